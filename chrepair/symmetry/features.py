"""Step 1 of the detector and its inputs: the proxy mesh, the heat feature H and the voting samples.

Section 4 of Sipiran et al. 2014: ``H_t(x)`` on the Laplace-Beltrami
spectrum of the (proxy) mesh with ``t = t_factor x surface area``; the voting
samples of Section 5 are the vertices of positive mean curvature (convex
parts, outward normals).
"""
import dataclasses

import numpy as np
from scipy.spatial import ConvexHull, cKDTree

from .. import backends as _backends
from .. import curvature as _curvature
from .. import mesh as _mesh
from .. import spectral as _spectral
from .result import NoSymmetry

#: A surface whose mean curvature varies by less than this share of its mean
#: (area-weighted standard deviation) is sphere-like: every plane through its
#: centre is a symmetry and none is distinguished.
FEATURELESS_SPREAD = 0.1


def proxy_mesh(Vn, Fn, target):
    """``(Vn, Fn)`` quadric-decimated to about ``target`` vertices (unchanged when smaller)."""
    if len(Vn) <= target:
        return Vn, Fn
    return _backends.decimate(Vn, Fn, 1.0 - target / len(Vn))


def heat_feature(Vp, Fp, params):
    """``H`` of Eq. 4-6 on ``(Vp, Fp)``, divided by its maximum, and the number of eigenpairs.

    Raises
    ------
    NoSymmetry
        When the spectrum is degenerate.
    """
    L, M = _spectral.laplacian(Vp, Fp)
    evals, evecs = _spectral.eigenpairs(L, M, params.n_eigen)
    t = params.t_factor * _mesh.surface_area(Vp, Fp)
    H = _spectral.heat_accumulation(evals, evecs, t)
    if not np.all(np.isfinite(H)) or H.max() <= 0:
        raise NoSymmetry("the heat-accumulation feature could not be computed (degenerate spectrum)")
    return H / H.max(), len(evals)


def mean_curvature(Vp, Fp, rings):
    """Normal-cycle mean curvature per vertex, refusing sphere-like surfaces.

    Raises
    ------
    NoSymmetry
        When the curvature is nearly constant (:data:`FEATURELESS_SPREAD`).
    """
    k1, k2 = _curvature.principal_curvatures(Vp, Fp, rings)
    mean_curv = 0.5 * (k1 + k2)
    areas = _mesh.vertex_areas(Vp, Fp)
    mc_mean = float(np.average(mean_curv, weights=areas))
    mc_spread = float(np.sqrt(np.average((mean_curv - mc_mean) ** 2, weights=areas)))
    if mc_mean > 0 and mc_spread < FEATURELESS_SPREAD * mc_mean:
        raise NoSymmetry(
            "featureless surface: its curvature is nearly constant (a sphere-like shape, "
            f"spread {mc_spread / mc_mean:.1%} of the mean), so no plane is distinguished"
        )
    return mean_curv


@dataclasses.dataclass
class VotingSamples:
    """Voting samples: positions, unit normals and feature values (normalised frame).

    Attributes
    ----------
    X : (k, 3) float
    N : (k, 3) float
    H : (k,) float
    spacing : float
        Mean edge length of the mesh they come from (the sample spacing).
    tree : scipy.spatial.cKDTree
        Over ``X`` (built on construction).
    """

    X: np.ndarray
    N: np.ndarray
    H: np.ndarray
    spacing: float = 1.0

    def __post_init__(self):
        self.tree = cKDTree(self.X)
        self._grids = {}

    def grid(self, radius):
        """The samples' cell grid for pair searches within ``radius`` (:func:`.kernels.cell_grid`), built once per radius.

        Returns ``(origin, dims, order, start, cell)``; cells are ``radius / 2`` wide, or
        wider where that would make far more cells than samples (a few
        samples far apart).
        """
        if radius not in self._grids:
            from .kernels import cell_grid

            extent = np.ptp(self.X, axis=0)
            cell = 0.5 * radius
            while np.prod(extent / cell + 1.0) > 64 * len(self.X) + 4096:
                cell *= 2.0
            self._grids[radius] = (*cell_grid(np.ascontiguousarray(self.X, dtype=float), cell), cell)
        return self._grids[radius]

    def __reduce__(self):
        # pickles as its arrays: the helper process builds its own tree
        return VotingSamples, (self.X, self.N, self.H, self.spacing)

    def thinned(self, factor):
        """One sample per cell of a grid ``factor`` spacings wide (spacing scaled to match)."""
        cell = np.floor(self.X / (factor * self.spacing)).astype(np.int64)
        _, first = _mesh.unique_rows(cell, return_index=True)
        first = np.sort(first)
        return VotingSamples(self.X[first], self.N[first], self.H[first], self.spacing * factor)


def voting_samples(Vp, Fp, H, mean_curv, delta):
    """The vertices of mean curvature above ``delta`` as :class:`VotingSamples`.

    Raises
    ------
    NoSymmetry
        When fewer than two vertices qualify.
    """
    sample_mask = mean_curv > delta
    if sample_mask.sum() < 2:
        raise NoSymmetry(f"no voting samples: no vertex has mean curvature above delta = {delta}")
    vnorm = _mesh.vertex_normals(Vp, Fp)
    E = _mesh.edges_unique(Fp)
    spacing = float(np.linalg.norm(Vp[E[:, 0]] - Vp[E[:, 1]], axis=1).mean())
    return VotingSamples(Vp[sample_mask], vnorm[sample_mask], H[sample_mask], spacing)


def hull_points(Vn):
    """The convex-hull vertices of ``Vn`` (all of ``Vn`` when the hull is degenerate).

    A linear function takes its extremes there, so the plane support (Eq. 8)
    needs only these points.
    """
    try:
        return Vn[ConvexHull(Vn).vertices]
    except Exception:  # qhull raises its own error types on flat or degenerate input
        return Vn
