"""Rough fractures jagged at the scale of their faces (``damage.cut_rough(grain=...)``): found or not by
``breaks.fracture_regions``. 25 % removed, 20 deg from the plane as in the completion benchmark.

    CHREPAIR_SHARED=... python docs/bench-logs/fracture-grain.py cow.obj homer.obj spot.obj
"""
import sys

import numpy as np

sys.path.insert(0, ".")
from benchmarks import common
from chrepair import breaks, damage
from chrepair import mesh as M
from chrepair.io import load_mesh

meshes = common.default_meshes()
refs = common.reference_planes(meshes)
print("| mesh | cells | grain (diag) | fracture dihedral p50 / p90 (deg) | recall | false |")
print("|---|---|---|---|---|---|")
for name in sys.argv[1:]:
    V, F = load_mesh(meshes / name)
    for resolution in (96, 192):
        for grain in (0.0, 0.001, 0.002):
            Vc, Fc, _ = damage.cut_rough(V, F, damage.tilted(np.asarray(refs[name]["normal"]), 20.0), 0.25, resolution=resolution, grain=grain)
            truth = damage.break_surface(V, F, Vc, Fc)
            N, A = M.face_normals_and_areas(Vc, Fc)
            pairs = M.face_adjacency(Fc)
            inner = pairs[truth[pairs].all(axis=1)]
            dihedral = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", N[inner[:, 0]], N[inner[:, 1]]), -1.0, 1.0)))
            found = breaks.fracture_regions(Vc, Fc)
            print(f"| {name} | {resolution} | {grain} | {np.median(dihedral):.1f} / {np.percentile(dihedral, 90):.1f} | "
                  f"{A[found & truth].sum() / A[truth].sum():.3f} | {A[found & ~truth].sum() / A.sum():.4f} |", flush=True)
