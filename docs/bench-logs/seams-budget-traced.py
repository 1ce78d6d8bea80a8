"""Run a benchmark module's main with every seam cleaning's refill logged: `python bench_traced.py refusal|complete ARGS...`.
Prints, per repair, the case's inputs and, where a refill step's cut left pieces apart, the pieces' faces and whether a step kept them."""
import sys, json, importlib
from chrepair import repair as _repair, seams as _seams
which = sys.argv[1]
mod = importlib.import_module(f"benchmarks.{which}")
current = {"case": None}
orig_repair = mod.repair
def traced_repair(inputs, *a, **k):
    current["case"] = [str(p) for p in inputs]
    return orig_repair(inputs, *a, **k)
mod.repair = traced_repair
orig_islands = _seams.cut_islands
def traced_islands(F, n, cut):
    r = orig_islands(F, n, cut)
    print("ISLANDS", json.dumps({"case": current["case"], "faces": len(F), "cut": int(cut.sum()), "apart": int(r.sum())}), file=sys.stderr, flush=True)
    return r
_seams.cut_islands = traced_islands
orig_clean = _repair.clean_seams
def traced_clean(*a, **k):
    V, F, rep = orig_clean(*a, **k)
    if rep.crossing_before:
        print("SEAMS", json.dumps({"case": current["case"], **rep.to_dict()}), file=sys.stderr, flush=True)
    return V, F, rep
_repair.clean_seams = traced_clean
sys.exit(mod.main(sys.argv[2:]))
