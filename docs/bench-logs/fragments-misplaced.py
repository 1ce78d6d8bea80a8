# run from /tmp with PYTHONPATH=/work/main: the completion benchmark's cheburashka fragment case (chrepair.damage.fragment_case),
# every piece but the first moved and turned as a hand alignment would leave it, then noise on every vertex;
# one line per case: shift and noise (bbox diagonals), turn (degrees), verdict, printable, why the merge was not exact,
# kept exactly and the put-back reason, seconds
import json, sys, tempfile, time
from pathlib import Path
from chrepair import _threads
_threads.configure_process()
import numpy as np, trimesh
from chrepair import damage, repair as R, mesh as MM
from chrepair.io import load_mesh
M = Path("/work/shared/data/meshes")
planes = json.loads((M / "planes.json").read_text())["planes"]
V, F = load_mesh(M / "cheburashka.obj"); ref = planes["cheburashka.obj"]
pieces, _ = damage.fragment_case(V, F, ref["normal"], ref["offset"])
diag = MM.bbox_diagonal(V)
for shift, angle, noise in [(0.001, 0.2, 0.0), (0.003, 0.5, 0.0), (0.01, 1.0, 0.0), (0.002, 0.3, 0.0005), (0.002, 0.3, 0.001)]:
    rng = np.random.default_rng(1)
    tmp = Path(tempfile.mkdtemp()); (tmp / "pieces").mkdir()
    for k, (a, b) in enumerate(pieces):
        if k > 0:
            d = rng.normal(size=3); d /= np.linalg.norm(d)
            ax = rng.normal(size=3); ax /= np.linalg.norm(ax)
            c = a.mean(axis=0)
            Rm = trimesh.transformations.rotation_matrix(np.radians(angle), ax, c)[:3, :3]
            a = (a - c) @ Rm.T + c + shift * diag * d
        a = a + rng.normal(scale=noise * diag, size=a.shape)
        trimesh.Trimesh(a, b, process=False).export(tmp / "pieces" / f"piece-{k}.ply")
    t = time.perf_counter()
    r = R.repair([tmp / "pieces"], tmp / "out", R.RepairOptions())
    ps = r.union.get("pieces_surface", {})
    print(shift, angle, noise, r.verdict["verdict"], r.verdict.get("printable"), r.merge.get("exact_reason"),
          round(ps.get("kept_exactly", float("nan")), 3), ps.get("reason", "kept"), f"{time.perf_counter() - t:.1f} s", flush=True)
