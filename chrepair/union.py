"""Completing an object with its aligned mirror image, only where data is missing.

A plain union ``O ∪ R`` keeps whatever lies outside, so on an object that is
only approximately symmetric the mirrored copy overwrites real surface
wherever it bulges out; and a Poisson cap invented over a hole survives
wherever it bulges outside the mirrored surface.  Instead the replica is

    replica = (O − K) ∪ (R ∩ K)

where ``K`` covers only the regions where the mirror image brings evidence
the input lacks:

- *replaceable* faces of ``O``: invented surface (a Poisson bridge or cap
  ``C``: faces far from every real point) and break surfaces of the input (a
  cut's cap, a fragment's uncovered break face: ``chrepair.breaks``).  The
  rest of ``O`` is original surface, which the mirror image never replaces;
- *evidence* ``S``: faces of ``R`` far (> ``tau``) from every real input
  point, that lie outside ``O`` or whose closest point on ``O`` is invented,
  and that are not the mirror image of invented surface (the mirror image of
  a Poisson cap is no evidence of the original surface);
- a connected piece of ``S`` counts only when it is *seated* on replaceable
  surface (at least ``SEATED_SHARE``, a quarter, of its area has its closest
  point of ``O`` there): a mirror image bulging out over original surface is
  asymmetry of the object (a plinth, hair, a raised arm), not missing data;
- pieces that are thin (height < ``min_height``) or small are dropped too;
- each remaining piece is split by a grid into patches, and each patch gives
  a convex hull of its vertices, their closest points on ``O``, and the
  invented faces of ``O`` it covers; ``K`` is the union of those hulls, each
  grown a little so that neighbours overlap (one hull per piece would reach
  across concave parts of the object and replace original surface there).

Outside ``K`` the replica is the input, face for face; inside ``K`` it is the
mirror image: invented caps and break faces included in ``K`` are replaced.
"""
import dataclasses

import numpy as np
from scipy.spatial import cKDTree

from . import backends as _backends
from . import mesh as _mesh
from .errors import MeshError


class UnionError(RuntimeError):
    """The replica could not be built as a valid manifold."""


@dataclasses.dataclass
class CompletionRegion:
    """One region the mirror image fills."""

    faces: int
    area: float
    height: float
    hull_volume: float
    #: share of its area over replaceable surface of the object
    seated: float = 1.0
    #: convex hulls ``K`` is made of for this piece
    patches: int = 1

    def to_dict(self):
        return dataclasses.asdict(self)


#: share of a piece of evidence's area that must lie over replaceable surface
SEATED_SHARE = 0.25
#: edges shorter than this (bbox diagonals) are collapsed after the booleans:
#: the seams' sliver triangles, which welding in float32 (STL) would fold
WELD_TOLERANCE = 1e-5


def invented_faces(O_V, O_F, real_points, tau):
    """Faces of ``O`` whose centroid is farther than ``tau`` from every real input point (a Poisson cap), ``(m,) bool``."""
    return cKDTree(real_points).query(O_V[O_F].mean(axis=1))[0] > tau


def replaceable_faces(O_V, O_F, real_points, on_break, tau):
    """Faces of ``O`` the mirror image may replace: invented, or nearest to a break surface of the input.

    Parameters
    ----------
    O_V : (n, 3) float
    O_F : (m, 3) int
    real_points : (k, 3) float
        Samples of the real input surface.
    on_break : (k,) bool
        Which samples lie on a break surface (``MergeResult.on_break``).
    tau : float
        Far-from-data distance.

    Returns
    -------
    invented : (m,) bool
        Farther than ``tau`` from every real point.
    replaceable : (m,) bool
        Invented, or whose nearest real point is on a break surface.

    Example
    -------
    >>> import numpy as np
    >>> V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 0, 0], [6, 0, 0], [5, 1, 0]], float)
    >>> F = np.array([[0, 1, 2], [3, 4, 5]])
    >>> invented, replaceable = replaceable_faces(V, F, np.array([[0.3, 0.3, 0.0]]), np.array([True]), 0.1)
    >>> invented.tolist(), replaceable.tolist()
    ([False, True], [True, True])
    """
    on_break = np.asarray(on_break, bool)
    if on_break.shape != (len(real_points),):
        raise ValueError("replaceable_faces: on_break must be one flag per real point")
    dist, nearest = cKDTree(real_points).query(O_V[O_F].mean(axis=1))
    invented = dist > tau
    return invented, invented | on_break[nearest]


