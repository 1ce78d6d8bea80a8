"""Bodies of revolution (beyond the paper): the axis fit and the rotational samples.

Every plane through the axis of a pot or a vase maps its rotational part onto
itself, so only handles, spouts and decoration can decide the plane; the
detector scores those alone (``docs/algorithm.md`` §5).
"""
import math

import numpy as np

#: Fewer samples than this are not tested for a body of revolution.
MIN_SAMPLES = 100
#: A body of revolution needs at least this share of non-rotational samples to decide a plane.
MIN_DECISIVE_SHARE = 0.02


def _line_complex(R, w):
    """Least-squares linear complex ``(c, cbar)``, ``|c| = 1``, of weighted lines ``R``."""
    M = (R * w[:, None]).T @ R
    A, B, C = M[:3, :3], M[:3, 3:], M[3:, 3:]
    Ci = np.linalg.pinv(C)
    _, evec = np.linalg.eigh(A - B @ Ci @ B.T)
    c = evec[:, 0]
    return c, -Ci @ B.T @ c


def revolution_axis(P, N, tolerance=0.005, trials=500, subset=6, seed=0):
    """Axis of the best-fitting surface of revolution (Pottmann and Randrup 1998).

    Every normal line of a surface of revolution meets its axis: in Plücker
    coordinates the normal lines ``(n, p x n)`` lie in the linear complex of
    the axis ``(u, a x u)``, a linear condition solved as a small eigenvalue
    problem.  Handles and spouts are outliers: random subsets propose axes
    (fixed seed), the one whose normal lines pass closest to the most samples
    is refitted to its inliers.

    Parameters
    ----------
    P : (k, 3) float
        Surface samples.
    N : (k, 3) float
        Their unit normals.
    tolerance : float
        Distance (the samples' units) within which a normal line meets the
        axis for its sample to count as an inlier.
    trials, subset, seed : int
        Random subsets: how many, of how many samples, and the seed.

    Returns
    -------
    direction : (3,) float
        Unit axis direction.
    point : (3,) float
        The axis point nearest the origin.
    inliers : float
        Share of samples whose normal line meets the axis.

    Example
    -------
    >>> import trimesh
    >>> cone = trimesh.creation.cone(radius=1.0, height=2.0, sections=720)
    >>> P, face = trimesh.sample.sample_surface(cone, 4000, seed=0)
    >>> u, a, share = revolution_axis(P, cone.face_normals[face], tolerance=0.01)
    >>> bool(abs(u[2]) > 0.9999), bool(np.allclose(a, 0.0, atol=0.005)), share > 0.6  # the base is not rotational
    (True, True, True)
    """
    P = np.asarray(P, float)
    N = np.asarray(N, float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape != N.shape or len(P) < subset:
        raise ValueError(f"revolution_axis: P and N must be matching (k, 3) arrays with k >= {subset}")
    R = np.concatenate([np.cross(P, N), N], axis=1)

    def meets(c, cbar):
        # distance between each normal line and the axis (reciprocal product / sine)
        return np.abs(R @ np.concatenate([c, cbar])) / np.maximum(np.linalg.norm(np.cross(N, c), axis=1), 1e-3) < tolerance

    rng = np.random.default_rng(seed)
    best, best_count = None, -1
    for _ in range(trials):
        pick = rng.choice(len(P), subset, replace=False)
        c, cbar = _line_complex(R[pick], np.ones(subset))
        count = int(np.count_nonzero(meets(c, cbar)))
        if count > best_count:
            best, best_count = (c, cbar), count
    c, cbar = best
    for _ in range(3):
        inlier = meets(c, cbar)
        if inlier.sum() < subset:
            break
        c, cbar = _line_complex(R, inlier.astype(float))
    # c is a unit vector; the complex's moment gives the axis point (pitch ignored)
    return c, np.cross(c, cbar), float(meets(c, cbar).mean())


def _rotation_matrix(u, degrees):
    u = np.asarray(u, float)
    a = math.radians(degrees)
    K = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    return np.eye(3) + math.sin(a) * K + (1.0 - math.cos(a)) * (K @ K)


def rotational_samples(P, N, tree, direction, point, angles=(30.0, 60.0, -30.0, -60.0), distance=0.006, min_cos=0.95, hits=2):
    """Samples that rotations about an axis map onto the surface.

    A sample counts when at least ``hits`` of the rotations by ``angles``
    (degrees) land within ``distance`` of a sample with an agreeing normal
    (cosine above ``min_cos``): two of four, so that a sample next to
    missing surface still counts.

    Parameters
    ----------
    P : (k, 3) float
        Surface samples.
    N : (k, 3) float
        Their unit normals.
    tree : scipy.spatial.cKDTree
        Tree over ``P``.
    direction : (3,) float
        Unit axis direction.
    point : (3,) float
        A point on the axis.

    Returns
    -------
    (k,) bool

    Example
    -------
    >>> from scipy.spatial import cKDTree
    >>> t = np.linspace(0, 2 * np.pi, 720, endpoint=False)
    >>> P = np.stack([np.cos(t), np.sin(t), np.zeros_like(t)], axis=1)  # a circle about z
    >>> bool(rotational_samples(P, P, cKDTree(P), np.array([0, 0, 1.0]), np.zeros(3)).all())
    True
    """
    count = np.zeros(len(P), int)
    for angle in angles:
        Rm = _rotation_matrix(direction, angle)
        Pr = (P - point) @ Rm.T + point
        dist, idx = tree.query(Pr, workers=1)
        count += (dist < distance) & (np.einsum("ij,ij->i", N @ Rm.T, N[idx]) > min_cos)
    return count >= hits


def body_of_revolution(registration, revolution_share):
    """The axis of the best surface of revolution and the samples that decide a plane of a body of revolution.

    Parameters
    ----------
    registration : MirrorRegistration
        Its samples (``P``, ``N``, ``tree``) are tested.
    revolution_share : float
        The object is a body of revolution when at least this share of the
        samples is rotational (and at least :data:`MIN_DECISIVE_SHARE` is not).

    Returns
    -------
    dict
        ``share`` (of rotational samples) and ``decisive``: ``None``, or for
        a body of revolution the indices of the non-rotational samples, with
        ``direction`` and ``point`` of the axis.
    """
    P, N = registration.P, registration.N
    out = {"share": 0.0, "decisive": None}
    if len(P) < MIN_SAMPLES:
        return out
    direction, point, _ = revolution_axis(P, N)
    rotational = rotational_samples(P, N, registration.tree, direction, point)
    out["share"] = float(rotational.mean())
    decisive = np.flatnonzero(~rotational)
    # a complete surface of revolution (nothing decisive) has every axial plane
    # as a symmetry: the ordinary score then picks one
    if out["share"] >= revolution_share and len(decisive) >= MIN_DECISIVE_SHARE * len(P):
        out.update(direction=direction, point=point, decisive=decisive)
    return out
