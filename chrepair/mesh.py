"""Plain ``(V, F)`` triangle meshes: validation, cleaning and basic geometry.

Every stage of chrepair passes meshes as two numpy arrays, ``V : (n, 3) float``
and ``F : (m, 3) int``.  This module is the ground floor: it depends on numpy
and scipy only and is used by every other module.
"""
import numpy as np
import scipy.sparse as sp

from .errors import MeshError


def validate(V, F, source="<array>"):
    """Coerce and check a triangle mesh.

    Parameters
    ----------
    V : (n, 3) array_like of float
        Vertex positions.
    F : (m, 3) array_like of int
        Triangles as indices into ``V``.
    source : str
        Name used in error messages (a file path or ``"<array>"``).

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64

    Raises
    ------
    MeshError
        Wrong shapes, no vertices or faces, non-finite coordinates, or face
        indices out of range.

    Example
    -------
    >>> V, F = validate([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> V.dtype, F.dtype, F.shape
    (dtype('float64'), dtype('int64'), (1, 3))
    """
    V = np.asarray(V, dtype=np.float64)
    if V.ndim != 2 or V.shape[1] != 3:
        raise MeshError(source, f"vertices must be (n, 3) floats, got shape {V.shape}")
    if len(V) == 0:
        raise MeshError(source, "mesh has no vertices")
    if not np.all(np.isfinite(V)):
        raise MeshError(source, f"{int((~np.isfinite(V)).any(axis=1).sum())} vertices have non-finite coordinates")
    F = np.asarray(F)
    if F.size == 0:
        raise MeshError(source, "mesh has no faces")
    if F.ndim != 2 or F.shape[1] != 3:
        raise MeshError(source, f"faces must be (m, 3) ints, got shape {F.shape}")
    if not np.issubdtype(F.dtype, np.integer):
        if not np.all(np.isfinite(F)) or not np.all(F == np.round(F)):
            raise MeshError(source, "faces must be (m, 3) ints")
    F = F.astype(np.int64)
    if F.min() < 0 or F.max() >= len(V):
        raise MeshError(source, f"face indices out of range [0, {len(V)})")
    return V, F


def clean(V, F, source="<array>"):
    """Weld coincident vertices, drop degenerate and duplicate faces and unused vertices.

    File formats split vertices along texture seams and normals creases; the
    spectral and curvature computations need one vertex per position.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    source : str
        Name used in error messages.

    Returns
    -------
    V : (k, 3) float64
        Unique, referenced vertices.
    F : (l, 3) int64
        Non-degenerate faces, each triangle once.

    Raises
    ------
    MeshError
        When no non-degenerate face is left.

    Example
    -------
    >>> V = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0]]
    >>> clean(V, [[0, 1, 2], [0, 3, 2]])[1].shape
    (1, 3)
    """
    V, F = validate(V, F, source)
    V_unique, inverse = np.unique(V, axis=0, return_inverse=True)
    F = inverse.reshape(-1)[F]
    keep = (F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])
    F = F[keep]
    if len(F):
        # Same triangle with the same orientation listed twice; opposite
        # orientations are kept (they are a real, if odd, double-sided sheet).
        rolled = _canonical_rotation(F)
        _, first = np.unique(rolled, axis=0, return_index=True)
        F = F[np.sort(first)]
    if len(F) == 0:
        raise MeshError(source, "mesh has no non-degenerate faces")
    used = np.zeros(len(V_unique), bool)
    used[F.reshape(-1)] = True
    remap = np.cumsum(used) - 1
    return V_unique[used], remap[F]


def _canonical_rotation(F):
    shift = np.argmin(F, axis=1)
    idx = (shift[:, None] + np.arange(3)[None, :]) % 3
    return np.take_along_axis(F, idx, axis=1)


def face_normals_and_areas(V, F):
    """Unit face normals and face areas.

    Returns
    -------
    N : (m, 3) float
        Unit normals (zero for zero-area faces).
    A : (m,) float
        Face areas.
    """
    cross = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    double_area = np.linalg.norm(cross, axis=1)
    N = np.divide(cross, double_area[:, None], out=np.zeros_like(cross), where=double_area[:, None] > 0)
    return N, 0.5 * double_area


