import numpy as np, sys, time
from chrepair import backends, mesh as M, seams
d = np.load(sys.argv[1])
V, F = M.weld(d["V"], d["F"])
crossing = backends.self_intersecting_mask(V, F)
parts = M.part_count(F, len(V))
print("faces", len(F), "crossing", crossing.sum(), "parts", parts, flush=True)
def fill(mask, rings):
    t = time.perf_counter()
    out = seams._filled(V, F, mask, rings, 600.0)
    return out, round(time.perf_counter() - t, 1)
for rings in [int(r) for r in sys.argv[2:]]:
    cut = M.grown_faces(F, len(V), crossing, rings)
    apart = seams.cut_islands(F, len(V), cut)
    (V1, F1), t1 = fill(crossing, rings)
    e = M.EdgeTable(F1)
    ob = M.open_half_edges(F1)
    # open-edge vertices at island positions
    isl_pos = {tuple(p) for p in V[np.unique(F[apart])]} if apart.any() else set()
    at_isl = sum(tuple(V1[v]) in isl_pos for v in np.unique(ob)) if len(ob) else 0
    print(f"rings {rings}: cut {cut.sum()} apart {apart.sum()} | first: {e.counts()} parts {M.part_count(F1, len(V1))} open-edge vertices {len(np.unique(ob))} at islands {at_isl} ({t1}s)", flush=True)
    if apart.any():
        (V2, F2), t2 = fill(cut | apart, 0)
        e2 = M.EdgeTable(F2)
        print(f"   retry: {e2.counts()} parts {M.part_count(F2, len(V2))} ({t2}s)", flush=True)
