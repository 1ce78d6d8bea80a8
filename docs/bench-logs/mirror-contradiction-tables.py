"""Tables of the mirror-contradiction experiment (rows of `python -m benchmarks.refusal --out` with
mirror-contradiction.patch applied on 8f01e55): for each variant (outside distance / slack, in
diagonals; slack -inf counts every mirrored point outside), the lowest limit that accepts no
non-symmetric case scoring 0.5-0.67 and the right planes it would gain."""
import json
import sys

rows = [r for f in sys.argv[1:] for r in json.load(open(f)) if "score" in r]


def cls(r):
    if r["group"] in ("not-symmetric", "fragments-not-symmetric"):
        return "N"
    return "R" if r["angle"] < 5 and r["offset"] < 0.02 else "W"


band = [r for r in rows if 0.5 <= r["score"] < 0.67]
print(f"{len(rows)} cases; scoring 0.5-0.67: " + ", ".join(f"{c} {sum(cls(r) == c for r in band)}" for c in "RWN"))
print("| outside / slack | lowest non-symmetric or wrong | which | right planes below it (gained) | of which fragment sets |")
print("|---|---|---|---|---|")
for k in band[0]["contradiction_variants"]:
    bad = sorted((r for r in band if cls(r) != "R"), key=lambda r: r["contradiction_variants"][k])
    low = bad[0]["contradiction_variants"][k]
    gained = [r for r in band if cls(r) == "R" and r["contradiction_variants"][k] < low]
    print(f"| {k} | {low:.3f} | {bad[0]['mesh']} {bad[0]['kind']} ({bad[0]['score']:.3f}) | {len(gained)} | {sum(r['group'] == 'fragments' for r in gained)} |")
print("\nPer case scoring 0.5-0.67 (variant 0.02/0.01, the patch's default)")
print("| class | group | mesh | case | score | contradiction | every point outside |")
print("|---|---|---|---|---|---|---|")
for r in sorted(band, key=lambda r: (cls(r), r["contradiction_variants"]["0.02/0.01"])):
    v = r["contradiction_variants"]
    print(f"| {cls(r)} | {r['group']} | {r['mesh']} | {r['kind']} | {r['score']:.3f} | {v['0.02/0.01']:.3f} | {v['0.02/-inf']:.3f} |")
