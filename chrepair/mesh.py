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


def unique_rows(A, return_index=False, return_inverse=False, return_counts=False):
    """``np.unique(A, axis=0, ...)`` by one stable sort of the columns.

    ``np.unique`` with ``axis=0`` sorts the rows as records, several times
    slower than :func:`numpy.lexsort` of the columns; the rows, their
    order (lexicographic, first column first), the first indices, the
    inverse and the counts are the same (``tests/test_io.py`` compares
    them).  Only where rows are equal but not bit for bit (``-0.0`` and
    ``0.0`` at the same place) may the sign of the row kept differ.

    Parameters
    ----------
    A : (n, k) array
    return_index, return_inverse, return_counts : bool

    Returns
    -------
    unique : (u, k) array
        And, as asked, ``index`` ``(u,) int`` (first occurrences),
        ``inverse`` ``(n,) int`` and ``counts`` ``(u,) int``.

    Example
    -------
    >>> u, inv = unique_rows(np.array([[1.0, 2.0], [0.0, 5.0], [1.0, 2.0]]), return_inverse=True)
    >>> u.tolist(), inv.tolist()
    ([[0.0, 5.0], [1.0, 2.0]], [1, 0, 1])
    """
    A = np.asarray(A)
    if A.ndim != 2:
        raise ValueError(f"unique_rows: expected a (n, k) array, got shape {A.shape}")
    n = len(A)
    order = np.lexsort(A.T[::-1]) if A.shape[1] else np.arange(n)
    S = A[order]
    first = np.ones(n, bool)
    if n > 1:
        first[1:] = np.any(S[1:] != S[:-1], axis=1)
    out = [S[first]]
    if return_index:
        out.append(order[first])
    if return_inverse:
        inverse = np.empty(n, np.int64)
        inverse[order] = np.cumsum(first) - 1
        out.append(inverse)
    if return_counts:
        out.append(np.diff(np.r_[np.flatnonzero(first), n]))
    return out[0] if len(out) == 1 else tuple(out)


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
    V_unique, inverse = unique_rows(V, return_inverse=True)
    F = inverse[F]
    keep = (F[:, 0] != F[:, 1]) & (F[:, 1] != F[:, 2]) & (F[:, 0] != F[:, 2])
    F = F[keep]
    if len(F):
        # Same triangle with the same orientation listed twice; opposite
        # orientations are kept (they are a real, if odd, double-sided sheet).
        rolled = _canonical_rotation(F)
        _, first = unique_rows(rolled, return_index=True)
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


def corner(V, F, k):
    """The ``k``-th corner of every face, ``(m, 3) float``: ``V[F[:, k]]``, gathered faster (``np.take``)."""
    return np.take(V, F[:, k], axis=0)


def cross_rows(a, b):
    """Row-wise cross products of ``(m, 3)`` arrays, ``(m, 3) float``.

    The same products, in the same order, as ``np.cross(a, b)``, which is
    several times slower on rows (2M rows: 0.23-0.34 against 0.06-0.08 s).

    Example
    -------
    >>> a, b = np.random.default_rng(0).normal(size=(2, 1000, 3))
    >>> bool(np.array_equal(cross_rows(a, b), np.cross(a, b)))
    True
    """
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), np.result_type(a, b))
    np.multiply(a[:, 1], b[:, 2], out=out[:, 0])
    out[:, 0] -= a[:, 2] * b[:, 1]
    np.multiply(a[:, 2], b[:, 0], out=out[:, 1])
    out[:, 1] -= a[:, 0] * b[:, 2]
    np.multiply(a[:, 0], b[:, 1], out=out[:, 2])
    out[:, 2] -= a[:, 1] * b[:, 0]
    return out


def face_normals_and_areas(V, F):
    """Unit face normals and face areas.

    Returns
    -------
    N : (m, 3) float
        Unit normals (zero for zero-area faces).
    A : (m,) float
        Face areas.
    """
    a = corner(V, F, 0)
    cross = cross_rows(corner(V, F, 1) - a, corner(V, F, 2) - a)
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


