#!/bin/bash
# alternate `chrepair repair` of one mesh between two checkouts, printing the stage times and the replica's hash
mesh=$1; runs=${2:-2}
for run in $(seq 1 $runs); do
  for wt in /work/wt-base /work/main; do
    out=/work/study/sp/ab-out-$(basename $wt)
    rm -rf $out
    (cd $wt && /work/main/.venv/bin/python -m chrepair repair $mesh -o $out > /dev/null 2>&1)
    python3 - "$wt" "$run" "$out" <<'PY'
import json, sys, hashlib
wt, run, out = sys.argv[1:]
r = json.load(open(out + "/report.json")); t = r["timings"]
sha = hashlib.sha256(open(out + "/replica.stl", "rb").read()).hexdigest()[:12]
print(f"{wt} run {run}: " + " ".join(f"{k}: {t[k]:.1f} s" for k in ("merge", "detect", "union", "check")) + f"  {t['total']:.1f} s verdict {r['verdict']['verdict']} sha {sha}")
PY
  done
done
