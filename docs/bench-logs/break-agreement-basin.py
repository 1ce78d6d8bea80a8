import sys
from pathlib import Path
import numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from benchmarks import common
from benchmarks.refusal import symmetric_cases, _write_case
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair import mesh as _mesh, damage
from chrepair.symmetry import DetectorParams
from chrepair.symmetry.detector import _normalized
from chrepair.symmetry import features
from chrepair.symmetry.selection import build_scorer, MULTISTART_SAMPLE_STRIDE
from chrepair.symmetry.registration import MirrorRegistration
from chrepair.planes import plane_angle_deg, to_normalized_frame
WANT = set(sys.argv[1].split(","))
meshes = common.default_meshes(); refs = common.reference_planes(meshes)
work = Path("/tmp/bstudy/work-pool"); work.mkdir(parents=True, exist_ok=True)
params = DetectorParams(); ab = params.ablation
names = sorted({w.split(":")[0] for w in WANT})
rng = np.random.default_rng(0)
for group, name, kind, mm, ref, hp in symmetric_cases(meshes, refs, names, (40,)):
    if f"{name}:{kind}" not in WANT: continue
    src = _write_case(group, name, kind, mm, work)
    merged = merge(load_inputs([src]))
    OV, OF = merged.V, merged.F
    diag = _mesh.bbox_diagonal(OV)
    invented, replaceable = replaceable_faces(OV, OF, merged.real_points, merged.on_break, 0.01 * diag, merged.filled)
    center, scale, Vn, Fn = _normalized(OV, OF)
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, {}, (center, scale), invented)
    reg = scorer.registration
    coarse = MirrorRegistration(reg.P[::MULTISTART_SAMPLE_STRIDE], reg.N[::MULTISTART_SAMPLE_STRIDE])
    nref, dref = to_normalized_frame(np.asarray(ref["normal"]), ref["offset"], center, scale)
    c = reg.P.mean(axis=0)
    print(name, kind, "ref score", round(scorer(nref, dref), 3), "centroid's distance to the plane", round(float(nref @ c + dref), 3))
    for tilt in (0, 5, 10, 15, 20):
        for point, label in ((c, "centroid"), (np.zeros(3), "bbox")):
            res = []
            for k in range(3 if tilt else 1):
                n0 = damage.tilted(nref, tilt, int(rng.integers(1 << 30))) if tilt else nref
                n1, d1 = coarse.refine(n0, -float(n0 @ point), ab.multistart_iterations, scale_start=ab.refine_scale_start)
                res.append(round(plane_angle_deg(n1, nref), 1))
            print(f"   tilt {tilt:2d} through {label:8s} -> angles {res}")
