"""Processor time of one refill step (chrepair._remesh_process.refill) on saved inputs, by rings."""
import sys, time
import numpy as np
sys.path.insert(0, sys.argv[1])  # the checkout whose code is timed
from chrepair import _remesh_process as rp
print("code:", rp.__file__)
print("| input | faces | crossing | rings | processor s | faces out |")
print("|---|---|---|---|---|---|")
for name in sys.argv[2:]:
    d = np.load(name)
    for r in (0, 1, 2, 3):
        t = time.process_time(); V, F = rp.refill(d["V"], d["F"], d["mask"], r); dt = time.process_time() - t
        print(f"| {name.split('/')[-1]} | {len(d['F'])} | {int(d['mask'].sum())} | {r} | {dt:.2f} | {len(F)} |", flush=True)
