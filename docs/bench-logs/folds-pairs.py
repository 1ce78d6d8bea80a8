"""The ogre's folds: its scan capped and its shells united, the faces that still cross, grouped; for each group the
nearest other group's faces (their centroids' median distance, in diagonals) and the median dot product of their normals.
    CHREPAIR_SHARED=... python docs/bench-logs/folds-pairs.py   (from the repository root)
"""
import os
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from chrepair import backends as B
from chrepair import mesh as M
from chrepair import merge as MG
from chrepair.io import load_mesh

V, F = load_mesh(Path(os.environ.get("CHREPAIR_SHARED", "../shared")) / "data" / "meshes" / "ogre.obj")
closed, _ = MG.holes_closed(V, F, "ogre.obj", folds=True)
Vu, Fu, info = MG.united_shells(closed[0], closed[1], "ogre.obj")
Vu, Fu = M.weld(Vu, Fu)
diag = M.bbox_diagonal(Vu)
cr = B.self_intersecting_mask(Vu, Fu)
sub = Fu[cr]
lab = np.unique(M.component_labels(sub, len(Vu))[sub[:, 0]], return_inverse=True)[1].ravel()
C = Vu[sub].mean(axis=1)
N = np.cross(Vu[sub[:, 1]] - Vu[sub[:, 0]], Vu[sub[:, 2]] - Vu[sub[:, 0]])
N /= np.linalg.norm(N, axis=1)[:, None]
print(f"shells {info['shells_united']}, crossing before / after the union {info['shell_crossings']}; {int(cr.sum())} faces still cross, in {lab.max() + 1} groups")
print("group faces  nearest-other-group  centroid distance (diag)  normal dot  centre")
for k in range(lab.max() + 1):
    m = lab == k
    d, j = cKDTree(C[~m]).query(C[m])
    print(f"{k:5d} {m.sum():5d}  {np.bincount(lab[~m][j]).argmax():5d}  {np.median(d) / diag:10.5f}  {np.median((N[m] * N[~m][j]).sum(1)):6.2f}  {np.round(C[m].mean(0), 2)}")
