"""The refill's steps replayed with MeshLab's "prevent self-intersections" filling on the 2.5M-face scan-like
max-planck's replica as 444340b wrote it (373 crossing faces): `python seams-prevented-after.py REPLICA.stl 0 1 1 2 2 3 3`.
Each step cuts out the faces still crossing and the rings given, widens the cut (seams.widened_cut) and fills
it (the code of this commit: prevented, then what is left open plainly); kept as the refill keeps a step."""
import sys, time
import numpy as np
from chrepair import _threads
_threads.configure_process()
import trimesh
from chrepair import mesh as M, seams, backends
m = trimesh.load(sys.argv[1], process=False)
V, F = M.weld(np.asarray(m.vertices, np.float64), np.asarray(m.faces))
V0, F0 = V, F
diag = float(np.linalg.norm(V.max(0) - V.min(0)))
crossing = backends.self_intersecting_mask(V, F)
print("crossing", crossing.sum(), flush=True)
original = backends.SurfaceQueries(V, F)
for rings in [int(x) for x in sys.argv[2:]]:
    if not crossing.any():
        break
    t = time.perf_counter()
    cut = M.grown_faces(F, len(V), crossing, rings)
    w, i, p = seams.widened_cut(V, F, cut, diag)
    V2, F2 = seams._filled(V, F, w, 0, 600, prevented=True)
    c = M.EdgeTable(F2).counts(); parts = M.part_count(F2, len(V2))
    c2 = seams.crossing_after_change(V, F, crossing, V2, F2)
    moved = max(original.closest(V2, signed=False)[2].max(), backends.closest_on_surface(V2, F2, V0, signed=False)[2].max()) / diag
    kept = c == (0, 0, 0) and parts == 1 and c2.sum() < crossing.sum()
    print(f"rings {rings}: cut {cut.sum()} widened {w.sum()} counts {c} parts {parts} crossing {crossing.sum()} -> {c2.sum()} moved {moved:.4f} kept {kept} {time.perf_counter()-t:.0f}s", flush=True)
    if kept:
        V, F, crossing = V2, F2, c2
print("final crossing", crossing.sum(), "counts", M.EdgeTable(F).counts())
