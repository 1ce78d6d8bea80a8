"""Each chrepair row of complete-pinch-{a,b} against complete-seampatch-{a,b}: verdict, recovery, strict fidelity, invented, plane angle, valid.
    python docs/bench-logs/complete-pinch-compare.py docs/bench-logs/complete-pinch-a.json docs/bench-logs/complete-pinch-b.json
"""
import json
import sys

LOGS = "docs/bench-logs/"
new = [r for f in sys.argv[1:] for r in json.load(open(f))]
base = {(r["mesh"], r["case"], r["method"]): r for f in ("complete-seampatch-a.json", "complete-seampatch-b.json") for r in json.load(open(LOGS + f))}
same = 0
keys = ("verdict", "recovery", "strict_fidelity", "exact", "invented", "angle", "valid", "merge")
for r in new:
    if r["method"] != "chrepair":
        continue
    b = base.get((r["mesh"], r["case"], r["method"]))
    if b is None:
        print("no baseline", r["mesh"], r["case"])
        continue
    if all(r.get(k) == b.get(k) for k in keys):
        same += 1
    else:
        print(r["mesh"], r["case"], {k: (b.get(k), r.get(k)) for k in keys if r.get(k) != b.get(k)})
print(same, "identical of", sum(r["method"] == "chrepair" for r in new))
