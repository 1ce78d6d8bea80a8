"""How asymmetric each complete mesh is about its reference plane: the share of its mirror image more than 1 % of the diagonal outside it."""
import sys, numpy as np
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks import common
from chrepair import mesh as _mesh, backends as _backends
from chrepair.io import load_mesh
from chrepair.planes import reflect_points
meshes = common.default_meshes()
refs = common.reference_planes(meshes)
for name in sys.argv[1:]:
    V, F = load_mesh(meshes / name)
    n, d = np.asarray(refs[name]["normal"], float), float(refs[name]["offset"])
    diag = _mesh.bbox_diagonal(V)
    S, _, _ = _mesh.sample_surface(V, F, 40000, seed=3)
    Sm = reflect_points(S, n, d)
    sd = _backends.closest_on_surface(V, F, Sm, signed=True)[2] / diag
    side = S @ n + d
    print(f"{name:18s} mirrored complete: outside>1%: {np.mean(sd>0.01):.3%}  |d|>1%: {np.mean(abs(sd)>0.01):.3%} outside>1% by side(+/-): {np.mean(sd[side>0]>0.01):.3%} {np.mean(sd[side<0]>0.01):.3%} p99 {np.percentile(sd,99):.4f}")