def face_volume_terms(V, F):
    """Each face's signed tetrahedron volume against the centre of the faces' bounding box.

    A closed shell's terms sum to its enclosed volume whatever the apex; an apex
    inside the mesh's extent keeps the sum exact far from the origin (a scan in
    survey coordinates, 1e5 away, would otherwise lose its volume to rounding).

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int

    Returns
    -------
    (m,) float
    """
    V = np.asarray(V, float)
    F = np.asarray(F)
    if len(F) == 0:
        return np.zeros(0)
    a, b, c = (corner(V, F, k) for k in range(3))
    centre = (np.minimum(np.minimum(a.min(axis=0), b.min(axis=0)), c.min(axis=0))
              + np.maximum(np.maximum(a.max(axis=0), b.max(axis=0)), c.max(axis=0))) / 2.0
    a -= centre
    b -= centre
    c -= centre
    return np.einsum("ij,ij->i", a, cross_rows(b, c)) / 6.0


def signed_volume(V, F):
    """Signed enclosed volume (positive for outward-wound closed meshes).

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(1.0, 2.0, 3.0))
    >>> round(signed_volume(box.vertices + 1e5, box.faces), 9)
    6.0
    """
    return float(face_volume_terms(V, F).sum())


def without_sliver_shells(V, F, relative=1e-5):
    """The mesh without its shells (parts by shared vertices) whose volume is at most ``relative`` of all shells' absolute volumes, and without its cavities.

    As :func:`chrepair.backends.drop_sliver_shells`, on arrays whose shells
    share no vertex (manifold3d's output), without decomposing the manifold:
    manifold3d's ``compose`` leaves out the shells wound inwards, so that a
    closed cavity is filled, and so does this.

    Returns
    -------
    V : (n', 3) float
    F : (m', 3) int
    removed : int
        Shells removed.

    Example
    -------
    >>> import trimesh
    >>> big, speck = trimesh.creation.box(), trimesh.creation.box(extents=(1e-3, 1e-3, 1e-3))
    >>> hollow = trimesh.creation.box(extents=(0.5, 0.5, 0.5))
    >>> V, F = concatenate([(big.vertices, big.faces), (speck.vertices + 5.0, speck.faces), (hollow.vertices, hollow.faces[:, ::-1])])
    >>> W, G, removed = without_sliver_shells(V, F)  # the speck and the cavity go
    >>> len(G), removed
    (12, 2)
    """
    V, F = np.asarray(V, float), np.asarray(F)
    shell = np.unique(component_labels(F, len(V))[F[:, 0]], return_inverse=True)[1].ravel()
    volume = np.bincount(shell, face_volume_terms(V, F))
    keep = volume > relative * np.abs(volume).sum()
    if keep.all():
        return V, F, 0
    used, index = np.unique(F[keep[shell]], return_inverse=True)
    return V[used], index.reshape(-1, 3), int((~keep).sum())


def point_tree(points):
    """A k-d tree of ``points`` (scipy's ``cKDTree``) that answers queries far from them fast too.

    scipy's default tree (balanced, its cells shrunk to the points) answers a
    query point far from every point slowly: the mirror image of a 2M-face
    scan's kept side over its missing side, 600k of 2M queries farther than
    ``tau`` from 100k samples, took 16 s, against 3 s with this tree
    (``docs/benchmarks.md``).  Nearest distances are the same with any exact
    tree; among points equally near a query, the index returned may differ.

    Parameters
    ----------
    points : (k, 3) float

    Example
    -------
    >>> P = np.array([[0.0, 0, 0], [1, 0, 0]])
    >>> point_tree(P).query([[3.0, 4, 0]])[0].tolist()
    [4.47213595499958]
    """
    from scipy.spatial import cKDTree

    return cKDTree(points, leafsize=32, balanced_tree=False, compact_nodes=False)


def bbox_diagonal(V):
    """Length of the axis-aligned bounding-box diagonal."""
    return float(np.linalg.norm(V.max(axis=0) - V.min(axis=0)))


