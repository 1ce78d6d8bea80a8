"""Prototype (not used by chrepair): a fragment set merged without Poisson. Each piece loses its faces lying on another piece (shared walls), the rest is welded by position, the faces at the open and non-manifold edges and `rings` rings around them are cut out, and the holes are capped by merge.holes_closed. Run on the completion benchmark's fragment folders (benchmarks.complete --work /work/bench-c/w)."""
import numpy as np
from pathlib import Path
from chrepair import backends, mesh as _mesh
from chrepair.io import load_mesh
from chrepair.merge import holes_closed
from scipy.sparse import coo_matrix
for name in ["cheburashka", "armadillo", "max-planck"]:
    pieces = [load_mesh(p) for p in sorted(Path(f"/work/bench-c/w/{name}-fragments").glob("*.ply"))]
    Vall = np.concatenate([V for V, _ in pieces]); diag = _mesh.bbox_diagonal(Vall)
    keep = []
    for i, (V, F) in enumerate(pieces):
        Vo, Fo = _mesh.concatenate([pieces[j] for j in range(len(pieces)) if j != i])
        pts = np.concatenate([V[F].reshape(-1, 3), V[F].mean(axis=1)])
        d = backends.closest_on_surface(Vo, Fo, pts, signed=False)[2].reshape(-1) / diag
        dv = d[: 3 * len(F)].reshape(-1, 3).max(axis=1); dc = d[3 * len(F):]
        keep.append((V, F[~((dv < 1e-6) & (dc < 1e-6))]))
    V, F = _mesh.weld(*_mesh.concatenate(keep))
    for rings in (1, 2, 3):
        t = _mesh.EdgeTable(F)
        bad_edge = t.count != 2
        bad = np.zeros(len(F), bool); bad[t.face[bad_edge[t.edge]]] = True
        # faces sharing a vertex with a bad face, `rings` times
        for _ in range(rings):
            verts = np.unique(F[bad]); vb = np.zeros(len(V), bool); vb[verts] = True
            bad |= vb[F].any(axis=1)
        Fk = F[~bad]
        closed, info = holes_closed(V, Fk, source=name)
        if closed is None:
            print(name, rings, "rings: removed", bad.sum(), "faces:", info.get("exact_reason")); continue
        Vc, Fc, filled = closed
        st = backends.manifold_with_status(Vc, Fc)[1]
        cross = int(backends.self_intersecting_mask(Vc, Fc).sum())
        A = _mesh.face_normals_and_areas(Vc, Fc)[1]
        print(name, rings, "rings: removed", bad.sum(), "faces; closed:", st, "crossing", cross, "kept exactly", f"{A[~filled].sum()/A.sum():.1%}", "holes", info.get("holes_filled"))
        Vi, Fi = _mesh.concatenate(pieces)
        Q = _mesh.sample_surface(Vc, Fc, 20000, seed=1)[0]
        dq = backends.closest_on_surface(Vi, Fi, Q, signed=False)[2] / diag
        print("    the closed set's surface within 0.25 % of the diagonal of the pieces:", f"{(dq < 0.0025).mean():.1%}", "p99", f"{np.percentile(dq, 99):.4f}", "max", f"{dq.max():.4f}")
