import sys, time, json
import numpy as np
sys.path.insert(0, sys.argv[1])
from chrepair import _threads
_threads.configure_process()
from chrepair import mesh as M, seams
print("code", seams.__file__, flush=True)
d = np.load("/tmp/big/refill-in.npz")
V, F, crossing, seam, diag = d["V"], d["F"], d["crossing"], d["seam"], float(d["diag"])
t0 = time.perf_counter()
f0 = seams._filled
def traced(V, F, mask, rings, limit):
    t = time.perf_counter(); r = f0(V, F, mask, rings, limit)
    print(f"  fill rings {rings} mask {int(mask.sum())}: {None if r is None else (M.EdgeTable(r[1]).counts(), M.part_count(r[1], len(r[0])))} {time.perf_counter()-t:.1f}s at {time.perf_counter()-t0:.0f}s", flush=True)
    return r
seams._filled = traced
if hasattr(seams, "widened_cut"):
    w0 = seams.widened_cut
    def tw(*a):
        t = time.perf_counter(); r = w0(*a); print(f"  widened {int(a[2].sum())} -> {int(r[0].sum())} islands {r[1]} pinches {r[2]} {time.perf_counter()-t:.1f}s", flush=True); return r
    seams.widened_cut = tw
failed = []
V2, F2, c2, s2, info = seams._refilled(V, F, crossing, seam, diag, lambda V, F, c: c, failed)
print("info", json.dumps(info), "crossing left", int(c2.sum()), "failed", failed, f"{time.perf_counter()-t0:.0f}s", flush=True)
np.savez("/tmp/big/replay-out.npz", V=V2, F=F2)
