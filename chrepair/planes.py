"""Plane geometry: reflections, plane errors, frames and clustering of planes.

A plane is ``n . x + d = 0`` with a unit normal ``n``; ``(n, d)`` and
``(-n, -d)`` are the same plane.  This module is on the ground floor with
:mod:`chrepair.mesh`: the detector, the aligner and the benchmarks all use it.
"""
import math

import numpy as np


def reflect_points(P, n, d):
    """Reflect points across the plane ``n . x + d = 0``.

    Parameters
    ----------
    P : (k, 3) float
    n : (3,) float
        Unit normal.
    d : float

    Returns
    -------
    (k, 3) float

    Example
    -------
    >>> reflect_points(np.array([[1.0, 2.0, 3.0]]), np.array([1.0, 0, 0]), -0.5)
    array([[0., 2., 3.]])
    """
    P = np.asarray(P, float)
    return P - 2.0 * (P @ n + d)[:, None] * n[None, :]


def reflection_matrix(n, d):
    """The 4x4 homogeneous reflection across ``n . x + d = 0`` (det of the 3x3 part = -1).

    Example
    -------
    >>> T = reflection_matrix([0.0, 0.0, 1.0], -1.0)
    >>> (T @ [0.0, 0.0, 3.0, 1.0]).tolist()
    [0.0, 0.0, -1.0, 1.0]
    """
    n = np.asarray(n, float)
    T = np.eye(4)
    T[:3, :3] -= 2.0 * np.outer(n, n)
    T[:3, 3] = -2.0 * d * n
    return T


def mirror_plane_of(A, b):
    """The mirror plane of an improper isometry ``x -> A x + b`` (det A = -1).

    A reflection composed with a small rotation is a rotoreflection; its
    plane is the eigenvector of ``A`` whose eigenvalue is closest to -1, with
    ``d = -n . b / 2``.

    Returns
    -------
    n : (3,) float
    d : float

    Example
    -------
    >>> T = reflection_matrix([0.0, 1.0, 0.0], 0.25)
    >>> n, d = mirror_plane_of(T[:3, :3], T[:3, 3])
    >>> np.round(np.abs(n), 6).tolist(), round(float(d * np.sign(n[1])), 6)
    ([0.0, 1.0, 0.0], 0.25)
    """
    w, vecs = np.linalg.eig(A)
    k = int(np.argmin(np.abs(w + 1.0)))
    n = np.real(vecs[:, k])
    n /= np.linalg.norm(n)
    return n, float(-0.5 * n @ b)


#: the missing part's area-weighted offset from the axis, as a share of the surface's, under which it has no side
AXIAL_SIDE_SHARE = 0.1


def axial_plane_facing(C, A, missing, point, direction):
    """The plane through an axis of revolution that faces the missing part: its mirror image covers that side.

    A body of revolution has every plane through its axis as a symmetry; the
    one whose normal points from the axis to the missing part mirrors the
    intact side over it.  None when the missing part has no side: its
    area-weighted offset from the axis is under :data:`AXIAL_SIDE_SHARE` of
    the whole surface's (nothing missing, or missing all round).

    Parameters
    ----------
    C : (m, 3) float
        Face centroids or surface samples.
    A : (m,) float
        Their areas (ones for area-weighted samples).
    missing : (m,) bool
        Those standing where surface is missing (a cap, a break, what the turns about the axis do not map).
    point, direction : (3,) float
        The axis.

    Returns
    -------
    (n, d) with ``n . x + d = 0``, or None

    Example
    -------
    >>> import numpy as np
    >>> C = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 0], [0, -1.0, 0]])
    >>> n, d = axial_plane_facing(C, np.ones(4), np.array([True, False, False, False]), [0, 0, 0], [0, 0, 1.0])
    >>> n.round(6).tolist(), round(d, 6)
    ([1.0, 0.0, 0.0], 0.0)
    """
    C, A, missing = np.asarray(C, float), np.asarray(A, float), np.asarray(missing, bool)
    u = np.asarray(direction, float) / np.linalg.norm(direction)
    r = C - np.asarray(point, float)
    r -= (r @ u)[:, None] * u
    if not missing.any():
        return None
    w = (A[missing, None] * r[missing]).sum(axis=0) / A[missing].sum()
    reach = float(A @ np.linalg.norm(r, axis=1) / A.sum())
    if np.linalg.norm(w) < AXIAL_SIDE_SHARE * reach:
        return None
    n = w / np.linalg.norm(w)
    return n, float(-n @ np.asarray(point, float))


def in_plane_axes(n):
    """Two unit vectors ``(t1, t2)`` spanning the plane of normal ``n`` (unit), ``t2 = n x t1``.

    Example
    -------
    >>> t1, t2 = in_plane_axes(np.array([0.0, 0.0, 1.0]))
    >>> t1.tolist(), t2.tolist()
    ([0.0, 1.0, 0.0], [-1.0, 0.0, 0.0])
    """
    t1 = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n, t1)


