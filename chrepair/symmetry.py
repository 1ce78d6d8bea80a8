"""Approximate reflective symmetry planes of partial meshes (Sipiran et al. 2014).

The detector follows Sections 4 and 5 of the paper:

1. heat accumulation ``H_t(x)`` on the Laplace-Beltrami spectrum
   (:mod:`chrepair.spectral`), with ``t = 0.01 x surface area``;
2. keypoints: the local maxima of ``H`` in the 2-ring neighbourhood;
3. candidate planes: the bisector of each keypoint pair ``i < j`` with
   ``|H_i - H_j| <= beta``;
4. partiality-aware voting: samples of positive mean curvature inside the
   plane support (Eq. 8), five rejection tests and the weight
   ``w_d w_n w_s`` of Eq. 9, summed over all pairs of samples;
5. selection by the paper's ``best`` or ``all`` (``>= 0.8 x max``) rule, with
   near-duplicate planes merged;
6. refinement of each selected plane by robust mirror registration.

All work happens in a normalised frame (bounding-box centre at the origin,
bounding-box diagonal 1), so results do not depend on scale or placement; the
planes are returned in the input's own coordinates.  Every choice made where
the paper is ambiguous is written down in ``docs/algorithm.md``.
"""
import dataclasses
import math
import time
import types

import numpy as np
from scipy.spatial import ConvexHull, Delaunay, cKDTree

from . import curvature as _curvature
from . import mesh as _mesh
from . import spectral as _spectral
from ._json import jsonable
from ._threads import query_workers


