"""Steps 2-3 of the detector: keypoints and candidate planes, from keypoint pairs and beyond.

The paper's candidates are bisectors of keypoint pairs with similar ``H``
(:func:`keypoints`, :func:`candidate_planes`).  Beyond the paper, pairs of
samples whose normals mirror each other vote in a Hough grid
(:func:`pair_candidate_planes`), and planes registered from fixed directions
join them (:func:`multistart_planes`); ``docs/algorithm.md`` §3 has the
measurements.  :class:`Candidates` holds them all with their votes.
"""
import dataclasses
import functools

import numpy as np

from .. import mesh as _mesh
from .. import planes as _planes
from .kernels import pair_planes
from .nearest import NearestSamples

#: ``Candidates.pairs`` of a sample-pair candidate and of a multi-start plane
#: (keypoint candidates hold the indices of their two keypoints).
SAMPLE_PAIR = -1
MULTI_START = -2

#: A keypoint exceeds its neighbours' ``H`` by more than this share of ``max H``.
KEYPOINT_MARGIN = 1e-9

#: A multi-start plane's offset is searched this far (diagonals) either side
#: of the centroid, by the mirror support at this Tukey scale (diagonals): a
#: 40 % break moves the centroid up to 0.11 off the plane, and a scale near
#: the narrow registration's tells the offsets apart.
MULTISTART_OFFSET_SPAN = 0.2
MULTISTART_OFFSET_SCALE = 0.03

#: Sample-pair cells closer than this (degrees) and two offset cells are one plane.
PAIR_MERGE_ANGLE = 5.0


@dataclasses.dataclass
class Candidates:
    """Candidate planes in the normalised frame and what voted for them.

    Attributes
    ----------
    normals : (c, 3) float
    offsets : (c,) float
    weights : (c,) float
        Votes (Eq. 9); 0 where not voted (yet).
    supports : (c,) float
        Plane supports (Eq. 8).
    pairs : (c, 2) int
        Indices into ``keypoint_points`` of the generating keypoints, or
        ``(SAMPLE_PAIR, SAMPLE_PAIR)`` / ``(MULTI_START, MULTI_START)``.
    keypoint_points : (k, 3) float
        Keypoint positions on the proxy mesh.
    n_keypoint : int
        The first ``n_keypoint`` candidates come from keypoint pairs (copies
        appended by :meth:`copy_rows` keep their pairs: :meth:`source`).
    extreme_points : (h, 3) float
        Hull vertices of the normalised mesh: the plane support (Eq. 8) and
        the consistency score's hull come from them.
    """

    normals: np.ndarray
    offsets: np.ndarray
    weights: np.ndarray
    supports: np.ndarray
    pairs: np.ndarray
    keypoint_points: np.ndarray
    n_keypoint: int
    extreme_points: np.ndarray

    def extend(self, normals, offsets, weights, supports, marker):
        """Append candidates of another generator (``marker``: SAMPLE_PAIR or MULTI_START); returns their indices."""
        first = len(self.normals)
        self.normals = np.concatenate([self.normals, normals])
        self.offsets = np.concatenate([self.offsets, offsets])
        self.weights = np.concatenate([self.weights, weights])
        self.supports = np.concatenate([self.supports, supports])
        self.pairs = np.concatenate([self.pairs, np.full((len(normals), 2), marker, dtype=self.pairs.dtype)])
        return np.arange(first, len(self.normals))

    def copy_rows(self, indices):
        """Append copies of candidates ``indices`` (same plane, vote and source); returns the copies' indices."""
        indices = np.asarray(indices, int)
        first = len(self.normals)
        for name in ("normals", "offsets", "weights", "supports", "pairs"):
            rows = getattr(self, name)
            setattr(self, name, np.concatenate([rows, rows[indices]]))
        return np.arange(first, len(self.normals))

    def source(self, c):
        """``"keypoints"``, ``"sample-pairs"`` or ``"multi-start"``."""
        i = self.pairs[c, 0]
        return "keypoints" if i >= 0 else ("sample-pairs" if i == SAMPLE_PAIR else "multi-start")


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
    # a maximum by less than the eigensolver's precision is no feature (flat
    # H on small separate pieces): it would come and go with rounding
    margin = KEYPOINT_MARGIN * float(np.abs(H).max(initial=0.0))
    idx = np.flatnonzero((H > neighbour_max + margin) & has_neighbour)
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
    normals, offsets = _planes.bisector_planes(S[i], S[j])
    return normals, offsets, np.stack([i, j], axis=1)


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
    m, d = pair_planes(X, N, H, i, j, beta, min_distance, cos_min)
    if len(m) == 0:
        return np.zeros((0, 3)), np.zeros(0), np.zeros(0, int)
    flip = m[:, 2] < 0
    m[flip] *= -1.0
    d[flip] *= -1.0
    _, cell_dir = _direction_lattice(directions).query(m)
    cell_off = np.round(d / offset_bin).astype(np.int64)
    cell = cell_dir.astype(np.int64) * 1_000_003 + cell_off
    _, inverse, counts = np.unique(cell, return_inverse=True, return_counts=True)
    # more cells than asked for: merging near-duplicates below thins them
    best = np.argsort(-counts, kind="stable")[: 4 * top]
    inverse = inverse.ravel()
    sums = np.stack([np.bincount(inverse, m[:, a], minlength=len(counts))[best] for a in range(3)], axis=1)
    normals = sums / np.linalg.norm(sums, axis=1)[:, None]
    offsets = np.bincount(inverse, d, minlength=len(counts))[best] / counts[best]
    keep, _ = _planes.merge_planes(normals, offsets, counts[best].astype(float), PAIR_MERGE_ANGLE, 2.0 * offset_bin)
    keep = keep[:top]
    return normals[keep], offsets[keep], counts[best][keep]


