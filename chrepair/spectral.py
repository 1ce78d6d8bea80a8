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


#: Eigenpairs per shift-invert call when :func:`eigenpairs` slices the spectrum.
SLICE_SIZE = 60
#: Eigenvalues closer than this share of the operator's scale (its mean
#: diagonal ratio, about the largest eigenvalue) are one cluster: a slice's
#: topmost cluster may continue above it and is taken from the next slice.
CLUSTER_TOLERANCE = 1e-6


def eigenpairs(L, M, k=300, slice_size=SLICE_SIZE):
    """The ``k`` smallest eigenpairs of ``L v = lambda M v``.

    The spectrum is computed in slices of about ``slice_size`` eigenpairs,
    each a shift-invert Lanczos run around its own shift: ARPACK's work
    grows with the square of the number of Lanczos vectors, so five runs of
    60 cost a third of one run of 300 (on 4000 vertices 0.6-1.1 s against
    2.3-3.0 s, ``docs/benchmarks.md``).
    Each slice overlaps the one below; eigenvalues next to a slice's upper
    end are taken from the next slice, so a cluster of equal eigenvalues is
    never split between two runs and the result equals one run's
    (``slice_size=None``) to the solver's precision.

    Parameters
    ----------
    L, M : (n, n) sparse
        From :func:`laplacian`.
    k : int
        Number of eigenpairs; reduced to ``n - 2`` for tiny meshes.
    slice_size : int or None
        Eigenpairs per shift-invert run; ``None``: one run for all ``k``.

    Returns
    -------
    evals : (k,) float
        Ascending eigenvalues.
    evecs : (n, k) float
        ``M``-orthonormal eigenvectors (``evecs.T @ M @ evecs = I``).

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=3)
    >>> L, Mass = laplacian(s.vertices, s.faces)
    >>> a, _ = eigenpairs(L, Mass, 60, slice_size=12)
    >>> b, _ = eigenpairs(L, Mass, 60, slice_size=None)
    >>> bool(np.allclose(a, b, rtol=1e-8, atol=1e-8))
    True
    """
    n = L.shape[0]
    k = int(min(k, n - 2))
    if k < 2:
        raise MeshError("<array>", f"mesh too small for a spectrum ({n} vertices)")
    # Shift slightly below zero: L is singular, L - sigma M is not.
    scale = float(L.diagonal().mean() / max(M.diagonal().mean(), 1e-300))
    v0 = np.ones(n)
    with _threads.single_blas_thread():
        if slice_size is None or k <= 2 * slice_size:
            evals, evecs = _shift_invert(L, M, k, -1e-6 * scale, v0)
        else:
            evals, evecs = _sliced(L, M, k, int(slice_size), -1e-6 * scale, v0, CLUSTER_TOLERANCE * scale)
    return evals[:k], evecs[:, :k]


#: Pivots of the shift-invert factorisation stay on the diagonal unless
#: smaller than this share of their column's largest entry: ``L - sigma M`` is
#: symmetric and indefinite, and a symmetric ordering of it fills in about 40 %
#: less than SuperLU's default (column ordering, partial pivoting).
DIAGONAL_PIVOT_THRESHOLD = 0.1


def shifted_inverse(L, M, sigma):
    """``(L - sigma M)^-1`` as a linear operator: a sparse LU in symmetric mode.

    The ordering is minimum degree on the matrix's own pattern (it is
    symmetric), and a pivot leaves the diagonal only when it is under
    :data:`DIAGONAL_PIVOT_THRESHOLD` of its column; on the 4000-vertex
    proxies a solve takes 0.35-0.40 ms against 0.47-0.50 ms with scipy's
    default factorisation, at the same backward error (about 1e-18,
    ``docs/benchmarks.md``).

    Example
    -------
    >>> import scipy.sparse as sp
    >>> A = sp.csc_matrix(np.array([[2.0, 1.0], [1.0, 3.0]]))
    >>> op = shifted_inverse(A, sp.identity(2, format="csc"), 1.0)
    >>> np.round(op.matvec(np.array([1.0, 0.0])), 6).tolist()
    [2.0, -1.0]
    """
    lu = sla.splu((L - sigma * M).tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=DIAGONAL_PIVOT_THRESHOLD,
                  options={"SymmetricMode": True})
    return sla.LinearOperator(L.shape, matvec=lu.solve, dtype=float)


