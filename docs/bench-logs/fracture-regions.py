"""Rough fracture faces found by ``breaks.fracture_regions``: on complete meshes (nothing should be)
and on rough breaks (``damage.cut_rough``, 20 deg from the symmetry plane as in the completion
benchmark, 10 / 25 / 40 %, seeds 0 and 1): the fracture's area found (recall) and original surface
taken for fracture (false, a share of the surface).

    CHREPAIR_SHARED=... python docs/bench-logs/fracture-regions.py cow.obj spot.obj ...
"""
import sys
import time

import numpy as np

sys.path.insert(0, ".")
from benchmarks import common
from chrepair import breaks, damage
from chrepair import mesh as M
from chrepair.io import load_mesh

meshes = common.default_meshes()
refs = common.reference_planes(meshes)
print("| mesh | case | fracture share | recall | false | time (s) |")
print("|---|---|---|---|---|---|")
for name in sys.argv[1:]:
    V, F = load_mesh(meshes / name)
    _, A = M.face_normals_and_areas(V, F)
    t = time.perf_counter()
    found = breaks.fracture_regions(V, F)
    print(f"| {name} | complete | - | - | {A[found].sum() / A.sum():.4f} | {time.perf_counter() - t:.2f} |", flush=True)
    if name not in refs:
        continue
    ref = np.asarray(refs[name]["normal"], float)
    for share in (0.1, 0.25, 0.4):
        for seed in (0, 1):
            try:
                Vc, Fc, _ = damage.cut_rough(V, F, damage.tilted(ref, 20.0), share, seed=seed)
            except ValueError as exc:  # an open mesh
                print(f"| {name} | rough {share:.0%} | not closed: {exc} |", flush=True)
                break
            truth = damage.break_surface(V, F, Vc, Fc)
            _, Ac = M.face_normals_and_areas(Vc, Fc)
            t = time.perf_counter()
            found = breaks.fracture_regions(Vc, Fc)
            t = time.perf_counter() - t
            print(f"| {name} | rough {share:.0%} seed {seed} | {Ac[truth].sum() / Ac.sum():.3f} | {Ac[found & truth].sum() / Ac[truth].sum():.3f} | "
                  f"{Ac[found & ~truth].sum() / Ac.sum():.4f} | {t:.2f} |", flush=True)
        else:
            continue
        break
