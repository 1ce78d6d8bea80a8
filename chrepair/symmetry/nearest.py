"""Exact nearest-sample queries on a cell grid: a k-d tree's answers, found faster.

The detector asks the nearest sample of many points that lie on or near a
surface (the mirror registration's reflected samples, the sample pairs'
plane directions against a direction lattice).  :class:`NearestSamples`
sorts the samples once into cells and answers each query with a compiled
scan (:func:`.kernels.nearest_within`): the distances are those of scipy's
``cKDTree`` bit for bit and the samples the same; where two samples are
exactly as near, the k-d tree itself is asked, so ties are broken as it
breaks them.
"""
import numpy as np
from scipy import ndimage
from scipy.spatial import cKDTree

#: About one cell per this many samples over their bounding box ...
SAMPLES_PER_CELL = 2.0
#: ... and at most this many cells along an axis (a flat or thin sample set).
MAX_CELLS_PER_AXIS = 256


class NearestSamples:
    """The samples sorted into cells, for exact nearest-sample queries.

    Parameters
    ----------
    X : (k, 3) float
        The samples.

    Example
    -------
    >>> X = np.array([[0.0, 0, 0], [1.0, 0, 0], [0.0, 2.0, 0]])
    >>> dist, idx = NearestSamples(X).query(np.array([[0.9, 0.1, 0.0], [0.0, 5.0, 0.0]]), bound=1.0)
    >>> np.round(dist, 3).tolist(), idx.tolist()
    ([0.141, inf], [1, 3])
    """

    def __init__(self, X):
        from .kernels import cell_grid

        self.X = np.ascontiguousarray(X, dtype=float)
        if self.X.ndim != 2 or self.X.shape[1] != 3:
            raise ValueError(f"NearestSamples: samples must be (k, 3) floats, got shape {self.X.shape}")
        self._tree = None
        if len(self.X) == 0:
            return
        extent = np.ptp(self.X, axis=0)
        cell = (np.prod(extent) * SAMPLES_PER_CELL / len(self.X)) ** (1.0 / 3.0)
        self.cell = max(cell, float(extent.max()) / MAX_CELLS_PER_AXIS, 1e-12)
        self.origin, self.dims, self.order, self.start = cell_grid(self.X, self.cell)
        occupied = (np.diff(self.start) > 0).reshape(tuple(self.dims))
        # per cell, the distance (in cells) from its centre to the nearest occupied cell's centre
        self.empty = ndimage.distance_transform_edt(~occupied) if not occupied.all() else np.zeros(occupied.shape)
        self.sorted = np.ascontiguousarray(self.X[self.order])

    def __reduce__(self):
        # pickles as its samples: a process that receives it sorts them again
        return NearestSamples, (self.X,)

    @property
    def tree(self):
        """A ``cKDTree`` of the samples, built on first use (ties, and callers that need other queries)."""
        if self._tree is None:
            self._tree = cKDTree(self.X)
        return self._tree

    def query(self, Q, bound=np.inf):
        """The nearest sample of each point of ``Q`` nearer than ``bound``, as ``cKDTree.query(Q, distance_upper_bound=bound)``.

        Parameters
        ----------
        Q : (q, 3) float
        bound : float
            ``inf``: no bound.

        Returns
        -------
        dist : (q,) float
            ``inf`` where no sample is nearer than ``bound``.
        idx : (q,) int
            Index into the samples; ``k`` (their number) where there is none.
        """
        from .kernels import nearest_within

        Q = np.ascontiguousarray(Q, dtype=float)
        k = len(self.X)
        if k == 0:
            return np.full(len(Q), np.inf), np.full(len(Q), k, np.int64)
        dist, pos, tied = nearest_within(Q, self.sorted, float(bound), self.origin, self.dims, self.start, self.cell, self.empty)
        idx = np.where(pos < k, self.order[np.minimum(pos, k - 1)], k)
        if tied.any():
            dist[tied], idx[tied] = self.tree.query(Q[tied], distance_upper_bound=bound)
        return dist, idx
