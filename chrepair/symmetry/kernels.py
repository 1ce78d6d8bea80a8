"""Compiled inner loops of the detector (numba): a cell grid over samples, the vote's mirror-weight sum, nearest samples.

A candidate's vote sums a weight over the pairs of samples ``(q, r)`` where
``r`` lies within a fixed radius of the reflection of ``q``.  A k-d tree
pair search per candidate (the reflected samples' tree against the
samples') cost most of the vote, with the pairs then filtered in numpy;
here the samples are sorted once into a grid of cubic cells and each
reflected sample scans the cells around it, applying the tests as it goes.  The pairs and the tests
are those of :func:`chrepair.symmetry.voting.vote_brute_force`; only the
order of the sum differs (results equal to about 1e-14).  The mirror
registration's nearest-sample queries scan the same kind of grid
(:func:`nearest_within`, wrapped by :class:`.nearest.NearestSamples`) and
return a k-d tree's answers exactly.

Compiled functions are cached on disk by numba: next to this file, or in the
user's cache directory when that is not writable, or (a read-only install
with no writable home, where numba itself would refuse to load the module)
in a folder of this user's in the system's temporary directory; only when
none is writable are they compiled in every process, with a warning.
"""
import math
import os
import tempfile
import warnings

import numba
import numpy as np


def _compiled(func):
    """``numba.njit(cache=True, nogil=True)`` with a cache folder wherever one can be written."""
    try:
        return numba.njit(cache=True, nogil=True)(func)
    except RuntimeError as exc:
        if "no locator available" not in str(exc):
            raise
    folder = os.path.join(tempfile.gettempdir(), f"chrepair-numba-{os.getuid() if hasattr(os, 'getuid') else 'user'}")
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
        # cached machine code is loaded from here: only from a real folder of this user's that no one else can write
        info = os.lstat(folder)
        if os.path.islink(folder) or (hasattr(os, "getuid") and info.st_uid != os.getuid()) or info.st_mode & 0o022:
            raise OSError(f"{folder} is not a private folder of this user's")
        tempfile.TemporaryFile(dir=folder).close()
        numba.config.CACHE_DIR = folder
        return numba.njit(cache=True, nogil=True)(func)
    except (OSError, RuntimeError):
        warnings.warn(f"chrepair: no writable folder to cache the compiled vote in; {func.__name__} is compiled in every process (a few seconds)",
                      RuntimeWarning, stacklevel=2)
        return numba.njit(nogil=True)(func)


@_compiled
def cell_grid(X, cell):
    """Sort points into a grid of cubic cells ``cell`` wide.

    Parameters
    ----------
    X : (k, 3) float
        Points.
    cell : float
        Cell width (> 0).

    Returns
    -------
    origin : (3,) float
        Lower corner of cell (0, 0, 0).
    dims : (3,) int
        Cells along each axis.
    order : (k,) int
        Point indices sorted by cell (row-major, z fastest).
    start : (prod(dims) + 1,) int
        ``order[start[c]:start[c + 1]]`` are the points of cell ``c``.
    """
    origin = np.empty(3)
    dims = np.empty(3, np.int64)
    for a in range(3):
        lo = X[:, a].min()
        origin[a] = lo - 1e-9 * max(1.0, abs(lo))
        dims[a] = int((X[:, a].max() - origin[a]) / cell) + 1
    k = X.shape[0]
    key = np.empty(k, np.int64)
    for i in range(k):
        cx = int((X[i, 0] - origin[0]) / cell)
        cy = int((X[i, 1] - origin[1]) / cell)
        cz = int((X[i, 2] - origin[2]) / cell)
        key[i] = (cx * dims[1] + cy) * dims[2] + cz
    order = np.argsort(key, kind="mergesort")
    start = np.zeros(dims[0] * dims[1] * dims[2] + 1, np.int64)
    for i in range(k):
        start[key[i] + 1] += 1
    for c in range(len(start) - 1):
        start[c + 1] += start[c]
    return origin, dims, order, start


