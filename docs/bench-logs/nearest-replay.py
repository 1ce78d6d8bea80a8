"""Replay a detection's registration queries against a k-d tree and NearestSamples (docs/benchmarks.md).

usage: python docs/bench-logs/nearest-replay.py MESH
Records every MirrorRegistration.residuals call of one single-process detection of MESH (the
samples, the reflected points, the bound), then times cKDTree.query and NearestSamples.query on
the same calls and counts the calls whose answers differ.
"""
import os
import sys
import time

os.environ.setdefault("CHREPAIR_DETECT_PROCESSES", "1")
from chrepair._threads import configure_process

configure_process()
import numpy as np
from scipy.spatial import cKDTree

from chrepair.io import load_mesh
from chrepair.symmetry import detect_symmetry, registration
from chrepair.symmetry.nearest import NearestSamples

samples, calls = {}, []
original = registration.MirrorRegistration.residuals


def recording(self, n, d, rows=None, bound=np.inf):
    out = original(self, n, d, rows, bound)
    samples.setdefault(id(self), self.P)
    calls.append((id(self), out[0].copy(), bound))
    return out


registration.MirrorRegistration.residuals = recording
V, F = load_mesh(sys.argv[1])
detect_symmetry(V, F)
trees = {k: cKDTree(P) for k, P in samples.items()}
grids = {k: NearestSamples(P) for k, P in samples.items()}
next(iter(grids.values())).query(np.zeros((1, 3)))  # numba's first call out of the timing
t = time.perf_counter()
want = [trees[k].query(Q, distance_upper_bound=b) for k, Q, b in calls]
tree_s = time.perf_counter() - t
t = time.perf_counter()
got = [grids[k].query(Q, b) for k, Q, b in calls]
grid_s = time.perf_counter() - t
differ = sum(not (np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])) for a, b in zip(want, got))
print(f"{len(calls)} calls on {len(samples)} sample sets: k-d tree {tree_s:.2f} s, grid {grid_s:.2f} s, calls differing {differ}")
