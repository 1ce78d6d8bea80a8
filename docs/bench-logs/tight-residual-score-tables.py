# Tables of tight-residual-score.py: reads the /tmp/tight/{symmetric,not-symmetric,fragments}.npz it writes (not kept: 8000 floats per case).
import json, numpy as np
logged = {(r["group"], r["mesh"], r["kind"]): r for r in json.load(open("/work/main/docs/bench-logs/missing-aware-score.json"))}
cases = {}
for g in ("symmetric", "not-symmetric", "fragments"):
    try:
        z = np.load(f"/tmp/tight/{g}.npz")
    except Exception as e:
        continue
    keys = sorted({k.rsplit("|", 1)[0] for k in z.files})
    for k in keys:
        cases[k] = {f: z[f"{k}|{f}"] for f in ("res", "dist", "inside", "own", "spacing")}
def score(c, res, dist, inside, tukey=True):
    inl = np.isfinite(res) & (dist < c)
    w = np.where(inl & (res < c), (1 - (res / c) ** 2) ** 2, 0.0) if tukey else inl.astype(float)
    chk = (inl | inside).mean()
    return w.mean() / np.sqrt(chk) if chk > 0 else 0.0
rows = []
for k, a in cases.items():
    g, mesh, kind = k.split("|")
    r = logged[(g, mesh, kind)]
    ang = r.get("angle")
    label = "nonsym" if g == "not-symmetric" else ("right" if ang is not None and ang < 5 else "wrong")
    own = a["own"]; s = float(a["spacing"][0])
    res, dist, inside = a["res"].astype(float), a["dist"].astype(float), a["inside"]
    feats = dict(score=r["score"], s015=score(0.015, res, dist, inside), s008=score(0.008, res, dist, inside), s005=score(0.005, res, dist, inside), s003=score(0.003, res, dist, inside))
    m = np.isfinite(res) & (dist < 0.015)
    feats["ratio005"] = feats["s005"] / max(feats["s015"], 1e-9)
    feats["ratio003"] = feats["s003"] / max(feats["s015"], 1e-9)
    feats["med_res_over_own"] = float(np.median(res[m]) / max(np.median(own), 1e-12)) if m.any() else np.inf
    feats["med_dist_over_s"] = float(np.median(dist[m]) / s) if m.any() else np.inf
    rows.append((label, g, mesh, kind, feats))
import sys
key = sys.argv[1] if len(sys.argv) > 1 else "ratio005"
for label, g, mesh, kind, f in sorted(rows, key=lambda x: x[4][key]):
    print(f"{label:7s} {g[:5]:5s} {mesh[:14]:14s} {kind[:20]:20s} " + " ".join(f"{n}={v:.3f}" for n, v in f.items()))
