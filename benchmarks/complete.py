"""Completion benchmark: ``python -m benchmarks.complete`` (``--speed-only``: the repair's speed).

For each bilateral shared mesh: cut 10, 25 and 40 % of the surface on one
side (a half-space cut whose normal is 20 deg from the symmetry normal), the
25 % cut made along a rough fracture instead (``rough-25``,
:func:`chrepair.damage.cut_rough`; the baselines' open mesh then keeps the
fracture, which is no exact plane to delete), and a fragment case (split into four pieces, one dropped; with
``--holed`` also the same pieces each with two scanner holes, ``fragments-holed``); run the repair and
two baselines a user would try:

- Poisson alone: the cut's flat cap deleted and the hole closed by screened
  Poisson (for fragments: the Poisson merge of the fragments);
- pymeshfix hole filling of the same open mesh (optional, GPL: used only
  when installed);
- for reference, the naive completion chrepair avoids: the input united
  with its whole aligned mirror image (same plane and alignment).

Measured with exact point-to-surface distances (open3d RaycastingScene) on
samples of the complete mesh:

- recovery: of the removed surface whose mirror image (across the reference
  plane) lies on the kept surface within 1 % of the diagonal, the share the
  result reproduces within 1 %; also the raw share of all removed surface and
  the restorable share;
- fidelity: share of the kept surface within 1 % of the result, and strictly
  within 0.25 %; *exact*: within 10⁻⁵ of the diagonal, where the result is the
  input's own surface (a smoothing surface such as Poisson's passes the 0.25 %
  test on coarse meshes, not this one);
- Chamfer (mean of the two mean distances) and Hausdorff distance between the
  result and the complete mesh, over the diagonal; time;
- invented: the share of the result's surface that was added and lies more
  than 1 % of the diagonal outside the complete mesh, with its p99; beside it
  the *mirror floor*, the same of an ideal mirror restoration with the
  reference plane (:func:`mirror_floor`): what the object's own asymmetry
  makes any mirror invent.
"""
import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import trimesh
from scipy.spatial import cKDTree

from chrepair import backends as _backends
from chrepair import damage
from chrepair import mesh as _mesh
from chrepair.io import Fragment, load_mesh
from chrepair.merge import merge
from chrepair.planes import plane_errors, reflect_points
from chrepair.repair import RepairOptions, RepairRefused, repair

from . import common

BILATERAL = ["cow.obj", "spot.obj", "homer.obj", "cheburashka.obj"]
#: a kept sample this close (bbox diagonals) to the result lies on the input's own surface (float32 rounding moves it ~1e-7)
EXACT_DISTANCE = 1e-5


def _remove_cap(V, F, normal, offset, tol):
    """Delete the faces of a boolean cut's flat cap (the hole a user would fill)."""
    C = V[F].mean(axis=1)
    on_plane = np.abs(C @ normal - offset) < tol
    Nf, _ = _mesh.face_normals_and_areas(V, F)
    facing = Nf @ normal > 0.99
    return _mesh.clean(V, F[~(on_plane & facing)])