def vertex_normals(V, F):
    """Area-weighted unit vertex normals, ``(n, 3) float``."""
    N, A = face_normals_and_areas(V, F)
    acc = np.zeros_like(V)
    for k in range(3):
        np.add.at(acc, F[:, k], N * A[:, None])
    length = np.linalg.norm(acc, axis=1, keepdims=True)
    return np.divide(acc, length, out=np.zeros_like(acc), where=length > 0)


def vertex_areas(V, F):
    """Barycentric vertex areas (a third of the adjacent faces' area), ``(n,) float``."""
    _, A = face_normals_and_areas(V, F)
    out = np.zeros(len(V))
    for k in range(3):
        np.add.at(out, F[:, k], A / 3.0)
    return out


def surface_area(V, F):
    """Total surface area."""
    return float(face_normals_and_areas(V, F)[1].sum())


def signed_volume(V, F):
    """Signed enclosed volume (positive for outward-wound closed meshes)."""
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def bbox_diagonal(V):
    """Length of the axis-aligned bounding-box diagonal."""
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


def edges_unique(F):
    """Unique undirected edges, ``(e, 2) int`` with ``e[:, 0] < e[:, 1]``."""
    E = np.sort(F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    return np.unique(E, axis=0)


def _edge_face_counts(F):
    E = np.sort(F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    return np.unique(E, axis=0, return_counts=True)[1]


def non_manifold_edge_count(F):
    """Number of edges shared by more than two faces."""
    return int((_edge_face_counts(F) > 2).sum())


def open_edge_count(F):
    """Number of edges with a single face (boundary edges)."""
    return int((_edge_face_counts(F) == 1).sum())


def adjacency(F, n):
    """Vertex adjacency as a symmetric boolean ``(n, n)`` sparse matrix (no diagonal)."""
    E = edges_unique(F)
    data = np.ones(2 * len(E), bool)
    A = sp.coo_matrix((data, (np.r_[E[:, 0], E[:, 1]], np.r_[E[:, 1], E[:, 0]])), shape=(n, n))
    return A.tocsr()


def component_labels(F, n):
    """Connected component (by shared vertices) of each of the ``n`` vertices, ``(n,) int``."""
    from scipy.sparse.csgraph import connected_components

    return connected_components(adjacency(F, n), directed=False)[1]


def ring_adjacency(F, n, rings):
    """Vertices within ``rings`` edges of each vertex (no diagonal), sparse ``(n, n)``."""
    F = np.asarray(F)
    # built from the faces' directed edges (both ways; duplicates sum), not
    # from the unique edges: sorting them was most of the cost on large meshes
    A = sp.csr_matrix((np.ones(6 * len(F)), (F[:, [0, 1, 2, 1, 2, 0]].ravel(), F[:, [1, 2, 0, 0, 1, 2]].ravel())), shape=(n, n))
    reach = A
    for _ in range(rings - 1):
        reach = reach + reach @ A
    reach = (reach - sp.diags(reach.diagonal())).tocsr()
    reach.eliminate_zeros()
    reach.data[:] = 1
    reach = reach.astype(np.int8)
    reach.sort_indices()
    return reach


def face_adjacency(F):
    """Pairs of faces sharing an edge, ``(p, 2) int`` (each pair once)."""
    F = np.asarray(F)
    E = np.sort(F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    face = np.repeat(np.arange(len(F)), 3)
    order = np.lexsort((E[:, 1], E[:, 0]))
    E, face = E[order], face[order]
    same = np.all(E[1:] == E[:-1], axis=1)
    return np.c_[face[:-1][same], face[1:][same]]


def _large_face_regions(F, A, pairs, min_share):
    """Edge-connected face regions joined by ``pairs`` with at least ``min_share`` of the area ``A``: face indices of each."""
    from scipy.sparse.csgraph import connected_components

    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(F), len(F)))
    count, label = connected_components(graph, directed=False)
    area = np.bincount(label, A, count)
    for region in np.flatnonzero(area >= min_share * A.sum()):
        yield np.flatnonzero(label == region)


def flat_regions(V, F, min_share=0.02, max_angle_deg=0.5, tolerance=1e-4):
    """Faces on large planar regions (a saw cut, a boolean cut's cap, a flat base).

    A region is a set of edge-connected faces whose neighbours' normals differ
    by less than ``max_angle_deg``; it counts when its area is at least
    ``min_share`` of the surface and all its vertices lie within ``tolerance``
    (the mesh's units) of its mean plane, so a finely tessellated curved
    surface, whose neighbouring faces also differ by little, does not.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    min_share : float
    max_angle_deg : float
    tolerance : float

    Returns
    -------
    flat : (m,) bool

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> bool(flat_regions(box.vertices, box.faces).all())
    True
    >>> ball = trimesh.creation.icosphere(subdivisions=4)
    >>> bool(flat_regions(ball.vertices, ball.faces).any())
    False
    """
    V = np.asarray(V, float)
    F = np.asarray(F)
    Nf, A = face_normals_and_areas(V, F)
    pairs = face_adjacency(F)
    smooth = np.einsum("ij,ij->i", Nf[pairs[:, 0]], Nf[pairs[:, 1]]) > np.cos(np.radians(max_angle_deg))
    flat = np.zeros(len(F), bool)
    for faces in _large_face_regions(F, A, pairs[smooth], min_share):
        normal = (Nf[faces] * A[faces, None]).sum(axis=0)
        normal /= np.linalg.norm(normal)
        height = V[np.unique(F[faces])] @ normal
        if np.abs(height - height.mean()).max() <= tolerance:
            flat[faces] = True
    return flat


def _vertex_spheres(V, F, rings):
    """Least-squares sphere through each vertex's ``rings``-neighbourhood: centres, radii, RMS distance."""
    n = len(V)
    X = V - V.mean(axis=0)
    R = ring_adjacency(F, n, rings).astype(float) + sp.identity(n, format="csr")
    # algebraic fit |x|^2 = 2 c.x + k, with rows a = (2x, 2y, 2z, 1): its normal
    # equations summed over every neighbourhood at once by sparse products
    a = np.c_[2.0 * X, np.ones(n)]
    b = np.einsum("ij,ij->i", X, X)
    iu = np.triu_indices(4)
    S_aa = R @ (a[:, :, None] * a[:, None, :])[:, iu[0], iu[1]]
    S_ab = R @ (a * b[:, None])
    S_bb = R @ (b * b)
    count = np.asarray(R.sum(axis=1)).ravel()
    M = np.zeros((n, 4, 4))
    M[:, iu[0], iu[1]] = S_aa
    M[:, iu[1], iu[0]] = S_aa
    M += 1e-12 * np.eye(4)
    p = np.linalg.solve(M, S_ab[:, :, None])[:, :, 0]
    residual = np.maximum(S_bb - 2.0 * np.einsum("ij,ij->i", p, S_ab) + np.einsum("ij,ijk,ik->i", p, M, p), 0.0)
    center = p[:, :3]
    radius = np.sqrt(np.maximum(p[:, 3] + np.einsum("ij,ij->i", center, center), 0.0))
    # the algebraic residual is about 2 r times the geometric distance
    rms = np.sqrt(residual / count) / np.maximum(2.0 * radius, 1e-300)
    return center + V.mean(axis=0), radius, rms


def spherical_regions(V, F, min_share=0.02, tolerance=1e-3, max_radius=None):
    """Faces on large spherical regions (the cap of a ball-shaped cut, a dome).

    A sphere is fitted to every vertex's 2-ring; faces whose vertices fit the
    same sphere (centre and radius within 5 % of the radius, RMS distance
    below ``tolerance`` x radius) are grown into edge-connected regions, and
    a region counts when its area is at least ``min_share`` of the surface and
    one sphere fitted to all its vertices passes within ``2 tolerance`` x
    radius of each.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    min_share : float
    tolerance : float
        Relative to the radius.
    max_radius : float, optional
        Larger spheres are not looked for (default: the bounding-box
        diagonal; flatter regions are :func:`flat_regions`).

    Returns
    -------
    spherical : (m,) bool

    Example
    -------
    >>> import trimesh
    >>> ball = trimesh.creation.icosphere(subdivisions=4)
    >>> bool(spherical_regions(ball.vertices, ball.faces).all())
    True
    >>> box = trimesh.creation.box().subdivide().subdivide()
    >>> bool(spherical_regions(box.vertices, box.faces).any())
    False
    """
    V = np.asarray(V, float)
    F = np.asarray(F)
    if max_radius is None:
        max_radius = bbox_diagonal(V)
    center, radius, rms = _vertex_spheres(V, F, rings=2)
    good = (rms < tolerance * radius) & (radius < max_radius)

    def agree(i, j):
        tol = 0.05 * radius[i]
        return (np.linalg.norm(center[i] - center[j], axis=-1) < tol) & (np.abs(radius[i] - radius[j]) < tol)

    on_sphere = good[F].all(axis=1) & agree(F[:, 0], F[:, 1]) & agree(F[:, 0], F[:, 2])
    pairs = face_adjacency(F)
    pairs = pairs[on_sphere[pairs[:, 0]] & on_sphere[pairs[:, 1]]]
    pairs = pairs[agree(F[pairs[:, 0], 0], F[pairs[:, 1], 0])]
    _, A = face_normals_and_areas(V, F)
    spherical = np.zeros(len(F), bool)
    for faces in _large_face_regions(F, A, pairs, min_share):
        if not on_sphere[faces].all():
            continue
        X = V[np.unique(F[faces])]
        origin = X.mean(axis=0)
        q = np.linalg.lstsq(np.c_[2.0 * (X - origin), np.ones(len(X))], np.einsum("ij,ij->i", X - origin, X - origin), rcond=None)[0]
        r = np.sqrt(q[3] + q[:3] @ q[:3])
        if np.abs(np.linalg.norm(X - origin - q[:3], axis=1) - r).max() <= 2.0 * tolerance * r:
            spherical[faces] = True
    return spherical


def sample_surface(V, F, count, seed=0):
    """Area-weighted random points on the surface, with their face normals.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    count : int
        Number of points.
    seed : int
        Seed of the random generator (results are reproducible).

    Returns
    -------
    P : (count, 3) float
    N : (count, 3) float
        Unit normals of the faces the points lie on.
    face : (count,) int
        Face index of each point.
    """
    Nf, A = face_normals_and_areas(V, F)
    rng = np.random.default_rng(seed)
    face = rng.choice(len(F), size=count, p=A / A.sum())
    u, v = rng.random(count), rng.random(count)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    a, b, c = V[F[face, 0]], V[F[face, 1]], V[F[face, 2]]
    P = a + u[:, None] * (b - a) + v[:, None] * (c - a)
    return P, Nf[face], face


def flip_winding(F):
    """Reverse the orientation of every face, ``(m, 3) int``."""
    return np.ascontiguousarray(F[:, ::-1])


def separate_coincident_vertices(V, F, distance):
    """Move apart distinct vertices that share a position, each towards the centroid of its faces.

    Booleans can return two sheets that meet at one position with separate
    vertex indices (valid topology); an STL reader, welding by position,
    would make that point non-manifold.

    Returns
    -------
    V : (n, 3) float
    F : (m, 3) int
    moved : int
        Number of vertices moved.
    """
    _, inverse, counts = np.unique(V, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    shared = np.flatnonzero(counts[inverse] > 1)
    if len(shared) == 0:
        return V, F, 0
    centroid_sum = np.zeros_like(V)
    degree = np.zeros(len(V))
    C = V[F].mean(axis=1)
    for k in range(3):
        np.add.at(centroid_sum, F[:, k], C)
        np.add.at(degree, F[:, k], 1)
    V = V.copy()
    direction = centroid_sum[shared] / np.maximum(degree[shared], 1)[:, None] - V[shared]
    length = np.linalg.norm(direction, axis=1, keepdims=True)
    V[shared] += distance * direction / np.maximum(length, 1e-300)
    return V, F, len(shared)
