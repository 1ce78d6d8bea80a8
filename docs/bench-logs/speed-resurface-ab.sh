#!/bin/bash
# chrepair repair on the completion benchmark's fragment sets merged by Poisson, alternating 24828be (before) and the change
cd /tmp
for round in 1 2; do
  for set in cheburashka-fragments max-planck-fragments armadillo-fragments; do
    for tree in wt-old wt-new; do
      s=$(date +%s.%N)
      PYTHONPATH=/work/$tree /work/main/.venv/bin/python -m chrepair repair /tmp/rs/w5/$set -o /tmp/rs/ab-out/$tree-$set > /dev/null 2>&1
      rc=$?
      e=$(date +%s.%N)
      printf "%s %-22s %-7s rc %s %6.1f s\n" $round $set $tree $rc $(echo "$e - $s" | bc)
    done
  done
done
