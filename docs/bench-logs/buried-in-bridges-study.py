"""Study: how much of each plane's buried share lies in Poisson's bridges, not in material that was scanned.

For the refusal benchmark's cases listed in a rows file (``--out`` of ``benchmarks.refusal``) that
score at least ``MIN_SCORE``: the repair's steps up to detection (merge, replaceable faces, detection
with them as breaks), then the detected plane's buried share as now, and with the buried reflections
whose closest face is invented (a bridge, a filled hole: not data) left out.  The detection is the
repair's: what it leaves out of detection (``not_data`` in ``chrepair.repair``) and its breaks.
    python docs/bench-logs/buried-in-bridges-study.py ROWS.json [GROUP ...]
"""
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks import common, refusal
from chrepair import mesh as _mesh
from chrepair.backends import SurfaceQueries
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.planes import to_normalized_frame
from chrepair.symmetry import DetectorParams, detect_symmetry, features
from chrepair.symmetry.detector import _bounded, _normalized
from chrepair.symmetry.registration import BURIED_DEPTH
from chrepair.symmetry.selection import build_scorer
from chrepair.union import replaceable_faces

MIN_SCORE = 0.45
rows = json.loads(Path(sys.argv[1]).read_text())
groups = set(sys.argv[2:]) or {r["group"] for r in rows}
wanted = {(r["group"], r["mesh"], r["kind"]) for r in rows if r["group"] in groups and (r.get("score") or 0) >= MIN_SCORE}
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
}
work = Path("/tmp/buried-bridges"); work.mkdir(parents=True, exist_ok=True)
params = DetectorParams()
print("| group | mesh | case | score | break agreement | buried | buried, bridges left out | invented share |")
print("|---|---|---|---|---|---|---|---|")
for group in sorted(groups):
    for case in generators[group]():
        g, name, kind, meshes = case[:4]
        if (g, name, kind) not in wanted:
            continue
        src = refusal._write_case(g, name, kind, meshes, work)
        fragments = load_inputs([src])
        m = merge(fragments)
        V, F = m.V, m.F
        diag = _mesh.bbox_diagonal(V)
        invented, replaceable = replaceable_faces(V, F, m.real_points, m.on_break, 0.01 * diag, m.filled)
        # what the repair leaves out of detection (chrepair.repair)
        not_data = None if m.skipped else replaceable if len(fragments) > 1 else invented
        res = detect_symmetry(V, F, invented=not_data, breaks=replaceable)
        if not res.planes:
            continue
        p = res.planes[0]
        Vb, Fb, inv_b, nd_b = _bounded(V, F, invented, not_data)
        c, s, Vn, Fn = _normalized(Vb, Fb)
        if len(_mesh.open_half_edges(Fn)):
            continue
        scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, {}, (c, s), nd_b)
        n, d = to_normalized_frame(np.asarray(p.normal), p.offset, c, s)
        reg, ab = scorer.registration, scorer.ablation
        inlier, loose, signed = reg._unmatched(n, d, SurfaceQueries(Vn, Fn), ab.score_inlier_distance, scorer.rows)
        _, face, _ = SurfaceQueries(Vn, Fn).closest(loose, signed=True)
        buried = signed < -BURIED_DEPTH
        in_bridges = buried & inv_b[face]
        print(f"| {g} | {name} | {kind} | {p.score:.3f} | {p.break_agreement:.3f} | {buried.sum() / len(inlier):.4f} | "
              f"{(buried & ~in_bridges).sum() / len(inlier):.4f} | {inv_b.mean():.3f} |", flush=True)
