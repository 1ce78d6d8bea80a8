"""The refusal benchmark's symmetric cases whose detected plane is wrong, repaired (forced) with the reference plane given by hand: would the right plane pass the score?"""
import sys, json
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks import common
from benchmarks.refusal import symmetric_cases, run_case
meshes = common.default_meshes(); refs = common.reference_planes(meshes)
want = {("armadillo.obj", "40%-broken-half-15"), ("armadillo.obj", "40%-rough-15"), ("cheburashka.obj", "40%-broken-half-15"), ("cheburashka.obj", "40%-rough-15"),
        ("homer.obj", "40%-broken-half-15"), ("homer.obj", "40%-rough-15"), ("horse.ply", "25%-broken-half-15"), ("horse.ply", "40%-broken-half-15"), ("horse.ply", "40%-rough-15")}
work = Path("bench-out/reference-plane-scores"); work.mkdir(parents=True, exist_ok=True)
names = sorted({n for n, _ in want})
for group, name, kind, meshes_, ref, hp in symmetric_cases(meshes, refs, names, (25, 40)):
    if (name, kind) not in want: continue
    hand = (*ref["normal"], ref["offset"])
    row = run_case(group, name, kind, meshes_, ref, hand, work)
    print(name, kind, "reference plane: score %.3f overlap %.3f fitness %.3f" % (row["score"], row["overlap"], row.get("fitness", float("nan"))), row["forced_reasons"], flush=True)
