"""Where `breaks.flat_regions` finds the flat caps cuts leave: the share of the true cap found, and of the rest taken.

    CHREPAIR_SHARED=... python docs/bench-logs/flat-parts.py > flat-parts-COMMIT.txt

For every shared mesh, complete and with 10 / 25 / 40 % cut away (``damage.damage_cases``: the
flat kinds, a broken half and a cut across the plane), at the detector's 2 % minimum and the
merge's 0.2 %; and every piece of the completion benchmark's fragment case
(``damage.fragment_case``) and of the detection benchmark's fragment sets (seeds 0-2) at the
merge's minimum for exact planes (``merge.fragment_break_shares``), without the faces another piece covers (as the merge sees them), on the normalised mesh as ``break_faces`` sees it. The truth is
``damage.break_surface`` (faces off the complete mesh's surface).
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path.cwd()))
from benchmarks import common  # noqa: E402
from chrepair import breaks, damage, merge  # noqa: E402
from chrepair import mesh as M  # noqa: E402
from chrepair.io import Fragment, load_mesh  # noqa: E402

KINDS = ("complete", "broken-half-15", "oblique-90")


def normalised(Vc, Fc):
    used, Fn = np.unique(Fc, return_inverse=True)
    Fn = Fn.reshape(Fc.shape)
    return (Vc[used] - Vc[used].mean(axis=0)) / M.bbox_diagonal(Vc[used]), Fn


def cells(V, F, Vc, Fc, shares, finder):
    """The cap's share, then per minimum share the share of the cap ``finder(Vn, Fn, share)`` finds and of the rest it takes."""
    truth = damage.break_surface(V, F, Vc, Fc)
    Vn, Fn = normalised(Vc, Fc)
    _, A = M.face_normals_and_areas(Vn, Fn)
    out = [f"{A[truth].sum() / A.sum():.3f}"]
    for share in shares:
        found = finder(Vn, Fn, share)
        out.append(f"{A[found & truth].sum() / A[truth].sum():.3f}" if truth.any() else "-")
        out.append(f"{A[found & ~truth].sum() / A.sum():.4f}")
    return out


def flat(Vn, Fn, share):
    return breaks.flat_regions(Vn, Fn, share, tolerance=1e-4)


def cut_table(finder, kinds, meshes, refs, names):
    """The table of every mesh complete and cut (``damage.damage_cases`` of ``kinds``) at the 2 % and 0.2 % minimums (``ball-caps.py`` prints it too)."""
    print("| mesh | level | kind | cap share | found (2 %) | taken elsewhere (2 %) | found (0.2 %) | taken elsewhere (0.2 %) |")
    print("|---|---|---|---|---|---|---|---|")
    for name in names:
        V, F = load_mesh(meshes / name)
        ref = refs.get(name, {"normal": [1.0, 0.0, 0.0], "offset": -float(V.mean(axis=0)[0])})
        for level in (0, 10, 25, 40):
            for kind, Vc, Fc in damage.damage_cases(V, F, ref, level):
                if kind in kinds:
                    print(f"| {name} | {level} | {kind} | " + " | ".join(cells(V, F, Vc, Fc, (0.02, 0.002), finder)) + " |", flush=True)


def fragment_table(meshes, refs, names):
    """The table of every piece of the fragment case and sets, at the merge's minimum for exact planes."""
    print("| mesh | set | piece | cap share | found (the merge's minimum) | taken elsewhere |")
    print("|---|---|---|---|---|---|")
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
            print(f"| {name} | - | - | {type(exc).__name__} | | |")
            continue
        for label, pieces in sets:
            # as the merge sees them: without the break faces another piece covers
            fragments = [Fragment(f"p{k}", Vp, Fp) for k, (Vp, Fp) in enumerate(pieces)]
            masks = merge.fracture_faces(fragments, 0.005 * M.bbox_diagonal(V))
            total = sum(M.surface_area(Vp, Fp) for Vp, Fp in pieces)
            for k, ((Vp, Fp), covered) in enumerate(zip(pieces, masks)):
                if covered.all():  # nothing of it left uncovered
                    continue
                share = merge.fragment_break_shares(M.surface_area(Vp, Fp[~covered]), total)[0]
                print(f"| {name} | {label} | {k} | " + " | ".join(cells(V, F, Vp, Fp[~covered], (share,), flat)) + " |", flush=True)


if __name__ == "__main__":
    meshes = common.default_meshes()
    refs = common.reference_planes(meshes)
    names = sorted(p.name for p in meshes.iterdir() if p.suffix in (".obj", ".ply"))
    cut_table(flat, KINDS, meshes, refs, names)
    print()
    fragment_table(meshes, refs, names)
