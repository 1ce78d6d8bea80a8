"""Speed benchmark: ``python -m benchmarks.speed [--names ogre armadillo] [--faces 25000 100000 ...]``.

For each shared scan and each target size, a *scan-like* mesh: Loop
subdivision, each level followed by a displacement of every vertex along
its normal by seeded Gaussian noise of ``--noise`` (0.05 %) of the diagonal,
so the detail of a finer scan is there (a flat subdivision is no test: the
union's simplification folds it back); then quadric decimation to the exact
face count.  Each mesh is cut 25 % by a half-space 15 deg from its
reference plane (the detection benchmark's broken half) and written as
binary PLY.  Every run is a fresh process (:data:`CHILD`) that reads the file, detects or repairs it with the default
options and reports the stage timings and its peak resident memory: the
largest sum, sampled every 50 ms, of its own and its children's (the
detector's helper process, the seam remeshing), or its own peak when
larger; the
table gives the median stage times and min / median / max of the total over
``--runs`` runs.  ``--compare CHECKOUT`` times the ``chrepair`` of another
checkout too (``git worktree add /tmp/prev HEAD~1``), alternating with this
one run by run so the machine's drift hits both alike; the processes a run
starts (the helper, the seam remeshing) import that checkout's too.  A detection's
helper process is started before the file is read, as ``chrepair detect``
and the repair do (``--helper inside``: by the detection, as a bare
``detect_symmetry`` call does).  ``--plot`` writes
total time and peak memory against size on log-log axes (matplotlib, the
``bench`` extra).
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

import numpy as np

from chrepair import backends as _backends
from chrepair import damage
from chrepair import mesh as _mesh
from chrepair.io import load_mesh

from . import common

REPAIR_STAGES = ("load", "merge", "detect", "align", "union", "check", "export")
DETECT_STAGES = ("decimation", "spectrum", "keypoints", "voting", "refinement")


def scan_like(V, F, faces, noise=5e-4, seed=0):
    """``(V, F)`` refined to about ``faces`` triangles with scan-like detail.

    Loop subdivision until there are at least ``faces`` triangles, each level
    followed by a displacement along the vertex normals by
    ``N(0, noise x diagonal)`` (seeded); then quadric decimation to
    ``faces`` (also when the input is larger).

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=3)
    >>> V, F = scan_like(s.vertices, s.faces, 5000)
    >>> abs(len(F) - 5000) < 100
    True
    """
    import trimesh

    rng = np.random.default_rng(seed)
    diag = _mesh.bbox_diagonal(V)
    V, F = np.asarray(V, float), np.asarray(F, np.int64)
    while len(F) < faces:
        V, F = trimesh.remesh.subdivide_loop(V, F)
        V = V + _mesh.vertex_normals(V, F) * rng.normal(0.0, noise * diag, size=(len(V), 1))
    if len(F) > faces * 1.01:
        V, F = _backends.decimate(V, F, 1.0 - faces / len(F))
    return V, F


def make_input(meshes_dir, name, faces, ref, work, noise):
    """The cut scan-like mesh of ``name`` with about ``faces`` faces, as a PLY in ``work`` (made once)."""
    path = Path(work) / f"{Path(name).stem}-{faces}-cut25.ply"
    if path.is_file():
        return path
    import trimesh

    V, F = load_mesh(Path(meshes_dir) / name)
    V, F = scan_like(V, F, faces, noise)
    Vc, Fc, _ = damage.cut_halfspace(V, F, damage.tilted(ref["normal"], 15.0, 1), 0.25)
    tmp = path.with_suffix(".tmp.ply")
    trimesh.Trimesh(Vc, Fc, process=False).export(tmp)
    tmp.replace(path)
    return path


#: One timed run, executed by a fresh ``python -c`` whose ``sys.path`` starts
#: with the checkout to time (argv: checkout, input, detect|repair, outdir).
#: It imports chrepair only, so another checkout's chrepair can be timed.
CHILD = r"""
import glob, json, os, sys, threading, time
sys.path.insert(0, sys.argv[1])
from pathlib import Path
from chrepair import _threads
_threads.configure_process()
from chrepair.io import load_mesh
from chrepair.repair import RepairError, RepairRefused, repair
from chrepair.symmetry import detect_symmetry