@_compiled
def mirror_vote_sum(X, side, H, dist, inside, pos, n, radius, origin, dims, order, start, cell, rho, theta, cos_min, max_sq, sigma):
    """Sum of the ``"mirror"`` weights over the pairs that pass the vote's tests.

    Parameters
    ----------
    X : (k, 3) float
        Samples.
    side : (k,) float
        Sign of each sample's normal along ``n``.
    H : (k,) float
        Feature values.
    dist : (k,) float
        Signed distances to the plane.
    inside : (k,) bool
        Samples inside the plane support.
    pos : (p,) int
        The samples ``q`` above the plane and inside the support.
    n : (3,) float
        Unit plane normal.
    radius : float
        Ball around each reflection that holds every partner ``r``.
    origin, dims, order, start, cell
        :func:`cell_grid` of ``X``; cells of any width (the scan reaches
        ``ceil(radius / cell)`` cells each way).
    rho, theta, cos_min, max_sq, sigma : float
        The tests' limits and the weights' scale (:func:`chrepair.symmetry.voting._mirror_vote`).

    Returns
    -------
    float
    """
    k = X.shape[0]
    # the samples in cell order: the scan reads them contiguously
    Xs = np.empty((k, 3))
    ds = np.empty(k)
    Hs = np.empty(k)
    ss = np.empty(k)
    below = np.empty(k, np.bool_)
    for j in range(k):
        r = order[j]
        Xs[j, 0] = X[r, 0]
        Xs[j, 1] = X[r, 1]
        Xs[j, 2] = X[r, 2]
        ds[j] = dist[r]
        Hs[j] = H[r]
        ss[j] = side[r]
        below[j] = inside[r] and dist[r] < 0.0
    reach = int(math.ceil(radius / cell))
    r2 = radius * radius
    inv_s2 = 1.0 / (sigma * sigma)
    total = 0.0
    for t in range(pos.shape[0]):
        q = pos[t]
        a = dist[q]
        hq = H[q]
        sq = side[q]
        px = X[q, 0] - 2.0 * a * n[0]
        py = X[q, 1] - 2.0 * a * n[1]
        pz = X[q, 2] - 2.0 * a * n[2]
        cx = int(math.floor((px - origin[0]) / cell))
        cy = int(math.floor((py - origin[1]) / cell))
        cz = int(math.floor((pz - origin[2]) / cell))
        z0 = max(cz - reach, 0)
        z1 = min(cz + reach + 1, dims[2])
        if z0 >= z1:
            continue
        for ix in range(max(cx - reach, 0), min(cx + reach + 1, dims[0])):
            for iy in range(max(cy - reach, 0), min(cy + reach + 1, dims[1])):
                base = (ix * dims[1] + iy) * dims[2]
                for j in range(start[base + z0], start[base + z1]):
                    ex = Xs[j, 0] - px
                    ey = Xs[j, 1] - py
                    ez = Xs[j, 2] - pz
                    gap_sq = ex * ex + ey * ey + ez * ez
                    if gap_sq > r2 or not below[j] or ss[j] == sq:
                        continue
                    b = ds[j]
                    dH = hq - Hs[j]
                    dd = a + b
                    if abs(dH) > rho or abs(dd) > theta:
                        continue
                    lateral_sq = max(gap_sq - dd * dd, 0.0)
                    along = a - b
                    if along / max(math.sqrt(along * along + lateral_sq), 1e-300) < cos_min:
                        continue
                    e = dd * dd + lateral_sq
                    if e > max_sq:
                        continue
                    total += math.exp(-e * inv_s2 - dH * dH)
    return total


