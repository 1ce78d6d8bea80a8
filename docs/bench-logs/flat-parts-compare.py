"""Summaries of two `flat-parts.py` logs: cap recall and original surface taken, per group of rows.

    python docs/bench-logs/flat-parts-compare.py flat-parts-3d202c9.txt flat-parts-15d1846.txt
"""
import sys

import numpy as np


def rows(path):
    out = {}
    for line in open(path):
        c = [x.strip() for x in line.strip().strip("|").split("|")]
        if len(c) in (6, 8) and c[0].endswith((".obj", ".ply")) and c[1] != "-":
            out[tuple(c[:3])] = [float(x) if x not in ("-", "") else np.nan for x in c[3:]]
    return out


a, b = rows(sys.argv[1]), rows(sys.argv[2])
keys = [k for k in a if k in b]
cuts = [k for k in keys if len(a[k]) == 5]
pieces = [k for k in keys if len(a[k]) == 3]
print(f"rows: {len(cuts)} cut cases, {len(pieces)} fragment pieces; changed: "
      f"{sum(not np.allclose(a[k], b[k], equal_nan=True) for k in cuts)} and "
      f"{sum(not np.allclose(a[k], b[k], equal_nan=True) for k in pieces)}")
print("| rows | minimum | cases with a cap | recall under 0.99 (before -> after) | mean recall | original surface taken, mean / largest |")
print("|---|---|---|---|---|---|")
for label, ks, col in (("cuts", cuts, 1), ("cuts", cuts, 3), ("fragment pieces", pieces, 1)):
    share = "2 %" if (label == "cuts" and col == 1) else "0.2 %"
    capped = [k for k in ks if a[k][0] > 0]
    ra = np.array([a[k][col] for k in capped]); rb = np.array([b[k][col] for k in capped])
    ta = np.array([a[k][col + 1] for k in ks]); tb = np.array([b[k][col + 1] for k in ks])
    print(f"| {label} | {share} | {len(capped)} | {int((ra < 0.99).sum())} -> {int((rb < 0.99).sum())} | {np.nanmean(ra):.3f} -> {np.nanmean(rb):.3f} | "
          f"{ta.mean():.4f} / {ta.max():.4f} -> {tb.mean():.4f} / {tb.max():.4f} |")
