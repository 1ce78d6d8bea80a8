import os, sys, time
sys.path.insert(0, "/work/main")
from pathlib import Path
from benchmarks import throughput
os.chdir("/tmp"); os.environ["PYTHONPATH"] = "/work/main"
seconds, summary, cpu = throughput.run(Path("/tmp/thr-new/collection"), Path("/tmp/thr-unique"), ["--workers", "1"])
print(f"{time.strftime('%H:%M:%S')} 1 worker {seconds:.1f} s, CPU {cpu:.1f} s, cores busy {cpu / seconds:.2f}, counts {summary['counts']}", flush=True)