class EdgeTable:
    """The faces' directed half-edges grouped by undirected edge: the one edge sort every edge query shares.

    Half-edge ``k`` of face ``f`` runs from ``F[f, k]`` to ``F[f, (k + 1) % 3]``;
    the half-edges are sorted by their undirected key (``lexsort`` on the
    smaller, then the larger vertex; stable, so half-edges of one edge keep
    their face order).

    Attributes
    ----------
    key : (3m, 2) int
        Undirected key ``(min, max)`` of each sorted half-edge.
    half : (3m, 2) int
        The directed half-edge ``(a, b)``.
    face : (3m,) int
        The face it belongs to.
    start : (e,) int
        Position of the first half-edge of each undirected edge.
    count : (e,) int
        Half-edges (faces) per undirected edge: 1 open, 2 manifold, > 2 non-manifold.
    edge : (3m,) int
        Index of the undirected edge of each sorted half-edge.

    Example
    -------
    >>> t = EdgeTable(np.array([[0, 1, 2], [0, 2, 3]]))
    >>> t.edges().tolist(), t.count.tolist()
    ([[0, 1], [0, 2], [0, 3], [1, 2], [2, 3]], [1, 2, 1, 1, 1])
    """

    def __init__(self, F):
        F = np.asarray(F)
        half = F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
        face = np.repeat(np.arange(len(F)), 3)
        key = np.sort(half, axis=1)
        order = np.lexsort((key[:, 1], key[:, 0]))
        self.key, self.half, self.face = key[order], half[order], face[order]
        new_edge = np.r_[True, np.any(self.key[1:] != self.key[:-1], axis=1)] if len(self.key) else np.zeros(0, bool)
        self.start = np.flatnonzero(new_edge)
        self.count = np.diff(np.r_[self.start, len(self.key)])
        self.edge = np.cumsum(new_edge) - 1

    def edges(self):
        """Unique undirected edges, ``(e, 2) int``, sorted."""
        return self.key[self.start]

    def face_pairs(self):
        """Pairs of faces that share an edge, ``(p, 2) int`` (consecutive faces of each edge)."""
        return self.face_pairs_and_edges()[0]

    def paired(self):
        """Positions ``(p,) int`` of the sorted half-edges whose next one shares their edge: the pairs
        ``(i, i + 1)`` of half-edges along one edge (consecutive, for an edge of more than two faces)."""
        return np.flatnonzero(self.edge[1:] == self.edge[:-1])

    def open(self):
        """Positions ``(k,) int`` of the sorted half-edges whose edge only one face has."""
        return np.flatnonzero((self.count == 1)[self.edge])

    def face_pairs_and_edges(self):
        """:meth:`face_pairs` and the undirected edge ``(p, 2) int`` each pair shares."""
        i = self.paired()
        return np.c_[self.face[i], self.face[i + 1]], self.key[i]

    def counts(self):
        """``(open, non_manifold, reversed_faces)``: open edges (one face), edges of more than two
        faces, and faces touching a two-face edge that both faces traverse the same way."""
        forward = (self.half[:, 0] < self.half[:, 1]).astype(np.int64)
        forward_per_edge = np.add.reduceat(forward, self.start) if len(self.start) else np.zeros(0, np.int64)
        reversed_edge = (self.count == 2) & (forward_per_edge != 1)
        bad_faces = np.unique(self.face[reversed_edge[self.edge]])
        return int((self.count == 1).sum()), int((self.count > 2).sum()), int(len(bad_faces))


def open_half_edges(F):
    """The half-edges ``(a, b)`` of the edges only one face has (the rims of the holes), ``(k, 2) int``.

    Example
    -------
    >>> sorted(open_half_edges(np.array([[0, 1, 2], [0, 2, 3]])).tolist())  # a quad of two triangles
    [[0, 1], [1, 2], [2, 3], [3, 0]]
    """
    table = EdgeTable(F)
    return table.half[table.open()]


