"""Per-case table rows of refusal logs against the last earlier row of each case (``FILES``, oldest first).

    python docs/bench-logs/refusal-table-diff.py NEW.txt [NEW.txt ...]

Prints each row whose score, angle, shares or verdicts differ, then the counts.
"""
import sys
from pathlib import Path
LOGS = Path(__file__).resolve().parent
FILES = ["refusal-rest-groups.txt", "refusal-jagged-symmetric.txt", "refusal-jagged-not-symmetric.txt",
         "refusal-refill.txt", "refusal-refill-teapot.txt", "refusal-ball-caps-not-symmetric.txt",
         "refusal-ball-caps-symmetric.txt", "refusal-fracture-parts-not-symmetric.txt",
         "refusal-fracture-parts-rough.txt", "refusal-shells-nothing-to-restore.txt",
         "refusal-shells-symmetric.txt", "refusal-horse-outward.txt", "refusal-evening-fragments.txt", "refusal-chips-symmetric.txt", "refusal-chips-rest.txt"]
def rows(p):
    out = {}
    for line in open(p):
        c = [x.strip() for x in line.strip().strip("|").split("|")]
        if len(c) == 12 and c[3] not in ("score", "---"):
            out[tuple(c[:3])] = c
    return out
old = {}
for f in FILES: old.update(rows(LOGS / f))
n = same = 0
for path in sys.argv[1:]:
    for k, c in rows(path).items():
        o = old.get(k)
        if o is None: print("new", c); continue
        if o[3:] != c[3:]:
            n += 1
            print(c[0], c[1], c[2], "score", o[3], c[3], "angle", o[7], c[7], "added", o[8], c[8], "mirrored", o[9], c[9], "|", o[11], "->", c[11])
        else: same += 1
print("changed", n, "identical", same)