def completion_regions(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, overlap=None, invented_O=None, replaceable_O=None, patch_size=None):
    """The hulls ``K`` where the reflection ``R`` fills data missing from ``O``.

    Parameters
    ----------
    O_V, O_F : arrays
        The merged (watertight) object.
    R_V, R_F : arrays
        Its aligned reflection (watertight, outward): face ``i`` is the
        mirror image of face ``i`` of ``O``, as
        :func:`chrepair.align.reflect_mesh` makes it.
    real_points : (k, 3) float
        Samples of the real input surface.
    tau : float
        Distance beyond which a surface is "far from data" (input units).
    min_height : float
        A piece of evidence must reach this far from the data.
    min_area : float
        ... and have at least this area.
    invented_O : (m,) bool, optional
        :func:`invented_faces` of ``O``, when the caller has it already.
    replaceable_O : (m,) bool, optional
        :func:`replaceable_faces` of ``O``; by default only the invented
        faces (every face of the input is original surface).
    patch_size : float, optional
        Edge of the grid cells a piece is split into, one convex hull per
        cell (default ``2 * min_height``).

    Returns
    -------
    hulls : list of manifold3d.Manifold
    regions : list of CompletionRegion
    """
    if overlap is None:
        overlap = 0.25 * tau
    real_tree = cKDTree(real_points)
    if invented_O is None:
        invented_O = invented_faces(O_V, O_F, real_points, tau)
    if replaceable_O is None:
        replaceable_O = invented_O
    if patch_size is None:
        patch_size = 2.0 * min_height
    if len(R_F) != len(O_F):
        raise ValueError(f"completion_regions: the reflection must be the mirror image of the object face for face ({len(R_F)} faces, the object {len(O_F)})")
    R_centroids = R_V[R_F].mean(axis=1)
    d_real_R = real_tree.query(R_centroids)[0]
    _, nearest_face, sd_O = _backends.closest_on_surface(O_V, O_F, R_centroids, signed=True)
    # the mirror image of invented surface (a Poisson bridge or cap) is no evidence of the original
    evidence = (d_real_R > tau) & ((sd_O > 0) | invented_O[nearest_face]) & ~invented_O
    idx, labels = _mesh.face_components(R_F, evidence)
    _, R_areas = _mesh.face_normals_and_areas(R_V, R_F)
    hulls, regions = [], []
    invented_idx, invented_labels = _mesh.face_components(O_F, invented_O)
    for lab in np.unique(labels):
        faces = idx[labels == lab]
        area = float(R_areas[faces].sum())
        height = float(d_real_R[faces].max())
        seated = float(R_areas[faces][replaceable_O[nearest_face[faces]]].sum()) / max(area, 1e-300)
        if height < min_height or area < min_area or seated < SEATED_SHARE:
            continue
        piece_hulls = _patch_hulls(O_V, O_F, R_V, R_F, faces, overlap, patch_size, _covered_caps(faces, nearest_face, invented_O, invented_idx, invented_labels))
        if not piece_hulls:
            continue
        hulls += piece_hulls
        hull_volume = float(_backends.manifold_union(piece_hulls).volume())
        regions.append(CompletionRegion(int(len(faces)), area, height, hull_volume, seated, len(piece_hulls)))
    return hulls, regions


def _covered_caps(faces, nearest_face, invented_O, invented_idx, invented_labels):
    """The invented faces of ``O`` in the caps (connected invented regions) that a piece of evidence lies over."""
    hit = np.unique(nearest_face[faces])
    hit = hit[invented_O[hit]]
    if not len(hit):
        return np.zeros(0, int)
    cap_labels = np.unique(invented_labels[np.searchsorted(invented_idx, hit)])
    return invented_idx[np.isin(invented_labels, cap_labels)]


def _patch_hulls(O_V, O_F, R_V, R_F, faces, overlap, patch_size, cap_faces):
    """Convex hulls filling the space between one piece of evidence and ``O``, a hull per grid cell.

    The faces of the piece are grouped by the grid cell (edge
    ``patch_size``) of their centroid.  Each group's hull holds its
    vertices, their closest points on ``O`` pushed ``overlap`` past it (so
    the hull overlaps ``O`` in volume instead of touching it, which would
    leave pinched geometry), and the invented cap faces of ``O`` nearest to
    the group.  Neighbouring groups share the vertices of the edges between
    them, so their hulls meet.  One hull for the whole piece would reach
    across concave parts of the object and replace original surface there.
    """
    C = R_V[R_F[faces]].mean(axis=1)
    _, group = _mesh.unique_rows(np.floor(C / patch_size).astype(np.int64), return_inverse=True)
    verts, corner = np.unique(R_F[faces], return_inverse=True)
    corner = corner.reshape(-1, 3)
    closest, _, _ = _backends.closest_on_surface(O_V, O_F, R_V[verts], signed=False)
    step = closest - R_V[verts]
    length = np.linalg.norm(step, axis=1, keepdims=True)
    below = closest + overlap * step / np.maximum(length, 1e-300)
    cap_group = group[cKDTree(C).query(O_V[O_F[cap_faces]].mean(axis=1))[1]] if len(cap_faces) else np.zeros(0, int)
    hulls = []
    for g in range(int(group.max()) + 1):
        ids = np.unique(corner[group == g])
        pts = [R_V[verts[ids]], below[ids], O_V[np.unique(O_F[cap_faces[cap_group == g]])]]
        hull = _backends.manifold_hull(np.concatenate(pts))
        if not hull.is_empty():
            hulls.append(hull)
    return hulls


