"""Is a wrong plane a search failure or the score's choice? The detector's plane against the reference plane and its narrow registrations.

    python docs/bench-logs/reference-reached.py MESH:LEVEL:KIND [...]

Each case is cut by chrepair.damage.damage_cases and rounded to float32 (as the refusal benchmark reads
its PLY inputs); prints the chosen plane's score and angle, the reference plane's score, and the best score of
the reference registered from Tukey scales 0.05, 0.03 and 0.015 (20 iterations) and how far that moved.
Output of 2026-12-22 (code f432837): reference-reached.txt.
"""
import json, sys, numpy as np
from pathlib import Path
from chrepair import damage
from chrepair.io import load_mesh
from chrepair.symmetry.detector import detect_symmetry, planes_evidence
from chrepair.symmetry import detector as D, features
from chrepair.symmetry.selection import build_scorer
from chrepair.symmetry.params import DetectorParams
from chrepair.planes import plane_errors, plane_angle_deg
Mdir = Path("/work/shared/data/meshes")
refs = json.load(open(Mdir/"planes.json"))["planes"]
cases = [a.split(":") for a in sys.argv[1:]]
for name, level, kind in cases:
    V, F = load_mesh(Mdir/name); ref = refs[name]
    Vc, Fc = next((a, b) for k, a, b in damage.damage_cases(V, F, ref, int(level)) if k == kind)
    Vc = Vc.astype(np.float32).astype(float)
    r = detect_symmetry(Vc, Fc); p = r.planes[0]
    Vb, Fb, _ = D._bounded(Vc, Fc, None)
    center, scale, Vn, Fn = D._normalized(Vb, Fb)
    sc = build_scorer(Vn, Fn, features.hull_points(Vn), DetectorParams(), {}, (center, scale))
    n0, d0 = D.to_normalized_frame(np.array(ref["normal"]), ref["offset"], center, scale)
    best = (sc(n0, d0), 0.0)
    for s0 in (0.05, 0.03, 0.015):
        n, d = sc.registration.refine(n0, d0, 20, scale_start=s0)
        best = max(best, (sc(n, d), plane_angle_deg(n, n0)))
    print(f"{name} {level} {kind}: chosen {p.score:.3f} at {plane_errors(p.normal, p.offset, ref['normal'], ref['offset'], V)[0]:.1f} deg; reference {sc(n0, d0):.3f}; best registered near reference {best[0]:.3f} ({best[1]:.1f} deg from it)", flush=True)
