"""Where the contradicted reflections of the detected plane land (break agreement's denominator)."""
import json, sys
from pathlib import Path
import numpy as np
sys.path.insert(0, "/work/main")
from chrepair._threads import configure_process
configure_process()
from benchmarks import common, refusal
from chrepair import mesh as _mesh
from chrepair.backends import SurfaceQueries
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.planes import to_normalized_frame, plane_errors
from chrepair.symmetry import DetectorParams, detect_symmetry, features
from chrepair.symmetry.detector import _bounded, _normalized
from chrepair.symmetry.registration import BURIED_DEPTH
from chrepair.symmetry.selection import build_scorer
from chrepair.union import replaceable_faces

meshes_dir = common.default_meshes()
refs = json.loads((meshes_dir / "planes.json").read_text())["planes"]
want = [tuple(a.split(":")) for a in sys.argv[1:]]  # name:kind e.g. ogre.obj:40%-broken-half-15
work = Path("/tmp/contradicted"); work.mkdir(exist_ok=True)
params = DetectorParams()
for name, kind in want:
    for case in refusal.symmetric_cases(meshes_dir, refs, [name], (int(kind.split("%")[0]),)):
        g, nm, k, meshes, ref = case[:5]
        if k != kind: continue
        src = refusal._write_case(g, nm, k, meshes, work)
        fragments = load_inputs([src])
        m = merge(fragments)
        V, F = m.V, m.F
        diag = _mesh.bbox_diagonal(V)
        invented, replaceable = replaceable_faces(V, F, m.real_points, m.on_break, 0.01 * diag, m.filled)
        not_data = None if m.skipped else replaceable if len(fragments) > 1 else invented
        res = detect_symmetry(V, F, invented=not_data, breaks=replaceable)
        p = res.planes[0]
        Vb, Fb, inv_b, nd_b, rep_b = _bounded(V, F, invented, not_data, replaceable)
        c, s, Vn, Fn = _normalized(Vb, Fb)
        scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, {}, (c, s), nd_b)
        n, d = to_normalized_frame(np.asarray(p.normal), p.offset, c, s)
        reg, ab = scorer.registration, scorer.ablation
        surf = SurfaceQueries(Vn, Fn)
        brk = SurfaceQueries(Vn, Fn[rep_b])
        tol = ab.score_inlier_distance
        inlier, loose, signed = reg._unmatched(n, d, surf, tol, scorer.rows)
        _, face, _ = surf.closest(loose, signed=True)
        _, _, to_break = brk.closest(loose, signed=False)
        explained = (signed >= -BURIED_DEPTH) & (to_break <= np.abs(signed) + tol)
        contra = ~explained
        a = np.abs(signed)
        print(f"\n{name} {kind}: score {p.score:.3f} agreement {p.break_agreement:.3f} angle {plane_errors(p.normal, p.offset, ref['normal'], ref['offset'], V)}; tol {tol:.4f} depth {BURIED_DEPTH}")
        print(f"  reflected {len(inlier)} matched {inlier.sum()} loose {len(loose)} explained {explained.sum()} contradicted {contra.sum()}  -> {inlier.sum()/(inlier.sum()+contra.sum()):.3f}")
        bins = [("buried", contra & (signed < -BURIED_DEPTH)),
                ("on surface (|s|<tol), normal/offset mismatch", contra & (signed >= -BURIED_DEPTH) & (a < tol)),
                ("outside tol..3tol", contra & (signed >= tol) & (a < 3 * tol)),
                ("outside 3tol..10tol", contra & (signed >= 3*tol) & (a < 10 * tol)),
                ("outside >10tol", contra & (signed >= 10 * tol)),
                ("inside shallow tol..depth", contra & (signed < -tol) & (signed >= -BURIED_DEPTH))]
        for lab, msk in bins:
            print(f"  {lab:48s} {msk.sum():6d}  ({msk.sum()/max(contra.sum(),1):.2f});  break within 2x|s|+tol: {(msk & (to_break <= 2*a + tol)).sum()}, within |s|+3tol: {(msk & (to_break <= a + 3*tol)).sum()}")
        # where: distance of contradicted points' ORIGINAL samples to the break surface (via reflecting back)
        Pc = loose[contra]
        Pback = Pc - 2 * (Pc @ n + d)[:, None] * n
        _, _, src_to_break = brk.closest(Pback, signed=False)
        print("  their source samples' distance to a break, quantiles (in tol):", np.round(np.quantile(src_to_break / tol, [0.1, 0.25, 0.5, 0.75, 0.9]), 2))
        print("  contradicted to-break quantiles (in tol):", np.round(np.quantile(to_break[contra] / tol, [0.1, 0.25, 0.5, 0.75, 0.9]), 2))
        print("  contradicted |signed| quantiles (in tol):", np.round(np.quantile(a[contra] / tol, [0.1, 0.25, 0.5, 0.75, 0.9]), 2))
        np.savez(f"/work/study/contra-{Path(name).stem}-{kind}.npz", loose=loose, signed=signed, to_break=to_break, contra=contra, face=face, Vn=Vn, Fn=Fn, rep=rep_b, n=n, d=d)
