"""Run a benchmark module's main with every seam cleaning logged: `python seams-pinch-traced.py refusal|complete ARGS...`.
Prints (stderr), per repair, the case's inputs and, where a refill step's first filling left the mesh open or in more
parts, the cut widened (seams.widened_cut: pieces apart and faces where holes met); then the seam report."""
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
orig_widened = _seams.widened_cut
def traced_widened(V, F, cut, diag):
    r = orig_widened(V, F, cut, diag)
    print("WIDENED", json.dumps({"case": current["case"], "faces": len(F), "cut": int(cut.sum()), "islands": r[1], "pinches": r[2]}), file=sys.stderr, flush=True)
    return r
_seams.widened_cut = traced_widened
orig_clean = _repair.clean_seams
def traced_clean(*a, **k):
    V, F, rep = orig_clean(*a, **k)
    if rep.crossing_before:
        print("SEAMS", json.dumps({"case": current["case"], **rep.to_dict()}), file=sys.stderr, flush=True)
    return V, F, rep
_repair.clean_seams = traced_clean
sys.exit(mod.main(sys.argv[2:]))