@_compiled
def nearest_within(Q, Xs, bound, origin, dims, start, cell, empty):
    """The nearest sample of each query point within ``bound``: what a k-d tree's bounded query returns.

    The samples are sorted into a grid of cubic cells (:func:`cell_grid`);
    ``empty`` holds, per cell, the distance from its centre to the nearest
    occupied cell's centre, so a query knows a distance within which some
    sample lies before it scans, and one farther than ``bound`` from every
    sample is answered without a scan.  Columns of cells are scanned ring by
    ring around the query, each over the height of the ball that may still
    hold a nearer sample.  Squared distances are summed in the order x, y, z
    and the root taken last, as scipy's ``cKDTree`` sums them, so the
    distances are its distances bit for bit (a test compares them).

    Parameters
    ----------
    Q : (q, 3) float
        Query points.
    Xs : (k, 3) float
        The samples in cell order (``X[order]`` of :func:`cell_grid`).
    bound : float
        Only samples nearer than this count (``inf``: no bound).
    origin, dims, start, cell
        :func:`cell_grid` of the samples.
    empty : (dims[0], dims[1], dims[2]) float
        Distance (in cells) from each cell's centre to the nearest occupied
        cell's centre (0 for an occupied one).

    Returns
    -------
    dist : (q,) float
        Distance to the nearest sample, ``inf`` when none is nearer than ``bound``.
    pos : (q,) int
        Its position in ``Xs``, ``k`` when there is none.
    tied : (q,) bool
        Another sample is exactly as near: which of them a k-d tree returns
        depends on its traversal, so the caller asks one.
    """
    nq = Q.shape[0]
    k = Xs.shape[0]
    dist = np.empty(nq)
    pos = np.empty(nq, np.int64)
    tied = np.zeros(nq, np.bool_)
    diag = math.sqrt(3.0) * cell
    for t in range(nq):
        qx, qy, qz = Q[t, 0], Q[t, 1], Q[t, 2]
        fx = min(max((qx - origin[0]) / cell, -1e9), 1e9)
        fy = min(max((qy - origin[1]) / cell, -1e9), 1e9)
        fz = min(max((qz - origin[2]) / cell, -1e9), 1e9)
        cx, cy, cz = int(math.floor(fx)), int(math.floor(fy)), int(math.floor(fz))
        # distance from the query to the grid's box, and the cell nearest it
        ox = max(origin[0] - qx, 0.0, qx - (origin[0] + dims[0] * cell))
        oy = max(origin[1] - qy, 0.0, qy - (origin[1] + dims[1] * cell))
        oz = max(origin[2] - qz, 0.0, qz - (origin[2] + dims[2] * cell))
        outside = math.sqrt(ox * ox + oy * oy + oz * oz)
        gap = empty[min(max(cx, 0), dims[0] - 1), min(max(cy, 0), dims[1] - 1), min(max(cz, 0), dims[2] - 1)] * cell
        lower = max(outside, gap - diag)
        dist[t] = np.inf
        pos[t] = k
        if lower >= bound:
            continue
        # some sample lies within `reach` (an occupied cell's centre is `gap` from this one's): the ball to scan
        reach = outside + gap + diag
        best_sq = bound * bound if bound <= reach else reach * reach * (1.0 + 1e-9)
        best = k
        tie = False
        # rings nearer than the grid's columns hold no cells: start at the first that reaches them
        rho = max(-cx, cx - (dims[0] - 1), -cy, cy - (dims[1] - 1), 0)
        while True:
            near = (rho - 1) * cell
            if rho > 0 and near > 0.0 and near * near >= best_sq:
                break
            x0, x1 = cx - rho, cx + rho
            for ix in range(max(x0, 0), min(x1, dims[0] - 1) + 1):
                edge_x = ix == x0 or ix == x1
                gx = max(origin[0] + ix * cell - qx, 0.0, qx - (origin[0] + (ix + 1) * cell))
                y0, y1 = cy - rho, cy + rho
                step = 1 if edge_x else 2 * rho
                iy = y0
                while iy <= y1:
                    if 0 <= iy < dims[1]:
                        gy = max(origin[1] + iy * cell - qy, 0.0, qy - (origin[1] + (iy + 1) * cell))
                        g_sq = gx * gx + gy * gy
                        if g_sq < best_sq:
                            half = math.sqrt(best_sq - g_sq)
                            z0 = max(int(math.floor(min(max((qz - half - origin[2]) / cell, -1e9), 1e9))), 0)
                            z1 = min(int(math.floor(min(max((qz + half - origin[2]) / cell, -1e9), 1e9))), dims[2] - 1)
                            if z0 <= z1:
                                base = (ix * dims[1] + iy) * dims[2]
                                for j in range(start[base + z0], start[base + z1 + 1]):
                                    ex = qx - Xs[j, 0]
                                    ey = qy - Xs[j, 1]
                                    ez = qz - Xs[j, 2]
                                    sq = ex * ex + ey * ey + ez * ez
                                    if sq < best_sq:
                                        best_sq = sq
                                        best = j
                                        tie = False
                                    elif sq == best_sq and best < k:
                                        tie = True
                    if step == 0:
                        break
                    iy += step
            rho += 1
        if best < k:
            dist[t] = math.sqrt(best_sq)
            pos[t] = best
            tied[t] = tie
    return dist, pos, tied


def warm_up():
    """Load the compiled scans the detector calls first (numba's start-up, about 0.3-0.5 s per process).

    The same argument types as the detector's calls, so the machine code is
    the cached one and nothing is compiled anew.
    """
    from .nearest import NearestSamples

    points = np.eye(3)
    NearestSamples(points).query(points, 1.0)
