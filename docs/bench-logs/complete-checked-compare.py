"""Each chrepair row of complete-checked-{a,b} against complete-offsets-{a,b}: verdict, recovery, strict fidelity, invented, plane angle, valid."""
#   python docs/bench-logs/complete-checked-compare.py docs/bench-logs/complete-checked-a.json docs/bench-logs/complete-checked-b.json
import json, os, sys
LOGS = "docs/bench-logs/"
new = []
for f in sys.argv[1:]:
    if os.path.exists(f):
        new += json.load(open(f))
base = {(r["mesh"], r["case"], r["method"]): r for f in ("complete-offsets-a.json", "complete-offsets-b.json") for r in json.load(open(LOGS + f))}
same = 0
keys = ("verdict", "recovery", "strict_fidelity", "invented", "angle", "valid")
for r in new:
    if r["method"] != "chrepair":
        continue
    b = base.get((r["mesh"], r["case"], r["method"]))
    if b is None:
        print("no baseline", r["mesh"], r["case"]); continue
    if all(r.get(k) == b.get(k) for k in keys):
        same += 1
    else:
        print(r["mesh"], r["case"], {k: (b.get(k), r.get(k)) for k in keys if r.get(k) != b.get(k)})
print(same, "identical of", sum(r["method"] == "chrepair" for r in new))
