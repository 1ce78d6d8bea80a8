"""Closed meshes broken at 25 % along a flat cut, a rough fracture (``damage.cut_rough``) and a jagged one
(``grain`` 0.2 % of the diagonal): what the repair restores and reports.

    CHREPAIR_SHARED=... python docs/bench-logs/rough-fracture.py cow.obj spot.obj homer.obj
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, ".")
from benchmarks import common
from chrepair import damage
from chrepair import mesh as M
from chrepair.io import load_mesh
from chrepair.repair import RepairOptions, RepairRefused, repair

meshes = common.default_meshes()
refs = common.reference_planes(meshes)
for name in sys.argv[1:]:
    V, F = load_mesh(meshes / name)
    ref = np.asarray(refs[name]["normal"], float)
    direction = damage.tilted(ref, 20.0)
    jagged = lambda V, F, n, share: damage.cut_rough(V, F, n, share, grain=0.002)
    for kind, cut in (("flat", damage.cut_halfspace), ("rough", damage.cut_rough), ("jagged", jagged)):
        Vc, Fc, _ = cut(V, F, direction, 0.25)
        work = Path("/tmp/rough-fracture")
        work.mkdir(exist_ok=True)
        src = work / f"{Path(name).stem}-{kind}.ply"
        import trimesh

        trimesh.Trimesh(Vc, Fc, process=False).export(src)
        verdict = "repaired"
        try:
            report = repair([src], None, RepairOptions(force=True))
            unforced = [r["rule"] for r in report.verdict["reasons"]] if report.verdict.get("forced") else []
        except RepairRefused as exc:
            print(name, kind, "refused even forced:", exc)
            continue
        area = M.surface_area(Vc, Fc)
        left = sum(r["area"] for rs in report.union["not_seated"] for r in rs) / area
        added = report.areas["added"] / report.areas["replica"]
        print(f"{name:14s} {kind:6s} score {report.planes[0]['score']:.3f} forced-over {','.join(unforced) or '-':28s} "
              f"mirrored regions {sum(len(r) for r in report.regions)} added {added:.1%} left out (not seated) {left:.1%}", flush=True)
