"""The face pairs open3d's self-intersection test reports, each decided in exact arithmetic.

``TriangleMesh.get_self_intersecting_triangles`` (double precision, with a
tolerance) and MeshLab's test (the one the issue names) disagree on some
replicas.  Here each pair open3d reports is tested exactly: the float
coordinates as rationals, two triangles crossing when an edge of one meets
the other (orientation signs by exact determinants); a pair with an edge in
the other's plane is reported as coplanar, not decided.

    python docs/bench-logs/crossing-exact-check.py MESH [MESH ...]
"""
import sys
import time
from fractions import Fraction

import numpy as np
import open3d as o3d

from chrepair import backends
from chrepair import mesh as _mesh
from chrepair.io import load_mesh


def _orient(a, b, c, d):
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    w = [d[i] - a[i] for i in range(3)]
    det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])
    return (det > 0) - (det < 0)


def _edge_meets(p, q, a, b, c):
    s1, s2 = _orient(a, b, c, p), _orient(a, b, c, q)
    if s1 == s2 != 0:
        return False
    if s1 == s2 == 0:
        return None  # the edge lies in the triangle's plane
    t = (_orient(p, q, a, b), _orient(p, q, b, c), _orient(p, q, c, a))
    return all(x >= 0 for x in t) or all(x <= 0 for x in t)


def crosses(T, U):
    """True, False, or None (coplanar, not decided) for two triangles of exact coordinates."""
    seen = [_edge_meets(X[i], X[(i + 1) % 3], *Y) for X, Y in ((T, U), (U, T)) for i in range(3)]
    return True if any(s is True for s in seen) else None if any(s is None for s in seen) else False


for path in sys.argv[1:]:
    V, F = _mesh.weld(*load_mesh(path))
    t0 = time.perf_counter()
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F))
    pairs = np.asarray(mesh.get_self_intersecting_triangles())
    t_o3d = time.perf_counter() - t0
    exact = [tuple([Fraction(float(x)) for x in V[k]] for k in F[f]) for a, b in pairs for f in (a, b)]
    verdicts = [crosses(exact[2 * i], exact[2 * i + 1]) for i in range(len(pairs))]
    meshlab = int(backends.self_intersecting_mask(V, F).sum())
    print(f"{path}: {len(F)} faces; open3d {len(pairs)} pairs ({t_o3d:.1f} s), of them crossing exactly {verdicts.count(True)}, "
          f"not {verdicts.count(False)}, coplanar {verdicts.count(None)}; MeshLab {meshlab} faces")
