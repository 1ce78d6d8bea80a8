"""Offline study: is an unmatched reflection explained by a break (it lands outside, beyond a replaceable face)?"""
import sys, json
from pathlib import Path
import numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from benchmarks import common
from benchmarks.refusal import symmetric_cases, other_cases, fragment_cases, _write_case
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair import mesh as _mesh
from chrepair.backends import SurfaceQueries
from chrepair.symmetry import detect_symmetry, DetectorParams
from chrepair.symmetry.detector import _normalized
from chrepair.symmetry import features
from chrepair.symmetry.selection import build_scorer
from chrepair.planes import to_normalized_frame

which = sys.argv[1]
meshes = common.default_meshes(); refs = common.reference_planes(meshes)
pj = json.loads((meshes / "planes.json").read_text())
work = Path(f"/tmp/bstudy/work-{which}"); work.mkdir(parents=True, exist_ok=True)
def cases():
    if which == "sym":
        yield from symmetric_cases(meshes, refs, sorted(refs), (25, 40))
    elif which == "frag":
        yield from fragment_cases(meshes, refs, sorted(refs), "fragments", (0, 1, 2))
    elif which == "not":
        yield from other_cases(meshes, sorted(pj["no_symmetry"]), [], (0, 25, 40))
    elif which == "fragnot":
        yield from fragment_cases(meshes, {}, sorted(pj["no_symmetry"]), "fragments-not-symmetric", (0, 1, 2))
ab = DetectorParams().ablation
out = []
for group, name, kind, mm, ref, hp in cases():
    src = _write_case(group, name, kind, mm, work)
    frags = load_inputs([src])
    merged = merge(frags)
    OV, OF = merged.V, merged.F
    diag = _mesh.bbox_diagonal(OV)
    invented, replaceable = replaceable_faces(OV, OF, merged.real_points, merged.on_break, 0.01 * diag, merged.filled)
    not_data = None if merged.skipped else replaceable if len(frags) > 1 else invented
    try:
        res = detect_symmetry(OV, OF, params=DetectorParams(), invented=not_data)
    except Exception as e:
        print(name, kind, "no plane", e); continue
    center, scale, Vn, Fn = _normalized(OV, OF)
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), DetectorParams(), {}, (center, scale), not_data)
    surface = SurfaceQueries(Vn, Fn)
    reg = scorer.registration
    rows = np.arange(len(reg.P)) if scorer.rows is None else scorer.rows
    planes = [("detected", np.asarray(res.planes[0].normal), res.planes[0].offset)]
    if ref is not None:
        planes.append(("reference", np.asarray(ref["normal"]), ref["offset"]))
    for label, n0, d0 in planes:
        n, d = to_normalized_frame(n0, d0, center, scale)
        Pr, dist, idx, inl = reg._inliers(n, d, ab.score_inlier_distance, rows, bound=ab.score_inlier_distance)
        loose = ~inl
        _, face, sd = surface.closest(Pr[loose], signed=True)
        rep = replaceable[face]
        inhull = reg.hull.find_simplex(Pr[loose]) >= 0
        row = dict(group=group, mesh=name, kind=kind, plane=label, score=float(scorer(n, d)), overlap=float(inl.mean()))
        if ref is not None:
            from chrepair.planes import plane_angle_deg
            row["angle"] = float(plane_angle_deg(n0, ref["normal"]))
        m = len(Pr)
        row["buried"] = float(np.count_nonzero(sd < -0.02) / m)
        row["replaceable_share"] = float(replaceable.mean())
        for t in (0.0, 0.01, 0.02):
            row[f"beyond{t}"] = float(np.count_nonzero((sd > t) & rep) / m)   # outside, nearest a break
            row[f"aside{t}"] = float(np.count_nonzero((sd > t) & ~rep) / m)   # outside, nearest real surface
        row["nearreal"] = float(np.count_nonzero((np.abs(sd) <= 0.0) | ((sd <= 0.02) & ~rep)) / m)
        checkable = inl.copy(); checkable[loose] = inhull
        explained = np.zeros(m, bool); explained[np.flatnonzero(loose)] = rep & (sd > -0.02)
        ch2 = checkable & ~explained
        row["checkable"] = float(checkable.mean()); row["checkable_break"] = float(ch2.mean())
        row["score_break"] = float(inl.mean() / np.sqrt(ch2.mean())) if ch2.any() else 0.0
        row["ratio_break"] = float(inl.sum() / max(1, (inl | (loose_mask := np.zeros(m, bool))).sum()))
        unexpl = loose.copy(); unexpl[np.flatnonzero(loose)] = ~(rep & (sd > -0.02))
        row["confirmed_of_explicable"] = float(inl.sum() / max(1, inl.sum() + unexpl.sum()))
        print(json.dumps({k: (round(v, 3) if isinstance(v, float) else v) for k, v in row.items()}), flush=True)
        out.append(row)
    json.dump(out, open(f"/tmp/bstudy/{which}.json", "w"))
