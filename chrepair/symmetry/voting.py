"""Step 4 of the detector: partiality-aware voting (Section 5, Eq. 8-9).

:func:`vote` sums the weights of all pairs of samples that pass the paper's
rejection tests without enumerating the pairs (a ball query around each
reflected sample); :func:`vote_brute_force` enumerates them and is the
reference it is tested against.  :func:`vote_candidates` votes a set of
candidates, screening them on thinned samples first.
"""
import dataclasses
import math

import numpy as np

from . import kernels
from .helper import Helper, forgotten_after_detection

#: Candidates per block of the screening's matrix product (bounds its memory) ...
SCREEN_BLOCK = 256
#: ... and per part of a block one process screens (a share of the work).
SCREEN_PART = 32
#: Samples within this many spacings beyond the plane support count as inside it:
#: the support's bounding planes pass through extreme vertices, and on shapes
#: whose curvature sits on the extremes (a box's edges) a strict bound would
#: drop exactly the samples that carry the evidence.
SUPPORT_MARGIN = 0.5


def plane_support(extreme_points, n, d):
    """Plane support of Eq. 8: ``min(|max dist|, |min dist|)`` over the mesh.

    ``extreme_points`` may be the convex-hull vertices of the mesh: a linear
    function reaches its extremes there.
    """
    dist = extreme_points @ n + d
    return float(min(abs(dist.max()), abs(dist.min())))


def _orientation_cos_min(params):
    if params.ablation.orientation_test == "angle":
        return math.cos(params.alpha)
    return 1.0 - params.alpha


def _pair_weights(samples, n, q, r, dist, lateral_sq, params, cos_min):
    """Apply the rejection tests to pairs (q, r) and return their weights (0 if rejected).

    ``lateral_sq`` is the squared offset of ``r`` from ``q`` across the plane
    normal (equal to that of ``r`` from the reflection of ``q``).
    """
    a = dist[q]
    b = dist[r]
    # 1. both sides of the plane, strictly: a sample on the plane is its own
    # mirror image and has no partner (the fast vote never pairs it)
    ok = np.sign(a) * np.sign(b) < 0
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
    if params.ablation.weights == "paper":
        w_d = np.exp(-(dd**2))
        w_n = np.exp(-((c - 1.0) ** 2))
    else:
        # "mirror": the Gaussians measure how far r is from the reflection of
        # q, in units of the sample spacing, along and across the normal.
        sigma = samples.spacing
        ok &= dd**2 + lateral_sq <= (params.ablation.mirror_radius * sigma) ** 2
        w_d = np.exp(-((dd / sigma) ** 2))
        w_n = np.exp(-lateral_sq / sigma**2)
    return np.where(ok, w_d * w_n * w_s, 0.0)


def _lateral_sq(samples, n, q, r, dist):
    """Squared offset of ``r`` from ``q`` across the plane normal.

    Taken from the component of ``q - r`` across ``n``, not as
    ``|q - r|^2 - along^2``: for a mirror pair far apart the lateral offset
    is tiny and that difference cancels to nothing.
    """
    seg = samples.X[q] - samples.X[r]
    perp = seg - (dist[q] - dist[r])[:, None] * n[None, :]
    return np.einsum("ij,ij->i", perp, perp)


def _query_radius(a, params, samples, cos_min, support):
    """Radius around the reflection of q that contains every r passing the tests."""
    if params.ablation.weights == "mirror":
        return np.full(len(a), params.ablation.mirror_radius * samples.spacing)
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
    inside = np.abs(dist) < support + SUPPORT_MARGIN * samples.spacing
    pos = np.flatnonzero(inside & (dist > 0))
    if len(pos) == 0:
        return 0.0
    cos_min = _orientation_cos_min(params)
    a = dist[pos]
    radius = _query_radius(a, params, samples, cos_min, support) * (1 + 1e-9) + 1e-12
    if params.ablation.weights == "mirror":
        return _mirror_vote(samples, n, dist, inside, pos, radius[0], params, cos_min)
    reflected = samples.X[pos] - 2.0 * a[:, None] * n[None, :]
    hits = samples.tree.query_ball_point(reflected, radius, return_sorted=False)
    counts = np.fromiter((len(h) for h in hits), dtype=np.int64, count=len(hits))
    if counts.sum() == 0:
        return 0.0
    r = np.concatenate([np.asarray(h, dtype=np.int64) for h in hits if len(h)])
    q = np.repeat(pos, counts)
    keep = inside[r] & (dist[r] < 0)
    q, r = q[keep], r[keep]
    if len(q) == 0:
        return 0.0
    lateral_sq = _lateral_sq(samples, n, q, r, dist)
    return float(_pair_weights(samples, n, q, r, dist, lateral_sq, params, cos_min).sum())


def _mirror_vote(samples, n, dist, inside, pos, radius, params, cos_min):
    """The vote with the ``"mirror"`` weights: :func:`_pair_weights`'s tests and weights on the pairs within ``radius``.

    One radius for all, so the pairs are found by scanning a cell grid of
    the samples around each reflection (:mod:`.kernels`, compiled); the
    pairs found are on both sides (``q`` above the plane, ``r`` below), and
    ``|r - q'|^2 = dd^2 + lateral^2`` with ``dd = (r - q') . n``, so the
    distance and lateral Gaussians are one ``exp(-|r - q'|^2 / sigma^2)``.
    """
    origin, dims, order, start, cell = samples.grid(radius)
    side = np.sign(samples.N @ n)
    sigma = samples.spacing
    return float(kernels.mirror_vote_sum(samples.X, side, samples.H, dist, inside, pos, np.ascontiguousarray(n, dtype=float), float(radius),
                                         origin, dims, order, start, cell, float(params.rho), float(params.theta), float(cos_min),
                                         float((params.ablation.mirror_radius * sigma) ** 2), float(sigma)))


