"""Where `breaks.spherical_regions` finds the caps cuts leave: the share of the true cap found, and of the rest taken.

    CHREPAIR_SHARED=... python docs/bench-logs/ball-caps.py > ball-caps-COMMIT.txt

For every shared mesh, complete and with 10 / 25 / 40 % cut away (``damage.damage_cases``: the
ball kinds, a broken half, a cut across the plane, a rough break), at the detector's 2 % minimum
and the merge's 0.2 % (``break_faces``' share), on the normalised mesh as the detector sees it.
The truth is ``damage.break_surface`` (faces off the complete mesh's surface).
"""
import runpy
import sys
from pathlib import Path

sys.path.insert(0, str(Path.cwd()))
from benchmarks import common  # noqa: E402
from chrepair import breaks  # noqa: E402

KINDS = ("complete", "sphere-a", "sphere-b", "both-sides", "broken-half-15", "oblique-90", "rough-15")

# the table is flat-parts.py's, with the spherical regions as the finder
cut_table = runpy.run_path(str(Path(__file__).resolve().parent / "flat-parts.py"))["cut_table"]
meshes = common.default_meshes()
cut_table(breaks.spherical_regions, KINDS, meshes, common.reference_planes(meshes), sorted(p.name for p in meshes.iterdir() if p.suffix in (".obj", ".ply")))
