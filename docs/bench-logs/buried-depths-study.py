"""Offline: the buried share of the detected plane at several depths, on the cases scoring 0.58-0.67."""
import sys, json
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from pathlib import Path
import numpy as np
from benchmarks import common
from benchmarks.refusal import symmetric_cases, other_cases, fragment_cases, run_case
from chrepair.symmetry import selection

DEPTHS = (0.01, 0.02, 0.03, 0.04, 0.06)
calls = []
orig = selection.Scorer.buried
def buried(self, n, d, surface):
    vals = {t: float(self.registration.buried_share(n, d, surface, depth=t, inlier_distance=self.ablation.score_inlier_distance, rows=self.rows)) for t in DEPTHS}
    calls.append(vals)
    return vals[0.02]
selection.Scorer.buried = buried

WANT = {("fragments", "rocker-arm.obj", k) for k in ("fragments-0", "fragments-1", "fragments-2")} | \
       {("fragments", "armadillo.obj", k) for k in ("fragments-0", "fragments-1", "fragments-2")} | \
       {("fragments-not-symmetric", "fandisk.obj", k) for k in ("fragments-x-0", "fragments-y-1", "fragments-z-1")} | \
       {("fragments-not-symmetric", "stanford-bunny.obj", k) for k in ("fragments-x-1", "fragments-z-2")} | \
       {("not-symmetric", "stanford-bunny.obj", k) for k in ("25%-broken-half-30", "40%-broken-half-30", "40%-sphere-a", "40%-oblique-90")} | \
       {("not-symmetric", "fandisk.obj", k) for k in ("40%-broken-half-15", "40%-rough-15")} | \
       {("symmetric", "rocker-arm.obj", "0%-complete"), ("symmetric", "armadillo.obj", "25%-broken-half-15"), ("symmetric", "armadillo.obj", "0%-complete"),
        ("symmetric", "armadillo.obj", "25%-rough-15"), ("symmetric", "rocker-arm.obj", "25%-sphere-a"), ("symmetric", "horse.ply", "25%-rough-15"), ("symmetric", "horse.ply", "0%-complete")}
meshes = common.default_meshes(); refs = common.reference_planes(meshes)
work = Path("/tmp/buried-depths"); work.mkdir(parents=True, exist_ok=True)
def cases():
    yield from fragment_cases(meshes, refs, ["rocker-arm.obj", "armadillo.obj"], "fragments")
    yield from fragment_cases(meshes, {}, ["fandisk.obj", "stanford-bunny.obj"], "fragments-not-symmetric")
    yield from other_cases(meshes, ["stanford-bunny.obj", "fandisk.obj"], [], (25, 40))
    yield from symmetric_cases(meshes, refs, ["rocker-arm.obj", "armadillo.obj", "horse.ply"], (0, 25))
out = []
for group, name, kind, mm, ref, hp in cases():
    if (group, name, kind) not in WANT:
        continue
    calls.clear()
    row = run_case(group, name, kind, mm, ref, hp, work)
    b = row.get("buried")
    match = [c for c in calls if b is not None and abs(c[0.02] - b) < 1e-12]
    rec = {"group": group, "mesh": name, "kind": kind, "score": row.get("score"), "reasons": row.get("forced_reasons"), "angle": row.get("angle")}
    rec.update({f"buried@{t}": (match[-1][t] if match else None) for t in DEPTHS})
    print(json.dumps({k: (round(v, 4) if isinstance(v, float) else v) for k, v in rec.items()}), flush=True)
    out.append(rec)
json.dump(out, open("/tmp/buried-depths/deep.json", "w"))
