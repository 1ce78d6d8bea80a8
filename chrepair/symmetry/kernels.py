"""Compiled inner loops of the detector: a cell grid over samples, the vote's mirror-weight sum, nearest samples, the sample pairs' tests.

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

The loops are C (``_scan.c``, built with the package): compiled ahead of
time, they load with the module, where a just-in-time compiler cost each
process about half a second at its first call (``docs/benchmarks.md``).
The functions here check and allocate the arrays; the C code reads and
fills them.
"""
import numpy as np

try:
    from . import _scan
except ImportError as exc:  # a source tree that was never installed
    raise ImportError("chrepair's compiled loops (chrepair/symmetry/_scan.c) are not built: install the package "
                      "(`pip install -e .` in the repository, or `bash scripts/setup.sh`), which compiles them") from exc


def _floats(a):
    return np.ascontiguousarray(a, dtype=np.float64)


def _ints(a):
    return np.ascontiguousarray(a, dtype=np.int64)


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

    Example
    -------
    >>> origin, dims, order, start = cell_grid(np.array([[0.0, 0, 0], [2.5, 0, 0], [0.5, 0, 0]]), 1.0)
    >>> dims.tolist(), order.tolist(), start.tolist()
    ([3, 1, 1], [0, 2, 1], [0, 2, 2, 3])
    """
    X = _floats(X)
    if X.ndim != 2 or X.shape[1] != 3 or len(X) == 0:
        raise ValueError(f"cell_grid: points must be a non-empty (k, 3) float array, got shape {X.shape}")
    cell = float(cell)
    if not cell > 0:
        raise ValueError(f"cell_grid: the cell width must be > 0, got {cell}")
    origin = np.empty(3)
    dims = np.empty(3, np.int64)
    for a in range(3):
        lo = float(X[:, a].min())
        origin[a] = lo - 1e-9 * max(1.0, abs(lo))
        dims[a] = int((float(X[:, a].max()) - origin[a]) / cell) + 1
    order = np.empty(len(X), np.int64)
    start = np.empty(int(np.prod(dims)) + 1, np.int64)
    _scan.cell_grid_fill(X, cell, origin, dims, order, start)
    return origin, dims, order, start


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
    return _scan.mirror_vote_sum(_floats(X), _floats(side), _floats(H), _floats(dist), np.ascontiguousarray(inside, dtype=bool), _ints(pos),
                                 _floats(n), float(radius), _floats(origin), _ints(dims), _ints(order), _ints(start), float(cell),
                                 float(rho), float(theta), float(cos_min), float(max_sq), float(sigma))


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
    Q = _floats(Q)
    nq = len(Q)
    dist = np.empty(nq)
    pos = np.empty(nq, np.int64)
    tied = np.empty(nq, bool)
    _scan.nearest_within(Q, _floats(Xs), float(bound), _floats(origin), _ints(dims), _ints(start), float(cell), _floats(empty), dist, pos, tied)
    return dist, pos, tied


def pair_planes(X, N, H, i, j, beta, min_distance, cos_min):
    """The bisector planes of the sample pairs that may mirror each other, in pair order.

    A pair ``(i[t], j[t])`` is kept when its features are similar
    (``|H_i - H_j| <= beta``), its samples more than ``min_distance`` apart
    and ``N_i`` reflected across the bisector agrees with ``N_j`` (cosine
    above ``cos_min``): :func:`chrepair.symmetry.candidates.pair_candidate_planes`'s
    tests in one pass, with numpy's arithmetic (sums of three in order).

    Parameters
    ----------
    X, N : (k, 3) float
        Samples and their unit normals.
    H : (k,) float
    i, j : (p,) int
        Sample pairs.
    beta, min_distance, cos_min : float

    Returns
    -------
    normals : (c, 3) float
        Unit normals from ``X[j]`` to ``X[i]``.
    offsets : (c,) float
        ``-n . (X[i] + X[j]) / 2``.

    Example
    -------
    >>> X = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0.0, 0.1, 0]])
    >>> N = np.array([[1.0, 0, 0], [-1.0, 0, 0], [0.0, 1.0, 0]])
    >>> m, d = pair_planes(X, N, np.zeros(3), np.array([0, 0]), np.array([1, 2]), 0.1, 0.02, 0.9)
    >>> m.tolist(), d.tolist()
    ([[1.0, 0.0, 0.0]], [-0.0])
    """
    i, j = _ints(i), _ints(j)
    m = np.empty((len(i), 3))
    d = np.empty(len(i))
    count = _scan.pair_planes(_floats(X), _floats(N), _floats(H), i, j, float(beta), float(min_distance), float(cos_min), m, d)
    return m[:count], d[:count]
