"""Study: the break agreement with reflections that float far in the air left out of its denominator.

A reflection that matches nothing, lies outside the solid (or less than the buried depth inside),
farther than K inlier distances from every surface, and nearer real surface than any break, now
contradicts the plane.  Variant K: such reflections are neither matched nor contradicted.
For every refusal case (rows file) scoring from MIN_SCORE: the repair's detection, then the best
plane's and its rival's agreement now and for each K.
    python air_study.py ROWS.json GROUP ...
"""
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

MIN_SCORE = 0.45
KS = (3, 5, 10)
rows = json.loads(Path(sys.argv[1]).read_text())
groups = set(sys.argv[2:])
wanted = {(r["group"], r["mesh"], r["kind"]): r for r in rows if r["group"] in groups and (r.get("score") or 0) >= MIN_SCORE}
meshes_dir = common.default_meshes()
planes_json = json.loads((meshes_dir / "planes.json").read_text())
refs = planes_json["planes"]
names = sorted(refs)
no_sym = sorted(planes_json.get("no_symmetry", {}))
generators = {
    "symmetric": lambda: refusal.symmetric_cases(meshes_dir, refs, names, (0, 25, 40)),
    "nothing-to-restore": lambda: refusal.nothing_to_restore_cases(meshes_dir, refs, names),
    "not-symmetric": lambda: refusal.other_cases(meshes_dir, no_sym, []),
    "two-objects": lambda: refusal.other_cases(meshes_dir, [], ["spot.obj", "max-planck.obj"]),
    "fragments": lambda: refusal.fragment_cases(meshes_dir, refs, names, "fragments"),
    "fragments-not-symmetric": lambda: refusal.fragment_cases(meshes_dir, {}, no_sym, "fragments-not-symmetric"),
    "hand-plane": lambda: refusal.hand_plane_cases(meshes_dir, refs, names),
}
work = Path("/tmp/air-study" + "-".join(sorted(groups))); work.mkdir(parents=True, exist_ok=True)
params = DetectorParams()

def agreements(reg, ab, rows_, surf, brk, n, d):
    tol = ab.score_inlier_distance
    inlier, loose, signed = reg._unmatched(n, d, surf, tol, rows_)
    if len(loose) == 0:
        return [1.0] * (1 + len(KS))
    _, _, to_break = brk.closest(loose, signed=False)
    explained = (signed >= -BURIED_DEPTH) & (to_break <= np.abs(signed) + tol)
    m = int(inlier.sum())
    out = [m / (m + int((~explained).sum()))]
    for k in KS:
        air = ~explained & (signed >= -BURIED_DEPTH) & (np.abs(signed) > k * tol)
        c = int((~explained & ~air).sum())
        out.append(m / (m + c) if m + c else 1.0)
    return out

print("| group | mesh | case | score | angle | now | " + " | ".join(f"K={k}" for k in KS) + " | rival angle | rival now | " + " | ".join(f"rival K={k}" for k in KS) + " |")
for group in sorted(groups):
    for case in generators[group]():
        g, name, kind, meshes, ref, hand = case
        if (g, name, kind) not in wanted:
            continue
        try:
            src = refusal._write_case(g, name, kind, meshes, work)
            fragments = load_inputs([src])
            m = merge(fragments)
            V, F = m.V, m.F
            diag = _mesh.bbox_diagonal(V)
            invented, replaceable = replaceable_faces(V, F, m.real_points, m.on_break, 0.01 * diag, m.filled)
            not_data = None if m.skipped else replaceable if len(fragments) > 1 else invented
            Vb, Fb, nd_b, rep_b = _bounded(V, F, not_data, replaceable)
            c, s, Vn, Fn = _normalized(Vb, Fb)
            if len(_mesh.open_half_edges(Fn)) or rep_b is None or not rep_b.any():
                print(f"| {g} | {name} | {kind} | skipped (open or no breaks) |", flush=True)
                continue
            scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, {}, (c, s), nd_b)
            surf, brk = SurfaceQueries(Vn, Fn), SurfaceQueries(Vn, Fn[rep_b])
            planes = []
            if hand is not None:
                planes.append((np.asarray(hand[:3]), hand[3], float("nan")))
            else:
                res = detect_symmetry(V, F, invented=not_data, breaks=replaceable)
                if not res.planes:
                    continue
                p = res.planes[0]
                planes.append((np.asarray(p.normal), p.offset, p.score))
                rv = getattr(p, "rival", None)
                if rv and rv.get("normal") is not None:
                    planes.append((np.asarray(rv["normal"]), rv["offset"], rv.get("score", float("nan"))))
            cells = []
            for normal, offset, score in planes:
                n, d = to_normalized_frame(normal, offset, c, s)
                ang = plane_errors(normal, offset, ref["normal"], ref["offset"], V)[0] if ref else float("nan")
                cells.append((score, ang, agreements(scorer.registration, scorer.ablation, scorer.rows, surf, brk, n, d)))
            sc, ang, ag = cells[0]
            line = f"| {g} | {name} | {kind} | {wanted[(g, name, kind)]['score']:.3f} | {ang:.1f} | " + " | ".join(f"{a:.3f}" for a in ag)
            if len(cells) > 1:
                line += f" | {cells[1][1]:.1f} | " + " | ".join(f"{a:.3f}" for a in cells[1][2])
            print(line + " |", flush=True)
        except Exception as exc:
            print(f"| {g} | {name} | {kind} | error {type(exc).__name__}: {exc} |", flush=True)