def vote_brute_force(samples, extreme_points, n, d, params):
    """The paper's vote: every unordered pair of samples inside the support is tested.

    Quadratic in the number of samples; kept as the reference that
    :func:`vote` is tested against.
    """
    support = plane_support(extreme_points, n, d)
    dist = samples.X @ n + d
    idx = np.flatnonzero(np.abs(dist) < support + SUPPORT_MARGIN * samples.spacing)
    q, r = np.triu_indices(len(idx), k=1)
    q, r = idx[q], idx[r]
    if len(q) == 0:
        return 0.0, support
    cos_min = _orientation_cos_min(params)
    lateral_sq = _lateral_sq(samples, n, q, r, dist)
    return float(_pair_weights(samples, n, q, r, dist, lateral_sq, params, cos_min).sum()), support


def vote_candidates(samples, extreme_points, normals, offsets, params, stats, helper=None):
    """Votes and supports of every candidate plane.

    With ``Ablation.screen_stride > 1`` and more than ``screen_keep``
    candidates, every vote is first estimated on samples thinned to one per
    grid cell ``screen_stride`` spacings wide (the ``"mirror"`` weights'
    ball ``screen_radius`` spacings); only the ``screen_keep`` best
    and those within ``screen_ratio`` of the best are then voted exactly.  The
    others keep their estimate (they are never reported).

    Parameters
    ----------
    helper : chrepair.symmetry.helper.Helper, optional
        Shares the screening and the exact votes with a helper process; the
        votes do not depend on which process took which.

    Returns
    -------
    weights, supports : (c,) float
    """
    helper = helper or Helper(1)
    ab = params.ablation
    weights = np.zeros(len(normals))
    supports = np.zeros(len(normals))
    exact = np.arange(len(normals))
    if ab.screen_stride > 1 and len(normals) > ab.screen_keep:
        coarse = samples.thinned(ab.screen_stride)
        # the estimate's ball (the "mirror" weights' radius; the "paper" weights have none)
        screen_params = dataclasses.replace(params, ablation=dataclasses.replace(ab, mirror_radius=ab.screen_radius))
        parts = [(block, (lo, min(lo + SCREEN_PART, block[1])))
                 for block in ((b, min(b + SCREEN_BLOCK, len(normals))) for b in range(0, len(normals), SCREEN_BLOCK))
                 for lo in range(block[0], block[1], SCREEN_PART)]
        for (_, (lo, hi)), (w, s) in zip(parts, helper.map(screen_part, parts, coarse, extreme_points, normals, offsets, screen_params)):
            weights[lo:hi], supports[lo:hi] = w, s
        order = np.argsort(-weights)
        near_top = np.flatnonzero(weights >= ab.screen_ratio * weights.max())
        exact = np.union1d(order[: ab.screen_keep], near_top)
        stats["screened_candidates"] = int(len(exact))
    votes = helper.map(exact_vote, exact, samples, extreme_points, normals, offsets, params)
    for c, (w, s) in zip(exact, votes):
        weights[c], supports[c] = w, s
    return weights, supports


def screen_part(part, coarse, extreme_points, normals, offsets, params):
    """Estimated votes and supports of the candidates ``lo:hi`` of ``part = ((block_lo, block_hi), (lo, hi))``.

    The distances come from the matrix product of the whole block, as
    when the block is screened at once, so the estimates do not depend on
    how the blocks are cut into parts.
    """
    (block_lo, block_hi), (lo, hi) = part
    dist_block, block_supports = _screen_block(coarse, extreme_points, normals, offsets, block_lo, block_hi)
    supports = block_supports[lo - block_lo:hi - block_lo]
    weights = np.array([_vote_core(coarse, normals[c], dist_block[:, c - block_lo], supports[c - lo], params) for c in range(lo, hi)])
    return weights, supports


#: The last block :func:`_screen_block` computed in this process, with the arrays it came from
#: (one element, read and replaced whole; dropped when a detection ends).
_LAST_BLOCK = [None]


@forgotten_after_detection
def _forget_last_block():
    _LAST_BLOCK[0] = None


def _screen_block(coarse, extreme_points, normals, offsets, block_lo, block_hi):
    """Signed distances of the thinned samples to the planes ``block_lo:block_hi``, and their supports.

    The parts of one block come one after another: the block's product is
    kept until another block (or another detection's arrays) is asked for.
    """
    inputs = (coarse, extreme_points, normals, offsets, block_lo, block_hi)
    cached = _LAST_BLOCK[0]
    if cached is not None and all(a is b for a, b in zip(cached[0][:4], inputs[:4])) and cached[0][4:] == inputs[4:]:
        return cached[1]
    dist_block = coarse.X @ normals[block_lo:block_hi].T + offsets[block_lo:block_hi]
    ext = extreme_points @ normals[block_lo:block_hi].T + offsets[block_lo:block_hi]
    supports = np.minimum(np.abs(ext.max(axis=0)), np.abs(ext.min(axis=0)))
    _LAST_BLOCK[0] = (inputs, (dist_block, supports))
    return dist_block, supports


def exact_vote(c, samples, extreme_points, normals, offsets, params):
    """:func:`vote` of candidate ``c``."""
    return vote(samples, extreme_points, normals[c], offsets[c], params)