def boundary_loops(F, through_pinches=False):
    """The holes' rims of a mesh: each a loop of vertices in the order its faces run its open edges.

    Parameters
    ----------
    F : (m, 3) int
        Oriented faces (no non-manifold edges).
    through_pinches : bool
        Where two holes touch at a vertex (or one rim touches itself), the
        vertex starts two open edges.  By default there is then no loop.
        With ``through_pinches``, a rim arriving there leaves by the open
        edge of the *other* fan of faces around the vertex
        (:func:`_fans`): capping each loop then joins the two
        fans into one disc and the vertex is a manifold one.  A loop may pass
        such a vertex twice (one rim touching itself).  A vertex where more
        than two fans meet gives None still.

    Returns
    -------
    list of (k,) int, or None
        One array per loop, ``[v0, v1, ...]`` with each ``(v_i, v_i+1)`` a
        half-edge of a face; None when a vertex starts two open edges (two
        holes touching at a vertex: no single loop through it) and
        ``through_pinches`` is not given or cannot pair them.

    Example
    -------
    >>> loops = boundary_loops(np.array([[0, 1, 2], [0, 2, 3]]))  # a quad of two triangles
    >>> [loop.tolist() for loop in loops]
    [[0, 1, 2, 3]]
    >>> fan = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 5, 6], [0, 6, 7], [0, 7, 8]])  # two fans touching at 0
    >>> boundary_loops(fan) is None, [loop.tolist() for loop in boundary_loops(fan, through_pinches=True)]
    (True, [[0, 1, 2, 3, 4, 0, 5, 6, 7, 8]])
    """
    table = EdgeTable(F)
    is_open = table.open()
    half, face = table.half[is_open], table.face[is_open]
    if len(half) == 0:
        return []
    if len(np.unique(half[:, 0])) < len(half) and not through_pinches:
        return None
    return _walked_loops(np.asarray(F), half, face)


def _fans(F, v):
    """``{face: fan}`` of the faces around vertex ``v``: two faces are of one fan when a chain of faces
    sharing edges at ``v`` joins them."""
    around = np.flatnonzero((F == v).any(axis=1))
    parent = {int(f): int(f) for f in around}

    def root(f):
        while parent[f] != f:
            parent[f] = parent[parent[f]]
            f = parent[f]
        return f

    by_neighbour = {}
    for f in around.tolist():
        for x in F[f].tolist():
            if x != v:
                by_neighbour.setdefault(x, []).append(f)
    for faces in by_neighbour.values():
        for f in faces[1:]:
            parent[root(f)] = root(faces[0])
    return {f: root(f) for f in parent}


def _walked_loops(F, half, face):
    """:func:`boundary_loops` of the open half-edges ``half`` (of faces ``face``): each followed by the open half-edge
    leaving its end, where two leave (a pinch) the one of the other fan; each loop starts at its lowest vertex."""
    leaving = {}
    for i, a in enumerate(half[:, 0].tolist()):
        leaving.setdefault(a, []).append(i)
    successor = np.full(len(half), -1, np.int64)
    for i, b in enumerate(half[:, 1].tolist()):
        out = leaving.get(b)
        if out is None:  # an open edge leads to a vertex no open edge leaves: not a loop
            return None
        if len(out) == 1:
            successor[i] = out[0]
    for v, out in leaving.items():
        if len(out) == 1:
            continue
        fans = _fans(F, v)
        arriving = np.flatnonzero(half[:, 1] == v)
        if len(out) != 2 or len(arriving) != 2 or len(set(fans.values())) != 2:
            return None
        for i in arriving.tolist():
            other = [o for o in out if fans[int(face[o])] != fans[int(face[i])]]
            if len(other) != 1:
                return None
            successor[i] = other[0]
    if len(np.unique(successor)) < len(successor):
        return None
    loops, seen = [], np.zeros(len(half), bool)
    for first in np.lexsort((half[:, 1], half[:, 0])).tolist():
        if seen[first]:
            continue
        loop, i = [], first
        while not seen[i]:
            seen[i] = True
            loop.append(int(half[i, 0]))
            i = int(successor[i])
        loops.append(np.array(loop))
    return loops