def plane_angle_deg(n1, n2):
    """Angle between two planes' normals in degrees, ignoring orientation."""
    c = abs(float(np.dot(n1, n2)) / (np.linalg.norm(n1) * np.linalg.norm(n2)))
    return math.degrees(math.acos(min(1.0, c)))


def plane_offset_error(n_est, d_est, n_ref, d_ref, center):
    """Distance from the reference plane's point nearest ``center`` to the estimated plane.

    With ``center`` the bounding-box centre, this measures how far apart the
    two planes are where the object is, whatever the sign conventions.
    """
    n_ref = np.asarray(n_ref, float)
    p = np.asarray(center, float) - (np.dot(n_ref, center) + d_ref) * n_ref
    return abs(float(np.dot(n_est, p) + d_est))


def plane_errors(n_est, d_est, n_ref, d_ref, V):
    """Angle (degrees) and offset error (fraction of the bbox diagonal) of a plane.

    Parameters
    ----------
    n_est, d_est : (3,) float, float
        Estimated plane.
    n_ref, d_ref : (3,) float, float
        Reference plane.
    V : (n, 3) float
        Vertices of the mesh (the complete one for damaged meshes): the offset
        is measured at its bounding-box centre and divided by its diagonal.

    Example
    -------
    >>> V = np.array([[-1.0, -1, -1], [1, 1, 1]])
    >>> angle, offset = plane_errors([1, 0, 0], 0.1, [-1, 0, 0], 0.0, V)
    >>> round(angle, 6), round(offset, 6)
    (0.0, 0.028868)
    """
    V = np.asarray(V, float)
    lo, hi = V.min(axis=0), V.max(axis=0)
    n_ref = np.asarray(n_ref, float)
    offset = plane_offset_error(np.asarray(n_est, float), d_est, n_ref, d_ref, 0.5 * (lo + hi))
    return plane_angle_deg(n_est, n_ref), offset / float(np.linalg.norm(hi - lo))


def to_input_frame(n, d, center, scale):
    """A plane of the frame ``(x - center) / scale`` in the input's coordinates.

    ``n . (x - c)/s + d = 0``  is  ``n . x + (s d - n . c) = 0``.
    """
    return n, float(scale * d - np.dot(n, center))


def to_normalized_frame(n, d, center, scale):
    """The inverse of :func:`to_input_frame`.

    Example
    -------
    >>> n, d = to_normalized_frame(np.array([1.0, 0, 0]), -3.0, np.array([1.0, 0, 0]), 4.0)
    >>> d, to_input_frame(n, d, np.array([1.0, 0, 0]), 4.0)[1]
    (-0.5, -3.0)
    """
    return n, float((d + np.dot(n, center)) / scale)


def bisector_planes(A, B):
    """Planes ``n . x + d = 0`` bisecting ``A[k]`` and ``B[k]``, ``n`` from B to A (points distinct).

    Example
    -------
    >>> n, d = bisector_planes(np.array([[2.0, 0, 0]]), np.array([[0.0, 0, 0]]))
    >>> n.tolist(), d.tolist()
    ([[1.0, 0.0, 0.0]], [-1.0])
    """
    diff = A - B
    normals = diff / np.linalg.norm(diff, axis=1)[:, None]
    offsets = -np.einsum("ij,ij->i", normals, 0.5 * (A + B))
    return normals, offsets


def hemisphere_directions(count):
    """``count`` nearly uniform unit vectors with ``z > 0`` (a Fibonacci lattice).

    Example
    -------
    >>> D = hemisphere_directions(100)
    >>> bool(np.allclose(np.linalg.norm(D, axis=1), 1.0) and (D[:, 2] > 0).all())
    True
    """
    i = np.arange(count) + 0.5
    z = i / count
    phi = math.pi * (1.0 + math.sqrt(5.0)) * i
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def merge_planes(normals, offsets, weights, angle_deg, offset_tol):
    """Greedy merge of near-duplicate planes, heaviest first.

    Two planes are the same when their normals are within ``angle_deg``
    (either orientation) and their offsets, with the orientations matched,
    within ``offset_tol``.

    Returns
    -------
    keep : list of int
        Index of the representative of each group (by decreasing weight).
    group_size : list of int

    Example
    -------
    >>> N = np.array([[1.0, 0, 0], [-1.0, 0.01, 0], [0, 1.0, 0]])
    >>> merge_planes(N / np.linalg.norm(N, axis=1)[:, None], np.array([0.1, -0.1, 0.0]), [3.0, 2.0, 1.0], 5.0, 0.02)
    ([0, 2], [2, 1])
    """
    order = np.argsort(-np.asarray(weights))
    cos_tol = math.cos(math.radians(angle_deg))
    keep, sizes = [], []
    assigned = np.zeros(len(order), bool)
    for i in order:
        if assigned[i]:
            continue
        c = normals @ normals[i]
        sign = np.where(c < 0, -1.0, 1.0)
        same = (np.abs(c) >= cos_tol) & (np.abs(sign * offsets - offsets[i]) <= offset_tol) & ~assigned
        assigned |= same
        assigned[i] = True
        keep.append(int(i))
        sizes.append(int(same.sum()) or 1)
    return keep, sizes
