"""The refusal rows with the buried share against the last rows of each case: verdicts under the new rule and the old (the score alone), and any score that moved."""
import json, sys
sys.path.insert(0, "/work/main")
from benchmarks.refusal import decide
from chrepair.verdict import Thresholds
new = json.load(open("/work/main/docs/bench-logs/refusal-unburied-symmetric-hand.json")) + json.load(open("/work/main/docs/bench-logs/refusal-unburied-rest.json"))
old = []
for f in ["refusal-icp-subset-symmetric", "refusal-icp-subset-fragments", "refusal-trimmed-not-symmetric", "refusal-flat-parts-fragments-not-symmetric", "refusal-rest-groups"]:
    try: old += json.load(open(f"/work/main/docs/bench-logs/{f}.json"))
    except Exception as e: print("no", f, e)
key = lambda r: (r["group"], r["mesh"], r["kind"])
oldd = {}
for r in old: oldd[key(r)] = r
th = Thresholds(); old_th = Thresholds(min_score_unburied=0.67)
changed = 0
for r in new:
    o = oldd.get(key(r))
    v_new = ",".join(decide(r, th)) or "repaired"
    v_old = ",".join(decide(r, old_th)) or "repaired"
    so = None if o is None else o.get("score")
    flag = "" if o is None or abs(so - r["score"]) < 1e-9 else f" score was {so:.3f}"
    if v_new != v_old or flag:
        changed += 1
        print(key(r), f"score {r['score']:.3f} buried {r['buried']:.3f} angle {r.get('angle', float('nan')):.1f}", v_old, "->", v_new, flag)
part = [r for r in new if r["group"] == "symmetric" and not r["kind"].startswith("0%")]
print("partial symmetric refused:", sum(bool(decide(r, th)) for r in part), "of", len(part), "before", sum(bool(decide(r, old_th)) for r in part))
print("missing old rows:", [key(r) for r in new if key(r) not in oldd])