def _grown(hull, distance):
    """A convex manifold whose faces all move out by at least ``distance``.

    The hull of its vertices offset to the 8 corners of a cube of half-edge
    ``distance`` (the Minkowski sum with the cube, which holds the ball of
    that radius).  Scaling about the centre would stretch a thin, oblique
    hull far beyond ``distance`` along its length.
    """
    P = np.asarray(hull.to_mesh().vert_properties, float)[:, :3]
    corners = distance * np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    return _backends.manifold_hull((P[:, None, :] + corners[None]).reshape(-1, 3))


def compose_replica(O_V, O_F, reflections, real_points, tau, min_height, min_area, weld_tolerance=None, invented_O=None, replaceable_O=None):
    """``(O − K) ∪ (R ∩ K)`` for each aligned reflection ``R`` in turn.

    Parameters
    ----------
    O_V, O_F : arrays
        Watertight, outward object.
    reflections : list of (V, F)
        Aligned reflections (outward).
    real_points, tau, min_height, min_area, invented_O, replaceable_O
        See :func:`completion_regions`.

    Returns
    -------
    V, F : arrays
        The replica (checked by manifold3d).
    regions : list of list of CompletionRegion
        Per reflection.
    info : dict
        Clean-up done on the boolean result.

    Raises
    ------
    UnionError
        When manifold3d rejects an input or the result.
    """
    if weld_tolerance is None:
        weld_tolerance = WELD_TOLERANCE * _mesh.bbox_diagonal(O_V)
    grow = 0.1 * tau
    try:
        replica = _backends.to_manifold(O_V, O_F, "merged mesh")
        all_regions = []
        for k, (R_V, R_F) in enumerate(reflections):
            R = _backends.to_manifold(R_V, R_F, f"reflection {k}")
            hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, invented_O=invented_O, replaceable_O=replaceable_O)
            all_regions.append(regions)
            if not hulls:
                continue
            # neighbouring hulls share faces; grown a little they overlap in
            # volume instead, and their union has no coincident inner faces
            K = _backends.manifold_union([_grown(h, 0.2 * grow) for h in hulls])
            # R is clipped by a slightly larger K, so the mirrored piece
            # overlaps the remaining object in a thin shell instead of
            # sharing K's faces with it (shared faces leave pinched seams).
            K_big = _backends.manifold_union([_grown(h, grow) for h in hulls])
            replica = (replica - K) + (R ^ K_big)
    except MeshError as exc:
        raise UnionError(str(exc)) from None
    import manifold3d

    # Booleans of near-coincident surfaces (the mirror image of a symmetric
    # object lies on it) leave sliver triangles whose vertices are a rounding
    # error apart; simplifying within a negligible tolerance removes them, so
    # welding by position (as slicers do) keeps the mesh 2-manifold.
    replica = replica.simplify(weld_tolerance) if weld_tolerance > 0 else replica
    replica, dropped = _backends.drop_sliver_shells(replica)
    if replica.status() != manifold3d.Error.NoError:
        raise UnionError(f"manifold3d union failed: {replica.status().name}")
    if replica.is_empty():
        raise UnionError("manifold3d union produced an empty result")
    V, F = _backends.from_manifold(replica)
    # STL readers and slicers weld vertices by position; where the boolean
    # left two sheets meeting at one position (a pinch), welding would make
    # the edges there non-manifold.  Each copy of a shared position is moved
    # 1e-6 of the diagonal towards its own faces, so welding keeps the
    # manifold's topology.
    V, F, pinched = _mesh.separate_coincident_vertices(V, F, 1e-6 * _mesh.bbox_diagonal(O_V))
    return V, F, all_regions, {"sliver_shells_removed": dropped, "weld_tolerance": weld_tolerance, "pinched_vertices_separated": int(pinched)}
