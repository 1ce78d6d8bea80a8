"""Feasibility, not in the code: the completion benchmark's fragment set of a mesh, whose exact union pinches along the shared
cut planes (so the merge falls back to Poisson), with balls around the faces at its non-manifold edges and its crossing faces
(single-linkage groups at 1 % of the diagonal, 0.5 % beyond) replaced by the merge's Poisson surface, as merge.folds_patched
does for one scan.  The share of the complete mesh's samples within 1e-5 and 0.25 % of the diagonal, patched and Poisson.
    CHREPAIR_SHARED=... python docs/bench-logs/fragment-union-patch-study.py MESH   (from the repository root)
"""
import sys, time, numpy as np, manifold3d as m3
from pathlib import Path
from chrepair import damage, mesh as M, merge as MG, backends as B
from chrepair.io import load_mesh, Fragment
sys.path.insert(0, ".")  # run from the repository root
from benchmarks import common
name = sys.argv[1] if len(sys.argv) > 1 else "cheburashka.obj"
d = Path(__import__("os").environ.get("CHREPAIR_SHARED", "../shared")) / "data" / "meshes"; refs = common.reference_planes(d)
V, F = load_mesh(d / name); diag = M.bbox_diagonal(V)
pieces, _ = damage.fragment_case(V, F, np.asarray(refs[name]["normal"]), float(refs[name]["offset"]))
frags = [Fragment(f"p{k}", Vp, Fp) for k, (Vp, Fp) in enumerate(pieces)]
t = time.perf_counter()
r = MG.merge(frags)
print("merge", f"{time.perf_counter()-t:.1f}s", r.info.get("exact"), r.info.get("exact_reason"))
parts = [B.to_manifold(f.V, M.wound_outwards(f.V, f.F)) for f in frags]
U, _ = B.drop_sliver_shells(B.manifold_union(parts))
UV, UF = B.from_manifold(U)
W, G = M.weld(UV, UF)
et = M.EdgeTable(G); print("welded counts", et.counts())
cr = B.self_intersecting_mask(W, G)
# faces at non-manifold edges
E = np.sort(np.c_[G[:, [0, 1]], G[:, [1, 2]], G[:, [2, 0]]].reshape(-1, 2), axis=1)
u, inv, cnt = np.unique(E, axis=0, return_inverse=True, return_counts=True)
bad_edge = cnt[inv.ravel()].reshape(-1, 3) > 2
bad = bad_edge.any(axis=1) | cr
print("bad faces", bad.sum(), "of which crossing", cr.sum())
C = W[G[bad]].mean(axis=1)
# balls: clusters of bad faces by proximity (grid of 1% diag)
from scipy.cluster.hierarchy import fcluster, linkage
lab = fcluster(linkage(C, "single"), 0.01 * diag, "distance") if len(C) > 1 else np.ones(1, int)
centres = np.array([C[lab == l].mean(0) for l in np.unique(lab)])
radii = np.array([np.linalg.norm(C[lab == l] - c, axis=1).max() for l, c in zip(np.unique(lab), centres)]) + 0.005 * diag
print("balls", len(radii), "max radius/diag", (radii.max() / diag).round(4))
P = r.V, r.F  # the merge's Poisson surface (it fell back)
holes = B.manifold_union([m3.Manifold.sphere(float(rr), 48).translate(tuple(c)) for c, rr in zip(centres, radii)])
reach = B.manifold_union([m3.Manifold.sphere(float(rr + 0.002 * diag), 48).translate(tuple(c)) for c, rr in zip(centres, radii)])
R = B.manifold_union([U - holes, B.to_manifold(*P) ^ reach])
RV, RF = B.from_manifold(R)
W2, G2 = M.weld(RV, RF)
print("patched: status", R.status(), "welded counts", M.EdgeTable(G2).counts(), "crossing", B.self_intersecting_mask(W2, G2).sum(), "parts", M.part_count(G2, len(W2)))
Ps, _, _ = M.sample_surface(V, F, 40000, seed=9)
for nm, (a, b) in {"patched": (RV, RF), "poisson": P}.items():
    dd = B.closest_on_surface(a, b, Ps, signed=False)[2] / diag
    print(nm, "within 1e-5", (dd < 1e-5).mean().round(4), "within 0.25%", (dd < 0.0025).mean().round(4))
