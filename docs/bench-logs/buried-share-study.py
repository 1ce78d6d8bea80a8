"""Offline study: features of the detected plane beside the mirror score, on cases near min_score."""
import sys, json, time
from pathlib import Path
import numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
import open3d as o3d
from benchmarks import common
from benchmarks.refusal import symmetric_cases, other_cases, _write_case
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair import mesh as _mesh
from chrepair.symmetry import detect_symmetry, DetectorParams
from chrepair.symmetry.detector import _normalized
from chrepair.symmetry import features
from chrepair.symmetry.selection import build_scorer
from chrepair.planes import to_normalized_frame, reflect_points

WANT = {
 ("symmetric","armadillo.obj","0%-complete"),("symmetric","armadillo.obj","25%-broken-half-15"),("symmetric","armadillo.obj","25%-rough-15"),
 ("symmetric","cow.obj","40%-rough-15"),("symmetric","spot.obj","40%-rough-15"),("symmetric","cheburashka.obj","40%-sphere-a"),
 ("symmetric","spot.obj","40%-broken-half-15"),("symmetric","rocker-arm.obj","0%-complete"),("symmetric","max-planck.obj","25%-sphere-a"),
 ("symmetric","cheburashka.obj","25%-rough-15"),("symmetric","horse.ply","0%-complete"),("symmetric","horse.ply","25%-rough-15"),
 ("symmetric","cow.obj","40%-broken-half-15"),("symmetric","armadillo.obj","25%-sphere-a"),
 ("not-symmetric","stanford-bunny.obj","40%-broken-half-30"),("not-symmetric","stanford-bunny.obj","40%-sphere-a"),
 ("not-symmetric","fandisk.obj","40%-broken-half-15"),("not-symmetric","fandisk.obj","40%-rough-15"),
 ("not-symmetric","stanford-bunny.obj","25%-broken-half-30"),("not-symmetric","fandisk.obj","40%-sphere-a"),
 ("not-symmetric","fandisk.obj","25%-oblique-90"),("not-symmetric","fandisk.obj","0%-complete"),("not-symmetric","stanford-bunny.obj","0%-complete"),
 ("not-symmetric","stanford-bunny.obj","40%-oblique-90"),("not-symmetric","fandisk.obj","25%-broken-half-15"),
}
meshes = common.default_meshes(); refs = common.reference_planes(meshes)
work = Path("/tmp/study/work"); work.mkdir(parents=True, exist_ok=True)
names = sorted({n for g, n, k in WANT if g == "symmetric"})
not_sym = sorted({n for g, n, k in WANT if g == "not-symmetric"})
def cases():
    yield from symmetric_cases(meshes, refs, names, (0, 25, 40))
    yield from other_cases(meshes, not_sym, [], (0, 25, 40))
out = []
for group, name, kind, mm, ref, hp in cases():
    if (group, name, kind) not in WANT: continue
    src = _write_case(group, name, kind, mm, work)
    frags = load_inputs([src])
    merged = merge(frags)
    OV, OF = merged.V, merged.F
    diag = _mesh.bbox_diagonal(OV)
    invented, replaceable = replaceable_faces(OV, OF, merged.real_points, merged.on_break, 0.01 * diag, merged.filled)
    not_data = None if merged.skipped else invented
    res = detect_symmetry(OV, OF, params=DetectorParams(), invented=not_data)
    p = res.planes[0]
    center, scale, Vn, Fn = _normalized(OV, OF)
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), DetectorParams(), {}, (center, scale), not_data)
    n, d = to_normalized_frame(np.asarray(p.normal), p.offset, center, scale)
    reg = scorer.registration; rows = scorer.rows
    P = reg.P if rows is None else reg.P[rows]
    idx_rows = np.arange(len(reg.P)) if rows is None else rows
    s = P @ n + d
    row = dict(group=group, mesh=name, kind=kind, score=float(scorer(n, d)))
    ab = DetectorParams().ablation
    for t in (0.05, 0.1, 0.15):
        far = idx_rows[np.abs(s) > t]
        row[f"far{t}"] = float(reg.score(n, d, ab.score, ab.score_inlier_distance, ab.score_power, ab.score_weighting, rows=far)) if len(far) > 50 else float("nan")
        row[f"farshare{t}"] = float(len(far) / len(idx_rows))
    # reflections inside the solid, deeper than 1 % diag, not matched
    Pr, dist, idx, inl = reg._inliers(n, d, ab.score_inlier_distance, idx_rows, bound=ab.score_inlier_distance)
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(Vn.astype(np.float32)), o3d.core.Tensor(Fn.astype(np.uint32)))
    sd = scene.compute_signed_distance(o3d.core.Tensor(Pr.astype(np.float32))).numpy()
    for t in (0.01, 0.02):
        row[f"inside{t}"] = float(np.mean((~inl) & (sd < -t)))
        row[f"outside{t}"] = float(np.mean((~inl) & (sd > t)))
    row["ratio"] = float(np.mean(inl))
    print(json.dumps({k: (round(v, 3) if isinstance(v, float) else v) for k, v in row.items()}), flush=True)
    out.append(row)
json.dump(out, open("/tmp/study/features.json", "w"))
