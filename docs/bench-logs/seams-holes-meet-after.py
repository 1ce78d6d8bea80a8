import sys, time
import numpy as np
sys.path.insert(0, "/work/main")
from chrepair import _threads
_threads.configure_process()
from chrepair import mesh as M, seams, backends
d = np.load("/tmp/big/replay-out.npz"); V, F = d["V"], d["F"]
diag = float(np.load("/tmp/big/refill-in.npz")["diag"])
t = time.perf_counter()
crossing = backends.self_intersecting_mask(V, F)
print("crossing", crossing.sum(), round(time.perf_counter() - t, 1), flush=True)
for rings, maxd in seams.ROUNDS:
    if not crossing.any(): break
    print(" grown", M.grown_faces(F, len(V), crossing, rings).sum(), flush=True)
    edges = M.edges_unique(F)
    target = float(np.median(np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)))
    t = time.perf_counter()
    V2, F2 = backends.remesh_faces(V, F, crossing, rings, 0.5 * target, maxd * diag)
    V2, F2 = M.weld(V2.astype(np.float32).astype(np.float64), F2)
    c = M.EdgeTable(F2).counts()
    t1 = time.perf_counter() - t
    if c != (0, 0, 0):
        print(f"round {rings}: counts {c} {t1:.1f}s", flush=True); continue
    c2 = seams.crossing_after_change(V, F, crossing, V2, F2)
    print(f"round {rings}: crossing {crossing.sum()} -> {c2.sum()} remesh {t1:.1f}s total {time.perf_counter()-t:.1f}s", flush=True)
    if c2.sum() < crossing.sum():
        V, F, crossing = V2, F2, c2
import sys, time
import numpy as np
sys.path.insert(0, "/work/main")
from chrepair import _threads
_threads.configure_process()
from chrepair import mesh as M, seams, backends
d = np.load("/tmp/big/replay-out.npz"); V, F = d["V"], d["F"]
d0 = np.load("/tmp/big/refill-in.npz"); V0, F0, diag = d0["V"], d0["F"], float(d0["diag"])
crossing = backends.self_intersecting_mask(V, F)
lab = M.component_labels(F, len(V))
# clusters of crossing faces (by shared vertex growth)
g = M.grown_faces(F, len(V), crossing, 2)
idx, labels = M.face_components(F, g)
print("crossing", crossing.sum(), "clusters (2-ring)", len(np.unique(labels)), "sizes", sorted(np.bincount(labels).tolist())[-8:], flush=True)
original = backends.SurfaceQueries(V0, F0)
for rings in [int(x) for x in sys.argv[1:]]:
    t = time.perf_counter()
    cut = M.grown_faces(F, len(V), crossing, rings)
    w, i, p = seams.widened_cut(V, F, cut, diag)
    out = seams._filled(V, F, w, 0, 600)
    V2, F2 = out
    c = M.EdgeTable(F2).counts(); parts = M.part_count(F2, len(V2))
    c2 = seams.crossing_after_change(V, F, crossing, V2, F2)
    moved = max(original.closest(V2, signed=False)[2].max(), backends.closest_on_surface(V2, F2, V0, signed=False)[2].max()) / diag
    print(f"rings {rings}: cut {cut.sum()} widened {w.sum()} counts {c} parts {parts} crossing -> {c2.sum()} moved {moved:.4f} {time.perf_counter()-t:.0f}s", flush=True)
import sys, time
import numpy as np
sys.path.insert(0, "/work/main")
from chrepair import _threads
_threads.configure_process()
import pymeshlab
from chrepair import mesh as M, seams, backends, _remesh_process
orig = pymeshlab.MeshSet.meshing_close_holes
def patched(self, **k):
    k["selfintersection"] = True
    return orig(self, **k)
pymeshlab.MeshSet.meshing_close_holes = patched
d = np.load(sys.argv[1]); V, F = d["V"], d["F"]
d0 = np.load("/tmp/big/refill-in.npz"); V0, F0, diag = d0["V"], d0["F"], float(d0["diag"])
crossing = backends.self_intersecting_mask(V, F) if "crossing" not in d else d["crossing"]
print("crossing", crossing.sum(), flush=True)
original = backends.SurfaceQueries(V0, F0)
for rings in [int(x) for x in sys.argv[2:]]:
    t = time.perf_counter()
    cut = M.grown_faces(F, len(V), crossing, rings)
    w, i, p = seams.widened_cut(V, F, cut, diag)
    V2, F2 = _remesh_process.refill(V, F, w, 0)
    V2, F2 = M.weld(V2.astype(np.float32).astype(np.float64), F2)
    t1 = time.perf_counter() - t
    c = M.EdgeTable(F2).counts(); parts = M.part_count(F2, len(V2))
    c2 = seams.crossing_after_change(V, F, crossing, V2, F2)
    moved = max(original.closest(V2, signed=False)[2].max(), backends.closest_on_surface(V2, F2, V0, signed=False)[2].max()) / diag
    print(f"rings {rings}: cut {cut.sum()} widened {w.sum()} counts {c} parts {parts} crossing -> {c2.sum()} moved {moved:.4f} fill {t1:.0f}s {time.perf_counter()-t:.0f}s", flush=True)