def edges_unique(F):
    """Unique undirected edges, ``(e, 2) int`` with ``e[:, 0] < e[:, 1]``."""
    return EdgeTable(F).edges()


def component_labels(F, n):
    """Connected component (by shared vertices) of each of the ``n`` vertices, ``(n,) int``."""
    from scipy.sparse.csgraph import connected_components

    F = np.asarray(F)
    # two edges of each face join its three vertices; the graph needs neither the third edge nor
    # unique edges (connected_components reads it undirected): ten times faster than the unique edges'
    graph = sp.csr_matrix((np.ones(2 * len(F), np.int8), (F[:, [0, 1]].ravel(), F[:, [1, 2]].ravel())), shape=(n, n))
    return connected_components(graph, directed=False)[1]


def part_count(F, n):
    """Number of connected parts (by shared vertices) of the faces ``F`` over ``n`` vertices; unused vertices do not count.

    Example
    -------
    >>> part_count(np.array([[0, 1, 2], [3, 4, 5]]), 7)
    2
    """
    F = np.asarray(F)
    referenced = np.bincount(F.reshape(-1), minlength=n) > 0
    return int(len(np.unique(component_labels(F, n)[referenced])))


def grown_faces(F, n, mask, rings):
    """The faces ``mask`` grown by ``rings`` rings, as MeshLab's selection dilation grows a selection.

    Each ring adds every face that shares a vertex with a face selected.

    Parameters
    ----------
    F : (m, 3) int
    n : int
        Number of vertices.
    mask : (m,) bool
    rings : int

    Returns
    -------
    (m,) bool

    Example
    -------
    >>> F = np.array([[0, 1, 2], [1, 2, 3], [3, 4, 5], [5, 6, 7]])
    >>> grown_faces(F, 8, np.array([True, False, False, False]), 2).tolist()
    [True, True, True, False]
    """
    F = np.asarray(F)
    grown = np.array(mask, bool)  # a copy, also for no ring
    for _ in range(rings):
        touched = np.zeros(n, bool)
        touched[F[grown].ravel()] = True
        grown = touched[F].any(axis=1)
    return grown


def ring_adjacency(F, n, rings):
    """Vertices within ``rings`` edges of each vertex (no diagonal), sparse ``(n, n)``."""
    F = np.asarray(F)
    # built from the faces' directed edges (both ways; duplicates sum), not
    # from the unique edges: sorting them costs more than the sums on large meshes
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
    return EdgeTable(F).face_pairs()


def face_labels(count, pairs):
    """Connected component of each of ``count`` faces joined by ``pairs`` (``(p, 2) int``): ``(count,) int``.

    Example
    -------
    >>> face_labels(4, np.array([[0, 1], [2, 3]])).tolist()
    [0, 0, 1, 1]
    """
    from scipy.sparse.csgraph import connected_components

    if count == 0:
        return np.zeros(0, np.int64)
    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(count, count))
    return connected_components(graph, directed=False)[1]


def face_components(F, mask):
    """Edge-connected components of the faces selected by ``mask``.

    Returns
    -------
    idx : (k,) int
        The selected faces.
    labels : (k,) int
        Component of each.

    Example
    -------
    >>> F = np.array([[0, 1, 2], [1, 3, 2], [4, 5, 6]])
    >>> idx, labels = face_components(F, np.array([True, True, True]))
    >>> labels.tolist()
    [0, 0, 1]
    """
    idx = np.flatnonzero(mask)
    return idx, face_labels(len(idx), face_adjacency(np.asarray(F)[idx]))


def large_face_regions(F, A, pairs, min_share):
    """Regions of faces joined by ``pairs`` holding at least ``min_share`` of the area ``A``: face indices of each."""
    label = face_labels(len(F), pairs)
    area = np.bincount(label, A, label.max() + 1 if len(label) else 0)
    for region in np.flatnonzero(area >= min_share * A.sum()):
        yield np.flatnonzero(label == region)


