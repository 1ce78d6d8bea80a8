"""Repair the 2.5M scan-like max-planck in-process; dump the inputs of seams._refilled, then stop."""
import sys, time, os
import numpy as np
sys.path.insert(0, "/work/main")
from chrepair import _threads
_threads.configure_process()
from benchmarks import speed, common
from chrepair import seams
meshes = common.default_meshes()
refs = common.reference_planes(meshes)
t = time.perf_counter()
path = speed.make_input(meshes, "max-planck.obj", 2_500_000, refs["max-planck.obj"], "/tmp/big", 5e-4)
print("input", path, round(time.perf_counter() - t, 1), flush=True)
_orig = seams._refilled
def dumped(V, F, crossing, seam, diag, seams_of, failed):
    np.savez("/tmp/big/refill-in.npz", V=V, F=F, crossing=crossing, seam=seam, diag=diag)
    print("dumped at", round(time.perf_counter() - t, 1), "faces", len(F), "crossing", crossing.sum(), "seam", seam.sum(), flush=True)
    os._exit(0)
seams._refilled = dumped
from chrepair import cli
cli.main(["repair", str(path), "-o", "/tmp/big/out", "-q"])
