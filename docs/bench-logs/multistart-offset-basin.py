"""Study: the multi-start's coarse registration from the reference plane's normal (tilted 0-20 deg, three
random tilts each), started through the centroid of what is left (now) or at the offset of most mirror
support within 0.2 diagonals of it (MirrorRegistration.best_offset); the angle (deg) it converges to.
"""
import sys, time
from pathlib import Path
import numpy as np
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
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
from chrepair.symmetry.candidates import MULTISTART_OFFSET_SPAN, MULTISTART_OFFSET_SCALE
from chrepair.planes import plane_angle_deg, to_normalized_frame, reflect_points

WANT = set(sys.argv[1].split(","))
meshes = common.default_meshes(); refs = common.reference_planes(meshes)
work = Path("/tmp/bstudy/work-offset"); work.mkdir(parents=True, exist_ok=True)
params = DetectorParams(); ab = params.ablation
names = sorted({w.split(":")[0] for w in WANT})
for group, name, kind, mm, ref, hp in symmetric_cases(meshes, refs, names, (25, 40)):
    if f"{name}:{kind}" not in WANT: continue
    src = _write_case(group, name, kind, mm, work)
    merged = merge(load_inputs([src]))
    OV, OF = merged.V, merged.F
    diag = _mesh.bbox_diagonal(OV)
    invented, replaceable = replaceable_faces(OV, OF, merged.real_points, merged.on_break, 0.01 * diag, merged.filled)
    center, scale, Vn, Fn = _normalized(OV, OF)
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, {}, (center, scale), invented)
    reg = scorer.registration
    nref, dref = to_normalized_frame(np.asarray(ref["normal"]), ref["offset"], center, scale)
    coarse = MirrorRegistration(reg.P[::MULTISTART_SAMPLE_STRIDE], reg.N[::MULTISTART_SAMPLE_STRIDE])
    c = reg.P.mean(axis=0)
    print(name, kind, "ref score", round(scorer(nref, dref), 3), "centroid offset", round(float(nref @ c + dref), 3))
    for tilt in (0, 5, 10, 15, 20):
        out = {"now": [], "grid": []}
        for k in range(3 if tilt else 1):
            n0 = damage.tilted(nref, tilt, 1000 * tilt + k) if tilt else nref
            n1, d1 = coarse.refine(n0, -float(n0 @ c), ab.multistart_iterations, scale_start=ab.refine_scale_start)
            out["now"].append(round(plane_angle_deg(n1, nref), 1))
            t = time.perf_counter()
            d0 = coarse.best_offset(n0, c, MULTISTART_OFFSET_SPAN, ab.multistart_offsets, MULTISTART_OFFSET_SCALE)
            n1, d1 = coarse.refine(n0, d0, ab.multistart_iterations, scale_start=ab.refine_scale_start)
            out["grid"].append(round(plane_angle_deg(n1, nref), 1))
        print(f"   tilt {tilt:2d}: now {out['now']}  offset grid {out['grid']}  ({time.perf_counter()-t:.3f} s grid+refine)")
    sys.stdout.flush()
