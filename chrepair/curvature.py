"""Principal curvatures by normal cycles (Cohen-Steiner & Morvan 2003).

The curvature measure of a region ``B`` of a polyhedral surface is the tensor

    T(B) = 1/|B| * sum_edges beta(e) |e ∩ B| e_hat e_hat^T

where ``beta(e)`` is the signed dihedral angle at edge ``e`` (positive where
the surface is convex for outward normals).  Its two eigenvalues of largest
magnitude are the principal curvatures (their eigenvectors are swapped: the
eigenvector of k_max points along the minimum-curvature direction); the third,
close to zero, belongs to the normal.

``B`` is the union of the barycentric cells of a vertex and its one-ring
neighbours.  An edge meets the barycentric cell of each endpoint in half its
length, so per vertex ``T_v = sum_{e ∋ v} beta(e) |e|/2 e e^T`` and
``T(B) = sum_{u in B} T_u / sum_{u in B} A_u``: the estimate is normalised by
area, so it does not depend on mesh resolution.
"""
import numpy as np
import scipy.sparse as sp

from . import mesh as _mesh


def edge_dihedral_angles(V, F):
    """Signed dihedral angles of interior manifold edges.

    Returns
    -------
    E : (e, 2) int
        Edges with exactly two adjacent faces that are consistently oriented.
    beta : (e,) float
        Signed angle between the two face normals: positive on convex edges
        of an outward-wound surface.
    """
    Nf, _ = _mesh.face_normals_and_areas(V, F)
    table = _mesh.EdgeTable(F)
    half, face = table.half, table.face
    h1 = table.start[table.count == 2]
    h2 = h1 + 1
    consistent = np.all(half[h1] == half[h2][:, ::-1], axis=1)
    h1, h2 = h1[consistent], h2[consistent]
    n1, n2 = Nf[face[h1]], Nf[face[h2]]
    a, b = half[h1, 0], half[h1, 1]
    e = V[b] - V[a]
    e_unit = e / np.maximum(np.linalg.norm(e, axis=1, keepdims=True), 1e-300)
    sin = np.einsum("ij,ij->i", np.cross(n1, n2), e_unit)
    cos = np.einsum("ij,ij->i", n1, n2)
    return np.stack([a, b], axis=1), np.arctan2(sin, cos)


def curvature_tensors(V, F, rings=1):
    """Per-vertex normal-cycle curvature tensors averaged over ``rings`` rings.

    Returns
    -------
    T : (n, 3, 3) float
    """
    E, beta = edge_dihedral_angles(V, F)
    vec = V[E[:, 1]] - V[E[:, 0]]
    length = np.linalg.norm(vec, axis=1)
    unit = vec / np.maximum(length, 1e-300)[:, None]
    contrib = (beta * length / 2.0)[:, None, None] * unit[:, :, None] * unit[:, None, :]
    n = len(V)
    T = np.zeros((n, 3, 3))
    np.add.at(T, E[:, 0], contrib)
    np.add.at(T, E[:, 1], contrib)
    area = _mesh.vertex_areas(V, F)
    if rings > 0:
        R = _mesh.ring_adjacency(F, n, rings) + sp.identity(n, format="csr")
        T = (R @ T.reshape(n, 9)).reshape(n, 3, 3)
        area = R @ area
    return T / np.maximum(area, 1e-300)[:, None, None]


def principal_curvatures(V, F, rings=1):
    """Principal curvatures ``k1 >= k2`` per vertex from normal cycles.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        Consistently oriented faces; signs follow the orientation (a sphere
        wound outward has positive curvature).
    rings : int
        Size of the averaging region ``B`` in rings around each vertex.

    Returns
    -------
    k1 : (n,) float
        Maximum curvature.
    k2 : (n,) float
        Minimum curvature.

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=4, radius=2.0)
    >>> k1, k2 = principal_curvatures(s.vertices, s.faces)
    >>> bool(abs(np.median((k1 + k2) / 2) - 0.5) < 0.01)
    True
    """
    V = np.asarray(V, float)
    F = np.asarray(F, np.int64)
    T = curvature_tensors(V, F, rings)
    w, vecs = np.linalg.eigh(T)
    normals = _mesh.vertex_normals(V, F)
    # The eigenvector closest to the surface normal carries no curvature.
    align = np.abs(np.einsum("nij,ni->nj", vecs, normals))
    normal_idx = np.argmax(align, axis=1)
    mask = np.ones_like(w, bool)
    mask[np.arange(len(w)), normal_idx] = False
    tangential = w[mask].reshape(-1, 2)
    return tangential.max(axis=1), tangential.min(axis=1)


def mean_curvature(V, F, rings=1):
    """Mean curvature ``(k1 + k2) / 2`` per vertex, ``(n,) float``."""
    k1, k2 = principal_curvatures(V, F, rings)
    return 0.5 * (k1 + k2)
