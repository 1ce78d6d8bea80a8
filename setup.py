"""The compiled part of chrepair: the detector's inner loops (``chrepair/symmetry/_scan.c``).

Everything else is in pyproject.toml.  The loops must compute what their Python
references compute, operation for operation: no fused multiply-adds.
"""
import sys

from setuptools import Extension, setup

flags = [] if sys.platform == "win32" else ["-O2", "-ffp-contract=off", "-fno-math-errno"]
setup(ext_modules=[Extension("chrepair.symmetry._scan", ["chrepair/symmetry/_scan.c"], extra_compile_args=flags)])
