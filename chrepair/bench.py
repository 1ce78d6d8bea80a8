"""Benchmarks, run as commands (not tests).

``python -m chrepair.bench detect [--meshes DIR] [--levels 0 10 25 40]``
cuts every symmetric shared mesh at several levels of missing surface,
runs the detector and the principal-plane baseline, and prints per level the
success rate (angle < 5 deg and offset < 2 % of the diagonal), median errors
and median times, plus per-stage times and the speed on a 100k-vertex mesh.
"""
import argparse
import json
import statistics
import sys
import time
from pathlib import Path

from . import _threads  # noqa: F401

import numpy as np

from . import damage
from . import mesh as _mesh
from .io import load_mesh
from .symmetry import DetectorParams, MirrorRegistration, detect_symmetry, plane_errors

SUCCESS_ANGLE = 5.0
SUCCESS_OFFSET = 0.02


def principal_plane_baseline(V, F, samples=8000):
    """Best of the three principal planes through the area centroid.

    "Best" is the plane with the lowest mirror error of the surface samples,
    what a user does by hand: try the three PCA planes, keep the one that
    looks most symmetric.

    Returns
    -------
    n : (3,) float
    d : float
    """
    P, N, _ = _mesh.sample_surface(V, F, samples, seed=0)
    centroid = P.mean(axis=0)
    _, _, axes = np.linalg.svd(P - centroid, full_matrices=False)
    scale = _mesh.bbox_diagonal(V)
    reg = MirrorRegistration((P - centroid) / scale, N)
    best = None
    for n in axes:
        err, _ = reg.mirror_error(n, 0.0)
        if best is None or err < best[0]:
            best = (err, n)
    n = best[1]
    return n, -float(n @ centroid)


def damage_cases(V, F, ref, level):
    """The damaged versions of one mesh at one level (share of surface removed).

    Yields ``(kind, V, F)``.  Kinds: ``broken-half-15/30`` (half-space cut with
    its normal 15/30 deg from the symmetry normal: one side alone loses
    geometry), ``oblique-60/90`` (half-space cuts at 60/90 deg), ``sphere-a/b``
    (a ball around a surface point) and ``both-sides`` (two balls, one on each
    side of the plane, at unrelated places).
    """
    share = level / 100.0
    n_ref = np.asarray(ref["normal"], float)
    if share == 0:
        yield "complete", V, F
        return
    for kind, tilt, seed in (("broken-half-15", 15, 1), ("broken-half-30", 30, 2), ("oblique-60", 60, 3), ("oblique-90", 90, 4)):
        direction = damage.tilted(n_ref if seed % 2 else -n_ref, tilt, seed)
        Vc, Fc, _ = damage.cut_halfspace(V, F, direction, share)
        yield kind, Vc, Fc
    P, _, _ = _mesh.sample_surface(V, F, 2000, seed=7)
    side = P @ n_ref + ref["offset"]
    rng = np.random.default_rng(level)
    for kind in ("sphere-a", "sphere-b"):
        center = P[rng.integers(len(P))]
        Vc, Fc, _ = damage.cut_spheres(V, F, [center], [share])
        yield kind, Vc, Fc
    pos, neg = P[side > 0.05 * _mesh.bbox_diagonal(V)], P[side < -0.05 * _mesh.bbox_diagonal(V)]
    centers = [pos[rng.integers(len(pos))], neg[rng.integers(len(neg))]]
    Vc, Fc, _ = damage.cut_spheres(V, F, centers, [share / 2, share / 2])
    yield "both-sides", Vc, Fc


def _median(values):
    values = [v for v in values if v is not None and np.isfinite(v)]
    return statistics.median(values) if values else float("nan")


