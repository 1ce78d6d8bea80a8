"""Alternate 1-worker batches of two checkouts on the throughput collection (drift hits both alike)."""
import os, sys, time
sys.path.insert(0, "/work/main")
from pathlib import Path
from benchmarks import throughput
collection = Path("/tmp/thr-new/collection")
codes = {"prev": "/tmp/prev", "new": "/work/main"}
os.chdir("/tmp")
for rnd in range(int(sys.argv[1])):
    for label in (("new", "prev") if rnd % 2 == 0 else ("prev", "new")):
        os.environ["PYTHONPATH"] = codes[label]
        out = Path(f"/tmp/thr-alt-{label}")
        t = time.strftime("%H:%M:%S")
        seconds, summary, cpu = throughput.run(collection, out, ["--workers", "1"])
        print(f"{t} round {rnd + 1} {label}: 1 worker {seconds:.1f} s, CPU {cpu:.1f} s, cores busy {cpu / seconds:.2f}, counts {summary['counts']}", flush=True)
