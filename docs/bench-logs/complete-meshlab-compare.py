"""Each chrepair row of complete-meshlab (cow, spot, homer, the ogre) against complete-pinch-{a,b} (2183419, the baseline complete-deep-2 was compared with): verdict, recovery, strict fidelity, invented, plane angle, valid.
    python docs/bench-logs/complete-meshlab-compare.py docs/bench-logs/complete-meshlab.json
"""
import json
import sys

LOGS = "docs/bench-logs/"
new = [r for f in sys.argv[1:] for r in json.load(open(f))]
base = {(r["mesh"], r["case"], r["method"]): r for f in ("complete-pinch-a.json", "complete-pinch-b.json") for r in json.load(open(LOGS + f))}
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