def evaluate(result, V, F, removed_mask, P, n_ref, d_ref, kept_tree, diag, input_mesh=None):
    """Recovery, fidelity, Chamfer, Hausdorff and invented material of a result against the complete mesh.

    ``invented``: the share of the result's surface that was added (farther
    than 1 % of the diagonal from ``input_mesh``) and lies more than 1 % of the
    diagonal outside the complete (closed) mesh: material that was never
    there; ``invented_p99``, the 99th percentile of that outside distance over
    the added surface (diagonals).
    """
    Vr, Fr = result
    _, _, d_gt_to_res = _backends.closest_on_surface(Vr, Fr, P, signed=False)
    removed = removed_mask
    mirrored = reflect_points(P[removed], n_ref, d_ref)
    restorable = kept_tree.query(mirrored)[0] <= 0.01 * diag
    rec_d = d_gt_to_res[removed]
    Q, _, _ = _mesh.sample_surface(Vr, Fr, 30000, seed=21)
    _, _, sd_res_to_gt = _backends.closest_on_surface(V, F, Q, signed=True)
    d_res_to_gt = np.abs(sd_res_to_gt)
    invented, invented_p99 = float("nan"), float("nan")
    if input_mesh is not None:
        added = _backends.closest_on_surface(*input_mesh, Q, signed=False)[2] > 0.01 * diag
        invented = float((added & (sd_res_to_gt > 0.01 * diag)).mean())
        invented_p99 = float(np.percentile(sd_res_to_gt[added], 99) / diag) if added.any() else 0.0
    kept = ~removed
    return {
        "invented": invented,
        "invented_p99": invented_p99,
        "restorable": float(restorable.mean()) if removed.any() else float("nan"),
        "recovery": float((rec_d[restorable] <= 0.01 * diag).mean()) if restorable.any() else float("nan"),
        "raw_recovery": float((rec_d <= 0.01 * diag).mean()) if removed.any() else float("nan"),
        "fidelity": float((d_gt_to_res[kept] <= 0.01 * diag).mean()),
        "strict_fidelity": float((d_gt_to_res[kept] < 0.0025 * diag).mean()),
        "exact": float((d_gt_to_res[kept] < EXACT_DISTANCE * diag).mean()),
        "chamfer": float(0.5 * (d_gt_to_res.mean() + d_res_to_gt.mean()) / diag),
        "hausdorff": float(max(d_gt_to_res.max(), d_res_to_gt.max()) / diag),
    }


def mirror_floor(V, F, P, removed_mask, n_ref, d_ref, diag, input_mesh):
    """The invented share and p99 of an ideal mirror restoration: the object's own asymmetry.

    The ideal restoration replaces each removed sample of the complete mesh
    by the reflection, across the reference plane, of the kept surface that
    lands there: the input's kept surface plus ``reflect(P[j])`` for every
    kept sample ``j`` whose reflection's nearest complete sample was removed.
    Where the object is not exactly symmetric, that reflection lies off the
    true surface; the share of the ideal replica that is added (farther than
    1 % of the diagonal from ``input_mesh``) and lies more than 1 % of the
    diagonal outside the complete mesh is what no mirror can avoid inventing.
    Counts of area-uniform samples stand for areas.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        The complete mesh.
    P : (k, 3) float
        Area-uniform samples of it.
    removed_mask : (k,) bool
        The samples the damage removed.
    n_ref : (3,) float
    d_ref : float
        The reference plane.
    diag : float
    input_mesh : tuple of (n, 3) float, (m, 3) int
        The damaged input.

    Returns
    -------
    share, p99 : float, float
        As ``invented`` and ``invented_p99`` of :func:`evaluate`; 0 and 0 when nothing is restored.
    """
    kept = ~removed_mask
    mirrored = reflect_points(P[kept], n_ref, d_ref)
    lands_removed = removed_mask[cKDTree(P).query(mirrored)[1]]
    restored = mirrored[lands_removed]
    if not len(restored):
        return 0.0, 0.0
    outside = _backends.closest_on_surface(V, F, restored, signed=True)[2]
    added = _backends.closest_on_surface(*input_mesh, restored, signed=False)[2] > 0.01 * diag
    share = float((added & (outside > 0.01 * diag)).sum() / (kept.sum() + len(restored)))
    p99 = float(np.percentile(outside[added], 99) / diag) if added.any() else 0.0
    return share, p99


def whole_union(V, F, plane):
    """The naive completion: the object united with its whole aligned mirror image."""
    from chrepair.align import align_reflection, apply_transform, reflect_mesh

    n, d = np.asarray(plane["normal"], float), float(plane["offset"])
    Vr, Fr = reflect_mesh(V, F, n, d)
    al = align_reflection(V, F, n, d)
    if al.accepted:
        Vr = apply_transform(Vr, al.correction)
    return _backends.from_manifold(_backends.to_manifold(V, F) + _backends.to_manifold(Vr, Fr))


