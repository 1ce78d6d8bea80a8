"""The merge of the shared open meshes that cross themselves, their folds patched (the default) or all of it remade by Poisson.
    CHREPAIR_SHARED=... python docs/bench-logs/folds-merge-study.py   (from the repository root)

Per mesh and merge: time, faces, and the share of the scan's samples within 1e-5 and 0.25 % of the
diagonal of the merged surface; for the ogre also the ceiling of any printable solid: its scan's
shells united, its closed cavities filled (the complete mesh's surface inside its own solid cannot
be kept by a solid replica).
"""
import os
import time
from pathlib import Path

import numpy as np

from chrepair import backends as B
from chrepair import mesh as M
from chrepair import merge as MG
from chrepair.io import Fragment, load_mesh

MESHES = Path(os.environ.get("CHREPAIR_SHARED", "../shared")) / "data" / "meshes"
for name in ("ogre.obj", "teapot.obj"):
    V, F = load_mesh(MESHES / name)
    diag = M.bbox_diagonal(V)
    P, _, _ = M.sample_surface(V, F, 40000, seed=9)
    for how, exact in (("folds patched", True), ("Poisson", False)):
        t = time.perf_counter()
        r = MG.merge([Fragment(name, V, F)], exact=exact)
        elapsed = time.perf_counter() - t
        d = B.closest_on_surface(r.V, r.F, P, signed=False)[2] / diag
        fp = r.info.get("folds_patched", {})
        print(f"{name:11s} {how:14s} {elapsed:5.1f} s  {len(r.F):6d} faces  within 1e-5: {(d < 1e-5).mean():6.1%}  within 0.25 %: {(d < 0.0025).mean():6.1%}"
              + (f"  folds {fp['folds']} ({fp['crossing_faces']} faces), balls {fp['share']:.1%} of the surface, lenses {fp['lenses_dropped']}" if fp else ""), flush=True)
    if name == "ogre.obj":
        closed, _ = MG.holes_closed(V, F, name, folds=True)
        Vu, Fu, _ = MG.united_shells(closed[0], closed[1], name)
        Vu, Fu = M.weld(Vu, Fu)
        part = M.component_labels(Fu, len(Vu))[Fu[:, 0]]
        solid = np.zeros(len(Fu), bool)
        for p in np.unique(part):
            solid |= (part == p) & (M.signed_volume(Vu, Fu[part == p]) > 0)
        for label, faces in (("united", Fu), ("united, cavities filled", Fu[solid])):
            d = B.closest_on_surface(Vu, faces, P, signed=False)[2] / diag
            print(f"{name:11s} ceiling: its scan {label}: within 0.25 %: {(d < 0.0025).mean():.1%}, within 1 %: {(d < 0.01).mean():.1%}")
