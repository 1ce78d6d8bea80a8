# the tables of missing-aware-score.txt from the rows missing-aware-score.json (glob: the per-part row files)
import json, glob, math, sys
rows = []
for f in sorted(glob.glob("/tmp/exp/*-[01].json")):
    rows += json.load(open(f))
rows = [r for r in rows if "f" in r]
def cls(r):
    if r["group"] == "not-symmetric": return "N"
    return "R" if r["angle"] < 5 and r["offset"] < 0.02 else "W"
def scores(r):
    f = r["f"]; o = f["overlap_tukey"]
    out = {"cur": r["score"], "recomp": o / math.sqrt(f["hull_checkable"])}
    for t in ("0.0", "0.01", "0.02", "0.04"):
        out[f"A{t}"] = o / math.sqrt(max(1e-9, 1 - f[f"outside_repl_{t}"]))
        out[f"D{t}"] = o / math.sqrt(max(1e-9, 1 - f[f"outside_{t}"]))
    out["B"] = o / math.sqrt(max(1e-9, 1 - f["unmatched_repl"]))
    out["C"] = o / math.sqrt(max(1e-9, f["hull_checkable"] - (f["unmatched_repl"] - f["unmatched_outside_hull_repl"])))
    out["E"] = o / math.sqrt(max(1e-9, f["hull_checkable"] - f["unmatched_repl"] + f["unmatched_outside_hull_repl"])) 
    return out
S = [(r, cls(r), scores(r)) for r in rows]
print(len(S), "cases;", {c: sum(1 for _, k, _ in S if k == c) for c in "RWN"})
print("max |cur - recomp|", max(abs(s["cur"] - s["recomp"]) for _, _, s in S))
for key in S[0][2]:
    WN = [s[key] for _, k, s in S if k in "WN"]
    bad = max(WN) if WN else 0
    R = [s[key] for r, k, s in S if k == "R"]
    Rp = [s[key] for r, k, s in S if k == "R" and not r["kind"].startswith("0%")]
    print(f"{key:8s} max W/N {bad:.3f}  R accepted above it {sum(x > bad for x in R)}/{len(R)} (partial {sum(x > bad for x in Rp)}/{len(Rp)}); at 0.67: R {sum(x >= 0.67 for x in R)}, W/N {sum(x >= 0.67 for x in WN)}")
if len(sys.argv) > 1:
    key = sys.argv[1]
    for r, k, s in sorted(S, key=lambda x: -x[2][key]):
        print(f"  {k} {r['group'][:5]} {r['mesh']:18s} {r['kind']:22s} cur {s['cur']:.3f} {key} {s[key]:.3f} repl {r['replaceable_share']:.3f}")

def far(r, t="0.04"):
    f = r["f"]
    return f[f"inside_{t}"] + f[f"outside_{t}"] - f[f"outside_repl_{t}"]
if len(sys.argv) > 2:
    print("class group mesh kind cur A0.0 overlap_tukey far0.04 far0.02 inside0.02")
    for r, k, s in sorted(S, key=lambda x: (x[1], -x[2]["A0.0"])):
        print(f"  {k} {r['group'][:5]} {r['mesh']:18s} {r['kind']:22s} cur {s['cur']:.3f} A {s['A0.0']:.3f} ov {r['f']['overlap_tukey']:.3f} far4 {far(r):.3f} far2 {far(r, '0.02'):.3f} in2 {r['f']['inside_0.02']:.3f}")

# ---- sweep
import json, glob, math, sys
sys.argv = [sys.argv[0]]
exec(open("/tmp/exp/analyse.py").read().split("for key in S[0][2]:")[0])
def count(key, th):
    R = [(r, s) for r, k, s in S if k == "R"]
    sym_partial = [(r, s) for r, s in R if r["group"] == "symmetric" and not r["kind"].startswith("0%")]
    frag = [(r, s) for r, s in R if r["group"] == "fragments"]
    comp = [(r, s) for r, s in R if r["kind"].startswith("0%")]
    W = [s for r, k, s in S if k == "W"]; N = [s for r, k, s in S if k == "N"]
    return (sum(s[key] < th for _, s in sym_partial), len(sym_partial), sum(s[key] < th for _, s in frag), len(frag), sum(s[key] < th for _, s in comp), len(comp),
            sum(s[key] >= th for s in W), len(W), sum(s[key] >= th for s in N), len(N))
print("| score | limit | right planes refused, cut (of 36) | fragment sets refused (of 24) | complete refused (of 11) | wrong planes accepted (of 8) | not-symmetric accepted (of 30) |")
print("|---|---|---|---|---|---|---|")
for key in ("cur", "A0.0", "B"):
    for th in (0.6, 0.62, 0.635, 0.65, 0.67, 0.7):
        c = count(key, th)
        print(f"| {key} | {th} | {c[0]} | {c[2]} | {c[4]} | {c[6]} | {c[8]} |")