def _pymeshfix(V, F):
    try:
        import pymeshfix
    except ImportError:
        return None
    v, f = pymeshfix.clean_from_arrays(np.ascontiguousarray(V, np.float64), np.ascontiguousarray(F, np.int32), remove_smallest_components=False)
    return np.asarray(v, float), np.asarray(f, np.int64)


def _try(fn, name, case, method):
    try:
        return fn()
    except Exception as exc:  # a failed baseline is a result, not a crash
        print(f"  {name} {case}: {method} failed: {exc}", flush=True)
        return None


def run_speed(args):
    Path(args.work).mkdir(parents=True, exist_ok=True)
    speed(Path(args.meshes), common.reference_planes(args.meshes), args)
    return 0


def _cut_case(V, F, name, case, level, n_ref, P, dense, work, depth, rough=False, open_input=False):
    """A half-space cut 20 deg from the symmetry plane, flat or along a rough fracture
    (:func:`chrepair.damage.cut_rough`): the input file, the ground truth and the baselines' inputs.

    ``open_input``: the repair is given the cut without its cap, as a scan
    that never saw the missing part leaves a hole (the baselines' open mesh).
    """
    diag = _mesh.bbox_diagonal(V)
    cut = damage.cut_rough if rough else damage.cut_halfspace
    Vc, Fc, region = cut(V, F, damage.tilted(n_ref, 20.0), level / 100.0)
    nrm, off = np.asarray(region["normal"]), region["offset"]
    src = work / f"{Path(name).stem}-{case}.ply"
    open_mesh = _remove_cap(Vc, Fc, nrm, off, 1e-4 * diag)
    trimesh.Trimesh(*(open_mesh if open_input else (Vc, Fc)), process=False).export(src)
    t0 = time.perf_counter()
    poisson = _try(lambda: merge([Fragment("open", *open_mesh)], depth=depth, force=True), name, case, "poisson")
    return {"inputs": [src], "removed": P @ nrm > off, "kept_tree": cKDTree(dense[dense @ nrm <= off]), "open_mesh": open_mesh,
            "input_mesh": open_mesh if open_input else (Vc, Fc), "poisson": poisson, "poisson_time": time.perf_counter() - t0,
            "cut": None if open_input else (Vc, Fc)}


def _fragment_case(V, F, name, n_ref, d_ref, P, dense, work, depth, holed=False):
    """Four pieces, one dropped (:func:`chrepair.damage.fragment_case`): the input folder, the ground truth, Poisson's merge.

    ``holed``: each piece given with two holes where a scanner saw nothing
    (:func:`chrepair.damage.scan_holes`, of radius 1.5 % of the diagonal, on
    the object's surface, not on the break)."""
    diag = _mesh.bbox_diagonal(V)
    pieces, (Vd, Fd) = damage.fragment_case(V, F, n_ref, d_ref)
    if holed:
        pieces = [(Vp, damage.scan_holes(Vp, Fp, count=2, radius=0.015 * diag / _mesh.bbox_diagonal(Vp), keep=damage.break_surface(V, F, Vp, Fp), seed=k))
                  for k, (Vp, Fp) in enumerate(pieces)]
    folder = work / f"{Path(name).stem}-fragments{'-holed' if holed else ''}"
    folder.mkdir(exist_ok=True)
    for k, (Vp, Fp) in enumerate(pieces):
        trimesh.Trimesh(Vp, Fp, process=False).export(folder / f"piece-{k}.ply")
    _, _, sd = _backends.closest_on_surface(Vd, Fd, P, signed=True)
    _, _, sdd = _backends.closest_on_surface(Vd, Fd, dense, signed=True)
    t0 = time.perf_counter()
    poisson = _try(lambda: merge([Fragment(f"p{k}", Vp, Fp) for k, (Vp, Fp) in enumerate(pieces)], depth=depth, exact=False), name, "fragments", "poisson")
    return {"inputs": [folder], "removed": sd < 0.002 * diag, "kept_tree": cKDTree(dense[sdd >= 0.002 * diag]),  # on or inside the dropped piece
            "open_mesh": _mesh.concatenate(pieces), "input_mesh": _mesh.concatenate(pieces), "poisson": poisson, "poisson_time": time.perf_counter() - t0, "cut": None}


