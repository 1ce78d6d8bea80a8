"""Each chrepair row of complete-folds-{a,b} against complete-checked-{a,b}: verdict, recovery, strict fidelity, invented, plane angle, valid.
    python docs/bench-logs/complete-folds-compare.py docs/bench-logs/complete-folds-a.json docs/bench-logs/complete-folds-b.json
"""
import json
import sys

LOGS = "docs/bench-logs/"
new = [r for f in sys.argv[1:] for r in json.load(open(f))]
base = {(r["mesh"], r["case"], r["method"]): r for f in ("complete-checked-a.json", "complete-checked-b.json") for r in json.load(open(LOGS + f))}
same = 0
keys = ("verdict", "recovery", "strict_fidelity", "invented", "angle", "valid", "merge")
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
print("\nkept exactly (kept surface within 1e-5 of the diagonal of the replica), chrepair rows:")
for r in new:
    if r["method"] == "chrepair" and "exact" in r:
        print(f"  {r['mesh']:16s} {r['case']:16s} {r['merge']:8s} exact {r['exact']:.1%}  strict {r['strict_fidelity']:.1%}")
