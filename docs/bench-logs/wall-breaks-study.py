"""Where `breaks.wall_regions` (a break through a thin wall) finds faces the other detectors do not.

    CHREPAIR_SHARED=... python docs/bench-logs/wall-breaks-study.py > wall-breaks-study.txt

For every shared mesh, complete and as each of `damage.damage_cases` at 10 / 25 / 40 % (on the
mesh as the merge sees it: `break_faces` at the merge's 0.2 % minimum), and every piece of the
completion benchmark's fragment case and of the detection benchmark's fragment sets (seeds 0-2)
at the merge's minimums, without the faces another piece covers: the faces the other detectors
found, and those only the wall detector adds, as shares of the surface, and of the added ones the
share on the true break (`damage.break_surface`: faces off the complete mesh's surface).
"""
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path.cwd()))
from benchmarks import common  # noqa: E402
from chrepair import breaks, damage, merge  # noqa: E402
from chrepair import mesh as M  # noqa: E402
from chrepair.io import Fragment, load_mesh  # noqa: E402

TOLERANCE = merge.BREAK_TOLERANCE


def without_wall(Vn, Fn, **kw):
    saved = breaks.wall_regions
    breaks.wall_regions = lambda V, F, *a, **k: np.zeros(len(F), bool)
    try:
        return breaks.break_faces(Vn, Fn, **kw)
    finally:
        breaks.wall_regions = saved


def row(V, F, Vc, Fc, flat_share, curved_share):
    truth = damage.break_surface(V, F, Vc, Fc)
    diag = M.bbox_diagonal(Vc)
    _, A = M.face_normals_and_areas(Vc, Fc)
    kw = dict(tolerance=TOLERANCE * diag, min_share=flat_share, curved_share=curved_share)
    t = time.perf_counter()
    before = without_wall(Vc, Fc, **kw)
    t_before = time.perf_counter() - t
    t = time.perf_counter()
    after = breaks.break_faces(Vc, Fc, **kw)
    t_after = time.perf_counter() - t
    added = after & ~before
    total = A.sum()
    on_truth = f"{A[added & truth].sum() / A[added].sum():.3f}" if added.any() else "-"
    return (f"{A[truth].sum() / total:.4f} | {A[before].sum() / total:.4f} | {A[added].sum() / total:.5f} | {int(added.sum())} | "
            f"{on_truth} | {'same' if not added.any() else 'more'} | {t_before:.2f} | {t_after:.2f}")


HEAD = "| true break | found before | added | added faces | added on the true break | faces | time before (s) | time after (s) |"


def cut_table(meshes, refs, names):
    print("| mesh | level | kind " + HEAD)
    print("|---|---|---" + "|---" * 8 + "|")
    for name in names:
        V, F = load_mesh(meshes / name)
        ref = refs.get(name, {"normal": [1.0, 0.0, 0.0], "offset": -float(V.mean(axis=0)[0])})
        for level in (0, 10, 25, 40):
            for kind, Vc, Fc in damage.damage_cases(V, F, ref, level):
                print(f"| {name} | {level} | {kind} | " + row(V, F, Vc, Fc, merge.BREAK_MIN_SHARE, merge.BREAK_MIN_SHARE) + " |", flush=True)


def fragment_table(meshes, refs, names):
    print("| mesh | set | piece " + HEAD)
    print("|---|---|---" + "|---" * 8 + "|")
    for name in names:
        if name not in refs:
            continue
        V, F = load_mesh(meshes / name)
        n, d = np.asarray(refs[name]["normal"], float), float(refs[name]["offset"])
        sets = []
        try:
            sets.append(("case", damage.fragment_case(V, F, n, d)[0]))
            for seed in (0, 1, 2):
                sets.append((f"seed {seed}", damage.fragment_set(V, F, n, d, seed=seed)[0]))
        except Exception as exc:  # open meshes cannot be broken into closed pieces
            print(f"| {name} | - | - | {type(exc).__name__} |")
            continue
        for label, pieces in sets:
            fragments = [Fragment(f"p{k}", Vp, Fp) for k, (Vp, Fp) in enumerate(pieces)]
            masks = merge.fracture_faces(fragments, 0.005 * M.bbox_diagonal(V))
            total = sum(M.surface_area(Vp, Fp) for Vp, Fp in pieces)
            for k, ((Vp, Fp), covered) in enumerate(zip(pieces, masks)):
                if covered.all():
                    continue
                flat_share, curved_share = merge.fragment_break_shares(M.surface_area(Vp, Fp[~covered]), total)
                print(f"| {name} | {label} | {k} | " + row(V, F, Vp, Fp[~covered], flat_share, curved_share) + " |", flush=True)


if __name__ == "__main__":
    meshes = common.default_meshes()
    refs = common.reference_planes(meshes)
    names = sys.argv[1:] or sorted(p.name for p in meshes.iterdir() if p.suffix in (".obj", ".ply"))
    cut_table(meshes, refs, names)
    print()
    fragment_table(meshes, refs, names)
