import sys, json, time, numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
import chrepair.symmetry.detector as det
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair import mesh as _mesh
from chrepair.planes import plane_angle_deg
from chrepair.symmetry import detect_symmetry, DetectorParams, Ablation
refs = json.load(open("/work/shared/data/meshes/planes.json"))["planes"]
cases = [("homer.obj","40%-broken-half-15"),("homer.obj","40%-rough-15"),("cheburashka.obj","40%-broken-half-15"),("cheburashka.obj","40%-rough-15"),("armadillo.obj","40%-broken-half-15"),("suzanne.obj","40%-broken-half-15"),("ogre.obj","40%-broken-half-15")]
for name, kind in cases:
    src = f"bench-out/refusal/{name.split('.')[0]}-symmetric-{kind}.ply"
    frags = load_inputs([src]); merged = merge(frags)
    OV, OF = merged.V, merged.F
    diag = _mesh.bbox_diagonal(OV)
    invented, replaceable = replaceable_faces(OV, OF, merged.real_points, merged.on_break, 0.01 * diag, merged.filled)
    not_data = None if merged.skipped else invented
    for pool in (16, 32, 48):
        t = time.time()
        res = detect_symmetry(OV, OF, params=DetectorParams(ablation=Ablation(rescore_pool=pool)), invented=not_data)
        p = res.planes[0]
        print(name, kind, "pool", pool, "angle %.2f score %.3f buried %.3f  %.1fs" % (plane_angle_deg(np.asarray(p.normal), np.asarray(refs[name]["normal"])), p.score, p.buried_share, time.time()-t), flush=True)
