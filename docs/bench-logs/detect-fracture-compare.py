"""Detection rows of two runs compared (times dropped); rows of kinds the old run lacks (rough-15) listed apart.

    python docs/bench-logs/detect-fracture-compare.py OLD.txt NEW.txt
"""
import re
import sys


def rows(path):
    out = {}
    for line in open(path):
        if "angle" in line and ("ok" in line or "FAIL" in line) and not line.lstrip().startswith("|"):
            key = tuple(line.split()[:3])
            out[key] = re.sub(r"\s+\d+(\.\d+)?s(?=\s|$)", "", line.rstrip())
    return out


old, new = rows(sys.argv[1]), rows(sys.argv[2])
same = [k for k in new if k in old and old[k] == new[k]]
print("old rows", len(old), "new rows", len(new), "identical", len(same))
for k in new:
    if k in old and old[k] != new[k]:
        print("  OLD", old[k])
        print("  NEW", new[k])
for k in new:
    if k not in old:
        print("  ADDED", new[k])
