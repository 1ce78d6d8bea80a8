"""Laplace-Beltrami spectrum and the heat-accumulation feature H(x, t).

Implements Section 4 of Sipiran et al. 2014: the first ``k`` eigenpairs of the
Laplace-Beltrami operator and

    H_t(x) = sum_i (1 - exp(-lambda_i t)) / lambda_i * v_i(x)^2      (Eq. 4-6)

with zero eigenvalues dropped.  The operator is the intrinsic-Delaunay
cotangent Laplacian with a lumped (barycentric) mass matrix of Sharp & Crane
2020 (``robust_laplacian``); see ``docs/algorithm.md`` for why it replaces
Belkin et al. 2008.
"""
import numpy as np
import scipy.sparse.linalg as sla

from . import _threads
from .errors import MeshError


def laplacian(V, F):
    """Intrinsic-Delaunay cotangent Laplacian and lumped mass matrix.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int

    Returns
    -------
    L : (n, n) scipy.sparse matrix
        Positive semi-definite stiffness matrix (weak Laplacian).
    M : (n, n) scipy.sparse matrix
        Diagonal mass matrix (vertex areas).
    """
    import robust_laplacian

    L, M = robust_laplacian.mesh_laplacian(np.ascontiguousarray(V, float), np.ascontiguousarray(F, np.int64))
    return L.tocsc(), M.tocsc()


def eigenpairs(L, M, k=300):
    """The ``k`` smallest eigenpairs of ``L v = lambda M v``.

    Parameters
    ----------
    L, M : (n, n) sparse
        From :func:`laplacian`.
    k : int
        Number of eigenpairs; reduced to ``n - 2`` for tiny meshes.

    Returns
    -------
    evals : (k,) float
        Ascending eigenvalues.
    evecs : (n, k) float
        ``M``-orthonormal eigenvectors (``evecs.T @ M @ evecs = I``).
    """
    n = L.shape[0]
    k = int(min(k, n - 2))
    if k < 2:
        raise MeshError("<array>", f"mesh too small for a spectrum ({n} vertices)")
    # Shift slightly below zero: L is singular, L - sigma M is not.
    scale = float(L.diagonal().mean() / max(M.diagonal().mean(), 1e-300))
    sigma = -1e-6 * scale
    with _threads.single_blas_thread():
        evals, evecs = sla.eigsh(L, k=k, M=M, sigma=sigma, which="LM", v0=np.ones(n))
    order = np.argsort(evals)
    return evals[order], evecs[:, order]


def heat_accumulation(evals, evecs, t, zero_tol=1e-8):
    """Accumulated heat H_t(x) = sum_i (1 - e^{-lambda_i t}) / lambda_i v_i(x)^2.

    Parameters
    ----------
    evals : (k,) float
        Eigenvalues (ascending).
    evecs : (n, k) float
        Mass-orthonormal eigenvectors.
    t : float
        Diffusion time (the paper: 0.01 x surface area).
    zero_tol : float
        Eigenvalues below ``zero_tol * max(evals)`` count as zero and are
        dropped (one per connected component), as in the paper.

    Returns
    -------
    H : (n,) float

    Example
    -------
    >>> lam = np.array([0.0, 1.0, 2.0]); vec = np.eye(3)
    >>> np.round(heat_accumulation(lam, vec, t=1.0), 4)
    array([0.    , 0.6321, 0.4323])
    """
    evals = np.asarray(evals, float)
    keep = evals > zero_tol * max(float(evals.max()), 1e-300)
    lam = evals[keep]
    filt = -np.expm1(-lam * t) / lam
    return (evecs[:, keep] ** 2) @ filt
