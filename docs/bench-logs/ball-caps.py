"""Where `breaks.spherical_regions` finds the caps cuts leave: the share of the true cap found, and of the rest taken.

    CHREPAIR_SHARED=... python docs/bench-logs/ball-caps.py > ball-caps-COMMIT.txt

For every shared mesh, complete and with 10 / 25 / 40 % cut away (``damage.damage_cases``: the
ball kinds, a broken half, a cut across the plane, a rough break), at the detector's 2 % minimum
and the merge's 0.2 % (``break_faces``' share), on the normalised mesh as the detector sees it.
The truth is ``damage.break_surface`` (faces off the complete mesh's surface).
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path.cwd()))
from benchmarks import common  # noqa: E402
from chrepair import breaks, damage  # noqa: E402
from chrepair import mesh as M  # noqa: E402
from chrepair.io import load_mesh  # noqa: E402

KINDS = ("complete", "sphere-a", "sphere-b", "both-sides", "broken-half-15", "oblique-90", "rough-15")

meshes = common.default_meshes()
refs = common.reference_planes(meshes)
names = sorted(p.name for p in meshes.iterdir() if p.suffix in (".obj", ".ply"))
print("| mesh | level | kind | cap share | found (2 %) | taken elsewhere (2 %) | found (0.2 %) | taken elsewhere (0.2 %) |")
print("|---|---|---|---|---|---|---|---|")
for name in names:
    V, F = load_mesh(meshes / name)
    ref = refs.get(name, {"normal": [1.0, 0.0, 0.0], "offset": -float(V.mean(axis=0)[0])})
    for level in (0, 10, 25, 40):
        for kind, Vc, Fc in damage.damage_cases(V, F, ref, level):
            if kind not in KINDS:
                continue
            truth = damage.break_surface(V, F, Vc, Fc)
            used, Fn = np.unique(Fc, return_inverse=True)
            Fn = Fn.reshape(Fc.shape)
            Vn = (Vc[used] - Vc[used].mean(axis=0)) / M.bbox_diagonal(Vc[used])
            _, A = M.face_normals_and_areas(Vn, Fn)
            cells = []
            for share in (0.02, 0.002):
                found = breaks.spherical_regions(Vn, Fn, share)
                cells.append(f"{A[found & truth].sum() / A[truth].sum():.3f}" if truth.any() else "-")
                cells.append(f"{A[found & ~truth].sum() / A.sum():.4f}")
            print(f"| {name} | {level} | {kind} | {A[truth].sum() / A.sum():.3f} | " + " | ".join(cells) + " |", flush=True)
