"""Detection benchmark: ``python -m benchmarks.detect [--meshes DIR] [--levels 0 10 25 40]``.

Cuts every shared mesh with a reference plane at several levels of missing
surface (:func:`chrepair.damage.damage_cases`), runs the detector and the
principal-plane baseline, and prints per level the success rate (angle < 5
deg and offset < 2 % of the diagonal), median errors and median times, plus
per-stage times and the speed on a 100k-vertex mesh.  ``--out`` writes every
row, the detected plane included, as JSON (two such files compare runs to the
last bit).  Every ``chrepair.symmetry.Ablation`` field is an option.
"""
import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from chrepair import mesh as _mesh
from chrepair.damage import damage_cases, fragment_set
from chrepair.errors import MeshError
from chrepair.io import Fragment, load_mesh
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair.planes import plane_errors
from chrepair.symmetry import detect_symmetry
from chrepair.symmetry.registration import MirrorRegistration

from . import common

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


def _median(values):
    values = [v for v in values if v is not None and np.isfinite(v)]
    return statistics.median(values) if values else float("nan")


def run_detect(args):
    meshes_dir = Path(args.meshes)
    ref_all = common.reference_planes(meshes_dir)
    names = args.names or sorted(ref_all)
    params = common.params_from_args(args)
    if args.speed_only:
        speed(meshes_dir, params)
        return 0
    print(f"detection benchmark: {common.describe(params)}, levels={args.levels}, meshes={names}", flush=True)
    rows = []
    for name in names:
        V, F = load_mesh(meshes_dir / name)
        ref = ref_all[name]
        for level in args.levels:
            for kind, Vc, Fc in damage_cases(V, F, ref, level):
                row = detect_row(name, level, kind, V, Vc, Fc, ref, params)
                rows.append(row)
                print(
                    f"  {name:18s} {level:3d}% {kind:15s} angle {row['angle']:7.2f} offset {row['offset']:.4f} "
                    f"{'ok ' if row['ok'] else 'FAIL'} {row['time']:5.1f}s | baseline angle {row['base_angle']:6.2f} "
                    f"offset {row['base_offset']:.4f} {'ok' if row['base_ok'] else 'FAIL'}",
                    flush=True,
                )
    if args.fragments:
        rows += fragment_rows(meshes_dir, ref_all, names, params, args.fragments)
    print_detect_table(rows)
    if args.speed:
        speed(meshes_dir, params)
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1, default=float))
    return 0


def fragment_rows(meshes_dir, ref_all, names, params, count):
    """Fragment sets (:func:`chrepair.damage.fragment_set`, the pieces across the plane dropped), merged by
    Poisson as the repair merges them and detected with its bridges and the pieces' uncovered break faces left out (as the repair does), ``count`` seeds per closed mesh."""
    rows = []
    for name in names:
        V, F = load_mesh(meshes_dir / name)
        ref = ref_all[name]
        for seed in range(count):
            try:
                kept, dropped = fragment_set(V, F, ref["normal"], ref["offset"], seed=seed)
            except MeshError:  # an open mesh cannot be broken by booleans
                break
            gone = sum(_mesh.surface_area(*m) for m in dropped) / _mesh.surface_area(V, F)
            merged = merge([Fragment(f"piece-{k}", *m) for k, m in enumerate(kept)], depth=7)
            # as the repair leaves them out: Poisson's bridges and the pieces' uncovered break faces
            _, not_data = replaceable_faces(merged.V, merged.F, merged.real_points, merged.on_break, 0.01 * _mesh.bbox_diagonal(merged.V))
            row = detect_row(name, round(100 * gone), f"fragments-{seed}", V, merged.V, merged.F, ref, params, not_data)
            row["fragments"] = {"kept": len(kept), "dropped": len(dropped), "surface_gone": gone}
            rows.append(row)
            print(f"  {name:18s} {row['level']:3d}% {row['kind']:15s} angle {row['angle']:7.2f} offset {row['offset']:.4f} "
                  f"{'ok ' if row['ok'] else 'FAIL'} {row['time']:5.1f}s ({len(kept)} pieces kept, {len(dropped)} dropped)", flush=True)
    return rows


def detect_row(name, level, kind, V, Vc, Fc, ref, params, invented=None):
    """One benchmark row: the detector's and the baseline's plane errors on one damaged mesh."""
    t0 = time.perf_counter()
    res = detect_symmetry(Vc, Fc, params=params, invented=invented)
    elapsed = time.perf_counter() - t0
    row = {"mesh": name, "level": level, "kind": kind, "time": elapsed, "timings": res.timings,
           "revolution_share": res.stats.get("revolution_share"), "cap_share": res.stats.get("cap_share")}
    if res.planes:
        p = res.planes[0]
        row["angle"], row["offset"] = plane_errors(p.n, p.d, ref["normal"], ref["offset"], V)
        row["voted_angle"], row["voted_offset"] = plane_errors(p.voted_normal, p.voted_offset, ref["normal"], ref["offset"], V)
        row["plane"] = {k: v for k, v in p.to_dict().items() if k != "keypoints"}
        row["rival"] = res.stats.get("rival")
    else:
        row["angle"] = row["offset"] = float("inf")
        row["reason"] = res.reason
    t0 = time.perf_counter()
    bn, bd = principal_plane_baseline(Vc, Fc)
    row["base_time"] = time.perf_counter() - t0
    row["base_angle"], row["base_offset"] = plane_errors(bn, bd, ref["normal"], ref["offset"], V)
    row["ok"] = row["angle"] < SUCCESS_ANGLE and row["offset"] < SUCCESS_OFFSET
    row["base_ok"] = row["base_angle"] < SUCCESS_ANGLE and row["base_offset"] < SUCCESS_OFFSET
    return row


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

    every = rows
    fragments = [r for r in rows if "fragments" in r]
    rows = [r for r in rows if "fragments" not in r]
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
    if fragments:
        table("Fragment sets (the pieces across the plane dropped, merged by Poisson; level: share of the surface gone)",
              [("all", fragments)] + [(m, [r for r in fragments if r["mesh"] == m]) for m in sorted({r["mesh"] for r in fragments})])
    print("\nMedian stage times (s)")
    print("| level | spectrum | keypoints | voting | refinement | total |")
    print("|---|---|---|---|---|---|")
    for lv in levels:
        rs = [r for r in rows if r["level"] == lv]
        stage = lambda k: _median([r["timings"].get(k) for r in rs])  # noqa: E731
        print(f"| {lv}% | {stage('spectrum'):.2f} | {stage('keypoints'):.2f} | {stage('voting'):.2f} | {stage('refinement'):.2f} | {stage('total'):.2f} |")
    failures = [r for r in every if not r["ok"]]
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
    common.start()
    parser = argparse.ArgumentParser(prog="python -m benchmarks.detect", description="Detection under missing surface.")
    parser.add_argument("--meshes", default=str(common.default_meshes()), help="folder with the meshes and planes.json")
    parser.add_argument("--levels", type=int, nargs="+", default=[0, 10, 25, 40])
    parser.add_argument("--names", nargs="+", help="only these meshes")
    parser.add_argument("--no-speed", dest="speed", action="store_false", help="skip the 100k-vertex timing")
    parser.add_argument("--speed-only", action="store_true", help="only time detection on a 100k-vertex mesh")
    parser.add_argument("--out", help="write all rows as JSON here")
    parser.add_argument("--fragments", type=int, default=0, metavar="N",
                        help="also N fragment sets per closed mesh with the pieces across the plane dropped, merged by Poisson")
    common.add_ablation_arguments(parser)
    return run_detect(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
