"""The ``chrepair`` command line.

Exit codes: 0 success; 2 bad input (unreadable or invalid mesh, bad
arguments); 3 no symmetry found (the result, with its reason, is still printed
and written).
"""
import argparse
import json
import sys

from . import _threads  # noqa: F401  (thread policy before numpy loads)

EXIT_OK = 0
EXIT_BAD_INPUT = 2
EXIT_NO_SYMMETRY = 3


def _detect(args):
    from .errors import MeshError
    from .io import load_mesh, write_text_atomic
    from .symmetry import DetectorParams, detect_symmetry

    try:
        V, F = load_mesh(args.mesh)
        params = DetectorParams(proxy_vertices=args.proxy_vertices, weights=args.weights)
        result = detect_symmetry(V, F, rule="all" if args.all else "best", params=params, source=args.mesh)
    except MeshError as exc:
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
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