def concatenate(meshes):
    """One ``(V, F)`` from several, faces renumbered.

    Example
    -------
    >>> V, F = concatenate([(np.zeros((3, 3)), np.array([[0, 1, 2]])), (np.ones((3, 3)), np.array([[0, 1, 2]]))])
    >>> V.shape, F.tolist()
    ((6, 3), [[0, 1, 2], [3, 4, 5]])
    """
    meshes = list(meshes)
    offsets = np.cumsum([0] + [len(V) for V, _ in meshes[:-1]])
    V = np.concatenate([np.asarray(V, float) for V, _ in meshes])
    F = np.concatenate([np.asarray(F, np.int64) + off for (_, F), off in zip(meshes, offsets)])
    return V, F


def sample_surface(V, F, count, seed=0, face_geometry=None):
    """Area-weighted random points on the surface, with their face normals.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    count : int
        Number of points.
    seed : int
        Seed of the random generator (results are reproducible).
    face_geometry : ((m, 3) float, (m,) float), optional
        :func:`face_normals_and_areas` of ``(V, F)``, when already computed.

    Returns
    -------
    P : (count, 3) float
    N : (count, 3) float
        Unit normals of the faces the points lie on.
    face : (count,) int
        Face index of each point.
    """
    Nf, A = face_normals_and_areas(V, F) if face_geometry is None else face_geometry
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


def wound_outwards(V, F):
    """``F``, or ``F`` flipped when the mesh's signed volume is negative (its faces turn inwards), ``(m, 3) int``.

    Example
    -------
    >>> V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    >>> F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    >>> signed_volume(V, wound_outwards(V, flip_winding(F))) > 0
    True
    """
    F = np.asarray(F)
    return F if signed_volume(np.asarray(V, float), F) >= 0 else flip_winding(F)


def coherent_winding(V, F):
    """The faces turned so that every two-face edge is traversed both ways, each closed part wound outwards.

    What MeshLab's "Re-Orient all faces coherently" does for a scan exported
    with faces wound at random: across each edge shared by two faces, one
    face is turned when both run the edge the same way.  In a connected part
    the winding most of its faces had is kept; a closed part whose volume
    comes out negative is then turned as a whole.  A part that cannot be
    oriented (a Mobius strip) is left as it is, and a mesh already coherent
    is returned as given (wound outwards or not: :func:`wound_outwards`).

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int

    Returns
    -------
    F : (m, 3) int
    turned : (m,) bool
        The faces whose winding was reversed.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> F = box.faces.copy()
    >>> F[:5] = F[:5, ::-1]
    >>> F2, turned = coherent_winding(box.vertices, F)
    >>> int(turned.sum()), bool((F2 == box.faces).all())
    (5, True)
    """
    from scipy.sparse.csgraph import connected_components

    F = np.asarray(F)
    m = len(F)
    if m == 0:
        return F, np.zeros(0, bool)
    # two faces run an edge the same way only if some directed edge occurs twice: a sort of
    # integer keys tells, ten times faster than the edge table a turned face needs
    half = F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2).astype(np.int64)
    keys = np.sort(half[:, 0] * (int(F.max()) + 1) + half[:, 1])
    if not (keys[1:] == keys[:-1]).any():
        return F, np.zeros(m, bool)
    table = EdgeTable(F)
    first = table.start[table.count == 2]
    a, b = table.face[first], table.face[first + 1]
    same_way = table.half[first, 0] == table.half[first + 1, 0]
    if not same_way.any():  # coherent already: each closed part's outward winding is the caller's to check
        return F, np.zeros(m, bool)
    # faces as two nodes each, f as given (f) and f turned (f + m): a pair run the same way joins a
    # to b turned, a pair run both ways a to b; an orientable part splits into two node sets
    src = np.concatenate([a, a + m])
    dst = np.concatenate([np.where(same_way, b + m, b), np.where(same_way, b, b + m)])
    doubled = sp.csr_matrix((np.ones(len(src), np.int8), (src, dst)), shape=(2 * m, 2 * m))
    _, node_label = connected_components(doubled, directed=False)
    _, part = connected_components(sp.csr_matrix((np.ones(len(a), np.int8), (a, b)), shape=(m, m)), directed=False)
    root = np.full(part.max() + 1, -1)
    root[part[::-1]] = np.arange(m)[::-1]  # each part's first face
    orientable = node_label[root] != node_label[root + m]
    turned = (node_label[:m] != node_label[root[part]]) & orientable[part]
    faces_in_part = np.bincount(part)
    majority_turned = np.bincount(part, turned) > faces_in_part / 2.0
    turned ^= majority_turned[part] & orientable[part]
    F = np.where(turned[:, None], F[:, ::-1], F)
    # closed parts outwards: every edge of the part has two faces
    open_face = np.zeros(m, bool)
    open_face[table.face[(table.count != 2)[table.edge]]] = True
    closed = np.bincount(part, open_face, minlength=len(root)) == 0
    inwards = closed & orientable & (np.bincount(part, face_volume_terms(V, F), minlength=len(root)) < 0)
    turned ^= inwards[part]
    F = np.where(inwards[part][:, None], F[:, ::-1], F)
    return np.ascontiguousarray(F), turned