def rss_kb(status):
    with open(status) as fh:
        text = fh.read()
    fields = dict(line.split(":", 1) for line in text.splitlines() if ":" in line)
    return int(fields["PPid"].strip()), int(fields.get("VmRSS", "0 kB").split()[0]), int(fields.get("VmHWM", "0 kB").split()[0])

peak = [0]
def sample():
    # this process and its children (the detector's helper, the seam remeshing), summed
    me = os.getpid()
    while True:
        total = 0
        for status in glob.glob("/proc/[0-9]*/status"):
            try:
                ppid, rss, _ = rss_kb(status)
            except (OSError, KeyError, ValueError):
                continue
            if ppid == me or status == f"/proc/{me}/status":
                total += rss
        peak[0] = max(peak[0], total)
        time.sleep(0.05)

threading.Thread(target=sample, daemon=True).start()
path, what, out, helper = sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5]
try:
    from chrepair.symmetry import start_helper
except ImportError:  # a checkout from before the helper could be started ahead
    start_helper = None
if what == "detect" and helper == "ahead" and start_helper is not None:
    start_helper()  # as `chrepair detect` does (the repair starts it itself)
V, F = load_mesh(path)
row = {"faces": int(len(F)), "vertices": int(len(V)), "helper": helper if start_helper is not None else "inside"}
t0 = time.perf_counter()
if what == "detect":
    res = detect_symmetry(V, F, source=path)
    row["timings"], row["found"] = dict(res.timings), bool(res.planes)
else:
    try:
        report = repair([path], Path(out))
        row["timings"], row["verdict"] = dict(report.timings), report.verdict["verdict"]
    except RepairRefused as exc:
        row["timings"] = dict(exc.report.timings) | {"total": time.perf_counter() - t0}
        row["verdict"] = "refused: " + ",".join(r.get("rule", "?") for r in exc.report.verdict["reasons"])
    except RepairError as exc:
        row["timings"], row["verdict"] = {"total": time.perf_counter() - t0}, f"{type(exc).__name__}: {exc}"[:200]
row["wall"] = time.perf_counter() - t0
row["peak_rss_mb"] = max(peak[0], rss_kb(f"/proc/{os.getpid()}/status")[2]) / 1024.0
print(json.dumps(row))
"""


def _child(path, what, out, timeout, code=None, helper="ahead"):
    """One run in a fresh process importing the ``chrepair`` of ``code`` (default: this checkout)."""
    out = Path(out).resolve()
    checkout = str(Path(code or common.REPO).resolve())
    cmd = [sys.executable, "-c", CHILD, checkout, str(Path(path).resolve()), what, str(out), helper]
    # the processes the repair starts (`python -m chrepair._remesh_process`, the detection's helper)
    # import the checkout's chrepair too, not the one installed in the environment
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in (checkout, os.environ.get("PYTHONPATH", "")) if p)}
    try:
        # run outside the repository, so the current directory does not put this chrepair first
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=out.parent, env=env)
    except subprocess.TimeoutExpired:
        return {"error": f"no result within {timeout} s"}
    if done.returncode != 0:
        return {"error": (done.stderr.strip().splitlines() or [f"exit {done.returncode}"])[-1][:200]}
    return json.loads(done.stdout.strip().splitlines()[-1])


def _table(rows, what):
    stages = DETECT_STAGES if what == "detect" else REPAIR_STAGES
    print(f"\n{what}: median stage times (s), total min / median / max over the runs, peak RSS (max)")
    print("| mesh | code | faces | vertices | " + " | ".join(stages) + " | total min | median | max | peak RSS (MB) | result |")
    print("|---|---|---|---|" + "---|" * len(stages) + "---|---|---|---|---|")
    for r in rows:
        runs = [x for x in r["runs"] if "error" not in x]
        if not runs:
            print(f"| {r['mesh']} | {r['code']} | {r['faces']} | - | " + " | ".join("-" for _ in stages) + f" | - | - | - | - | {r['runs'][0]['error']} |")
            continue
        # "-": a stage no run reached or needed (a refused repair's union, a small mesh's decimation)
        med = {s: (f"{statistics.median(v):.2f}" if (v := [x["timings"][s] for x in runs if s in x["timings"]]) else "-") for s in stages}
        totals = [x["timings"]["total"] for x in runs]
        result = runs[0].get("verdict", "plane" if runs[0].get("found") else "none")
        print(f"| {r['mesh']} | {r['code']} | {runs[0]['faces']} | {runs[0]['vertices']} | " + " | ".join(med[s] for s in stages)
              + f" | {min(totals):.2f} | {statistics.median(totals):.2f} | {max(totals):.2f} | {max(x['peak_rss_mb'] for x in runs):.0f} | {result} |", flush=True)


def plot(rows_by_what, path):
    """Total time and peak memory against faces, log-log, one line per mesh and job."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(10, 4))
    for what, rows in rows_by_what.items():
        for mesh in sorted({r["mesh"] for r in rows}):
            pts = []
            for r in rows:
                runs = [x for x in r["runs"] if "error" not in x]
                if r["mesh"] == mesh and r["code"] == "this" and runs:
                    refused = str(runs[0].get("verdict", "")).startswith("refused")
                    pts.append((runs[0]["faces"], statistics.median(x["timings"]["total"] for x in runs), max(x["peak_rss_mb"] for x in runs), refused))
            if pts:
                pts.sort()
                f, t, m, refused = (np.array(x) for x in zip(*pts))
                for ax, y in ((ax_t, t), (ax_m, m)):
                    line, = ax.loglog(f, y, "-", label=f"{what} {Path(mesh).stem}")
                    ax.loglog(f[~refused], y[~refused], "o", color=line.get_color())
                    ax.loglog(f[refused], y[refused], "o", color=line.get_color(), markerfacecolor="none")
    for ax, label in ((ax_t, "median total time (s)"), (ax_m, "peak RSS (MB)")):
        ax.set_xlabel("faces")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    ax_t.legend(fontsize=7, title="hollow: repair refused", title_fontsize=7)
    fig.tight_layout()
    tmp = Path(path).with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=110)
    tmp.replace(path)


