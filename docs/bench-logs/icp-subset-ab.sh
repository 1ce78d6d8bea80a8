#!/bin/bash
# run from the repository root, with bench-out/ the completion benchmark's --work folder and ../wt-previous a worktree of the previous commit
# alternate previous / this on each input, 2 rounds; print the report's total and align times
for round in 1 2; do
for inp in mp-cut.stl bench-out/cheburashka-cut-25.ply bench-out/armadillo-fragments bench-out/max-planck-fragments bench-out/cow-cut-25.ply; do
  inp=$(realpath "$inp")
  for code in previous this; do
    if [ $code = previous ]; then root=$(realpath ../wt-previous); else root=$(pwd); fi
    out=/tmp/ab-$code-$(basename $inp)
    (cd $root && PYTHONPATH=$root python -m chrepair repair $inp -o $out > /dev/null 2>&1)
    python3 -c "
import json; r=json.load(open('$out/report.json')); t=r['timings']; print('$round', '$(basename $inp)'.ljust(24), '$code'.ljust(8), 'total %.2f align %.2f check %.2f' % (t['total'], t['align'], t['check']), r['verdict']['verdict'], 'accepted', r['alignments'][0]['accepted'] if r.get('alignments') else None)"
  done
done
done
