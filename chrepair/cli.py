"""The ``chrepair`` command line.

Exit codes: 0 success (``repair``: repaired and the replica printable); 2 bad
input (unreadable or invalid mesh, bad arguments); 3 no symmetry found or the
repair refused (``detect`` still prints and writes the result with its
reason; ``repair`` writes only ``report.json``, with the reasons, and no
replica; see :mod:`chrepair.verdict`); 4 the repair failed (Poisson, union),
its replica is not printable, or ``check`` found the mesh not printable.
"""
import argparse
import json
import sys

from . import _threads

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_NO_SYMMETRY = 3
EXIT_FAILED = 4


def _detect(args):
    from .errors import MeshError
    from .io import load_mesh, write_text_atomic
    from .symmetry import Ablation, DetectorParams, detect_symmetry

    try:
        V, F = load_mesh(args.mesh)
        params = DetectorParams(proxy_vertices=args.proxy_vertices, ablation=Ablation(weights=args.weights))
        result = detect_symmetry(V, F, rule="all" if args.all else "best", params=params, source=args.mesh)
    except (MeshError, ValueError) as exc:
        print(f"chrepair detect: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    out = result.to_dict()
    out["mesh"] = str(args.mesh)
    text = json.dumps(out, indent=1)
    if args.json:
        write_text_atomic(args.json, text + "\n")
    if not result.planes:
        print(f"{args.mesh}: no symmetry found: {result.reason}")
    else:
        for k, p in enumerate(result.planes):
            n = p.normal
            print(
                f"plane {k}: normal ({n[0]: .6f}, {n[1]: .6f}, {n[2]: .6f})  offset {p.offset: .6g}  "
                f"weight {p.weight:.1f}  mirror error {p.mirror_error:.4f}  overlap {p.inlier_fraction:.0%}"
            )
    if args.verbose:
        print(text)
    return EXIT_OK if result.planes else EXIT_NO_SYMMETRY


def _plane_arg(text):
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--plane needs nx,ny,nz,d, got {text!r}") from None
    if len(values) != 4:
        raise argparse.ArgumentTypeError(f"--plane needs four numbers nx,ny,nz,d, got {text!r}")
    return tuple(values)


def _planes_arg(text):
    if text in ("best", "all"):
        return text
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--planes takes best, all or a number, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError("--planes N needs N >= 1")
    return n


def _repair(args):
    from .errors import MeshError
    from .merge import MergeError
    from .repair import RepairError, RepairOptions, RepairRefused, repair
    from .union import UnionError
    from .verdict import Verdict

    options = RepairOptions(
        planes=args.planes,
        plane=args.plane,
        depth=args.depth,
        force_merge=args.force_merge,
        drop_fracture=not args.keep_fracture,
        units=args.units,
        scale=args.scale,
        force=args.force,
    )
    try:
        options.scale_to_mm()
        report = repair(args.inputs, args.output, options)
    except MeshError as exc:
        print(f"chrepair repair: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RepairRefused as exc:
        print(f"chrepair repair: refused, no replica written (report in {args.output}/report.json):", file=sys.stderr)
        for reason in exc.report.verdict["reasons"]:
            print(f"  {reason['rule']}: {reason['message']}", file=sys.stderr)
        return Verdict(**exc.report.verdict).exit_code
    except (RepairError, MergeError, UnionError, ValueError) as exc:
        print(f"chrepair repair: failed: {exc}", file=sys.stderr)
        return EXIT_FAILED
    c, verdict = report.check, report.verdict
    print(
        f"{verdict['verdict']}{' (forced)' if verdict['forced'] else ''}, {'printable' if verdict['printable'] else 'NOT printable'}: "
        f"replica written to {args.output}: volume {report.volumes['replica']:.6g} (merged {report.volumes['merged']:.6g}), "
        f"added area {report.areas['added']:.4g}, {c['parts']} part(s), open edges {c['open_edges']}, "
        f"{report.timings['total']:.1f} s"
    )
    for reason in verdict["reasons"]:
        print(f"  {reason['rule']}: {reason['message']}")
    for warning in report.warnings:
        print(f"warning: {warning}")
    return Verdict(**verdict).exit_code


def _check(args):
    from .check import check_mesh
    from .errors import MeshError
    from .io import load_mesh

    try:
        V, F = load_mesh(args.mesh, clean=False)
    except MeshError as exc:
        print(f"chrepair check: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    r = check_mesh(V, F)
    for k, v in r.to_dict().items():
        print(f"{k} = {v}")
    if args.json:
        from .io import write_text_atomic

        write_text_atomic(args.json, json.dumps(r.to_dict(), indent=1) + "\n")
    return EXIT_OK if r.printable else EXIT_FAILED


def _batch(args):
    from .batch import discover_objects, run_batch

    objects = discover_objects(args.folder)
    if not objects:
        print(f"chrepair batch: error: {args.folder}: no mesh files or fragment folders", file=sys.stderr)
        return EXIT_BAD_INPUT
    results = run_batch(objects, args.output, {"planes": args.planes, "depth": args.depth, "units": args.units}, args.workers, args.scheduler)
    for r in results:
        print(f"{r['status']:8s} {r['object']}  {r.get('error', '')}")
    counts = {status: sum(r["status"] == status for r in results) for status in ("ok", "refused", "failed")}
    print(f"{counts['ok']} repaired, {counts['refused']} refused, {counts['failed']} failed; summary in {args.output}/batch.json")
    return EXIT_OK if counts["ok"] == len(results) else EXIT_FAILED


def build_parser():
    parser = argparse.ArgumentParser(prog="chrepair", description="Symmetry-based repair of scanned cultural-heritage objects.")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("detect", help="detect approximate reflective symmetry planes of a mesh")
    p.add_argument("mesh", help="PLY, OBJ, STL, OFF or GLB mesh")
    p.add_argument("--all", action="store_true", help="report every plane with weight >= 0.8 x max (default: the best)")
    p.add_argument("--json", metavar="OUT", help="write the result as JSON to OUT")
    p.add_argument("--weights", choices=["mirror", "paper"], default="mirror", help="vote weights (see docs/algorithm.md)")
    p.add_argument("--proxy-vertices", type=int, default=4000, help="size of the spectral/voting proxy (default 4000)")
    p.add_argument("-v", "--verbose", action="store_true", help="also print the JSON")
    p.set_defaults(func=_detect)

    r = sub.add_parser("repair", help="complete an object by symmetry and write a printable replica")
    r.add_argument("inputs", nargs="+", help="one mesh, fragment meshes, folders of fragments, or PLY point clouds with normals")
    r.add_argument("-o", "--output", required=True, help="output folder")
    r.add_argument("--planes", type=_planes_arg, default="best", help="best (default), all, or N heaviest")
    r.add_argument("--plane", type=_plane_arg, help="use this plane nx,ny,nz,d instead of detecting")
    r.add_argument("--depth", type=int, default=7, help="Poisson octree depth (default 7, see docs/benchmarks.md)")
    r.add_argument("--force-merge", action="store_true", help="run Poisson even on a single watertight mesh")
    r.add_argument("--keep-fracture", action="store_true", help="keep fracture faces of fragments for Poisson")
    r.add_argument("--units", default="mm", choices=["mm", "cm", "m", "in"], help="units of the input (outputs are mm)")
    r.add_argument("--scale", type=float, help="factor from input units to mm (overrides --units)")
    r.add_argument("--force", action="store_true", help="make the replica even when the evidence does not support it (recorded in the report)")
    r.set_defaults(func=_repair)

    b = sub.add_parser("batch", help="repair every object (mesh file or fragment folder) in a folder")
    b.add_argument("folder")
    b.add_argument("-o", "--output", required=True, help="output folder: one subfolder per object and batch.json")
    b.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    b.add_argument("--scheduler", help="Dask scheduler address (optional; needs dask.distributed)")
    b.add_argument("--planes", type=_planes_arg, default="best")
    b.add_argument("--depth", type=int, default=7)
    b.add_argument("--units", default="mm", choices=["mm", "cm", "m", "in"])
    b.set_defaults(func=_batch)

    c = sub.add_parser("check", help="print-preparation checks (open edges, reversed facets, parts, volume, size, ...)")
    c.add_argument("mesh")
    c.add_argument("--json", metavar="OUT")
    c.set_defaults(func=_check)
    return parser


def main(argv=None):
    """Run the command line; returns the exit code."""
    _threads.configure_process()
    parser = build_parser()
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