def run_detect(args):
    meshes_dir = Path(args.meshes)
    ref_all = json.loads((meshes_dir / "planes.json").read_text())["planes"]
    names = args.names or sorted(ref_all)
    params = DetectorParams(
        weights=args.weights, rescore=args.rescore, pair_candidates=args.pair_candidates,
        rescore_pool=args.rescore_pool, score=args.score, revolution=args.revolution, ignore_caps=args.ignore_caps,
        screen_refine=args.screen_refine, refine_scale_start=args.refine_scale_start, score_power=args.score_power,
        score_inlier_distance=args.score_inlier_distance, score_weighting=args.score_weighting,
        polish_iterations=args.polish_iterations,
    )
    if args.speed_only:
        speed(meshes_dir, params)
        return 0
    rows = []
    print(
        f"detection benchmark: weights={args.weights}, rescore={args.rescore}, rescore_pool={args.rescore_pool}, "
        f"pair_candidates={args.pair_candidates}, score={args.score}, revolution={args.revolution}, ignore_caps={args.ignore_caps}, "
        f"screen_refine={args.screen_refine}, refine_scale_start={args.refine_scale_start}, score_power={args.score_power}, "
        f"score_inlier_distance={args.score_inlier_distance}, score_weighting={args.score_weighting}, "
        f"polish_iterations={args.polish_iterations}, levels={args.levels}, meshes={names}",
        flush=True,
    )
    for name in names:
        V, F = load_mesh(meshes_dir / name)
        ref = ref_all[name]
        for level in args.levels:
            for kind, Vc, Fc in damage_cases(V, F, ref, level):
                t0 = time.perf_counter()
                res = detect_symmetry(Vc, Fc, params=params)
                elapsed = time.perf_counter() - t0
                row = {"mesh": name, "level": level, "kind": kind, "time": elapsed, "timings": res.timings,
                       "revolution_share": res.stats.get("revolution_share"), "cap_share": res.stats.get("cap_share")}
                if res.planes:
                    p = res.planes[0]
                    row["angle"], row["offset"] = plane_errors(p.n, p.d, ref["normal"], ref["offset"], V)
                    row["voted_angle"], row["voted_offset"] = plane_errors(p.voted_normal, p.voted_offset, ref["normal"], ref["offset"], V)
                else:
                    row["angle"] = row["offset"] = float("inf")
                    row["reason"] = res.reason
                t0 = time.perf_counter()
                bn, bd = principal_plane_baseline(Vc, Fc)
                row["base_time"] = time.perf_counter() - t0
                row["base_angle"], row["base_offset"] = plane_errors(bn, bd, ref["normal"], ref["offset"], V)
                row["ok"] = row["angle"] < SUCCESS_ANGLE and row["offset"] < SUCCESS_OFFSET
                row["base_ok"] = row["base_angle"] < SUCCESS_ANGLE and row["base_offset"] < SUCCESS_OFFSET
                rows.append(row)
                print(
                    f"  {name:18s} {level:3d}% {kind:15s} angle {row['angle']:7.2f} offset {row['offset']:.4f} "
                    f"{'ok ' if row['ok'] else 'FAIL'} {elapsed:5.1f}s | baseline angle {row['base_angle']:6.2f} "
                    f"offset {row['base_offset']:.4f} {'ok' if row['base_ok'] else 'FAIL'}",
                    flush=True,
                )
    print_detect_table(rows)
    if args.speed:
        speed(meshes_dir, params)
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1, default=float))
    return 0


def print_detect_table(rows):
    def table(title, groups):
        print(f"\n{title}")
        print(
            "| level | cases | success | median angle (deg) | median offset (diag) | median time (s) "
            "| baseline success | baseline median angle | baseline median offset |"
        )
        print("|---|---|---|---|---|---|---|---|---|")
        for label, rs in groups:
            if not rs:
                continue
            print(
                f"| {label} | {len(rs)} | {np.mean([r['ok'] for r in rs]):.0%} | {_median([r['angle'] for r in rs]):.2f} "
                f"| {_median([r['offset'] for r in rs]):.4f} | {_median([r['time'] for r in rs]):.1f} "
                f"| {np.mean([r['base_ok'] for r in rs]):.0%} | {_median([r['base_angle'] for r in rs]):.2f} "
                f"| {_median([r['base_offset'] for r in rs]):.4f} |"
            )

    levels = sorted({r["level"] for r in rows})
    table("All cases, by level of missing surface", [(f"{lv}%", [r for r in rows if r["level"] == lv]) for lv in levels])
    table(
        "Broken half (cut normal within 30 deg of the symmetry normal: one side loses geometry)",
        [(f"{lv}%", [r for r in rows if r["level"] == lv and r["kind"].startswith("broken-half")]) for lv in levels if lv > 0],
    )
    partial = [r for r in rows if r["level"] > 0]
    if partial:
        table("All partial cases", [("10-40%", partial)])
    meshes = sorted({r["mesh"] for r in rows})
    table("By mesh (all levels)", [(m, [r for r in rows if r["mesh"] == m]) for m in meshes])
    print("\nMedian stage times (s)")
    print("| level | spectrum | keypoints | voting | refinement | total |")
    print("|---|---|---|---|---|---|")
    for lv in levels:
        rs = [r for r in rows if r["level"] == lv]
        stage = lambda k: _median([r["timings"].get(k) for r in rs])  # noqa: E731
        print(f"| {lv}% | {stage('spectrum'):.2f} | {stage('keypoints'):.2f} | {stage('voting'):.2f} | {stage('refinement'):.2f} | {stage('total'):.2f} |")
    failures = [r for r in rows if not r["ok"]]
    if failures:
        print("\nFailures:")
        for r in failures:
            print(f"  {r['mesh']} {r['level']}% {r['kind']}: angle {r['angle']:.2f} offset {r['offset']:.4f} {r.get('reason', '')}")


