"""chrepair's benchmarks: commands that print tables, not tests (not part of the package).

Run from the repository root:

- ``python -m benchmarks.detect`` -- detection under missing surface;
- ``python -m benchmarks.complete`` -- completion against baselines, and
  the repair's speed;
- ``python -m benchmarks.compare`` -- two runs of ``complete`` or ``refusal``,
  row by row.

``docs/benchmarks.md`` holds their output with the machine it ran on.
"""