def main(argv=None):
    common.start()
    parser = argparse.ArgumentParser(prog="python -m benchmarks.speed", description="Detection and repair time and memory against size.")
    parser.add_argument("--meshes", default=str(common.default_meshes()))
    parser.add_argument("--names", nargs="+", default=["ogre.obj", "armadillo.obj"])
    parser.add_argument("--faces", type=int, nargs="+", default=[25_000, 100_000, 200_000, 400_000, 1_000_000, 4_000_000])
    parser.add_argument("--what", nargs="+", choices=("detect", "repair"), default=["detect", "repair"])
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--noise", type=float, default=5e-4, help="displacement per subdivision level (share of the diagonal)")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds per run")
    parser.add_argument("--work", default="bench-out/speed")
    parser.add_argument("--compare", metavar="CHECKOUT", help="also time the chrepair of this checkout (e.g. a git worktree of the previous commit), alternating run by run")
    parser.add_argument("--helper", choices=("ahead", "inside"), default="ahead",
                        help="detect: start the detection's helper process before the mesh is read, as `chrepair detect` does (ahead), "
                             "or let the detection start it (inside)")
    parser.add_argument("--plot", help="write the log-log plot here (PNG)")
    parser.add_argument("--json", help="write all runs as JSON here")
    args = parser.parse_args(argv)
    refs = common.reference_planes(args.meshes)
    missing = [name for name in args.names if name not in refs]
    if missing:
        raise SystemExit(f"{', '.join(missing)}: no reference plane in {Path(args.meshes) / 'planes.json'} (the cut is placed by it)")
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    print(f"speed benchmark: {', '.join(args.names)}; faces {args.faces}; {args.runs} runs each, one process per run, noise {args.noise}")
    inputs = []
    for name in args.names:
        for faces in args.faces:
            inputs.append((name, faces, make_input(args.meshes, name, faces, refs[name], work, args.noise)))
    # with --compare the two codes alternate run by run, so the machine's drift hits both alike
    codes = [("previous", args.compare), ("this", None)] if args.compare else [("this", None)]
    results = {}
    for what in args.what:
        rows = []
        for name, faces, path in inputs:
            by_code = {label: [] for label, _ in codes}
            for _ in range(args.runs):
                for label, code in codes:
                    if not by_code[label] or "error" not in by_code[label][-1]:
                        by_code[label].append(_child(path, what, work / f"out-{path.stem}-{label}", args.timeout, code, args.helper))
            rows += [{"mesh": name, "faces": faces, "code": label, "runs": by_code[label]} for label, _ in codes]
        _table(rows, what)
        results[what] = rows
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1))
    if args.plot:
        plot(results, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
