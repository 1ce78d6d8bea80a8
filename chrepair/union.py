"""Completing an object with its aligned mirror image, only where data is missing.

A plain union ``O ∪ R`` keeps whatever lies outside, so on an object that is
only approximately symmetric the mirrored copy overwrites real surface
wherever it bulges out; and a Poisson cap invented over a hole survives
wherever it bulges outside the mirrored surface.  Instead the replica is

    replica = (O − K) ∪ (R ∩ K)

where ``K`` covers only the regions where the mirror image brings evidence
the input lacks:

- *evidence* ``S``: faces of ``R`` far (> ``tau``) from every real input
  point, that lie outside ``O`` or whose closest point on ``O`` is invented
  surface (a Poisson cap ``C``: faces of ``O`` far from real points);
- connected pieces of ``S`` that are thin (height < ``min_height``) or
  small are asymmetry of the object, not missing data, and are dropped;
- each remaining piece gives a convex hull of its vertices, their closest
  points on ``O``, and the invented faces of ``O`` it covers; ``K`` is the
  union of those hulls.

Outside ``K`` the replica is the input, face for face; inside ``K`` it is the
mirror image, invented caps included in ``K`` are replaced.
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

    def to_dict(self):
        return dataclasses.asdict(self)


def invented_faces(O_V, O_F, real_points, tau):
    """Faces of ``O`` whose centroid is farther than ``tau`` from every real input point (a Poisson cap), ``(m,) bool``."""
    return cKDTree(real_points).query(O_V[O_F].mean(axis=1))[0] > tau


def completion_regions(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, overlap=None, invented_O=None):
    """The hulls ``K`` where the reflection ``R`` fills data missing from ``O``.

    Parameters
    ----------
    O_V, O_F : arrays
        The merged (watertight) object.
    R_V, R_F : arrays
        Its aligned reflection (watertight, outward).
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
    R_centroids = R_V[R_F].mean(axis=1)
    d_real_R = real_tree.query(R_centroids)[0]
    _, nearest_face, sd_O = _backends.closest_on_surface(O_V, O_F, R_centroids, signed=True)
    evidence = (d_real_R > tau) & ((sd_O > 0) | invented_O[nearest_face])
    idx, labels = _mesh.face_components(R_F, evidence)
    _, R_areas = _mesh.face_normals_and_areas(R_V, R_F)
    hulls, regions = [], []
    invented_idx, invented_labels = _mesh.face_components(O_F, invented_O)
    for lab in np.unique(labels):
        faces = idx[labels == lab]
        area = float(R_areas[faces].sum())
        height = float(d_real_R[faces].max())
        if height < min_height or area < min_area:
            continue
        verts = np.unique(R_F[faces])
        pts = [R_V[verts]]
        closest, _, _ = _backends.closest_on_surface(O_V, O_F, R_V[verts], signed=False)
        # Reach a little past O's surface so the hull overlaps O in volume
        # instead of touching it (exact contact leaves coincident, pinched
        # geometry in the boolean).
        step = closest - R_V[verts]
        length = np.linalg.norm(step, axis=1, keepdims=True)
        pts.append(closest + overlap * step / np.maximum(length, 1e-300))
        # invented caps of O under this piece are replaced with it
        hit = np.unique(nearest_face[faces])
        hit = hit[invented_O[hit]]
        if len(hit):
            cap_labels = np.unique(invented_labels[np.searchsorted(invented_idx, hit)])
            cap_faces = invented_idx[np.isin(invented_labels, cap_labels)]
            pts.append(O_V[np.unique(O_F[cap_faces])])
        hull = _backends.manifold_hull(np.concatenate(pts))
        if hull.is_empty():
            continue
        hulls.append(hull)
        regions.append(CompletionRegion(int(len(faces)), area, height, float(hull.volume())))
    return hulls, regions


def _grown(hull, distance):
    """A convex manifold scaled about its centre so its faces move out by at least ``distance``."""
    box = np.asarray(hull.bounding_box(), float)
    lo, hi = box[:3], box[3:]
    center = 0.5 * (lo + hi)
    half = np.maximum(0.5 * (hi - lo), 1e-12)
    factor = 1.0 + distance / half
    return hull.translate((-center).tolist()).scale(factor.tolist()).translate(center.tolist())


def _drop_slivers(manifold, relative=1e-5):
    """Remove shells whose volume is a negligible share of the whole.

    The thin overlap between the object and the mirrored piece can leave
    microscopic cavities (inverted shells of volume ~1e-6 of the object);
    they are filled.  Real parts and real cavities are far larger.
    """
    import manifold3d

    parts = manifold.decompose()
    if len(parts) <= 1:
        return manifold, 0
    total = sum(abs(p.volume()) for p in parts)
    keep = [p for p in parts if abs(p.volume()) > relative * total]
    return manifold3d.Manifold.compose(keep), len(parts) - len(keep)


def compose_replica(O_V, O_F, reflections, real_points, tau, min_height, min_area, weld_tolerance=None, invented_O=None):
    """``(O − K) ∪ (R ∩ K)`` for each aligned reflection ``R`` in turn.

    Parameters
    ----------
    O_V, O_F : arrays
        Watertight, outward object.
    reflections : list of (V, F)
        Aligned reflections (outward).
    real_points, tau, min_height, min_area, invented_O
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
        weld_tolerance = 1e-7 * _mesh.bbox_diagonal(O_V)
    grow = 0.1 * tau
    try:
        replica = _backends.to_manifold(O_V, O_F, "merged mesh")
        all_regions = []
        for k, (R_V, R_F) in enumerate(reflections):
            R = _backends.to_manifold(R_V, R_F, f"reflection {k}")
            hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, invented_O=invented_O)
            all_regions.append(regions)
            if not hulls:
                continue
            K = _backends.manifold_union(hulls)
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
    replica, dropped = _drop_slivers(replica)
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