@dataclasses.dataclass
class DetectorParams:
    """Parameters of the detector (defaults: the paper's Section 6 values).

    Lengths are in units of the bounding-box diagonal; ``H`` is divided by its
    maximum so that ``beta`` and ``rho`` are fractions of the feature's range.

    Attributes
    ----------
    n_eigen : int
        Eigenpairs of the Laplace-Beltrami operator (paper: 300).
    t_factor : float
        Diffusion time as a fraction of the surface area (paper: 0.01).
    keypoint_rings : int
        Neighbourhood of the local-maximum test (paper: 2-ring).
    beta : float
        Maximum ``|H_i - H_j|`` of a generating pair (the paper names beta but
        gives no value).
    theta : float
        Coherence on plane distance (paper: 0.1 x diagonal).
    alpha : float
        Orientation to plane, radians (paper: pi/18).
    orientation_test : {"angle", "paper"}
        ``"angle"`` rejects a pair whose segment makes an angle larger than
        ``alpha`` with the plane normal; ``"paper"`` applies the printed test
        ``1 - |cos| > alpha`` literally.  See ``docs/algorithm.md``.
    weights : {"mirror", "paper"}
        ``"paper"``: Eq. 9 as printed, ``w_d = exp(-dd^2)``,
        ``w_n = exp(-(|cos| - 1)^2)`` (sign of the exponent fixed),
        ``w_s = exp(-dH^2)``.  ``"mirror"`` (default): ``w_d`` and ``w_n``
        measure the offset of ``r`` from the reflection of ``q`` along and
        across the plane normal in units of the sample spacing, and pairs
        farther apart than ``mirror_radius`` spacings are rejected.  The
        benchmark shows the paper's weights, which are nearly 1 for every
        pair that passes the tests, favour planes that merely split the
        object into two large halves; see ``docs/algorithm.md``.
    mirror_radius : float
        Rejection radius of the ``"mirror"`` weights, in sample spacings.
    rho : float
        Geometric similarity threshold on ``H`` (paper: 0.4).
    delta : float
        Mean-curvature threshold of voting samples (paper: 0.01).
    proxy_vertices : int
        Meshes with more vertices run the spectral step and the voting on a
        quadric-decimated proxy of about this many vertices.
    screen_stride : int
        Screening: every vote is first estimated on samples thinned to one
        per grid cell ``screen_stride`` spacings wide (with the spacing scaled
        to match); 1 votes every candidate exactly.
    screen_keep : int
        The ``screen_keep`` best estimates ...
    screen_ratio : float
        ... and all within ``screen_ratio`` of the best are then voted exactly.
    curvature_rings : int
        Rings of the normal-cycle averaging region.
    all_ratio : float
        The ``all`` rule keeps planes with weight ``>= all_ratio x max``.
    merge_angle : float
        Planes closer than this angle (degrees) ...
    merge_offset : float
        ... and this offset (diagonals) are one plane.
    refine : bool
        Refine selected planes by robust mirror registration.
    rescore : int
        Beyond the paper: screen a pool of candidates (the ``rescore_pool``
        heaviest distinct keypoint candidates and the ``pair_candidates``) by
        their mirror ``score``, refine the best ``rescore`` and apply the
        selection rule (best, or ``>= all_ratio x max``) to the refined
        planes' score.  0: the paper's rule on the votes, then refine.
    rescore_pool : int
        Keypoint candidates in the screened pool.
    multistart : int
        Beyond the paper, with ``rescore``: this many planes through the
        samples' centroid, with directions spread over a hemisphere, are
        coarsely registered (as ``screen_refine``, on an eighth of the
        samples) and join the screened pool, so a symmetry that no voted
        candidate comes near can still be found.  0: off.
    screen_refine : int
        When positive, each pooled plane is first refined coarsely (this many
        iterations on a quarter of the samples) and screened by the score of
        that coarse plane, from which the full refinement then starts.
    score : {"consistency", "overlap"}
        The mirror score used by ``rescore`` (see
        :meth:`MirrorRegistration.score`).
    score_inlier_distance : float
        A sample counts as mapped onto the surface by the score when its
        reflection lands within this distance (normalised units) of a sample
        with agreeing normal; with ``score_weighting = "tukey"`` also the
        scale of the biweight.
    score_weighting : {"tukey", "count"}
        How much a mapped sample counts in the score: Tukey's biweight of
        its reflection's distance to the matched sample's tangent plane
        (``"tukey"``: a true symmetry maps the surface closely, a wrong
        plane loosely), or 1 (``"count"``, the previous default, with
        ``score_inlier_distance = 0.01``).
    score_power : float
        Exponent of the checkable share in the consistency score
        (``overlap / checkable**score_power``; 0.5 the geometric mean).
    pair_candidates : int
        Beyond the paper: this many extra candidates voted by pairs of
        samples whose normals mirror each other (a Hough grid, see
        :func:`pair_candidate_planes`), added to the pool that ``rescore``
        ranks.  0: keypoint candidates only, as in the paper.
    pair_normal_angle : float
        Largest angle (degrees) between a sample's mirrored normal and its
        partner's normal for the pair to vote.
    revolution : bool
        Beyond the paper, with ``rescore``: when most of the surface is a
        surface of revolution (a pot, a vase, an amphora), every plane
        through its axis maps that part onto itself, so only the other
        samples (handles, spouts, decoration) decide the plane: they alone
        are scored (see :func:`revolution_axis` and ``docs/algorithm.md``).
    revolution_share : float
        Share of the surface samples that rotations about the fitted axis
        must map onto the surface for the object to count as a body of
        revolution.
    ignore_caps : {"mixed", "off", "score", "all"}
        Beyond the paper, with ``rescore``: samples on large planar or
        spherical regions (:func:`chrepair.mesh.flat_regions`,
        :func:`chrepair.mesh.spherical_regions`: the cap of a cut, a sawn
        face, a flat base, a dome) are set aside: ``"mixed"`` leaves flat
        ones out of the registration and does not score spherical ones,
        ``"score"`` scores neither, ``"all"`` leaves both out, ``"off"`` uses
        them like any surface.  A flat face is mapped
        onto itself by every plane perpendicular to it, a sphere by every
        plane through its centre, and a cut's cap is not original surface: such
        regions neither confirm nor refute a plane.
    cap_max_share : float
        Caps are ignored only while they hold at most this share of the
        samples (a box or a machined part is mostly flat: its faces are the
        evidence).
    refine_samples : int
        Surface samples used by the refinement.
    refine_iterations : int
        Gauss-Newton iterations of the refinement.
    refine_scale_start : float
        Tukey scale of the refinement's first iteration (normalised units);
        it shrinks geometrically to 0.004, so a wider start widens the basin.
    polish_iterations : int
        Iterations of the full refinement (same scale schedule) of a plane
        that a coarse registration (``screen_refine``, ``multistart``)
        produced: it starts near its optimum.
    max_refine_angle : float
        A refinement that turns the plane by more than this (degrees) or
        moves it by more than ``max_refine_offset`` diagonals is rejected
        and the voted plane is kept.
    max_refine_offset : float
    """

    n_eigen: int = 300
    t_factor: float = 0.01
    keypoint_rings: int = 2
    beta: float = 0.05
    theta: float = 0.1
    alpha: float = math.pi / 18
    orientation_test: str = "angle"
    weights: str = "mirror"
    mirror_radius: float = 3.0
    rho: float = 0.4
    delta: float = 0.01
    proxy_vertices: int = 4000
    screen_stride: int = 2
    screen_keep: int = 64
    screen_ratio: float = 0.5
    curvature_rings: int = 1
    all_ratio: float = 0.8
    merge_angle: float = 5.0
    merge_offset: float = 0.02
    refine: bool = True
    rescore: int = 8
    rescore_pool: int = 16
    screen_refine: int = 20
    multistart: int = 30
    multistart_iterations: int = 12
    score: str = "consistency"
    score_power: float = 0.5
    score_weighting: str = "tukey"
    score_inlier_distance: float = 0.015
    pair_candidates: int = 16
    pair_normal_angle: float = 20.0
    revolution: bool = True
    revolution_share: float = 0.4
    ignore_caps: str = "mixed"
    cap_max_share: float = 0.5
    refine_samples: int = 8000
    refine_iterations: int = 30
    refine_scale_start: float = 0.1
    polish_iterations: int = 20
    max_refine_angle: float = 15.0
    max_refine_offset: float = 0.05

    def __post_init__(self):
        if self.weights not in ("mirror", "paper"):
            raise ValueError("weights must be 'mirror' or 'paper'")
        if self.orientation_test not in ("angle", "paper"):
            raise ValueError("orientation_test must be 'angle' or 'paper'")
        if self.ignore_caps not in ("off", "score", "all", "mixed"):
            raise ValueError("ignore_caps must be 'off', 'score', 'all' or 'mixed'")
        if self.score not in ("consistency", "overlap"):
            raise ValueError("score must be 'consistency' or 'overlap'")
        if self.score_weighting not in ("count", "tukey"):
            raise ValueError("score_weighting must be 'count' or 'tukey'")
        if not self.score_inlier_distance > 0:
            raise ValueError("score_inlier_distance must be positive")
        if not self.refine_scale_start > 0:
            raise ValueError("refine_scale_start must be positive")
        for name in ("n_eigen", "proxy_vertices", "refine_samples"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be positive")
        for name in ("rescore", "rescore_pool", "pair_candidates", "screen_refine", "multistart", "multistart_iterations", "polish_iterations"):
            if getattr(self, name) < 0:
                raise ValueError(f"{name} must not be negative")
        for name in ("revolution_share", "cap_max_share"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must be between 0 and 1")


@dataclasses.dataclass
class SymmetryPlane:
    """A reflective symmetry plane ``n . x + d = 0`` in the input's coordinates.

    Attributes
    ----------
    normal : (3,) list of float
        Unit normal of the refined plane (the voted one when not refined).
    offset : float
        ``d`` of the refined plane.
    weight : float
        Accumulated vote (Eq. 9) of the reported plane: of the refined plane
        when ``rescore`` is on, else of the voted candidate.
    support : float
        Plane support (Eq. 8), in the input's units.
    keypoints : (2, 3) list of float
        The generating keypoints ``s_i, s_j`` (full-mesh vertices); empty
        for a sample-pair candidate.
    voted_normal : (3,) list of float
        The candidate plane as voted, before refinement.
    voted_offset : float
    voted_weight : float
        The vote of the candidate as generated by its keypoints.
    refined : bool
        Whether the refinement was accepted.
    mirror_error : float
        Mean distance from reflected surface samples to the surface, over the
        bounding-box diagonal (about 0.003 is the sampling floor).
    inlier_fraction : float
        Share of reflected samples within 1 % of the diagonal of the surface:
        on partial meshes, the overlap of the object with its mirror image.
    merged : int
        Number of voted candidates merged into this plane.
    score : float
        The mirror score (``DetectorParams.score``) the selection used, when
        ``rescore`` is on.
    source : {"keypoints", "sample-pairs", "multi-start"}
        Which generator proposed the candidate: a keypoint pair (the paper),
        the Hough vote of sample pairs, or a mirror registration started from
        a fixed direction (``keypoints`` is then empty; for ``multi-start``
        the voted plane is that registration's result).
    """

    normal: list
    offset: float
    weight: float
    support: float
    keypoints: list
    voted_normal: list
    voted_offset: float
    voted_weight: float = float("nan")
    refined: bool = False
    mirror_error: float = float("nan")
    inlier_fraction: float = float("nan")
    merged: int = 1
    score: float = float("nan")
    source: str = "keypoints"

    def to_dict(self):
        """JSON-ready dictionary."""
        return {k: jsonable(v) for k, v in dataclasses.asdict(self).items()}

    @property
    def n(self):
        return np.asarray(self.normal, float)

    @property
    def d(self):
        return float(self.offset)


@dataclasses.dataclass
class SymmetryResult:
    """What the detector found.

    Attributes
    ----------
    planes : list of SymmetryPlane
        Sorted by weight, heaviest first (the selection itself may use the
        re-scored overlap, see ``DetectorParams.rescore``); empty when none
        was found.
    reason : str or None
        Why no plane was found (``None`` when planes were found).
    timings : dict
        Seconds per stage (``spectrum``, ``keypoints``, ``voting``,
        ``refinement``, ``total``).
    stats : dict
        Counts (vertices, proxy vertices, keypoints, candidates, samples);
        with ``rescore``, ``revolution_share`` (share of rotational samples)
        and, for a body of revolution, ``revolution_axis`` (``direction``
        and ``point`` in the input's coordinates); with ``ignore_caps``,
        ``cap_share`` (share of the samples on flat or spherical regions).
    params : dict
        The parameters used.
    """

    planes: list
    reason: object = None
    timings: dict = dataclasses.field(default_factory=dict)
    stats: dict = dataclasses.field(default_factory=dict)
    params: dict = dataclasses.field(default_factory=dict)

    def to_dict(self):
        out = {"planes": [p.to_dict() for p in self.planes]}
        if self.reason is not None:
            out["reason"] = self.reason
        out["timings"] = {k: round(v, 4) for k, v in self.timings.items()}
        out["stats"] = jsonable(self.stats)
        out["params"] = jsonable(self.params)
        return out


# --------------------------------------------------------------------------
# plane geometry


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
    """The 4x4 homogeneous reflection across ``n . x + d = 0`` (det of the 3x3 part = -1)."""
    n = np.asarray(n, float)
    T = np.eye(4)
    T[:3, :3] -= 2.0 * np.outer(n, n)
    T[:3, 3] = -2.0 * d * n
    return T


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


def _to_input_frame(n, d, center, scale):
    # n . (x - c)/s + d = 0  <=>  n . x + (s d - n . c) = 0
    return n, float(scale * d - np.dot(n, center))


def _to_normalized_frame(n, d, center, scale):
    return n, float((d + np.dot(n, center)) / scale)


# --------------------------------------------------------------------------
# stages


def keypoints(H, F, rings=2):
    """Indices of strict local maxima of ``H`` over the ``rings``-ring neighbourhood.

    Parameters
    ----------
    H : (n,) float
        Non-negative feature.
    F : (m, 3) int
    rings : int

    Returns
    -------
    (k,) int
        Vertex indices, by decreasing ``H``.
    """
    R = _mesh.ring_adjacency(F, len(H), rings)
    neighbour_max = R.multiply(H[None, :]).max(axis=1).toarray().ravel()
    has_neighbour = np.diff(R.indptr) > 0
    idx = np.flatnonzero((H > neighbour_max) & has_neighbour)
    return idx[np.argsort(-H[idx])]


def candidate_planes(S, H_s, beta):
    """Bisector planes of keypoint pairs ``i < j`` with ``|H_i - H_j| <= beta``.

    Parameters
    ----------
    S : (k, 3) float
        Keypoint positions.
    H_s : (k,) float
        Their feature values.
    beta : float

    Returns
    -------
    normals : (c, 3) float
        ``(s_i - s_j) / ||s_i - s_j||``.
    offsets : (c,) float
        ``-n . (s_i + s_j) / 2``.
    pairs : (c, 2) int
        ``(i, j)`` with ``i < j``.
    """
    i, j = np.triu_indices(len(S), k=1)
    keep = np.abs(H_s[i] - H_s[j]) <= beta
    i, j = i[keep], j[keep]
    ok = np.linalg.norm(S[i] - S[j], axis=1) > 1e-12
    i, j = i[ok], j[ok]
    normals, offsets = _bisector_planes(S[i], S[j])
    return normals, offsets, np.stack([i, j], axis=1)


def _bisector_planes(A, B):
    """Planes ``n . x + d = 0`` bisecting ``A[k]`` and ``B[k]``, ``n`` from B to A (points distinct)."""
    diff = A - B
    normals = diff / np.linalg.norm(diff, axis=1)[:, None]
    offsets = -np.einsum("ij,ij->i", normals, 0.5 * (A + B))
    return normals, offsets


def _hemisphere_directions(count):
    """``count`` nearly uniform unit vectors with ``z > 0`` (a Fibonacci lattice)."""
    i = np.arange(count) + 0.5
    z = i / count
    phi = math.pi * (1.0 + math.sqrt(5.0)) * i
    r = np.sqrt(1.0 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def pair_candidate_planes(samples, beta, cos_min, top, min_distance=0.02, max_pairs=1_500_000, directions=4000, offset_bin=0.01, seed=0):
    """Candidate planes voted by pairs of samples that mirror each other.

    Beyond the paper (whose candidates come from keypoint pairs only): every
    pair of voting samples with similar feature (``|H_i - H_j| <= beta``)
    whose normals are mirror images of each other across their bisector
    (cosine above ``cos_min``) votes for that bisector in a Hough grid of
    plane directions (a hemisphere lattice) and offsets.  The ``top``
    heaviest cells, each as the mean plane of its pairs, are returned, near
    duplicates merged.  A plane survives the loss of most of the surface as
    long as some symmetric pairs remain, where a keypoint pair needs both of
    its keypoints to survive.

    Parameters
    ----------
    samples : VotingSamples
    beta : float
    cos_min : float
    top : int
    min_distance : float
        Pairs closer than this (normalised units) do not vote.
    max_pairs : int
        At most this many pairs, drawn at random (fixed seed), are examined.
    directions : int
        Cells of the direction grid (4000: about 3 deg apart).
    offset_bin : float
        Offset cell size (normalised units).

    Returns
    -------
    normals : (c, 3) float
    offsets : (c,) float
    counts : (c,) int
        Pairs in each returned cell.
    """
    X, N, H = samples.X, samples.N, samples.H
    k = len(X)
    total = k * (k - 1) // 2
    if total == 0 or top <= 0:
        return np.zeros((0, 3)), np.zeros(0), np.zeros(0, int)
    if total > max_pairs:
        flat = np.random.default_rng(seed).choice(total, max_pairs, replace=False)
    else:
        flat = np.arange(total)
    # flat index -> (i, j), i < j, row-major over the upper triangle
    i = (k - 0.5 - np.sqrt((k - 0.5) ** 2 - 2.0 * flat)).astype(np.int64)
    i = np.clip(i, 0, k - 2)
    start = i * (2 * k - i - 1) // 2
    i = np.where(flat < start, i - 1, i)
    start = i * (2 * k - i - 1) // 2
    over = flat >= start + (k - 1 - i)
    i = np.where(over, i + 1, i)
    start = i * (2 * k - i - 1) // 2
    j = i + 1 + (flat - start)
    keep = np.abs(H[i] - H[j]) <= beta
    i, j = i[keep], j[keep]
    keep = np.linalg.norm(X[i] - X[j], axis=1) > min_distance
    i, j = i[keep], j[keep]
    m, d = _bisector_planes(X[i], X[j])
    mirrored = N[i] - 2.0 * np.einsum("ij,ij->i", N[i], m)[:, None] * m
    keep = np.einsum("ij,ij->i", mirrored, N[j]) > cos_min
    m, d = m[keep], d[keep]
    if len(m) == 0:
        return np.zeros((0, 3)), np.zeros(0), np.zeros(0, int)
    flip = m[:, 2] < 0
    m[flip] *= -1.0
    d[flip] *= -1.0
    grid = _hemisphere_directions(directions)
    _, cell_dir = cKDTree(grid).query(m, workers=1)
    cell_off = np.round(d / offset_bin).astype(np.int64)
    cell = cell_dir.astype(np.int64) * 1_000_003 + cell_off
    _, inverse, counts = np.unique(cell, return_inverse=True, return_counts=True)
    best = np.argsort(-counts, kind="stable")[: 4 * top]
    normals = np.empty((len(best), 3))
    offsets = np.empty(len(best))
    for r, c in enumerate(best):
        members = inverse == c
        mean = m[members].mean(axis=0)
        normals[r] = mean / np.linalg.norm(mean)
        offsets[r] = d[members].mean()
    keep, _ = merge_planes(normals, offsets, counts[best].astype(float), 5.0, 2.0 * offset_bin)
    keep = keep[:top]
    return normals[keep], offsets[keep], counts[best][keep]


def plane_support(extreme_points, n, d):
    """Plane support of Eq. 8: ``min(|max dist|, |min dist|)`` over the mesh.

    ``extreme_points`` may be the convex-hull vertices of the mesh: a linear
    function reaches its extremes there.
    """
    dist = extreme_points @ n + d
    return float(min(abs(dist.max()), abs(dist.min())))


@dataclasses.dataclass
class VotingSamples:
    """Voting samples: positions, unit normals and feature values (normalised frame)."""

    X: np.ndarray
    N: np.ndarray
    H: np.ndarray
    spacing: float = 1.0

    def __post_init__(self):
        self.tree = cKDTree(self.X)

    def thinned(self, factor):
        """One sample per cell of a grid ``factor`` spacings wide (spacing scaled to match)."""
        cell = np.floor(self.X / (factor * self.spacing)).astype(np.int64)
        _, first = np.unique(cell, axis=0, return_index=True)
        first = np.sort(first)
        return VotingSamples(self.X[first], self.N[first], self.H[first], self.spacing * factor)


def _orientation_cos_min(params):
    if params.orientation_test == "angle":
        return math.cos(params.alpha)
    return 1.0 - params.alpha


def _pair_weights(samples, n, q, r, dist, lateral_sq, params, cos_min):
    """Apply the rejection tests to pairs (q, r) and return their weights (0 if rejected).

    ``lateral_sq`` is the squared offset of ``r`` from ``q`` across the plane
    normal (equal to that of ``r`` from the reflection of ``q``).
    """
    a = dist[q]
    b = dist[r]
    # 1. both sides of the plane
    ok = np.sign(a) != np.sign(b)
    # 2. coherence on plane distance
    dd = np.abs(a) - np.abs(b)
    ok &= np.abs(dd) <= params.theta
    # 3. orientation to plane: |<n, (q - r)/|q - r|>| from the components
    along = a - b
    c = np.abs(along) / np.maximum(np.sqrt(along**2 + lateral_sq), 1e-300)
    ok &= c >= cos_min
    # 4. consistency of normals: reject if both normals point the same way along n
    ok &= np.sign(samples.N[q] @ n) != np.sign(samples.N[r] @ n)
    # 5. geometric similarity
    dH = samples.H[q] - samples.H[r]
    ok &= np.abs(dH) <= params.rho
    w_s = np.exp(-(dH**2))
    if params.weights == "paper":
        w_d = np.exp(-(dd**2))
        w_n = np.exp(-((c - 1.0) ** 2))
    else:
        # "mirror": the Gaussians measure how far r is from the reflection of
        # q, in units of the sample spacing, along and across the normal.
        sigma = samples.spacing
        ok &= dd**2 + lateral_sq <= (params.mirror_radius * sigma) ** 2
        w_d = np.exp(-((dd / sigma) ** 2))
        w_n = np.exp(-lateral_sq / sigma**2)
    return np.where(ok, w_d * w_n * w_s, 0.0)


def _lateral_sq(samples, n, q, r, dist):
    seg = samples.X[q] - samples.X[r]
    along = dist[q] - dist[r]
    return np.maximum(np.einsum("ij,ij->i", seg, seg) - along**2, 0.0)


def _query_radius(a, params, samples, cos_min, support):
    """Radius around the reflection of q that contains every r passing the tests."""
    if params.weights == "mirror":
        return np.full(len(a), params.mirror_radius * samples.spacing)
    if cos_min <= 0:
        return np.full(len(a), 2.0 * support + params.theta)
    tan_max = math.sqrt(max(0.0, 1.0 - cos_min**2)) / cos_min
    return np.sqrt(params.theta**2 + ((2 * a + params.theta) * tan_max) ** 2)


def vote(samples, extreme_points, n, d, params):
    """Accumulated weight of one candidate plane (Eq. 9), without enumerating all pairs.

    A pair can pass the tests only if ``r`` lies near the reflection ``q'`` of
    ``q``: its distance to the plane differs by at most ``theta`` and its
    lateral offset is at most ``(2|a| + theta) tan(phi_max)`` where ``a`` is
    ``q``'s distance to the plane and ``phi_max`` the largest angle the
    orientation test allows.  A ball query around ``q'`` with that radius on
    a k-d tree of the samples therefore finds every pair that passes, and the
    tests are then applied exactly: the sum equals :func:`vote_brute_force`.

    Parameters
    ----------
    samples : VotingSamples
    extreme_points : (h, 3) float
        Points whose extremes along ``n`` equal the mesh's (hull vertices).
    n : (3,) float
        Unit plane normal.
    d : float
    params : DetectorParams

    Returns
    -------
    weight : float
    support : float
    """
    support = plane_support(extreme_points, n, d)
    return _vote_core(samples, n, samples.X @ n + d, support, params), support


def _vote_core(samples, n, dist, support, params):
    # The support's bounding planes pass through extreme vertices; samples
    # within half a spacing of them count as inside (see docs/algorithm.md).
    inside = np.abs(dist) < support + 0.5 * samples.spacing
    pos = np.flatnonzero(inside & (dist > 0))
    if len(pos) == 0:
        return 0.0
    cos_min = _orientation_cos_min(params)
    a = dist[pos]
    radius = _query_radius(a, params, samples, cos_min, support) * (1 + 1e-9) + 1e-12
    reflected = samples.X[pos] - 2.0 * a[:, None] * n[None, :]
    if params.weights == "mirror":
        # one radius for all: a tree-to-tree query runs entirely in C
        # one radius for all: a tree-to-tree query runs entirely in C
        found = cKDTree(reflected).sparse_distance_matrix(samples.tree, radius[0], output_type="ndarray")
        q, r, gap = pos[found["i"]], found["j"].astype(np.int64), found["v"]
    else:
        hits = samples.tree.query_ball_point(reflected, radius, return_sorted=False)
        counts = np.fromiter((len(h) for h in hits), dtype=np.int64, count=len(hits))
        if counts.sum() == 0:
            return 0.0
        r = np.concatenate([np.asarray(h, dtype=np.int64) for h in hits if len(h)])
        q = np.repeat(pos, counts)
        gap = None
    keep = inside[r] & (dist[r] < 0)
    q, r = q[keep], r[keep]
    if len(q) == 0:
        return 0.0
    if gap is None:
        lateral_sq = _lateral_sq(samples, n, q, r, dist)
    else:
        # |r - q'|^2 = dd^2 + lateral^2, and dd = (r - q') . n
        dd = dist[q] + dist[r]
        lateral_sq = np.maximum(gap[keep] ** 2 - dd**2, 0.0)
    return float(_pair_weights(samples, n, q, r, dist, lateral_sq, params, cos_min).sum())


def vote_brute_force(samples, extreme_points, n, d, params):
    """The paper's vote: every unordered pair of samples inside the support is tested.

    Quadratic in the number of samples; kept as the reference that
    :func:`vote` is tested against.
    """
    support = plane_support(extreme_points, n, d)
    dist = samples.X @ n + d
    idx = np.flatnonzero(np.abs(dist) < support + 0.5 * samples.spacing)
    q, r = np.triu_indices(len(idx), k=1)
    q, r = idx[q], idx[r]
    if len(q) == 0:
        return 0.0, support
    cos_min = _orientation_cos_min(params)
    lateral_sq = _lateral_sq(samples, n, q, r, dist)
    return float(_pair_weights(samples, n, q, r, dist, lateral_sq, params, cos_min).sum()), support


def merge_planes(normals, offsets, weights, angle_deg, offset_tol):
    """Greedy merge of near-duplicate planes, heaviest first.

    Returns
    -------
    keep : list of int
        Index of the representative of each group (by decreasing weight).
    group_size : list of int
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


def _refine(registration, n0, d0, params, registered=False):
    """Refined plane, or the voted one when refinement is off, diverges or does not help.

    ``registered``: ``(n0, d0)`` comes from a coarse registration already, so
    the refinement takes ``polish_iterations`` instead of ``refine_iterations``.
    """
    n1, d1, refined = n0, d0, False
    if params.refine:
        iterations = params.polish_iterations if registered else params.refine_iterations
        n_r, d_r = registration.refine(n0, d0, iterations, scale_start=params.refine_scale_start)
        moved = plane_offset_error(n_r, d_r, n0, d0, np.zeros(3))
        if plane_angle_deg(n_r, n0) <= params.max_refine_angle and moved <= params.max_refine_offset:
            # accept when it maps at least as much surface onto the surface
            # (the mean error alone grows on partial meshes)
            if registration.mirror_error(n_r, d_r)[1] >= registration.mirror_error(n0, d0)[1]:
                n1, d1, refined = n_r, d_r, True
    if np.dot(n1, n0) < 0:
        n1, d1 = -n1, -d1  # keep the voted orientation (i < j)
    return n1, d1, refined


class MirrorRegistration:
    """Robust mirror registration: refine a plane so the surface maps onto itself.

    Minimises the Tukey-weighted point-to-plane distance between reflected
    surface samples and their nearest samples on the surface over the plane's
    three degrees of freedom (Gauss-Newton, coarse to fine).  Reflected
    samples that land where the surface is missing get zero weight, so partial
    meshes are handled.

    Parameters
    ----------
    P : (k, 3) float
        Surface samples.
    N : (k, 3) float
        Their unit outward normals.
    hull_points : (h, 3) float, optional
        Points whose convex hull bounds the object (for the consistency
        score of :meth:`score`).
    hull_margin : float
        The hull is shrunk by about this much (the points' units).

    Attributes
    ----------
    score_rows : (r,) int or None
        When set, :meth:`score` reflects and counts only these samples (the
        detector sets the non-rotational samples of a body of revolution).
    """

    def __init__(self, P, N, hull_points=None, hull_margin=0.01):
        self.P = np.asarray(P, float)
        self.N = np.asarray(N, float)
        self.tree = cKDTree(self.P)
        self.score_rows = None
        self.hull = None
        if hull_points is not None:
            # the hull shrunk by about hull_margin: its points moved toward the centroid
            X = np.asarray(hull_points, float)
            c = X.mean(axis=0)
            r = np.linalg.norm(X - c, axis=1)
            shrunk = c + (X - c) * np.clip(1.0 - hull_margin / np.maximum(r, 1e-300), 0.0, 1.0)[:, None]
            try:
                self.hull = Delaunay(shrunk)
            except Exception:  # flat or degenerate: no hull test
                self.hull = None

    def residuals(self, n, d, rows=None, bound=np.inf):
        """Reflected samples (``rows`` of them, default all), their normals, nearest-sample distances and indices.

        With a finite ``bound``, samples with no sample nearer than it get
        distance ``inf`` and index 0 (the k-d tree then prunes: faster).
        """
        P, N = (self.P, self.N) if rows is None else (self.P[rows], self.N[rows])
        Pr = reflect_points(P, n, d)
        Nr = reflect_points(N, n, 0.0)  # a direction: the plane through the origin
        dist, idx = self.tree.query(Pr, workers=query_workers(), distance_upper_bound=bound)
        if np.isfinite(bound):
            idx = np.where(idx < len(self.P), idx, 0)
        return Pr, Nr, dist, idx

    def mirror_error(self, n, d, inlier_distance=0.01):
        """Mean distance of reflected samples to the samples, and the inlier share.

        A sample is an inlier when its reflection lies within
        ``inlier_distance`` of a sample whose normal agrees (cos > 0.5): the
        inlier share is the part of the surface that the plane maps onto the
        surface, a global measure of the symmetry.
        """
        _, dist, _, inlier = self._inliers(n, d, inlier_distance)
        return float(dist.mean()), float(inlier.mean())

    def _inliers(self, n, d, inlier_distance, rows=None, bound=np.inf):
        """Reflected samples, their nearest-sample distances (``inf`` beyond ``bound``) and indices, and the inlier mask."""
        Pr, Nr, dist, idx = self.residuals(n, d, rows, bound)
        return Pr, dist, idx, (dist < inlier_distance) & (np.einsum("ij,ij->i", Nr, self.N[idx]) > 0.5)

    def score(self, n, d, kind="consistency", inlier_distance=0.01, power=0.5, weighting="count"):
        """Mirror score of a plane, higher is better.

        ``"overlap"``: the inlier share of :meth:`mirror_error`.
        ``"consistency"``: ``overlap / checkable**power`` (``power`` 0.5: the
        square root), where a
        sample is *checkable* when it is an inlier or its reflection lies
        inside the convex hull of ``hull_points`` (shrunk by ``hull_margin``):
        a reflection that leaves the hull lands where the surface may be
        missing, so it neither confirms nor refutes the plane.  The ratio
        alone would favour planes that shave off a small self-similar tip;
        the geometric mean with the overlap keeps the amount of evidence.
        Without ``hull_points`` it is the overlap.  ``weighting``:
        ``"count"``, each inlier counts 1 in the overlap; ``"tukey"``, it
        counts ``(1 - (r / inlier_distance)**2)**2``, ``r`` the distance of
        its reflection to the matched sample's tangent plane (0 beyond).
        When ``score_rows`` is
        set (indices of samples), only those samples are reflected and
        counted; they are still matched against all samples.
        """
        if kind not in ("overlap", "consistency"):
            raise ValueError(f"unknown mirror score {kind!r}: use 'overlap' or 'consistency'")
        if weighting not in ("count", "tukey"):
            raise ValueError(f"unknown score weighting {weighting!r}: use 'count' or 'tukey'")
        Pr, _, idx, inlier = self._inliers(n, d, inlier_distance, self.score_rows, bound=inlier_distance)
        if weighting == "count":
            overlap = float(inlier.mean())
        else:
            # Tukey's biweight of the distance to the matched sample's tangent
            # plane: a close match is better evidence than a loose one
            u = np.einsum("ij,ij->i", Pr - self.P[idx], self.N[idx]) / inlier_distance
            overlap = float(np.where(inlier & (np.abs(u) < 1.0), (1.0 - u**2) ** 2, 0.0).mean())
        if kind == "overlap" or self.hull is None:
            return overlap
        inside = inlier.copy()
        inside[~inlier] = self.hull.find_simplex(Pr[~inlier]) >= 0
        checkable = float(inside.mean())
        # power 0.5: the geometric mean of the overlap and of the share of
        # checkable samples that are confirmed
        return overlap / checkable**power if checkable > 0 else 0.0

    def refine(self, n, d, iterations=30, scale_start=0.05, scale_end=0.004):
        """Refined ``(n, d)``; lengths are in the samples' units."""
        n = np.asarray(n, float) / np.linalg.norm(n)
        d = float(d)
        for k in range(iterations):
            c = scale_start * (scale_end / scale_start) ** (k / max(iterations - 1, 1))
            # matches at 3 c or beyond get zero weight: the query need not find them
            Pr, Nr, dist, idx = self.residuals(n, d, bound=3 * c)
            Ny = self.N[idx]
            res = np.einsum("ij,ij->i", Pr - self.P[idx], Ny)
            normal_ok = np.einsum("ij,ij->i", Nr, Ny) > 0.5
            u = res / c
            w = np.where((np.abs(u) < 1) & normal_ok & (dist < 3 * c), (1 - u**2) ** 2, 0.0)
            if np.count_nonzero(w) < 12:
                break
            t1 = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
            t1 /= np.linalg.norm(t1)
            t2 = np.cross(n, t1)
            s = self.P @ n + d
            J = np.empty((len(res), 3))
            for col, t in enumerate((t1, t2)):
                dP = -2.0 * (self.P @ t)[:, None] * n[None, :] - 2.0 * s[:, None] * t[None, :]
                J[:, col] = np.einsum("ij,ij->i", dP, Ny)
            J[:, 2] = -2.0 * (Ny @ n)
            A = J.T @ (w[:, None] * J)
            g = J.T @ (w * res)
            try:
                step = -np.linalg.solve(A + 1e-9 * np.trace(A) * np.eye(3), g)
            except np.linalg.LinAlgError:
                break
            n = n + step[0] * t1 + step[1] * t2
            n /= np.linalg.norm(n)
            d = d + step[2]
            if np.linalg.norm(step) < 1e-7:
                break
        return n, d


# --------------------------------------------------------------------------
# bodies of revolution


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


def _body_of_revolution(registration, params):
    """Axis, share of rotational samples and, for a body of revolution, the indices of the decisive (non-rotational) samples."""
    P, N = registration.P, registration.N
    out = {"share": 0.0, "decisive": None}
    if len(P) < 100:
        return out
    direction, point, _ = revolution_axis(P, N)
    rotational = rotational_samples(P, N, registration.tree, direction, point)
    out["share"] = float(rotational.mean())
    decisive = np.flatnonzero(~rotational)
    # a complete surface of revolution (nothing decisive) has every axial plane
    # as a symmetry: the ordinary score then picks one
    if out["share"] >= params.revolution_share and len(decisive) >= 0.02 * len(P):
        out.update(direction=direction, point=point, decisive=decisive)
    return out


# --------------------------------------------------------------------------
# the detector


def _flatness(Vn):
    centered = Vn - Vn.mean(axis=0)
    sv = np.linalg.svd(centered, compute_uv=False, full_matrices=False)
    return float(sv[-1] / max(sv[0], 1e-300))


def _proxy(Vn, Fn, target):
    if len(Vn) <= target:
        return Vn, Fn
    import fast_simplification

    Vp, Fp = fast_simplification.simplify(
        Vn.astype(np.float32), Fn.astype(np.int32), target_reduction=1.0 - target / len(Vn)
    )
    return _mesh.clean(Vp.astype(np.float64), Fp.astype(np.int64))


def _voted_candidates(Vn, Fn, params, stats, timings):
    """Steps 1-4 on the normalised mesh: spectrum, keypoints, candidates, votes.

    Returns the reason (str) when no candidate can be voted, else a
    namespace with the proxy's vertices ``Vp``, the keypoint indices ``kp``,
    the candidates ``normals, offsets, pairs`` (the first ``n_keypoint`` from
    keypoint pairs, the rest from sample pairs with ``pairs = (-1, -1)``),
    their ``weights`` and ``supports``, the voting ``samples`` and the hull
    points ``extreme``.
    """
    # ---- spectrum and feature on the (proxy) mesh
    t0 = time.perf_counter()
    Vp, Fp = _proxy(Vn, Fn, params.proxy_vertices)
    stats["proxy_vertices"] = int(len(Vp))
    L, M = _spectral.laplacian(Vp, Fp)
    evals, evecs = _spectral.eigenpairs(L, M, params.n_eigen)
    stats["eigenpairs"] = int(len(evals))
    t = params.t_factor * _mesh.surface_area(Vp, Fp)
    H = _spectral.heat_accumulation(evals, evecs, t)
    if not np.all(np.isfinite(H)) or H.max() <= 0:
        return "the heat-accumulation feature could not be computed (degenerate spectrum)"
    H = H / H.max()
    timings["spectrum"] = time.perf_counter() - t0

    # ---- keypoints and curvature
    t0 = time.perf_counter()
    k1, k2 = _curvature.principal_curvatures(Vp, Fp, params.curvature_rings)
    mean_curv = 0.5 * (k1 + k2)
    areas = _mesh.vertex_areas(Vp, Fp)
    mc_mean = float(np.average(mean_curv, weights=areas))
    mc_spread = float(np.sqrt(np.average((mean_curv - mc_mean) ** 2, weights=areas)))
    if mc_mean > 0 and mc_spread < 0.1 * mc_mean:
        return (
            "featureless surface: its curvature is nearly constant (a sphere-like shape, "
            f"spread {mc_spread / mc_mean:.1%} of the mean), so no plane is distinguished"
        )
    kp = keypoints(H, Fp, params.keypoint_rings)
    stats["keypoints"] = int(len(kp))
    if len(kp) < 2:
        return f"featureless surface: {len(kp)} keypoint(s) (local maxima of H), at least 2 are needed"
    normals, offsets, pairs = candidate_planes(Vp[kp], H[kp], params.beta)
    stats["candidates"] = int(len(normals))
    if len(normals) == 0:
        return f"no keypoint pair has similar features (|dH| <= beta = {params.beta})"
    vnorm = _mesh.vertex_normals(Vp, Fp)
    sample_mask = mean_curv > params.delta
    stats["voting_samples"] = int(sample_mask.sum())
    if sample_mask.sum() < 2:
        return f"no voting samples: no vertex has mean curvature above delta = {params.delta}"
    E = _mesh.edges_unique(Fp)
    spacing = float(np.linalg.norm(Vp[E[:, 0]] - Vp[E[:, 1]], axis=1).mean())
    samples = VotingSamples(Vp[sample_mask], vnorm[sample_mask], H[sample_mask], spacing)
    try:
        extreme = Vn[ConvexHull(Vn).vertices]
    except Exception:  # a degenerate hull: fall back to all vertices
        extreme = Vn
    timings["keypoints"] = time.perf_counter() - t0

    # ---- voting
    t0 = time.perf_counter()
    weights = np.zeros(len(normals))
    supports = np.zeros(len(normals))
    exact = np.arange(len(normals))
    if params.screen_stride > 1 and len(normals) > params.screen_keep:
        # Screening: estimate every vote from a fixed subset of the samples and
        # vote exactly only for candidates near the top; the others keep their
        # estimate (never reported).
        coarse = samples.thinned(params.screen_stride)
        for lo in range(0, len(normals), 256):
            block = slice(lo, lo + 256)
            dist_block = coarse.X @ normals[block].T + offsets[block]
            ext = extreme @ normals[block].T + offsets[block]
            supports[block] = np.minimum(np.abs(ext.max(axis=0)), np.abs(ext.min(axis=0)))
            for k, c in enumerate(range(lo, min(lo + 256, len(normals)))):
                weights[c] = _vote_core(coarse, normals[c], dist_block[:, k], supports[c], params)
        order = np.argsort(-weights)
        near_top = np.flatnonzero(weights >= params.screen_ratio * weights.max())
        exact = np.union1d(order[: params.screen_keep], near_top)
        stats["screened_candidates"] = int(len(exact))
    for c in exact:
        weights[c], supports[c] = vote(samples, extreme, normals[c], offsets[c], params)
    n_keypoint = len(normals)
    if params.pair_candidates > 0:
        pn, pd, _ = pair_candidate_planes(samples, params.beta, math.cos(math.radians(params.pair_normal_angle)), params.pair_candidates)
        pw, ps = np.zeros(len(pn)), np.zeros(len(pn))
        for c in range(len(pn)):
            if params.rescore > 0:
                # re-scoring ranks them by mirror score, not by vote: only the support now,
                # the vote of a reported one later
                ps[c] = plane_support(extreme, pn[c], pd[c])
            else:
                pw[c], ps[c] = vote(samples, extreme, pn[c], pd[c], params)
        normals, offsets = np.concatenate([normals, pn]), np.concatenate([offsets, pd])
        weights, supports = np.concatenate([weights, pw]), np.concatenate([supports, ps])
        pairs = np.concatenate([pairs, np.full((len(pn), 2), -1, dtype=pairs.dtype)])
        stats["pair_candidates"] = len(pn)
    timings["voting"] = time.perf_counter() - t0
    if weights.max() <= 0:
        return "no candidate plane received a vote"

    return types.SimpleNamespace(
        Vp=Vp, kp=kp, normals=normals, offsets=offsets, pairs=pairs,
        weights=weights, supports=supports, samples=samples, extreme=extreme, n_keypoint=n_keypoint,
    )


def detect_symmetry(V, F, rule="best", params=None, source="<array>"):
    """Detect approximate reflective symmetry planes.

    Parameters
    ----------
    V : (n, 3) float
        Vertices.
    F : (m, 3) int
        Triangles.
    rule : {"best", "all"}
        ``best``: the plane with the highest weight; ``all``: every plane with
        weight ``>= params.all_ratio x`` the maximum.
    params : DetectorParams, optional
    source : str
        Name used in error messages.

    Returns
    -------
    SymmetryResult
        ``planes`` in the input's coordinates, heaviest first; when none is
        found, ``planes`` is empty and ``reason`` says why.

    Raises
    ------
    MeshError
        Invalid arrays.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(1.0, 1.6, 2.3)).subdivide().subdivide().subdivide()
    >>> planes = detect_symmetry(box.vertices, box.faces, rule="all").planes
    >>> sorted(np.round(np.abs(p.normal), 3).tolist() for p in planes), [round(abs(p.offset), 3) for p in planes]
    ([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]], [0.0, 0.0, 0.0])
    """
    if rule not in ("best", "all"):
        raise ValueError("rule must be 'best' or 'all'")
    params = params or DetectorParams()
    V, F = _mesh.validate(V, F, source)
    timings = {}
    t_start = time.perf_counter()
    stats = {"vertices": int(len(V)), "faces": int(len(F))}
    param_dict = dataclasses.asdict(params)
    param_dict["rule"] = rule

    def nothing(reason):
        timings["total"] = time.perf_counter() - t_start
        return SymmetryResult([], reason, timings, stats, param_dict)

    lo, hi = V.min(axis=0), V.max(axis=0)
    center = 0.5 * (lo + hi)
    scale = float(np.linalg.norm(hi - lo))
    if scale <= 0:
        return nothing("degenerate mesh: all vertices coincide")
    Vn = (V - center) / scale
    flat = _flatness(Vn)
    if flat < 1e-6:
        return nothing(f"flat mesh: it has no thickness (relative thickness {flat:.1e}), so it has no 3D features to match")
    Fn = F
    if _mesh.signed_volume(Vn, Fn) < 0:
        Fn = _mesh.flip_winding(Fn)  # outward normals: convex = positive curvature

    cand = _voted_candidates(Vn, Fn, params, stats, timings)
    if isinstance(cand, str):
        timings.setdefault("refinement", 0.0)
        return nothing(cand)
    Vp, kp, pairs, samples, extreme = cand.Vp, cand.kp, cand.pairs, cand.samples, cand.extreme
    normals, offsets, weights, supports = cand.normals, cand.offsets, cand.weights, cand.supports

    # ---- selection, refinement on the full mesh
    t0 = time.perf_counter()
    P, Np, sample_face = _mesh.sample_surface(Vn, Fn, params.refine_samples, seed=0)
    registered = np.ones(len(P), bool)  # samples the registration uses
    source = np.ones(len(P), bool)  # samples the score reflects
    if params.rescore > 0 and params.ignore_caps != "off":
        flat = _mesh.flat_regions(Vn, Fn)[sample_face]
        dome = _mesh.spherical_regions(Vn, Fn)[sample_face]
        cap = flat | dome
        stats["cap_share"] = float(cap.mean())
        if 0 < cap.mean() <= params.cap_max_share:
            # a cut's cap, a flat face, a dome: mapped onto itself by a whole
            # family of planes (and a cap is not original surface), it neither
            # confirms nor refutes a plane
            if params.ignore_caps == "all":
                registered = ~cap
            elif params.ignore_caps == "mixed":
                registered, source = ~flat, ~dome
            else:
                source = ~cap
    full_samples = (P, Np)
    P, Np, source = P[registered], Np[registered], source[registered]
    registration = MirrorRegistration(P, Np, hull_points=extreme)

    def mirror_score(n, d):
        return registration.score(n, d, params.score, params.score_inlier_distance, params.score_power, params.score_weighting)

    starts = {}
    if params.rescore > 0:
        # Improvement beyond the paper: a pool of the heaviest distinct
        # keypoint candidates, the sample-pair candidates and the multi-start
        # planes is screened by the mirror score of coarsely registered
        # planes; the best ``rescore`` distinct ones are refined and the
        # selection rule is applied to their mirror score (a local symmetry,
        # such as the mid-plane of a thin ear or of a flat cut, can out-vote
        # the global one on a cut mesh; docs/algorithm.md §5).
        n_kp = cand.n_keypoint
        kp_voted = np.flatnonzero(weights[:n_kp] > 0)
        keep, _ = merge_planes(normals[kp_voted], offsets[kp_voted], weights[kp_voted], params.merge_angle, params.merge_offset)
        pool = np.concatenate([kp_voted[keep][: params.rescore_pool], np.arange(n_kp, len(normals))]).astype(int)
        revolution = None
        if params.revolution:
            # the axis is fitted to all samples, caps included (a pot's base is rotational)
            revolution = _body_of_revolution(registration if registered.all() else MirrorRegistration(*full_samples), params)
        if revolution is not None:
            stats["revolution_share"] = revolution["share"]
            if revolution["decisive"] is not None:
                # a body of revolution: every plane through its axis maps the
                # rotational part onto itself, so only the other samples decide
                stats["revolution_axis"] = {"direction": revolution["direction"].tolist(), "point": (revolution["point"] * scale + center).tolist()}
                decisive = np.zeros(len(registered), bool)
                decisive[revolution["decisive"]] = True
                registration.score_rows = np.flatnonzero(decisive[registered])
        if not source.all():
            rows = np.arange(len(P)) if registration.score_rows is None else registration.score_rows
            registration.score_rows = rows[source[rows]]
        if params.multistart > 0:
            coarse = MirrorRegistration(P[::8], Np[::8])
            centroid = P.mean(axis=0)
            found_n, found_d = [], []
            for n0 in _hemisphere_directions(params.multistart):
                n1, d1 = coarse.refine(n0, -float(n0 @ centroid), params.multistart_iterations, scale_start=params.refine_scale_start)
                found_n.append(n1)
                found_d.append(d1)
            first = len(normals)
            normals = np.concatenate([normals, found_n])
            offsets = np.concatenate([offsets, found_d])
            weights = np.concatenate([weights, np.zeros(len(found_n))])
            supports = np.concatenate([supports, [plane_support(extreme, n, d) for n, d in zip(found_n, found_d)]])
            pairs = np.concatenate([pairs, np.full((len(found_n), 2), -2, dtype=pairs.dtype)])
            for c in range(first, len(normals)):
                starts[c] = (normals[c], offsets[c])
            pool = np.concatenate([pool, np.arange(first, len(normals))])
        if len(pool) > params.rescore:
            if params.screen_refine > 0:
                coarse = MirrorRegistration(P[::4], Np[::4])
                for c in pool:
                    if c in starts:
                        continue
                    starts[c] = coarse.refine(normals[c], offsets[c], params.screen_refine, scale_start=params.refine_scale_start)
            planes = [starts.get(c, (normals[c], offsets[c])) for c in pool]
            screen = np.array([mirror_score(n, d) for n, d in planes])
            if starts:
                # coarse registration makes candidates converge onto one
                # another: keep the best of each group, so the refined ones differ
                distinct, _ = merge_planes(np.array([n for n, _ in planes]), np.array([d for _, d in planes]), screen, params.merge_angle, params.merge_offset)
                pool, screen = pool[distinct], screen[distinct]
            pool = pool[np.argsort(-screen, kind="stable")[: params.rescore]]
    else:
        wmax = weights.max()
        pool = np.flatnonzero(weights >= params.all_ratio * wmax) if rule == "all" else np.array([np.argmax(weights)])
        keep, _ = merge_planes(normals[pool], offsets[pool], weights[pool], params.merge_angle, params.merge_offset)
        pool = pool[keep]
    found = []
    for c in pool:
        n1, d1, refined = _refine(registration, *starts.get(c, (normals[c], offsets[c])), params, registered=c in starts)
        err, overlap = registration.mirror_error(n1, d1)
        final_weight = vote(samples, extreme, n1, d1, params)[0] if params.rescore > 0 else weights[c]
        score = mirror_score(n1, d1) if params.rescore > 0 else final_weight
        found.append({"c": int(c), "n": n1, "d": d1, "refined": refined, "weight": float(final_weight), "score": float(score), "error": err, "overlap": overlap})
    # refined planes may converge onto one another: merge, then apply the rule
    fw = np.array([f["score"] for f in found])
    keep, sizes = merge_planes(np.array([f["n"] for f in found]), np.array([f["d"] for f in found]), fw, params.merge_angle, params.merge_offset)
    found = [dict(found[k], merged=s) for k, s in zip(keep, sizes)]
    top = max(f["score"] for f in found)
    found = [f for f in found if f["score"] >= params.all_ratio * top] if rule == "all" else [max(found, key=lambda f: f["score"])]
    found.sort(key=lambda f: -f["score"])
    timings["refinement"] = time.perf_counter() - t0
    if top <= 0:
        return nothing("no refined plane received a vote")

    # keypoints mapped back to the full mesh
    full_tree = cKDTree(Vn)
    planes = []
    for f in found:
        c = f["c"]
        i, j = pairs[c]
        from_keypoints = i >= 0
        if from_keypoints:
            _, vid = full_tree.query(Vp[kp[[i, j]]])
        n_in, d_in = _to_input_frame(f["n"], f["d"], center, scale)
        nv, dv = _to_input_frame(normals[c], offsets[c], center, scale)
        if not from_keypoints and params.rescore > 0:
            weights[c] = vote(samples, extreme, normals[c], offsets[c], params)[0]
        planes.append(
            SymmetryPlane(
                normal=n_in.tolist(),
                offset=d_in,
                weight=f["weight"],
                support=float(supports[c] * scale),
                keypoints=V[vid].tolist() if from_keypoints else [],
                voted_normal=nv.tolist(),
                voted_offset=dv,
                voted_weight=float(weights[c]),
                refined=bool(f["refined"]),
                mirror_error=f["error"],
                inlier_fraction=f["overlap"],
                merged=int(f["merged"]),
                score=f["score"] if params.rescore > 0 else float("nan"),
                source="keypoints" if from_keypoints else ("sample-pairs" if i == -1 else "multi-start"),
            )
        )
    planes.sort(key=lambda p: -p.weight)
    timings["total"] = time.perf_counter() - t_start
    return SymmetryResult(planes, None, timings, stats, param_dict)
