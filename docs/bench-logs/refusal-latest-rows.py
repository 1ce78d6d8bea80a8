"""The symmetric group's verdicts from the last row of each case across the refusal logs (later files win).

    python docs/bench-logs/refusal-latest-rows.py

Partial cases (not the complete meshes): how many are refused, how many of those had the right
plane (under 5 deg), and which accepted planes are wrong (5 deg or more), at the default thresholds
(each log's "verdict (defaults)" column).
"""
from pathlib import Path

LOGS = Path(__file__).resolve().parent
#: oldest first: each later log holds the rerun of some cases
FILES = ["refusal-jagged-symmetric.txt", "refusal-refill.txt", "refusal-ball-caps-symmetric.txt",
         "refusal-fracture-parts-rough.txt", "refusal-shells-symmetric.txt", "refusal-horse-outward.txt",
         "refusal-chips-symmetric.txt", "refusal-narrow-symmetric.txt"]

rows = {}
for name in FILES:
    for line in open(LOGS / name):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 12 and cells[0] == "symmetric":
            rows[tuple(cells[1:3])] = {"angle": float(cells[7]), "verdict": cells[11], "log": name}
partial = {k: r for k, r in rows.items() if "complete" not in k[1]}
refused = {k: r for k, r in partial.items() if r["verdict"] != "repaired"}
right_refused = {k: r for k, r in refused.items() if r["angle"] < 5.0}
wrong_accepted = {k: r for k, r in partial.items() if r["verdict"] == "repaired" and r["angle"] >= 5.0}
print(f"partial symmetric cases {len(partial)}: refused {len(refused)}, of them with the right plane {len(right_refused)} "
      f"(of {sum(r['angle'] < 5.0 for r in partial.values())} with the right plane); wrong planes accepted {len(wrong_accepted)}")
for label, group in (("right plane refused", right_refused), ("wrong plane accepted", wrong_accepted)):
    for (mesh, case), r in sorted(group.items()):
        print(f"  {label}: {mesh} {case} ({r['angle']:.1f} deg, {r['log']})")
