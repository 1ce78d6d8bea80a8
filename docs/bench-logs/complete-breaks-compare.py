# python docs/bench-logs/complete-breaks-compare.py (run from the repository root; reads the runs from /tmp/cb): each chrepair row against the last run of its case (complete-icp-subset, complete-bulge-ogre, complete-unburied), verdict, recovery, strict fidelity, invented, plane angle
import json, sys
new = json.load(open("/tmp/cb/a.json")) + json.load(open("/tmp/cb/b.json")) + json.load(open("/tmp/cb/c.json"))
base = {}
for f in ["docs/bench-logs/complete-icp-subset.json", "docs/bench-logs/complete-bulge-ogre.json", "docs/bench-logs/complete-unburied.json"]:
    for r in json.load(open(f)):
        base[(r["mesh"], r["case"], r["method"])] = r
same = 0
for r in new:
    if r["method"] != "chrepair": continue
    k = (r["mesh"], r["case"], r["method"]); b = base.get(k)
    if b is None: print("no baseline", k); continue
    d = []
    for key in ("verdict", "recovery", "strict_fidelity", "invented", "angle"):
        x, y = b.get(key), r.get(key)
        if isinstance(x, float) and isinstance(y, float):
            if abs(x - y) > 5e-4: d.append(f"{key} {x:.4f}->{y:.4f}")
        elif x != y: d.append(f"{key} {x}->{y}")
    if d: print(k[:2], "; ".join(d))
    else: same += 1
print("same", same)