def weld(V, F):
    """Vertices welded by exact position, as an STL reader welds them: ``(V, F)``.

    Unlike :func:`clean`, nothing else is changed: faces that become
    degenerate stay, so a check sees what a slicer sees.

    Example
    -------
    >>> V, F = weld([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 0, 0]], [[0, 1, 2], [3, 0, 2]])
    >>> len(V), F.tolist()
    (3, [[0, 2, 1], [2, 0, 1]])
    """
    Vw, inverse = unique_rows(np.asarray(V, float), return_inverse=True)
    return Vw, inverse[np.asarray(F)]


def collapse_short_edges(V, F, length=0.0, rounds=4):
    """Collapse the edges no longer than ``length`` and drop the faces that become degenerate.

    Rounding coordinates to float32, as STL stores them, can put both ends
    of a sliver edge at one position, and an STL reader then welds them into
    a zero-area face whose edges count three or four faces; the slivers a
    boolean leaves along its seams cross their neighbours.  Collapsing such
    edges first (each group of joined vertices keeps its lowest index's
    position) leaves the faces around them intact.  A collapse that would
    make an edge open or non-manifold is not made: the short edges at its
    vertices are kept, and the rest collapsed again.

    Returns
    -------
    V : (n, 3) float
    F : (k, 3) int
        Without the collapsed faces and the unreferenced vertices.
    collapsed : int
        Edges collapsed.

    Example
    -------
    >>> V = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    >>> F = np.array([[0, 1, 3], [1, 2, 3]])
    >>> V2, F2, n = collapse_short_edges(V, F)
    >>> len(V2), F2.tolist(), n
    (3, [[0, 1, 2]], 1)
    """
    V = np.asarray(V, float)
    F = np.asarray(F, np.int64)
    n = len(V)
    edges = edges_unique(F)
    short = edges[np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1) <= length]
    before = EdgeTable(F).counts()
    kept = np.zeros(n, bool)
    for _ in range(rounds):
        short = short[~(kept[short[:, 0]] | kept[short[:, 1]])]
        if len(short) == 0:
            return V, F, 0
        graph = sp.coo_matrix((np.ones(len(short)), (short[:, 0], short[:, 1])), shape=(n, n))
        _, label = sp.csgraph.connected_components(graph, directed=False)
        first = np.full(label.max() + 1, n, np.int64)
        np.minimum.at(first, label, np.arange(n))
        rep = first[label]
        F2 = rep[F]
        F2 = F2[(F2[:, 0] != F2[:, 1]) & (F2[:, 1] != F2[:, 2]) & (F2[:, 0] != F2[:, 2])]
        table = EdgeTable(F2)
        if table.counts()[:2] <= before[:2]:
            used, F2 = np.unique(F2, return_inverse=True)
            return V[used], F2.reshape(-1, 3), int(len(short))
        bad = np.unique(table.edges()[table.count != 2])
        kept |= np.isin(rep, bad)
    return V, F, 0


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
    _, inverse, counts = unique_rows(V, return_inverse=True, return_counts=True)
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