@functools.lru_cache(maxsize=4)
def _direction_lattice(directions):
    """The Hough grid's plane directions (:func:`chrepair.planes.hemisphere_directions`) ready for nearest queries."""
    return NearestSamples(_planes.hemisphere_directions(directions))


def multistart_planes(registration, centroid, count, iterations, scale_start, offsets=1):
    """Planes from ``count`` directions on a hemisphere, near ``centroid``, each registered.

    Parameters
    ----------
    registration : MirrorRegistration
        On the samples (typically a thinned copy: the registration is coarse).
    centroid : (3,) float
        The samples' centroid.
    count, iterations : int
    scale_start : float
        First Tukey scale of the registration.
    offsets : int
        1: each direction's plane starts through ``centroid``.  More: a
        second plane starts at the offset of most
        :meth:`.MirrorRegistration.support` at :data:`MULTISTART_OFFSET_SCALE`
        among this many within :data:`MULTISTART_OFFSET_SPAN` of it (a broken
        object's centroid lies off its plane), unless that is the centroid's.

    Returns
    -------
    normals : (s, 3) float
        ``count <= s <= 2 count``: each direction's planes in turn.
    offsets : (s,) float

    Example
    -------
    >>> import trimesh
    >>> from chrepair.symmetry.registration import MirrorRegistration
    >>> box = trimesh.creation.box(extents=(1.0, 0.6, 0.4)).subdivide().subdivide()
    >>> P, face = trimesh.sample.sample_surface_even(box, 3000, seed=0)
    >>> reg = MirrorRegistration(P, box.face_normals[face])
    >>> len(multistart_planes(reg, P.mean(axis=0), 12, 12, 0.1)[0])   # one plane per direction
    12
    >>> len(multistart_planes(reg, P.mean(axis=0), 12, 12, 0.1, offsets=21)[0])   # for 4 directions the best offset is the centroid's
    20
    """
    found_n, found_d = [], []
    for n0 in _planes.hemisphere_directions(count):
        starts = [-float(n0 @ centroid)]
        if offsets > 1:
            best = registration.best_offset(n0, centroid, MULTISTART_OFFSET_SPAN, offsets, MULTISTART_OFFSET_SCALE)
            if best != starts[0]:
                starts.append(best)
        for d0 in starts:
            n1, d1 = registration.refine(n0, d0, iterations, scale_start=scale_start)
            found_n.append(n1)
            found_d.append(d1)
    return np.array(found_n).reshape(-1, 3), np.array(found_d)