def repair_facts(report, n_ref, d_ref, V):
    """The verdict, the plane's errors and the validity of the written replica, from a repair's report."""
    facts = {"verdict": report.verdict.get("verdict", "failed"), "angle": float("nan"), "offset": float("nan"), "valid": False,
             # the merge's path, as the refusal benchmark records it, and why the exact one was not taken
             "merge": "as-is" if report.merge.get("skipped") else "exact" if report.merge.get("exact") else "poisson"}
    if report.merge.get("exact_reason"):
        facts["merge_reason"] = report.merge["exact_reason"]
    if report.planes:
        p = report.planes[0]
        facts["angle"], facts["offset"] = plane_errors(np.asarray(p["normal"]), p["offset"], n_ref, d_ref, V)
    if report.check:
        # the replica as written (float32, as STL stores it): closed 2-manifold once welded, no self-intersections
        facts["valid"] = bool(report.check["printable"])
    return facts


def _methods(data, name, case, depth, n_ref, d_ref, V):
    """``(method, (V, F) or None, seconds, facts)`` for chrepair and the baselines on one case."""
    t0 = time.perf_counter()
    facts = {}
    try:
        report = repair(data["inputs"], None, RepairOptions(depth=depth))
        ours, ours_time = report.replica, time.perf_counter() - t0
        facts = repair_facts(report, n_ref, d_ref, V)
    except RepairRefused as exc:  # a refusal is a result: no replica to measure
        ours, ours_time = None, time.perf_counter() - t0
        facts = repair_facts(exc.report, n_ref, d_ref, V) | {"reason": str(exc)}
        print(f"  {name} {case}: repair refused: {exc}", flush=True)
    except Exception as exc:  # a failed case is a result, not a crash
        ours, ours_time = None, time.perf_counter() - t0
        facts = {"verdict": "failed", "reason": str(exc)}
        print(f"  {name} {case}: repair failed: {exc}", flush=True)
    naive, naive_time = None, 0.0
    if ours is not None and data["cut"] is not None:
        t0 = time.perf_counter()
        naive = _try(lambda: whole_union(*data["cut"], report.planes[0]), name, case, "whole-union")
        naive_time = time.perf_counter() - t0
    t0 = time.perf_counter()
    fixed = _try(lambda: _pymeshfix(*data["open_mesh"]), name, case, "pymeshfix") if data["cut"] is not None else None
    fix_time = time.perf_counter() - t0
    poisson = data["poisson"]
    return [("chrepair", ours, ours_time, facts), ("poisson", None if poisson is None else (poisson.V, poisson.F), data["poisson_time"], {}),
            ("pymeshfix", fixed, fix_time, {}), ("whole-union", naive, naive_time, {})]


