"""Experiment: which unmatched reflections are 'possibly missing' -- judged by the merged volume and by the nearest face's label."""
import json, sys, time
from pathlib import Path
import numpy as np
import trimesh
import open3d as o3d

from benchmarks.refusal import symmetric_cases, other_cases
from chrepair import _threads
_threads.configure_process()
from chrepair.io import Fragment, load_mesh
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair.repair import RepairOptions
from chrepair import mesh as _mesh
from chrepair.damage import fragment_set
from chrepair.symmetry import detect_symmetry, DetectorParams
from chrepair.symmetry.detector import _normalized, _bounded, _checked_mask
from chrepair.symmetry import features
from chrepair.symmetry.selection import build_scorer
from chrepair.planes import to_normalized_frame, plane_errors

meshes = Path("/work/shared/data/meshes")
pj = json.loads((meshes / "planes.json").read_text())
refs = pj["planes"]
which, out = sys.argv[1], Path(sys.argv[2])
part, parts = (int(x) for x in sys.argv[3].split("/"))


def fragment_cases():
    for name in ["armadillo.obj", "cheburashka.obj", "cow.obj", "homer.obj", "horse.ply", "max-planck.obj", "rocker-arm.obj", "spot.obj"]:
        V, F = load_mesh(meshes / name)
        for seed in range(3):
            kept, dropped = fragment_set(V, F, refs[name]["normal"], refs[name]["offset"], seed=seed)
            yield "fragments", name, f"fragments-{seed}", V, [Fragment(f"piece-{k}", *m) for k, m in enumerate(kept)], refs[name]


def single_cases(gen):
    for group, name, kind, (V, Vc, Fc), ref, _ in gen:
        yield group, name, kind, V, [Fragment("input", Vc, Fc)], ref


if which == "symmetric":
    cases = single_cases(symmetric_cases(meshes, refs, sorted(refs), [0, 25, 40]))
elif which == "not-symmetric":
    cases = single_cases(other_cases(meshes, sorted(pj.get("no_symmetry", {})), []))
else:
    cases = fragment_cases()
rows = []
opts = RepairOptions()
for i, (group, name, kind, V, frags, ref) in enumerate(cases):
    if i % parts != part:
        continue
    t0 = time.perf_counter()
    merged = merge(frags, depth=opts.depth, drop_fracture=opts.drop_fracture)
    O_V, O_F = merged.V, merged.F
    diag = _mesh.bbox_diagonal(O_V)
    invented, replaceable = replaceable_faces(O_V, O_F, merged.real_points, merged.on_break, opts.tau * diag)
    inv = None if merged.skipped else invented
    res = detect_symmetry(O_V, O_F, params=DetectorParams(), invented=inv)
    row = {"group": group, "mesh": name, "kind": kind, "replaceable_share": float(np.mean(replaceable))}
    if not res.planes:
        rows.append(row); continue
    p = res.planes[0]
    row["score"] = p.score
    row["plane"] = [*p.normal, p.offset]
    row["rival"] = res.stats.get("rival")
    if ref is not None:
        row["angle"], row["offset"] = plane_errors(p.normal, p.offset, ref["normal"], ref["offset"], V)
    Vb, Fb, invb = _bounded(O_V, O_F, _checked_mask(inv, O_F))
    center, scale, Vn, Fn = _normalized(Vb, Fb)
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), DetectorParams(), {}, (center, scale), invb)
    reg = scorer.registration
    Vfull = ((O_V - center) / scale).astype(np.float32)
    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(o3d.core.Tensor(Vfull), o3d.core.Tensor(O_F.astype(np.uint32)))
    n, d = to_normalized_frame(np.asarray(p.normal, float), float(p.offset), center, scale)
    c = DetectorParams().ablation.score_inlier_distance
    Pr, dist, idx, inl = reg._inliers(n, d, c, scorer.rows, bound=np.inf)
    u = np.einsum("ij,ij->i", Pr - reg.P[idx], reg.N[idx]) / c
    tuk = np.where(inl & (np.abs(u) < 1.0), (1.0 - u**2) ** 2, 0.0)
    q = o3d.core.Tensor(Pr.astype(np.float32))
    sd = scene.compute_signed_distance(q).numpy()
    nearest_face = scene.compute_closest_points(q)["primitive_ids"].numpy().astype(np.int64)
    repl = replaceable[nearest_face]
    inhull = inl.copy(); inhull[~inl] = reg.hull.find_simplex(Pr[~inl]) >= 0
    f = {"overlap_tukey": float(tuk.mean()), "overlap": float(inl.mean()), "hull_checkable": float(inhull.mean()), "samples": int(len(Pr))}
    um = ~inl
    for t in (0.0, 0.01, 0.02, 0.04):
        f[f"outside_{t}"] = float((um & (sd > t)).mean())
        f[f"outside_repl_{t}"] = float((um & (sd > t) & repl).mean())
        f[f"inside_{t}"] = float((um & (sd < -t)).mean())
    f["unmatched_repl"] = float((um & repl).mean())
    f["unmatched_outside_hull"] = float((um & ~inhull).mean())
    f["unmatched_outside_hull_repl"] = float((um & ~inhull & repl).mean())
    row["f"] = f
    row["time"] = time.perf_counter() - t0
    rows.append(row)
    print(group, name, kind, f"score {p.score:.3f} angle {row.get('angle', float('nan')):.1f}", {k: round(v, 3) for k, v in f.items()}, f"{row['time']:.1f}s", flush=True)
    out.write_text(json.dumps(rows, indent=1, default=float))
