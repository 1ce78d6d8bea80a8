"""The refusal benchmark as it is, each row also given the chosen plane's buried share at 3 % depth (``buried_deep``)."""
import sys
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from benchmarks import refusal
from chrepair.symmetry import selection

DEEP = 0.03
calls = []
def buried(self, n, d, surface):
    ab = self.ablation
    value = float(self.registration.buried_share(n, d, surface, inlier_distance=ab.score_inlier_distance, rows=self.rows))
    calls.append((value, float(self.registration.buried_share(n, d, surface, depth=DEEP, inlier_distance=ab.score_inlier_distance, rows=self.rows))))
    return value
selection.Scorer.buried = buried
run_case = refusal.run_case
def recorded(*args, **kwargs):
    calls.clear()
    row = run_case(*args, **kwargs)
    b = row.get("buried")
    match = [deep for value, deep in calls if b is not None and value == b]
    row["buried_deep"] = match[-1] if match else None
    return row
refusal.run_case = recorded
sys.exit(refusal.main(sys.argv[1:]))