def run_complete(args):
    meshes_dir = Path(args.meshes)
    refs = common.reference_planes(meshes_dir)
    rows = []
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    for name in args.names or BILATERAL:
        V, F = load_mesh(meshes_dir / name)
        n_ref, d_ref = np.asarray(refs[name]["normal"], float), float(refs[name]["offset"])
        diag = _mesh.bbox_diagonal(V)
        P, _, _ = _mesh.sample_surface(V, F, 40000, seed=9)
        dense, _, _ = _mesh.sample_surface(V, F, 200000, seed=10)
        cases = ([(f"cut-{lv}", lv) for lv in args.levels] + [(f"rough-{lv}", lv) for lv in args.rough] + [(f"open-{lv}", lv) for lv in args.open]
                 + ([("fragments", None)] if args.fragments else []) + ([("fragments-holed", None)] if args.holed else []))
        closed = len(_mesh.open_half_edges(F)) == 0
        for case, level in cases:
            if not closed and (case.startswith("rough") or level is None):
                # a rough fracture and the fragment sets are made by manifold3d booleans on a closed solid
                print(f"  {name} {case}: skipped: the mesh is open (a rough cut and fragment sets need a closed one)", flush=True)
                continue
            if level is not None:
                data = _cut_case(V, F, name, case, level, n_ref, P, dense, work, args.depth, rough=case.startswith("rough"), open_input=case.startswith("open"))
            else:
                data = _fragment_case(V, F, name, n_ref, d_ref, P, dense, work, args.depth, holed=case == "fragments-holed")
            floor, floor_p99 = mirror_floor(V, F, P, data["removed"], n_ref, d_ref, diag, data["input_mesh"])
            for method, result, elapsed, facts in _methods(data, name, case, args.depth, n_ref, d_ref, V):
                if result is None:
                    if method == "chrepair":
                        rows.append({"mesh": name, "case": case, "method": method, "time": elapsed, **facts,
                                     "invented_floor": floor, "invented_floor_p99": floor_p99})
                    continue
                metrics = evaluate(result, V, F, data["removed"], P, n_ref, d_ref, data["kept_tree"], diag, data["input_mesh"])
                row = {"mesh": name, "case": case, "method": method, "time": elapsed, **metrics, **facts,
                       "invented_floor": floor, "invented_floor_p99": floor_p99}
                rows.append(row)
                plane = f" plane {facts['angle']:.2f}deg {facts['offset']:.4f} valid {facts['valid']} merge {facts['merge']}" if facts else ""
                print(
                    f"  {name:16s} {case:10s} {method:9s} recovery {row['recovery']:.1%} (raw {row['raw_recovery']:.1%}, restorable {row['restorable']:.1%}) "
                    f"fidelity {row['fidelity']:.1%} strict {row['strict_fidelity']:.1%} exact {row['exact']:.1%} invented {row['invented']:.2%} (p99 {row['invented_p99']:.4f}; "
                    f"mirror floor {floor:.2%}, p99 {floor_p99:.4f}) "
                    f"chamfer {row['chamfer']:.4f} hausdorff {row['hausdorff']:.3f}{plane} {elapsed:5.1f}s",
                    flush=True,
                )
    print_table(rows)
    if args.speed:
        speed(meshes_dir, refs, args)
    if args.out:
        Path(args.out).write_text(json.dumps(rows, indent=1))
    return 0


