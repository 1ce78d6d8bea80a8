"""The tables of refusal-deep-{sym,rest}.json together, with each row's deep buried share (the per-case table's "buried deep").
    python docs/bench-logs/refusal-deep-tables.py   (from the repository root)
"""
import json
import sys

sys.path.insert(0, ".")
from benchmarks.refusal import print_tables  # noqa: E402
from chrepair.verdict import Thresholds  # noqa: E402

rows = [r for g in ("sym", "rest") for r in json.load(open(f"docs/bench-logs/refusal-deep-{g}.json"))]
print_tables(rows, Thresholds(), sweep=True)
