"""Max-planck's completion fragment case with each piece scaled about its mean by 1 + G (pieces that overlap, as
neighbouring scans can), repaired with the defaults: ``python docs/bench-logs/overlapping-pieces.py max-planck.obj G``
from the repository root; output of G = 1e-3, 3e-3, 1e-2 in ``overlapping-pieces.txt`` (2026-12-23)."""
import sys
import numpy as np, trimesh
from pathlib import Path
sys.path.insert(0, '.')
from benchmarks import common
from chrepair import _threads, damage, mesh as M, backends as B
from chrepair.io import load_mesh
from chrepair.repair import repair, RepairOptions
_threads.configure_process()
md = common.default_meshes(); refs = common.reference_planes(md)
name = sys.argv[1]; g = float(sys.argv[2])
V, F = load_mesh(md / name); diag = M.bbox_diagonal(V)
n = np.asarray(refs[name]['normal'], float); d = float(refs[name]['offset'])
pieces, _ = damage.fragment_case(V, F, n, d)
folder = Path(f'/tmp/overlap-{Path(name).stem}-{g}'); folder.mkdir(exist_ok=True)
for k, (Vp, Fp) in enumerate(pieces):
    c = Vp.mean(0)
    trimesh.Trimesh(c + (1+g)*(Vp-c), Fp, process=False).export(folder / f'piece-{k}.ply')
rep = repair([folder], None, RepairOptions())
print(rep.verdict['verdict'], 'merge exact', rep.merge.get('exact'), rep.merge.get('exact_reason'))
Vr, Fr = rep.replica; Vr = Vr / rep.scale_to_output
Q, _, _ = M.sample_surface(Vr, Fr, 60000, seed=1)
_, _, sd = B.closest_on_surface(V, F, Q, signed=True)
print(f'{name} growth {g}: replica inside >1% diag share {(sd < -0.01*diag).mean():.4f}, deepest {-sd.min()/diag:.4f}, outside >1% {(sd > 0.01*diag).mean():.4f}')