def print_cases(rows):
    """One line per chrepair case: the verdict, the issue's completion metrics and the plane's errors."""
    print("\n| mesh | case | verdict | recovery | fidelity | strict fidelity | exact | invented | invented p99 | mirror floor | floor p99 | plane angle (deg) | offset (diag) | valid |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["method"] != "chrepair":
            continue
        if "recovery" not in r:
            print(f"| {r['mesh']} | {r['case']} | {r['verdict']} | | | | | | | {_floor(r)} | {r.get('angle', float('nan')):.2f} | {r.get('offset', float('nan')):.4f} | |")
            continue
        print(f"| {r['mesh']} | {r['case']} | {r['verdict']} | {r['recovery']:.1%} | {r['fidelity']:.1%} | {r['strict_fidelity']:.1%} | {_exact(r)} | {r['invented']:.2%} "
              f"| {r['invented_p99']:.4f} | {_floor(r)} | {r['angle']:.2f} | {r['offset']:.4f} | {'yes' if r['valid'] else 'no'} |")


def _exact(row):
    """The share kept exactly (rows written before it was measured have none)."""
    return f"{row['exact']:.1%}" if "exact" in row else ""


def _floor(row):
    """The mirror floor's two cells (rows written before it was measured have none)."""
    if "invented_floor" not in row:
        return " | "
    return f"{row['invented_floor']:.2%} | {row['invented_floor_p99']:.4f}"


def print_table(rows):
    print_cases(rows)
    rows = [r for r in rows if "recovery" in r]
    print("\n| case | method | n | recovery | raw recovery | restorable | fidelity | strict fidelity | exact | invented | invented p99 | Chamfer | Hausdorff | time (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    cases = sorted({r["case"] for r in rows}, key=lambda c: (c.startswith("fragments"), c))
    for case in cases:
        for method in ("chrepair", "poisson", "pymeshfix", "whole-union"):
            rs = [r for r in rows if r["case"] == case and r["method"] == method]
            if not rs:
                continue
            med = lambda k: float(np.nanmedian([r[k] for r in rs]))  # noqa: E731
            mean = lambda k: float(np.nanmean([r[k] for r in rs]))  # noqa: E731
            print(
                f"| {case} | {method} | {len(rs)} | {mean('recovery'):.1%} | {mean('raw_recovery'):.1%} | {mean('restorable'):.1%} "
                f"| {mean('fidelity'):.1%} | {mean('strict_fidelity'):.1%} | {mean('exact') if all('exact' in r for r in rs) else float('nan'):.1%} | {mean('invented'):.2%} | {max(r['invented_p99'] for r in rs):.4f} "
                f"| {med('chamfer'):.4f} | {med('hausdorff'):.3f} | {med('time'):.1f} |"
            )
    print("(recovery, fidelity, invented: means over meshes; invented p99: the largest; Chamfer, Hausdorff (diagonals) and time: medians)")


def speed(meshes_dir, refs, args):
    V, F = load_mesh(Path(meshes_dir) / "cheburashka.obj")
    m = trimesh.Trimesh(V, F, process=False).subdivide().subdivide()
    V, F = np.asarray(m.vertices), np.asarray(m.faces)
    ref = refs["cheburashka.obj"]
    Vc, Fc, _ = damage.cut_halfspace(V, F, damage.tilted(ref["normal"], 20.0), 0.05)
    src = Path(args.work) / "cheburashka-100k-cut5.ply"
    trimesh.Trimesh(Vc, Fc, process=False).export(src)
    print(f"\nSpeed: repair of a {len(Vc)}-vertex input (cheburashka subdivided twice, 5 % cut), written to disk")
    print("| run | load | merge | detect | align | union | check | export | total (s) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for run in range(2):
        r = repair([src], Path(args.work) / "speed-out", RepairOptions(depth=args.depth))
        t = r.timings
        print(f"| {run + 1} | {t['load']:.2f} | {t['merge']:.2f} | {t['detect']:.2f} | {t['align']:.2f} | {t['union']:.2f} | {t['check']:.2f} | {t['export']:.2f} | {t['total']:.2f} |", flush=True)


def main(argv=None):
    common.start()
    parser = argparse.ArgumentParser(prog="python -m benchmarks.complete", description="Completion of cut and fragmented meshes against baselines.")
    parser.add_argument("--meshes", default=str(common.default_meshes()))
    parser.add_argument("--names", nargs="+", help="only these meshes (default: the bilateral ones)")
    parser.add_argument("--levels", type=int, nargs="*", default=[10, 25, 40])
    parser.add_argument("--rough", type=int, nargs="*", default=[25], help="levels of the rough-fracture cuts (chrepair.damage.cut_rough)")
    parser.add_argument("--open", type=int, nargs="*", default=[25], help="levels of the cuts given to the repair without their caps (a scan with a hole)")
    parser.add_argument("--no-fragments", dest="fragments", action="store_false")
    parser.add_argument("--holed", action="store_true", help="also the fragment case with two scanner holes in each piece (fragments-holed)")
    parser.add_argument("--depth", type=int, help="Poisson octree depth (default: the repair's, chrepair.merge.poisson_depth)")
    parser.add_argument("--work", default="bench-out", help="folder for the damaged inputs")
    parser.add_argument("--no-speed", dest="speed", action="store_false")
    parser.add_argument("--out", help="write all rows as JSON here")
    parser.add_argument("--speed-only", action="store_true", help="only time the repair of a 100k-vertex input")
    args = parser.parse_args(argv)
    return run_speed(args) if args.speed_only else run_complete(args)


if __name__ == "__main__":
    sys.exit(main())
