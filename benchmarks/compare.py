"""Two runs of a benchmark, row by row: ``python -m benchmarks.compare complete|refusal --base FILE... --new FILE...``.

- ``complete``: the chrepair rows of ``python -m benchmarks.complete --out`` JSON files: verdict,
  recovery, strict fidelity, kept exactly, invented, plane angle, validity and merge path;
- ``refusal``: the live output of ``python -m benchmarks.refusal`` (its text logs): each case's
  forced reasons, score, buried share, break and checked agreement and plane angle, and the verdict
  of its per-case table (each run's default thresholds).

Prints each row that differs and how many are identical; a row of the new run with no row in the
base says so.  Run from the repository root.
"""
import argparse
import json
import re

COMPLETE_KEYS = ("verdict", "recovery", "strict_fidelity", "exact", "invented", "angle", "valid", "merge")
REFUSAL_LINE = re.compile(r"\s+(\S+)\s+(\S+)\s+(\S+)\s+reasons (.*?)\s+score (\S+) buried (\S+) break (\S+) checked (\S+) .* angle (\S+)")


def complete_rows(files):
    """``{(mesh, case): row}`` of the chrepair rows of completion benchmark JSON files."""
    return {(r["mesh"], r["case"]): r for f in files for r in json.load(open(f)) if r["method"] == "chrepair"}


def refusal_evidence(files):
    """``{(group, mesh, case): (reasons, score, buried, break, checked, angle)}`` from refusal benchmark logs."""
    out = {}
    for f in files:
        for line in open(f):
            m = REFUSAL_LINE.match(line)
            if m:
                out[(m[1], m[2], m[3])] = (m[4].strip(), *m.groups()[4:])
    return out


def refusal_verdicts(files):
    """``{(group, mesh, case): verdict}`` from the per-case tables of refusal benchmark logs."""
    out = {}
    for f in files:
        for line in open(f):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if line.startswith("| ") and len(cells) >= 15 and cells[0] not in ("group", "---"):
                out[(cells[0], cells[1], cells[2])] = cells[-1]
    return out


def compare(base, new, what):
    """Print the rows of ``new`` that differ from ``base`` and a count; return the number identical."""
    same = 0
    for key, value in new.items():
        if key not in base:
            print("no base row", key)
        elif base[key] != value:
            print("differs", key, base[key], "->", value)
        else:
            same += 1
    print(f"{len(new)} compared, {same} identical in {what}")
    return same


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("benchmark", choices=("complete", "refusal"))
    parser.add_argument("--base", nargs="+", required=True)
    parser.add_argument("--new", nargs="+", required=True)
    args = parser.parse_args(argv)
    if args.benchmark == "complete":
        pick = lambda rows: {k: tuple(r.get(c) for c in COMPLETE_KEYS) for k, r in rows.items()}  # noqa: E731
        compare(pick(complete_rows(args.base)), pick(complete_rows(args.new)), "(" + ", ".join(COMPLETE_KEYS) + ")")
    else:
        compare(refusal_evidence(args.base), refusal_evidence(args.new), "forced reasons, score, buried, break and checked agreement, angle")
        compare(refusal_verdicts(args.base), refusal_verdicts(args.new), "verdicts")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
