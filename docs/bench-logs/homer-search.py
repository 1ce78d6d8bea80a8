"""Homer's 40 % broken half: is the reference plane among the detector's candidates, and where does each near it go? (python docs/bench-logs/homer-search.py homer.obj 40%-broken-half-15 [pool])"""
import sys, json, numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
import chrepair.symmetry.selection as sel
import chrepair.symmetry.detector as det
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair import mesh as _mesh
from chrepair.planes import plane_angle_deg, to_normalized_frame
from chrepair.symmetry import detect_symmetry, DetectorParams, plane_evidence
name, kind = sys.argv[1], sys.argv[2]
refs = json.load(open("/work/shared/data/meshes/planes.json"))["planes"]
ref = refs[name]
src = f"bench-out/refusal/{name.split('.')[0]}-symmetric-{kind}.ply"
frags = load_inputs([src]); merged = merge(frags)
OV, OF = merged.V, merged.F
diag = _mesh.bbox_diagonal(OV)
invented, replaceable = replaceable_faces(OV, OF, merged.real_points, merged.on_break, 0.01 * diag, merged.filled)
not_data = None if merged.skipped else invented
center, scale, Vn, Fn = det._normalized(OV, OF)
nref, dref = to_normalized_frame(np.asarray(ref["normal"]), ref["offset"], center, scale)
orig_select = sel.select_planes
orig_pool = sel.rescored_pool
def pool_spy(cand, scorer, params, helper=None, multistart=None):
    pool, starts, scales = orig_pool(cand, scorer, params, helper, multistart)
    # every candidate near the reference: its voted plane, its start, its score
    for c in range(len(cand.normals)):
        n = cand.normals[c]; a = plane_angle_deg(n, nref)
        if a < 6:
            st = starts.get(c)
            sa = plane_angle_deg(st[0], nref) if st is not None else float('nan')
            from chrepair.symmetry.registration import MirrorRegistration
            coarse = MirrorRegistration(scorer.registration.P[::4], scorer.registration.N[::4])
            for sc in (params.ablation.refine_scale_start, params.ablation.narrow_scale_start):
                cn, cd = coarse.refine(n, cand.offsets[c], params.ablation.screen_refine, scale_start=sc)
                print(f"    coarse from scale {sc}: angle {plane_angle_deg(cn, nref):.2f} score {scorer(cn, cd):.3f}")
            print(f"  cand {c} src {cand.source(c)} voted angle {a:.2f} start angle {sa:.2f} start score {scorer(*st) if st is not None else float('nan'):.3f} in pool {c in set(pool.tolist())}")
    from chrepair.planes import merge_planes as _mp
    n_kp = cand.n_keypoint
    kv = np.flatnonzero(cand.weights[:n_kp] > 0)
    order = np.argsort(-cand.weights[kv], kind="stable")
    print("keypoint candidates voted", len(kv), "rank of 1147 by weight", int(np.flatnonzero(kv[order] == 1147)[0]) if 1147 in kv else None)
    keep, sizes = _mp(cand.normals[kv], cand.offsets[kv], cand.weights[kv], params.merge_angle, params.merge_offset)
    reps = kv[keep]
    print("distinct", len(reps), "rank of 1147 among distinct", int(np.flatnonzero(reps == 1147)[0]) if 1147 in reps else None)
    for r in reps[:40]:
        a = plane_angle_deg(cand.normals[r], nref)
        if a < 12: print("   distinct rep", int(r), "rank", int(np.flatnonzero(reps == r)[0]), "angle %.2f weight %.1f" % (a, cand.weights[r]))
    print("pool", len(pool), [ (int(c), round(plane_angle_deg(starts.get(c,(cand.normals[c],0))[0], nref),1), round(scorer(*starts[c]),3) if c in starts else None) for c in pool])
    return pool, starts, scales
def spy(cand, samples, scorer, rule, params, helper=None, multistart=None):
    print("reference plane score (this scorer):", round(scorer(nref, dref), 3))
    n1, d1, refined = sel.refine_plane(scorer.registration, nref, dref, params, registered=True)
    print("reference polished:", round(plane_angle_deg(n1, nref), 2), round(scorer(n1, d1), 3), refined)
    n2, d2, r2 = sel.refine_plane(scorer.registration, nref, dref, params, registered=False)
    print("reference refined fully:", round(plane_angle_deg(n2, nref), 2), round(scorer(n2, d2), 3), r2)
    found = orig_select(cand, samples, scorer, rule, params, helper, multistart)
    return found
sel.select_planes = spy; det.select_planes = spy
sel.rescored_pool = pool_spy
res = detect_symmetry(OV, OF, params=DetectorParams(ablation=__import__("chrepair.symmetry", fromlist=["Ablation"]).Ablation(rescore_pool=int(sys.argv[3]) if len(sys.argv) > 3 else 16)), invented=not_data)
p = res.planes[0]
print("detected angle", plane_angle_deg(np.asarray(p.normal), np.asarray(ref["normal"])), "score", p.score, "buried", p.buried_share)
