"""The mirror floor of every symmetric partial case and fragment set of the refusal benchmark.

For each case, the input as ``benchmarks.refusal`` makes it, and what an ideal
mirror restoration about the *reference* plane would add (``benchmarks.complete.mirror_floor``):
the share of its surface lying more than 1 % of the diagonal outside the complete
mesh, and that distance's p99 (diagonals).  ``restorable``: the share of the removed
surface whose reflection lands on kept surface (what a mirror can bring back at all).
The removed surface: the complete mesh's samples farther than 0.2 % of the diagonal
from the input.  Beside them, the verdict the refusal benchmark's recorded rows get.

    CHREPAIR_SHARED=/work/shared python docs/bench-logs/refusal-mirror-floor-study.py ROWS.json [ROWS.json ...]
"""
import json
import sys

import numpy as np
from scipy.spatial import cKDTree

from benchmarks import common
from benchmarks.complete import mirror_floor
from benchmarks.refusal import decide, fragment_cases, symmetric_cases
from chrepair import backends, mesh as _mesh
from chrepair.planes import reflect_points
from chrepair.io import load_mesh
from chrepair.verdict import Thresholds

common.start()
rows = {(r["group"], r["mesh"], r["kind"]): r for f in sys.argv[1:] for r in json.load(open(f))}
meshes = common.default_meshes()
refs = common.reference_planes(meshes)
names = sorted(refs)
th = Thresholds()
print("| group | mesh | case | restorable | mirror floor | its p99 | verdict |")
print("|---|---|---|---|---|---|---|")
for name in names:
    V, F = load_mesh(meshes / name)
    diag = _mesh.bbox_diagonal(V)
    P, _, _ = _mesh.sample_surface(V, F, 40000, seed=9)
    n_ref, d_ref = np.asarray(refs[name]["normal"], float), float(refs[name]["offset"])
    cases = list(symmetric_cases(meshes, refs, [name], (25, 40))) + list(fragment_cases(meshes, refs, [name], "fragments"))
    for group, _, kind, m, _, _ in cases:
        inp = (m[1], m[2]) if len(m) == 3 else _mesh.concatenate(m[1])
        removed = backends.closest_on_surface(*inp, P, signed=False)[2] > 0.002 * diag
        floor, p99 = mirror_floor(V, F, P, removed, n_ref, d_ref, diag, inp)
        lands_kept = ~removed[cKDTree(P).query(reflect_points(P[removed], n_ref, d_ref))[1]]
        restorable = float(lands_kept.mean()) if removed.any() else float("nan")
        row = rows.get((group, name, kind))
        verdict = "-" if row is None else (",".join(decide(row, th)) or "repaired")
        print(f"| {group} | {name} | {kind} | {restorable:.1%} | {floor:.2%} | {p99:.4f} | {verdict} |", flush=True)
