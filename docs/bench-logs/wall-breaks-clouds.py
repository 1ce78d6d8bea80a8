"""Does `breaks.wall_regions` take anything on point clouds' triangulations (`breaks.cloud_triangulation`)?

    CHREPAIR_SHARED=... python docs/bench-logs/wall-breaks-clouds.py > wall-breaks-clouds.txt

The clouds of `clouds-study.py` (spot's and homer's broken half, rough break and complete mesh at
25 %, 60k and 12k oriented samples; the bundled sample's pieces at 8k and 20k), the same with noise of
0.05 % of the diagonal, and the complete armadillo and max-planck at 100k: the faces `break_faces`
finds as the merge calls it, with the wall detector and without, and the points on breaks.
"""
import json
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path.cwd()))
from chrepair import breaks, damage, merge  # noqa: E402
from chrepair import mesh as M  # noqa: E402
from chrepair.io import load_mesh  # noqa: E402

MESHES = Path(os.environ.get("CHREPAIR_SHARED", "/work/shared")) / "data" / "meshes"
REF = json.loads((MESHES / "planes.json").read_text())["planes"]


def without_wall(*args, **kw):
    saved = breaks.wall_regions
    breaks.wall_regions = lambda V, F, *a, **k: np.zeros(len(F), bool)
    try:
        return breaks.break_faces(*args, **kw)
    finally:
        breaks.wall_regions = saved


def row(label, P, N):
    index, Q, F = breaks.cloud_triangulation(P, N)
    kw = dict(tolerance=merge.BREAK_TOLERANCE * M.bbox_diagonal(Q), min_share=merge.BREAK_MIN_SHARE, crease_rings=2)
    before, after = without_wall(Q, F, **kw), breaks.break_faces(Q, F, **kw)
    points = breaks.points_on_breaks(P, index, F, after).sum(), breaks.points_on_breaks(P, index, F, before).sum()
    print(f"| {label} | {len(P)} | {len(F)} | {int(before.sum())} | {int((after & ~before).sum())} | {points[1]} → {points[0]} |", flush=True)


print("| cloud | points | triangles | break faces without the wall detector | added by it | points on breaks |")
print("|---|---|---|---|---|---|")
rng = np.random.default_rng(7)
for name in ("spot.obj", "homer.obj"):
    V, F = load_mesh(MESHES / name)
    damaged = {kind: (Vc, Fc) for kind, Vc, Fc in damage.damage_cases(V, F, REF[name], 25)}
    for kind, count in (("broken-half-15", 60000), ("rough-15", 60000), ("broken-half-15", 12000), ("complete", 60000)):
        Vc, Fc = (V, F) if kind == "complete" else damaged[kind]
        P, N, _ = M.sample_surface(Vc, Fc, count, seed=3)
        row(f"{name} {kind} {count // 1000}k", P, N)
        if count == 60000 and kind != "rough-15":
            noisy = P + rng.normal(0.0, 0.0005 * M.bbox_diagonal(P), P.shape)
            row(f"{name} {kind} {count // 1000}k, noise 0.05 %", noisy, N)
for piece in sorted((Path.cwd() / "samples" / "spot-fragments").iterdir()):
    Vp, Fp = load_mesh(piece)
    for count in (8000, 20000):
        P, N, _ = M.sample_surface(Vp, Fp, count, seed=3)
        row(f"sample {piece.name} {count // 1000}k", P, N)
for name in ("armadillo.obj", "max-planck.obj"):
    V, F = load_mesh(MESHES / name)
    P, N, _ = M.sample_surface(V, F, 100000, seed=3)
    row(f"{name} complete 100k", P, N)
