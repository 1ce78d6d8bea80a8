"""Compare refusal rows (--out JSON) with refusal-correction-score.json: verdicts, shares, printable.

    python docs/bench-logs/refusal-seated-compare.py docs/bench-logs/refusal-seated.json
"""
import runpy
import sys

compare = runpy.run_path("docs/bench-logs/refusal-compare.py")["compare"]
compare("docs/bench-logs/refusal-correction-score.json", sys.argv[1:])
