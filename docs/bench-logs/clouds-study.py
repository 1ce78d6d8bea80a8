"""Point clouds as a scanner delivers them, repaired by the checkout given: a table.

``python docs/bench-logs/clouds-study.py CHECKOUT WORK``: the clouds (oriented samples of damaged shared
meshes, written as PLY with normals; spot's vertices without normals) are made in WORK; each is repaired
by the ``chrepair`` of CHECKOUT (API, no output folder) and measured against the complete mesh: the
share of the complete mesh's samples within 1 % of the diagonal of the replica (restored), its 99th
percentile distance, the replica's samples more than 1 % outside the complete mesh (invented), the
added share the report gives, and the time.
"""
import json
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, sys.argv[1])
import numpy as np  # noqa: E402

from chrepair import backends as B  # noqa: E402
from chrepair import damage  # noqa: E402
from chrepair import mesh as M  # noqa: E402
from chrepair.io import load_mesh  # noqa: E402
from chrepair.repair import RepairOptions, RepairRefused, repair  # noqa: E402

MESHES = Path(os.environ.get("CHREPAIR_SHARED", "/work/shared")) / "data" / "meshes"
WORK = Path(sys.argv[2])
WORK.mkdir(parents=True, exist_ok=True)
REF = json.loads((MESHES / "planes.json").read_text())["planes"]


def write_cloud(path, P, N=None):
    props = b"property float x\nproperty float y\nproperty float z\n" + (b"property float nx\nproperty float ny\nproperty float nz\n" if N is not None else b"")
    data = np.hstack([P, N]) if N is not None else P
    path.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % len(P) + props + b"end_header\n" + data.astype("<f4").tobytes())


cases = []
for name in ("spot.obj", "homer.obj"):
    V, F = load_mesh(MESHES / name)
    damaged = {kind: (Vc, Fc) for kind, Vc, Fc in damage.damage_cases(V, F, REF[name], 25)}
    for kind, count in (("broken-half-15", 60000), ("rough-15", 60000), ("broken-half-15", 12000), ("complete", 60000)):
        Vc, Fc = (V, F) if kind == "complete" else damaged[kind]
        P, N, _ = M.sample_surface(Vc, Fc, count, seed=3)
        path = WORK / f"{name[:-4]}-{kind}-{count // 1000}k.ply"
        write_cloud(path, P, N)
        cases.append((path, V, F))
V, F = load_mesh(MESHES / "spot.obj")
write_cloud(WORK / "spot-complete-vertices-no-normals.ply", V)
cases.append((WORK / "spot-complete-vertices-no-normals.ply", V, F))
# the bundled sample's three pieces (one of four lost) as clouds
SAMPLE = Path(__file__).resolve().parents[2] / "samples" / "spot-fragments"
for count in (8000, 20000):
    folder = WORK / f"spot-fragments-{count // 1000}k"
    folder.mkdir(exist_ok=True)
    for piece in sorted(SAMPLE.iterdir()):
        Vp, Fp = load_mesh(piece)
        P, N, _ = M.sample_surface(Vp, Fp, count, seed=3)
        write_cloud(folder / piece.name, P, N)
    cases.append((folder, V, F))

print(f"checkout {sys.argv[1]}")
print("| cloud | verdict | restored (within 1 %) | p99 (diag) | invented (> 1 % outside) | volume / complete | added share (report) | time (s) |")
print("|---|---|---|---|---|---|---|---|")
for path, Vt, Ft in cases:
    diag = M.bbox_diagonal(Vt)
    t0 = time.perf_counter()
    try:
        report = repair([path], None, RepairOptions())
    except RepairRefused as exc:
        print(f"| {path.name} | refused ({', '.join(r['rule'] for r in exc.report.verdict['reasons'])}) | | | | | | {time.perf_counter() - t0:.1f} |", flush=True)
        continue
    Vr, Fr = report.replica[0] / report.scale_to_output, report.replica[1]
    T, _, _ = M.sample_surface(Vt, Ft, 50000, seed=9)
    d_truth = B.closest_on_surface(Vr, Fr, T, signed=False)[2] / diag
    Q, _, _ = M.sample_surface(Vr, Fr, 50000, seed=9)
    outside = B.closest_on_surface(Vt, Ft, Q, signed=True)[2] / diag
    print(f"| {path.name} | {report.verdict['verdict']}{'' if report.verdict['printable'] else ', not printable'} | {np.mean(d_truth < 0.01):.1%} | "
          f"{np.percentile(d_truth, 99):.4f} | {np.mean(outside > 0.01):.2%} | {M.signed_volume(Vr, Fr) / M.signed_volume(Vt, Ft):.4f} | {report.areas['added'] / report.areas['replica']:.3f} | {time.perf_counter() - t0:.1f} |", flush=True)
