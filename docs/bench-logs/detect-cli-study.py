"""`chrepair detect` before and after it reads the inputs as the repair does (2026-12-24).

Each mesh with a reference plane, cut 25 % and 40 % by a half-space 20 deg
from its plane (the completion benchmark's cut-25 and cut-40) and a ball cut
25 % (the refusal benchmark's sphere-a): the bare detector on the mesh as
given (what `chrepair detect` ran before) against `chrepair.repair.detect_planes`
(what it runs now, the repair's own choice).  A plane is right within 5 deg and
2 % of the diagonal (``benchmarks.detect.SUCCESS_ANGLE``, ``SUCCESS_OFFSET``).

    PYTHONPATH=. .venv/bin/python docs/bench-logs/detect-cli-study.py WORKDIR
"""
import sys
from pathlib import Path

import numpy as np
import trimesh

from benchmarks import common
from benchmarks.detect import SUCCESS_ANGLE, SUCCESS_OFFSET
from chrepair import _threads, damage
from chrepair.io import load_mesh
from chrepair.planes import plane_errors
from chrepair.repair import detect_planes
from chrepair.symmetry import detect_symmetry

_threads.configure_process()
work = Path(sys.argv[1])
work.mkdir(parents=True, exist_ok=True)
meshes = common.default_meshes()
refs = common.reference_planes(meshes)
print("| mesh | case | bare detector: angle (deg) / offset | detect now: angle / offset | verdict | rule |")
print("|---|---|---|---|---|---|")
counts = {"bare right": 0, "now right": 0, "now right trusted": 0, "now wrong trusted": 0, "cases": 0}
for name in sorted(refs):
    V, F = load_mesh(meshes / name)
    n_ref, d_ref = np.asarray(refs[name]["normal"], float), float(refs[name]["offset"])
    cases = [(f"cut-{lv}", lambda lv=lv: damage.cut_halfspace(V, F, damage.tilted(n_ref, 20.0), lv / 100.0)[:2]) for lv in (25, 40)]
    cases.append(("25%-sphere-a", lambda: next((Vd, Fd) for kind, Vd, Fd in damage.damage_cases(V, F, refs[name], 25) if kind == "sphere-a")))
    for case, make in cases:
        try:
            Vc, Fc = make()
        except Exception as exc:  # an open mesh cannot be cut by a boolean ball
            print(f"| {name} | {case} | skipped: {exc} | | | |")
            continue
        path = work / f"{Path(name).stem}-{case}.ply"
        trimesh.Trimesh(Vc, Fc, process=False).export(path)
        bare = detect_symmetry(Vc, Fc)
        found = detect_planes([path])
        a0 = plane_errors(bare.planes[0].n, bare.planes[0].d, n_ref, d_ref, V) if bare.planes else (float("inf"), float("inf"))
        p = found.planes[0] if found.planes else None
        a1 = plane_errors(np.asarray(p["normal"]), p["offset"], n_ref, d_ref, V) if p else (float("inf"), float("inf"))
        right0, right1 = [a[0] < SUCCESS_ANGLE and a[1] < SUCCESS_OFFSET for a in (a0, a1)]
        counts["cases"] += 1
        counts["bare right"] += right0
        counts["now right"] += right1
        counts["now right trusted"] += right1 and found.verdict == "trusted"
        counts["now wrong trusted"] += (not right1) and found.verdict == "trusted"
        rules = ", ".join(sorted({r["rule"] for r in found.reasons}))
        print(f"| {name} | {case} | {a0[0]:.2f} / {a0[1]:.4f} | {a1[0]:.2f} / {a1[1]:.4f} | {found.verdict} | {rules} |", flush=True)
print()
print(counts)
