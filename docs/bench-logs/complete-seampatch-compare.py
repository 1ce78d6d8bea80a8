"""Each chrepair row of complete-seampatch-{a,b} against complete-folds-{a,b}: verdict, recovery, strict fidelity, invented, plane angle, valid.
    python docs/bench-logs/complete-seampatch-compare.py docs/bench-logs/complete-seampatch-a.json docs/bench-logs/complete-seampatch-b.json
"""
import json
import sys

LOGS = "docs/bench-logs/"
new = [r for f in sys.argv[1:] for r in json.load(open(f))]
base = {(r["mesh"], r["case"], r["method"]): r for f in ("complete-folds-a.json", "complete-folds-b.json") for r in json.load(open(LOGS + f))}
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
print("\ncheck-stage time is not in the rows; the whole repair's seconds, chrepair rows (new against base):")
for r in new:
    b = base.get((r["mesh"], r["case"], r["method"]))
    if r["method"] == "chrepair" and b is not None and "time" in r:
        print(f"  {r['mesh']:16s} {r['case']:16s} {b['time']:6.1f} {r['time']:6.1f}")
