"""Per case of missing-aware-score.json: the residuals of the chosen plane's reflected samples (no detection)."""
import json, sys, time
from pathlib import Path
import numpy as np
sys.path.insert(0, "/work/main")
from benchmarks.refusal import symmetric_cases, other_cases
from chrepair import _threads
_threads.configure_process()
from chrepair.io import Fragment, load_mesh
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair.repair import RepairOptions
from chrepair import mesh as _mesh
from chrepair.damage import fragment_set
from chrepair.symmetry import DetectorParams
from chrepair.symmetry.detector import _normalized, _bounded, _checked_mask
from chrepair.symmetry import features
from chrepair.symmetry.selection import build_scorer
from chrepair.planes import to_normalized_frame

meshes = Path("/work/shared/data/meshes")
pj = json.loads((meshes / "planes.json").read_text())
refs = pj["planes"]
which, out = sys.argv[1], Path(sys.argv[2])
part, parts = (int(x) for x in sys.argv[3].split("/"))
logged = {(r["group"], r["mesh"], r["kind"]): r for r in json.load(open("/work/main/docs/bench-logs/missing-aware-score.json"))}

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
opts = RepairOptions()
arrays = {}
for i, (group, name, kind, V, frags, ref) in enumerate(cases):
    if i % parts != part:
        continue
    row = logged.get((group, name, kind))
    if row is None or "plane" not in row:
        continue
    t0 = time.perf_counter()
    merged = merge(frags, depth=opts.depth, drop_fracture=opts.drop_fracture)
    O_V, O_F = merged.V, merged.F
    diag = _mesh.bbox_diagonal(O_V)
    invented, replaceable = replaceable_faces(O_V, O_F, merged.real_points, merged.on_break, opts.tau * diag)
    inv = None if merged.skipped else invented
    Vb, Fb, invb = _bounded(O_V, O_F, _checked_mask(inv, O_F))
    center, scale, Vn, Fn = _normalized(Vb, Fb)
    params = DetectorParams()
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, {}, (center, scale), invb)
    reg = scorer.registration
    p = row["plane"]
    n, d = to_normalized_frame(np.asarray(p[:3], float), float(p[3]), center, scale)
    Pr, dist, idx, inl = reg._inliers(n, d, 0.03, scorer.rows, bound=np.inf)
    res = np.abs(np.einsum("ij,ij->i", Pr - reg.P[idx], reg.N[idx]))
    inside = inl.copy()
    if reg.hull is not None:
        inside[~inl] = reg.hull.find_simplex(Pr[~inl]) >= 0
    # the sampling floor: each sample's residual against its own nearest other sample's tangent plane
    dd, ii = reg.tree.query(reg.P, k=2)
    own = np.abs(np.einsum("ij,ij->i", reg.P - reg.P[ii[:, 1]], reg.N[ii[:, 1]]))
    key = f"{group}|{name}|{kind}"
    arrays[key + "|res"] = np.where(inl, res, np.inf).astype(np.float32)
    arrays[key + "|dist"] = dist.astype(np.float32)
    arrays[key + "|inside"] = inside
    arrays[key + "|own"] = own.astype(np.float32)
    arrays[key + "|spacing"] = np.array([np.median(dd[:, 1])])
    np.savez_compressed(out, **arrays)
    print(key, f"score {row['score']:.3f}", f"{time.perf_counter() - t0:.1f}s", flush=True)
