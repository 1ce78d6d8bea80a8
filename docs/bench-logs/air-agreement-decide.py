"""Re-decide the refusal rows with the best plane's break agreement replaced by the air variant K (offline)."""
import json, sys
sys.path.insert(0, "/work/main")
from benchmarks import refusal
from chrepair.verdict import Thresholds
rows = json.load(open(sys.argv[1]))
study = {}
for f in sys.argv[2:]:
    for line in open(f):
        c = [x.strip() for x in line.strip().strip("|").split("|")]
        if len(c) >= 9 and c[0] != "group" and not c[3].startswith(("skipped", "error")):
            study[(c[0], c[1], c[2])] = [float(x) for x in c[5:9]]
th = Thresholds()
for k, label in enumerate(["now", "K=3", "K=5", "K=10"]):
    new = []
    for r in rows:
        r2 = dict(r)
        key = (r["group"], r["mesh"], r["kind"])
        if key in study and "break_agreement" in r:
            r2["break_agreement"] = study[key][k]
        new.append(r2)
    print(f"\n{label}")
    for g, s in refusal.summary(new, th).items():
        print(f"  {g}: {s}")
    for r, r2 in zip(rows, new):
        a, b = refusal.decide(r, th), refusal.decide(r2, th)
        if bool(a) != bool(b):
            print(f"    flips: {r['group']} {r['mesh']} {r['kind']} angle {r.get('angle')} score {r.get('score'):.3f} buried {r.get('buried')} agreement {r.get('break_agreement'):.3f} -> {r2['break_agreement']:.3f}: {a} -> {b}")
    for least in (0.8, 0.85, 0.9):
        m = refusal._sweep_counts(new, Thresholds(min_break_agreement=least))
        print(f"  min_break_agreement {least}: sym refused {m[0]}, frag refused {m[1]}, wrong accepted {m[2]}, not-sym accepted {m[3]}, hand {m[4]}, nothing-wrong {m[5]}")