def hundred_k_mesh(meshes_dir):
    """homer subdivided twice (Loop-free midpoint subdivision): about 96k vertices."""
    import trimesh

    V, F = load_mesh(Path(meshes_dir) / "homer.obj")
    m = trimesh.Trimesh(V, F, process=False)
    m = m.subdivide().subdivide()
    return np.asarray(m.vertices), np.asarray(m.faces)


def speed(meshes_dir, params):
    V, F = hundred_k_mesh(meshes_dir)
    ref = json.loads((Path(meshes_dir) / "planes.json").read_text())["planes"]["homer.obj"]
    print(f"\nSpeed on a {len(V)}-vertex mesh (homer, subdivided twice)")
    print("| run | spectrum | keypoints | voting | refinement | total (s) | angle | offset |")
    print("|---|---|---|---|---|---|---|---|")
    for run in range(3):
        res = detect_symmetry(V, F, params=params)
        t = res.timings
        a, o = plane_errors(res.planes[0].n, res.planes[0].d, ref["normal"], ref["offset"], V)
        print(f"| {run + 1} | {t['spectrum']:.2f} | {t['keypoints']:.2f} | {t['voting']:.2f} | {t['refinement']:.2f} | {t['total']:.2f} | {a:.2f} | {o:.4f} |", flush=True)


def main(argv=None):
    default_meshes = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "meshes"
    parser = argparse.ArgumentParser(prog="python -m chrepair.bench")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("detect", help="detection under missing surface")
    p.add_argument("--meshes", default=str(default_meshes), help="folder with the meshes and planes.json")
    p.add_argument("--levels", type=int, nargs="+", default=[0, 10, 25, 40])
    p.add_argument("--names", nargs="+", help="only these meshes")
    p.add_argument("--weights", choices=["mirror", "paper"], default="mirror")
    p.add_argument("--rescore", type=int, default=DetectorParams.rescore, help="refined candidates (0: the paper's selection)")
    p.add_argument("--pair-candidates", type=int, default=DetectorParams.pair_candidates, help="sample-pair candidates (0: keypoint pairs only)")
    p.add_argument("--rescore-pool", type=int, default=DetectorParams.rescore_pool, help="keypoint candidates screened")
    p.add_argument("--score", choices=["consistency", "overlap"], default=DetectorParams.score)
    p.add_argument("--no-revolution", dest="revolution", action="store_false", help="no body-of-revolution handling")
    p.add_argument("--screen-refine", type=int, default=DetectorParams.screen_refine, help="coarse refinement iterations before screening (0: screen the voted planes)")
    p.add_argument("--refine-scale-start", type=float, default=DetectorParams.refine_scale_start)
    p.add_argument("--score-power", type=float, default=DetectorParams.score_power, help="exponent of the checkable share in the consistency score")
    p.add_argument("--score-inlier-distance", type=float, default=DetectorParams.score_inlier_distance)
    p.add_argument("--ignore-caps", choices=["off", "score", "all", "mixed"], default=DetectorParams.ignore_caps, help="planar and spherical regions (cut caps): scored (off), not scored (score), not used at all (all), flat not used and spherical not scored (mixed)")
    p.add_argument("--score-weighting", choices=["count", "tukey"], default=DetectorParams.score_weighting, help="each mapped sample counts 1 (count) or by Tukey's biweight of its point-to-plane residual (tukey)")
    p.add_argument("--polish-iterations", type=int, default=DetectorParams.polish_iterations, help="full-refinement iterations of a coarsely registered plane")
    p.add_argument("--no-speed", dest="speed", action="store_false", help="skip the 100k-vertex timing")
    p.add_argument("--speed-only", action="store_true", help="only time detection on a 100k-vertex mesh")
    p.add_argument("--out", help="write all rows as JSON here")
    p.set_defaults(func=run_detect)
    from . import bench_complete

    c = sub.add_parser("complete", help="completion of cut and fragmented meshes against baselines")
    c.add_argument("--meshes", default=str(default_meshes))
    c.add_argument("--names", nargs="+", help="only these meshes (default: the bilateral ones)")
    c.add_argument("--levels", type=int, nargs="+", default=[10, 25, 40])
    c.add_argument("--no-fragments", dest="fragments", action="store_false")
    c.add_argument("--depth", type=int, default=7)
    c.add_argument("--work", default="bench-out", help="folder for the damaged inputs")
    c.add_argument("--no-speed", dest="speed", action="store_false")
    c.add_argument("--out", help="write all rows as JSON here")
    c.add_argument("--speed-only", action="store_true", help="only time the repair of a 100k-vertex input")
    c.set_defaults(func=lambda a: bench_complete.run_speed(a) if a.speed_only else bench_complete.run_complete(a))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
