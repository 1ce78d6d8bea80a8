"""The ``chrepair`` command line.

Exit codes: 0 success (``repair``: repaired and the replica printable;
``detect``: the planes pass the repair's plane rules); 2 bad input
(unreadable or invalid mesh, bad arguments); 3 no symmetry found or the
repair refused (``detect`` still prints and writes the planes with the
reasons; ``repair`` writes only ``report.json``, with the reasons, and no
replica; see :mod:`chrepair.verdict`); 4 the repair failed (Poisson, union),
its replica is not printable, or ``check`` found the mesh not printable
(``batch``/``run``: an object failed); 130 a batch interrupted (Ctrl-C,
SIGTERM): rerun it to resume.  ``batch``/``run`` exit 3 when no object failed
but some were refused.
"""
import argparse
import json
import math
import sys

from . import _threads

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_NO_SYMMETRY = 3
EXIT_FAILED = 4
EXIT_INTERRUPTED = 130

#: how ``chrepair detect`` names a plane that no vote weighed
PLANE_SOURCES = {"given": "given by hand", "revolution-facing": "through the axis of revolution, facing the break"}


def _detect(args):
    from .errors import MeshError
    from .io import write_text_atomic
    from .merge import MergeError
    from .repair import RepairError, RepairOptions, detect_planes
    from .symmetry import Ablation, DetectorParams, start_helper
    from .verdict import TRUSTED

    name = ", ".join(map(str, args.inputs))
    try:
        if args.plane is None:
            start_helper()  # its start-up runs while the inputs are read
        options = RepairOptions(planes="all" if args.all else "best", plane=args.plane, depth=args.depth)
        params = DetectorParams(proxy_vertices=args.proxy_vertices, ablation=Ablation(weights=args.weights))
        found = detect_planes(args.inputs, options, params)
    except (MeshError, ValueError) as exc:
        print(f"chrepair detect: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (RepairError, MergeError) as exc:
        print(f"chrepair detect: failed: {exc}", file=sys.stderr)
        return EXIT_FAILED
    out = found.to_dict()
    text = json.dumps(out, indent=1)
    if args.json:
        write_text_atomic(args.json, text + "\n")
    for k, p in enumerate(found.planes):
        n = p["normal"]
        buried = ("buried -- (open mesh)" if p["buried_share"] is None or math.isnan(p["buried_share"])
                  else f"buried {p['buried_share']:.1%} (deeper than 3 %: {p['deep_buried_share']:.2%})")
        weight = PLANE_SOURCES.get(p["source"]) or f"weight {p['weight']:.1f}"
        print(
            f"plane {k}: normal ({n[0]: .6f}, {n[1]: .6f}, {n[2]: .6f})  offset {p['offset']: .6g}  "
            f"{weight}  score {p['score']:.3f}  mirror error {p['mirror_error']:.4f}  overlap {p['inlier_fraction']:.0%}  {buried}"
        )
    if found.verdict == TRUSTED:
        print(f"{name}: trusted: the repair would mirror about {'these planes' if len(found.planes) > 1 else 'this plane'} "
              "(its alignment and union are checked by chrepair repair)")
    else:
        print(f"{name}: refused: the repair would make no replica:")
        for reason in found.reasons:
            print(f"  {reason['rule']}: {reason['message']}")
    for warning in found.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    if args.verbose:
        print(text)
    return EXIT_OK if found.verdict == TRUSTED else EXIT_NO_SYMMETRY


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


def _console(args):
    from .progress import Console

    return Console(quiet=args.quiet, verbose=args.verbose, log_file=args.log_file, jsonl=args.jsonl)


def _repair_options(args):
    return dict(planes=args.planes, plane=args.plane, depth=args.depth, force_merge=args.force_merge, drop_fracture=not args.keep_fracture,
                units=args.units, scale=args.scale, force=args.force)


def _repair(args):
    from .errors import MeshError
    from .merge import MergeError
    from .repair import REPAIR_STAGES, RepairError, RepairOptions, RepairRefused, repair
    from .union import UnionError
    from .verdict import Verdict

    console = _console(args)
    try:
        options = RepairOptions(**_repair_options(args))
        options.scale_to_mm()
    except ValueError as exc:
        console.error(f"chrepair repair: error: {exc}")
        return EXIT_BAD_INPUT
    bar = console.bar(len(REPAIR_STAGES), "repair", "stage")

    def progress(stage, seconds):
        console.event("stage", stage=stage, seconds=seconds)
        if bar is not None:
            bar.set_postfix_str(stage)
            bar.update(1)
        else:
            console.info(f"{stage}: {seconds:.1f} s")

    try:
        report = repair(args.inputs, args.output, options, progress=progress)
    except MeshError as exc:
        console.end_bar()
        console.error(f"chrepair repair: error: {exc}")
        console.event("result", verdict="failed", error=str(exc), exit_code=EXIT_BAD_INPUT)
        return EXIT_BAD_INPUT
    except RepairRefused as exc:
        console.end_bar()
        console.error(f"chrepair repair: refused, no replica written (report in {args.output}/report.json):")
        for reason in exc.report.verdict["reasons"]:
            console.error(f"  {reason['rule']}: {reason['message']}")
        for warning in exc.report.warnings:
            console.warning(f"warning: {warning}")
        code = Verdict(**exc.report.verdict).exit_code
        console.event("result", verdict="refused", reasons=exc.report.verdict["reasons"], warnings=exc.report.warnings, exit_code=code)
        return code
    except (RepairError, MergeError, UnionError, ValueError) as exc:
        console.end_bar()
        console.error(f"chrepair repair: failed: {exc}")
        console.event("result", verdict="failed", error=str(exc), exit_code=EXIT_FAILED)
        return EXIT_FAILED
    finally:
        console.end_bar()
    c, verdict = report.check, report.verdict
    code = Verdict(**verdict).exit_code
    if not console.quiet and not console.jsonl:
        print(
            f"{verdict['verdict']}{' (forced)' if verdict['forced'] else ''}, {'printable' if verdict['printable'] else 'NOT printable'}: "
            f"replica written to {args.output}: volume {report.volumes['replica']:.6g} mm³ (merged {report.volumes['merged']:.6g} mm³), "
            f"added area {report.areas['added']:.4g} mm², {c['parts']} part(s), open edges {c['open_edges']}, "
            f"{report.timings['total']:.1f} s"
        )
    for reason in verdict["reasons"]:
        (console.info if code == EXIT_OK else console.error)(f"  {reason['rule']}: {reason['message']}")
    for warning in report.warnings:
        console.warning(f"warning: {warning}")
    console.event("result", verdict=verdict["verdict"], printable=verdict["printable"], reasons=verdict["reasons"], warnings=report.warnings,
                  volume_mm3=report.volumes["replica"], seconds=report.timings["total"], exit_code=code)
    return code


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


def _batch_options(args, defaults=None):
    from .batch import BatchOptions

    values = dict(defaults or {})
    for key in ("workers", "time_limit", "retry_failed", "scheduler"):
        if getattr(args, key, None) not in (None, False):
            values[key] = getattr(args, key)
    if getattr(args, "memory_limit", None) is not None:
        values["memory_limit"] = args.memory_limit * 2**30
    return BatchOptions(**values)


def _run_objects(args, objects, options_dict, batch_options):
    """Run a batch with progress on the console; the exit code."""
    from .batch import BatchError, run_batch
    from .errors import MeshError

    console = _console(args)
    total = len(objects)
    bar = console.bar(total, "batch", "object")
    seen = [0]

    def progress(event, record):
        if event == "start":
            return
        seen[0] += 1
        fields = {k: record.get(k) for k in ("name", "state", "kind", "error", "seconds")}
        console.event("object", skipped=event == "skip", **fields)
        skipped = " (finished before, inputs and options unchanged)" if event == "skip" else ""
        seconds = f"  {record['seconds']:.1f} s" if record.get("seconds") is not None and event == "done" else ""
        why = f"  {record['error']}" if record.get("error") and record["state"] != "repaired" else ""
        line = f"[{seen[0]}/{total}] {record['state']:8s} {record['name']}{seconds}{skipped}{why}"
        (console.warning if record["state"] == "failed" else console.info)(line)
        if bar is not None:
            bar.update(1)

    try:
        result = run_batch(objects, args.output, options_dict, batch_options, progress)
    except (BatchError, MeshError) as exc:
        console.end_bar()
        console.error(f"chrepair: error: {exc}")
        return EXIT_BAD_INPUT
    finally:
        console.end_bar()
    counts = result.counts()
    not_done = f", {counts['pending']} not done" if counts["pending"] else ""
    summary = (f"{counts['repaired']} repaired, {counts['refused']} refused, {counts['failed']} failed{not_done} "
               f"({result.skipped} finished before); report: {args.output}/index.html")
    console.event("batch", interrupted=result.interrupted, skipped=result.skipped, **counts)
    if result.interrupted:
        console.error(f"chrepair: interrupted: running objects were cancelled; {summary}; rerun the same command to resume")
        return EXIT_INTERRUPTED
    console.info(summary)
    if counts["failed"]:
        return EXIT_FAILED
    return EXIT_NO_SYMMETRY if counts["refused"] else EXIT_OK


def _objects_of(inputs):
    """Objects named by ``inputs``: a file is one object, a folder holds objects (its mesh files and fragment folders)."""
    from pathlib import Path

    from .batch import discover_objects
    from .errors import MeshError

    objects = []
    for item in map(Path, inputs):
        if item.is_dir():
            objects += discover_objects(item)
        elif item.exists():
            objects.append(item)
        else:
            raise MeshError(item, "no such file or folder")
    return objects


def _start_batch(args, inputs, options):
    """Validate ``options()`` (repair options, batch defaults) and the inputs, then run the batch; the exit code."""
    from .repair import RepairOptions

    try:
        options_dict, batch_defaults = options()
        RepairOptions(**options_dict).scale_to_mm()
        batch_options = _batch_options(args, batch_defaults)
        objects = _objects_of(inputs)
    except (OSError, ValueError) as exc:
        print(f"chrepair {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    if not objects:
        print(f"chrepair {args.command}: error: {', '.join(inputs)}: no mesh files or fragment folders", file=sys.stderr)
        return EXIT_BAD_INPUT
    return _run_objects(args, objects, options_dict, batch_options)


def _batch(args):
    return _start_batch(args, [args.folder], lambda: (_repair_options(args), None))


def _run(args):
    from .pipeline import load_recipe

    def options():
        recipe = load_recipe(args.recipe)
        return recipe.repair, recipe.batch

    return _start_batch(args, args.inputs, options)


def _add_repair_options(r):
    r.add_argument("--planes", type=_planes_arg, default="best", help="best (default), all, or N heaviest")
    r.add_argument("--plane", type=_plane_arg, help="use this plane nx,ny,nz,d instead of detecting")
    r.add_argument("--depth", type=int, help="Poisson octree depth (default: 7, or 8 for a scan whose edges are finer than half a depth-7 cell; docs/repair.md §2)")
    r.add_argument("--force-merge", action="store_true", help="run Poisson even on a single watertight mesh or one open mesh whose holes could be filled")
    r.add_argument("--keep-fracture", action="store_true", help="keep fracture faces of fragments for Poisson")
    r.add_argument("--units", default="mm", choices=["mm", "cm", "m", "in"], help="units of the input (outputs are mm)")
    r.add_argument("--scale", type=float, help="factor from input units to mm (overrides --units)")
    r.add_argument("--force", action="store_true", help="make the replica even when the evidence does not support it (recorded in the report)")


def _add_batch_options(b, defaults=True):
    b.add_argument("--workers", type=int, default=2 if defaults else None, help="objects repaired at once, one process each (default 2)")
    b.add_argument("--time-limit", type=float, default=3600.0 if defaults else None, metavar="S", help="seconds per object before it is stopped (default 3600)")
    b.add_argument("--memory-limit", type=float, metavar="GB", help="resident memory per object before it is stopped (default: 90%% of the available memory shared by the workers; none on a Dask cluster)")
    b.add_argument("--retry-failed", action="store_true", help="redo objects that failed in an earlier run (default: keep them as failed)")
    b.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run on this Dask scheduler's workers (needs dask[distributed]; the output folder must be shared)")


def _messages_parent():
    m = argparse.ArgumentParser(add_help=False)
    g = m.add_argument_group("messages")
    g.add_argument("-q", "--quiet", action="store_true", help="print only errors")
    g.add_argument("-v", "--verbose", action="store_true", help="print details too")
    g.add_argument("--log-file", metavar="FILE", help="also write every message, with a time stamp, to FILE")
    g.add_argument("--jsonl", action="store_true", help="events as JSON lines on standard output (messages stay on standard error)")
    return m


def build_parser():
    from . import __version__

    parser = argparse.ArgumentParser(prog="chrepair", description="Symmetry-based repair of scanned cultural-heritage objects.")
    parser.add_argument("--version", action="version", version=f"chrepair {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    messages = _messages_parent()
    p = sub.add_parser("detect", help="the symmetry planes a repair would mirror about, and whether its rules trust them")
    p.add_argument("inputs", nargs="+", help="one mesh, fragment meshes, folders of fragments, or PLY point clouds with normals (merged as repair merges them)")
    p.add_argument("--all", action="store_true", help="report every plane with weight >= 0.8 x max, judged as repair --planes all (default: the best)")
    p.add_argument("--plane", type=_plane_arg, help="measure this plane nx,ny,nz,d on the data instead of detecting one")
    p.add_argument("--depth", type=int, help="Poisson octree depth where the inputs are merged by Poisson (as repair)")
    p.add_argument("--json", metavar="OUT", help="write the result as JSON to OUT")
    p.add_argument("--weights", choices=["mirror", "paper"], default="mirror", help="vote weights (see docs/algorithm.md)")
    p.add_argument("--proxy-vertices", type=int, default=4000, help="size of the spectral/voting proxy (default 4000)")
    p.add_argument("-v", "--verbose", action="store_true", help="also print the JSON")
    p.set_defaults(func=_detect)

    r = sub.add_parser("repair", help="complete an object by symmetry and write a printable replica", parents=[messages])
    r.add_argument("inputs", nargs="+", help="one mesh, fragment meshes, folders of fragments, or PLY point clouds with normals")
    r.add_argument("-o", "--output", required=True, help="output folder")
    _add_repair_options(r)
    r.set_defaults(func=_repair)

    b = sub.add_parser("batch", help="repair every object (mesh file or fragment folder) in a folder, resumably", parents=[messages])
    b.add_argument("folder")
    b.add_argument("-o", "--output", required=True, help="output folder: one folder per object, manifest.json, summary.json/.csv, index.html")
    _add_repair_options(b)
    _add_batch_options(b)
    b.set_defaults(func=_batch)

    u = sub.add_parser("run", help="run a pipeline recipe (pipelines/*.toml) on objects", parents=[messages])
    u.add_argument("recipe", help="a recipe: pipelines/batch-repair.toml, print-prep.toml or overlay-export.toml")
    u.add_argument("inputs", nargs="+", help="mesh files (one object each) or folders of objects (each mesh file and fragment folder in it)")
    u.add_argument("-o", "--output", required=True, help="output folder")
    _add_batch_options(u, defaults=False)
    u.set_defaults(func=_run)

    c = sub.add_parser("check", help="print-preparation checks (open edges, reversed facets, parts, volume, size, ...)")
    c.add_argument("mesh")
    c.add_argument("--json", metavar="OUT")
    c.set_defaults(func=_check)
    return parser


def main(argv=None):
    """Run the command line; returns the exit code."""
    import signal

    if hasattr(signal, "SIGPIPE") and argv is None:
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # `chrepair ... | head` ends quietly
    _threads.configure_process()
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:  # a batch handles its own interrupts; a single repair writes its files atomically
        print(f"chrepair {args.command}: interrupted; nothing unfinished was left behind", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
