"""The completion benchmark with every ICP correction rejected (the plain reflection applied).

    PYTHONPATH=. python docs/bench-logs/complete-plain-reflection.py --no-speed --names cow.obj spot.obj homer.obj cheburashka.obj max-planck.obj armadillo.obj

An experiment (log ``complete-plain-reflection.txt``): a drift bound of 1e-9 deg rejects every correction.
"""
import functools
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import chrepair.repair as R  # noqa: E402

R.align_reflection = functools.partial(R.align_reflection, max_plane_angle=1e-9)

from benchmarks import complete  # noqa: E402

if __name__ == "__main__":
    sys.exit(complete.main(sys.argv[1:]))
