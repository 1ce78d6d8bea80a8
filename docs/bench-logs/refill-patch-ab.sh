#!/bin/bash
# forced repairs with the base worktree and main, replica hashes and times: ab_repair.sh OUT INPUT...
out=$1; shift
for inp in "$@"; do
  n=$(basename $inp .ply)
  for side in base main; do
    root=/work/main; [ $side = base ] && root=/work/wt-base
    t0=$(date +%s.%N)
    (cd $root && PYTHONPATH=$root /work/main/.venv/bin/python -m chrepair repair $inp -o $out/$n-$side --force -q > $out/$n-$side.log 2>&1); rc=$?
    t1=$(date +%s.%N)
    echo "$n $side rc=$rc $(echo "$t1 - $t0" | bc) s $(sha256sum $out/$n-$side/*.stl 2>/dev/null | cut -c1-12) $(python3 -c "import json;r=json.load(open('$out/$n-$side/report.json'));s=r.get('union',{}).get('seams',{});print('printable',r['verdict'].get('printable'),'refill',s.get('refill_steps'),s.get('refill_timed_out'), 'check', r.get('timings',{}).get('check'))" 2>&1 | tail -1)"
  done
done
