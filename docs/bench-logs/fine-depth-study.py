"""The ogre's merge by screened Poisson at depths 7-10 and its depth-8 surface decimated (2026-12-23).

Run from the repository root: ``python docs/bench-logs/fine-depth-study.py``; output in
``fine-depth-study.txt``.  Strict: the share of 40k samples of the scan within 0.25 % of the
diagonal of the merged surface.
"""
import sys
import time

import numpy as np

sys.path.insert(0, ".")
from benchmarks import common  # noqa: E402
from chrepair import _threads, backends as B, mesh as M, merge as MG  # noqa: E402
from chrepair.io import Fragment, load_mesh  # noqa: E402

_threads.configure_process()
V, F = load_mesh(common.default_meshes() / "ogre.obj")
diag = M.bbox_diagonal(V)
P, _, _ = M.sample_surface(V, F, 40000, seed=9)


def strict(Vr, Fr):
    return (B.closest_on_surface(Vr, Fr, P, signed=False)[2] < 0.0025 * diag).mean()


print("depth | points | merge (s) | faces | strict")
for depth in (7, 8, 9, 10):
    for points in (200000, 400000):
        t0 = time.perf_counter()
        merged = MG.merge([Fragment("ogre", V, F)], depth=depth, points=points)
        print(depth, points, f"{time.perf_counter() - t0:.1f}", len(merged.F), f"{strict(merged.V, merged.F):.4f}", flush=True)
merged = MG.merge([Fragment("ogre", V, F)], depth=8, exact=False)
print("decimation of the depth-8 surface | faces | seconds | strict | crossing faces")
for share in (0.5, 0.25):
    t0 = time.perf_counter()
    Vd, Fd = B.decimate(merged.V, merged.F, 1.0 - share)
    print("fast-simplification", len(Fd), f"{time.perf_counter() - t0:.2f}", f"{strict(Vd, Fd):.4f}", int(B.self_intersecting_mask(Vd, Fd).sum()), flush=True)
    t0 = time.perf_counter()
    Vd, Fd = B.decimate_preserving(merged.V, merged.F, int(share * len(merged.F)))
    print("meshlab preservenormal", len(Fd), f"{time.perf_counter() - t0:.2f}", f"{strict(Vd, Fd):.4f}", int(B.self_intersecting_mask(Vd, Fd).sum()), flush=True)