def _shift_invert(L, M, k, sigma, v0):
    """The ``k`` eigenpairs nearest ``sigma``, ascending."""
    try:
        evals, evecs = sla.eigsh(L, k=k, M=M, sigma=sigma, which="LM", v0=v0, OPinv=shifted_inverse(L, M, sigma))
    except RuntimeError as exc:
        raise RuntimeError(f"{exc} at sigma={sigma!r}") from exc
    order = np.argsort(evals)
    return evals[order], evecs[:, order]


def _sliced(L, M, k, size, sigma0, v0, tol):
    """The ``k`` smallest eigenpairs from overlapping shift-invert slices.

    Each slice's eigenpairs below a boundary ``upper`` are kept, ``upper``
    the middle of the last gap wider than ``tol`` below the slice's topmost
    cluster; the next slice keeps those from ``upper`` on, and it must reach
    below ``upper``: a run returns the eigenvalues nearest its shift, every
    one strictly between its lowest and highest, so all from ``upper`` up to
    its own topmost cluster are there.
    The first slice also holds the zero eigenvalues, one per connected
    component.  Each slice is checked complete by counting the eigenvalues
    below its boundary (:func:`_count_below`); a slice that is not, or that
    does not reach below the one before, is run again with twice the
    eigenpairs.
    """
    import scipy.sparse.csgraph

    n = L.shape[0]
    components = scipy.sparse.csgraph.connected_components(L != 0, directed=False)[0]
    values, vectors = [], []
    count, lower, shift, run, misses = 0, -np.inf, sigma0, size + components, 0
    while count < k:
        w, v = _shift_invert(L, M, min(run, n - 2), shift, v0)
        gaps = np.flatnonzero(np.diff(w) > tol)
        gaps = gaps[0.5 * (w[gaps] + w[gaps + 1]) > lower]
        whole = run >= n - 2
        upper = np.inf if whole else (0.5 * float(w[gaps[-1]] + w[gaps[-1] + 1]) if len(gaps) else None)
        take = (w >= lower) & (w < (upper if upper is not None else -np.inf))
        # the run must reach below the boundary, have a gap above it and, by
        # Sylvester's law of inertia, hold every eigenvalue below its own
        # boundary (Lanczos can miss a member of an exactly repeated one)
        below = None if upper is None or np.isinf(upper) else _count_below(L, M, upper)
        complete = upper is not None and (below is None or count + int(take.sum()) == below)
        if (np.isfinite(lower) and not w[0] < lower) or not complete:
            misses += 1
            if whole or misses > 8:
                raise RuntimeError(f"eigenpairs: the spectrum slice above {lower:.6g} could not be completed")
            shift, run = (shift if np.isinf(lower) else lower + 0.5 * (shift - lower)), 2 * run
            continue
        values.append(w[take])
        vectors.append(v[:, take])
        count += int(take.sum())
        spacing = (w[-1] - w[0]) / (len(w) - 1)
        lower, run, misses = upper, size, 0
        shift = upper + (size / 2 - max(2, size // 8)) * spacing
    return np.concatenate(values), np.concatenate(vectors, axis=1)


def _count_below(L, M, x):
    """How many eigenvalues of ``L v = lambda M v`` are below ``x``: the negative pivots of ``L - x M`` (Sylvester).

    ``None`` when the factorisation had to pivot off the diagonal (then its
    pivots are not those of a symmetric ``L D L^T``, and nothing is counted).
    """
    lu = sla.splu((L - x * M).tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    if not np.array_equal(lu.perm_r, lu.perm_c):
        return None
    return int(np.count_nonzero(lu.U.diagonal() < 0))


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
