"""Break surfaces: the large flat and spherical regions a cut or a break leaves.

A saw cut, a boolean cut's cap, or a fragment's break face that no other
fragment covers is a large planar region; a ball-shaped cut leaves a large
spherical one.  Such a region is where the object ends because it was
damaged, not where its original surface is: the detector sets it aside
(:mod:`chrepair.symmetry.caps`), and the union may cover it with mirrored
surface, never the object's original surface (:mod:`chrepair.union`).

Only exact planes and spheres are found (vertices within a small tolerance
of one fitted surface): a rough, scanned fracture face is not, and is then
treated as original surface (``docs/repair.md``).
"""
import numpy as np
import scipy.sparse as sp

from . import mesh as _mesh


def flat_regions(V, F, min_share=0.02, max_angle_deg=0.5, tolerance=1e-4, pairs=None, face_geometry=None):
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
    pairs : (p, 2) int, optional
        :func:`chrepair.mesh.face_adjacency` of ``F``, when already computed.
    face_geometry : ((m, 3) float, (m,) float), optional
        :func:`chrepair.mesh.face_normals_and_areas` of ``(V, F)``, when already computed.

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
    Nf, A = _mesh.face_normals_and_areas(V, F) if face_geometry is None else face_geometry
    pairs = _mesh.face_adjacency(F) if pairs is None else pairs
    smooth = np.einsum("ij,ij->i", Nf[pairs[:, 0]], Nf[pairs[:, 1]]) > np.cos(np.radians(max_angle_deg))
    flat = np.zeros(len(F), bool)
    for faces in _mesh.large_face_regions(F, A, pairs[smooth], min_share):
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
    R = _mesh.ring_adjacency(F, n, rings).astype(float) + sp.identity(n, format="csr")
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


def spherical_regions(V, F, min_share=0.02, tolerance=1e-3, max_radius=None, pairs=None, face_geometry=None):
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
    pairs : (p, 2) int, optional
        :func:`chrepair.mesh.face_adjacency` of ``F``, when already computed.
    face_geometry : ((m, 3) float, (m,) float), optional
        :func:`chrepair.mesh.face_normals_and_areas` of ``(V, F)``, when already computed.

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
        max_radius = _mesh.bbox_diagonal(V)
    center, radius, rms = _vertex_spheres(V, F, rings=2)
    good = (rms < tolerance * radius) & (radius < max_radius)

    def agree(i, j):
        tol = 0.05 * radius[i]
        return (np.linalg.norm(center[i] - center[j], axis=-1) < tol) & (np.abs(radius[i] - radius[j]) < tol)

    on_sphere = good[F].all(axis=1) & agree(F[:, 0], F[:, 1]) & agree(F[:, 0], F[:, 2])
    pairs = _mesh.face_adjacency(F) if pairs is None else pairs
    pairs = pairs[on_sphere[pairs[:, 0]] & on_sphere[pairs[:, 1]]]
    pairs = pairs[agree(F[pairs[:, 0], 0], F[pairs[:, 1], 0])]
    _, A = _mesh.face_normals_and_areas(V, F) if face_geometry is None else face_geometry
    spherical = np.zeros(len(F), bool)
    for faces in _mesh.large_face_regions(F, A, pairs, min_share):
        if not on_sphere[faces].all():
            continue
        X = V[np.unique(F[faces])]
        origin = X.mean(axis=0)
        q = np.linalg.lstsq(np.c_[2.0 * (X - origin), np.ones(len(X))], np.einsum("ij,ij->i", X - origin, X - origin), rcond=None)[0]
        r = np.sqrt(q[3] + q[:3] @ q[:3])
        if np.abs(np.linalg.norm(X - origin - q[:3], axis=1) - r).max() <= 2.0 * tolerance * r:
            spherical[faces] = True
    return spherical


def break_faces(V, F, tolerance=1e-4, min_share=0.02):
    """Faces on a break surface: :func:`flat_regions` or :func:`spherical_regions`, ``(m,) bool``.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    tolerance : float
        Largest distance of a flat region's vertices from its plane, in the
        mesh's units (spheres: relative to the radius, 10x this over the
        diagonal).
    min_share : float
        Smallest region, as a share of the surface.

    Example
    -------
    >>> import manifold3d
    >>> from chrepair.backends import from_manifold
    >>> ball = manifold3d.Manifold.sphere(1.0, 64)
    >>> V, F = from_manifold(ball - manifold3d.Manifold.cube([4, 4, 2]).translate([-2, -2, 0]))
    >>> bool(break_faces(V, F).all())  # a dome and its flat cut: both can be left by cuts
    True
    >>> V, F = from_manifold(ball.scale([1.0, 1.3, 0.8]))
    >>> bool(break_faces(V, F).any())  # an ellipsoid is neither
    False
    """
    V = np.asarray(V, float)
    F = np.asarray(F)
    if len(F) == 0:
        return np.zeros(0, bool)
    # on the vertices the faces use, centred and scaled to a unit diagonal:
    # the sphere fits are then well conditioned in any unit
    used, Fn = np.unique(F, return_inverse=True)
    Fn = Fn.reshape(F.shape)
    diag = max(_mesh.bbox_diagonal(V[used]), 1e-300)
    Vn = (V[used] - V[used].mean(axis=0)) / diag
    pairs = _mesh.face_adjacency(Fn)
    flat = flat_regions(Vn, Fn, min_share, tolerance=tolerance / diag, pairs=pairs)
    return flat | spherical_regions(Vn, Fn, min_share, tolerance=10.0 * tolerance / diag, pairs=pairs)
