"""Each chrepair row of complete-offsets-{a,b} against the same case in complete-breaks-{a,b,ogre}: verdict, recovery, strict fidelity, invented, plane angle, valid.

    python docs/bench-logs/complete-offsets-compare.py   (from the repository root)
"""
import json

LOGS = "docs/bench-logs/"
new = json.load(open(LOGS + "complete-offsets-a.json")) + json.load(open(LOGS + "complete-offsets-b.json"))
base = {}
for f in ("complete-breaks-a.json", "complete-breaks-b.json", "complete-breaks-ogre.json"):
    for r in json.load(open(LOGS + f)):
        base[(r["mesh"], r["case"], r["method"])] = r
same = 0
for r in new:
    if r["method"] != "chrepair":
        continue
    k = (r["mesh"], r["case"], r["method"])
    b = base.get(k)
    if b is None:
        print("no baseline", k)
        continue
    d = []
    for key in ("verdict", "recovery", "strict_fidelity", "invented", "angle", "valid"):
        x, y = b.get(key), r.get(key)
        if isinstance(x, float) and isinstance(y, float):
            if abs(x - y) > 5e-4:
                d.append(f"{key} {x:.4f}->{y:.4f}")
        elif x != y:
            d.append(f"{key} {x}->{y}")
    if d:
        print(k[:2], "; ".join(d))
    else:
        same += 1
print("same", same, "of", sum(r["method"] == "chrepair" for r in new))
