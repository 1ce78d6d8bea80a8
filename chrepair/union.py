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
  point of ``O``, or the first point of ``O`` beneath it, there): a mirror
  image bulging out over original surface is asymmetry of the object (a
  plinth, hair, a raised arm), not missing data;
- pieces that are thin (height < ``min_height``) or small are dropped too,
  unless they lie over replaceable surface for the most part (``CHIP_SEATED``):
  the surface of a lost chip rises little above the break it left;
- each remaining piece is seated (:func:`seat_piece`): a small rigid motion,
  fitted on the mirrored surface around it that lies on original surface,
  moves it onto the object where the missing part begins;
- each remaining piece is split by a grid into patches, and each patch gives
  a convex hull of its vertices, their closest points on ``O``, the
  invented faces of ``O`` it covers, the break faces that look out onto
  the piece (``BREAK_REACH``) and, where the piece restores a thin wall, the
  mirror image's other face behind it (``FAR_SIDE_REACH``); ``K`` is the union of those hulls, each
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
from .align import apply_transform, rotation_deg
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
    #: rigid correction (4 x 4) seating this piece's mirror image on the surface around it
    seat: list = dataclasses.field(default_factory=lambda: np.eye(4).tolist())
    #: the motion it was seated by (``SEAT_MODELS``), None when not moved
    seat_model: object = None
    #: its rotation (degrees) and the largest displacement of the piece's vertices (input units)
    seat_rotation_deg: float = 0.0
    seat_displacement: float = 0.0

    def to_dict(self):
        return dataclasses.asdict(self)


#: share of a piece of evidence's area that must lie over replaceable surface
SEATED_SHARE = 0.25
#: a piece seated at least this much (over a break or a bridge for the most part: the surface of a
#: lost chip or flake) counts however low, and from this share of ``min_area``
CHIP_SEATED = 0.5
CHIP_AREA = 0.1
#: edges shorter than this (bbox diagonals) are collapsed after the booleans:
#: the seams' sliver triangles, which welding in float32 (STL) would fold
WELD_TOLERANCE = 1e-5


def invented_faces(O_V, O_F, real_points, tau):
    """Faces of ``O`` whose centroid is farther than ``tau`` from every real input point (a Poisson cap), ``(m,) bool``."""
    return cKDTree(real_points).query(O_V[O_F].mean(axis=1))[0] > tau


def replaceable_faces(O_V, O_F, real_points, on_break, tau, filled=None):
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
    filled : (m,) bool, optional
        Faces known to have been added where the input has no surface
        (``MergeResult.filled``): invented however near the data.

    Returns
    -------
    invented : (m,) bool
        Farther than ``tau`` from every real point, or ``filled``.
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
    if filled is not None:
        if np.shape(filled) != (len(O_F),):
            raise ValueError("replaceable_faces: filled must be one flag per face")
        invented |= np.asarray(filled, bool)
    return invented, invented | on_break[nearest]


def completion_regions(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, overlap=None, invented_O=None, replaceable_O=None, patch_size=None, seat=True, surface=None, not_seated=None):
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
        A piece of evidence must reach this far from the data ...
    min_area : float
        ... and have at least this area; a piece lying over replaceable
        surface for the most part (``CHIP_SEATED``) counts however low and
        from ``CHIP_AREA`` x ``min_area``.
    invented_O : (m,) bool, optional
        :func:`invented_faces` of ``O``, when the caller has it already.
    replaceable_O : (m,) bool, optional
        :func:`replaceable_faces` of ``O``; by default only the invented
        faces (every face of the input is original surface).
    patch_size : float, optional
        Edge of the grid cells a piece is split into, one convex hull per
        cell (default ``2 * min_height``).
    seat : bool
        Seat each piece on the surface around it (:func:`seat_piece`).
    surface : chrepair.backends.SurfaceQueries, optional
        Of ``O``, when the caller has it (every closest point, inside test and
        ray on ``O`` is asked of it).
    not_seated : list, optional
        Receives a :class:`CompletionRegion` (``patches = 0``) for each piece
        of evidence high and large enough that is left out because it is not
        seated: the mirror image standing out over original surface (the
        object's asymmetry, or a break the input's surface does not show as
        one).

    Returns
    -------
    hulls : list of manifold3d.Manifold
    regions : list of CompletionRegion
    """
    if overlap is None:
        overlap = 0.25 * tau
    real_tree = _mesh.point_tree(real_points)  # the mirror image over missing data lies far from every sample
    if invented_O is None:
        invented_O = invented_faces(O_V, O_F, real_points, tau)
    if replaceable_O is None:
        replaceable_O = invented_O
    if patch_size is None:
        patch_size = 2.0 * min_height
    if len(R_F) != len(O_F):
        raise ValueError(f"completion_regions: the reflection must be the mirror image of the object face for face ({len(R_F)} faces, the object {len(O_F)})")
    if surface is None:
        surface = _backends.SurfaceQueries(O_V, O_F)
    R_centroids = R_V[R_F].mean(axis=1)
    d_real_R = real_tree.query(R_centroids)[0]
    _, nearest_face, sd_O = surface.closest(R_centroids, signed=True)
    # the mirror image of invented surface (a Poisson bridge or cap) is no evidence of the original
    evidence = (d_real_R > tau) & ((sd_O > 0) | invented_O[nearest_face]) & ~invented_O
    idx, labels = _mesh.face_components(R_F, evidence)
    R_normals, R_areas = _mesh.face_normals_and_areas(R_V, R_F)
    # what a piece of evidence covers: its closest point of O, or the first point of O beneath it
    # (along its inward normal) -- over a deep dent (a ball-shaped break) the restored surface is
    # closer to the rim than to the dent's floor it covers
    over_replaceable = replaceable_O[nearest_face]
    if len(idx):
        _, beneath = surface.first_hits(R_centroids, -R_normals)
        over_replaceable = over_replaceable | ((beneath >= 0) & replaceable_O[np.maximum(beneath, 0)])
    hulls, regions = [], []
    O_normals = ring_faces = R_surface = None
    invented_idx, invented_labels = _mesh.face_components(O_F, invented_O)
    break_idx = np.flatnonzero(replaceable_O & ~invented_O)
    if len(break_idx):
        break_normals = _mesh.face_normals_and_areas(O_V, O_F[break_idx])[0]
        break_centroids = O_V[O_F[break_idx]].mean(axis=1)
    for lab in np.unique(labels):
        faces = idx[labels == lab]
        area = float(R_areas[faces].sum())
        height = float(d_real_R[faces].max())
        seated = float(R_areas[faces][over_replaceable[faces]].sum()) / max(area, 1e-300)
        chip = seated >= CHIP_SEATED
        if (height < min_height and not chip) or area < min_area * (CHIP_AREA if chip else 1.0) or seated < SEATED_SHARE:
            if not_seated is not None and height >= min_height and area >= min_area:
                not_seated.append(CompletionRegion(int(len(faces)), area, height, 0.0, seated, 0))
            continue
        if seat and O_normals is None:
            O_normals = _mesh.face_normals_and_areas(O_V, O_F)[0]
        if seat and ring_faces is None:
            # the ring lies on original surface, clear of the break's rim by tau: a mirrored face
            # hovering over the rim would be fitted onto the rim
            rim = cKDTree(O_V[O_F[replaceable_O]].mean(axis=1)).query(R_centroids, distance_upper_bound=tau)[0] <= tau if replaceable_O.any() else np.zeros(len(R_F), bool)
            ring_faces = ~over_replaceable & ~rim
        T, model = seat_piece(O_V, O_F, R_V, R_F, faces, d_real_R, ring_faces, tau, 2.0 * min_height, surface, O_normals, ~replaceable_O) if seat else (np.eye(4), None)
        piece_V = R_V if model is None else apply_transform(R_V, T)
        covered = _covered_caps(faces, nearest_face, invented_O, invented_idx, invented_labels)
        if len(break_idx) and BREAK_REACH:
            # a break face looking out onto the piece bounds the lost part: without it a hull spans only
            # the piece and its closest points, which on a deep break wall (a fragment's side) leave a
            # crevice between the restored surface and the wall
            t, _ = _backends.first_hits(piece_V, R_F[faces], break_centroids + 1e-6 * tau * break_normals, break_normals)
            covered = np.union1d(covered, break_idx[np.isfinite(t) & (t <= BREAK_REACH * tau)])
        hull_faces = faces[~bulging_over_original(faces, over_replaceable, d_real_R, min_height)]
        far_side = None
        if FAR_SIDE_REACH and len(hull_faces):
            if R_surface is None:
                R_surface = _backends.SurfaceQueries(R_V, R_F)
            far_side = _far_side(surface, R_surface, R_centroids, R_normals, hull_faces, evidence, FAR_SIDE_REACH * tau)
            far_side = (far_side[0], apply_transform(far_side[1], T))
        piece_hulls = _patch_hulls(surface, O_V, O_F, piece_V, R_F, hull_faces, overlap, patch_size, covered, far_side)
        if not piece_hulls:
            continue
        hulls += piece_hulls
        hull_volume = float(_backends.manifold_union(piece_hulls).volume())
        rotation = rotation_deg(T[:3, :3])
        piece_points = R_V[np.unique(R_F[faces])]
        shift = float(np.linalg.norm(apply_transform(piece_points, T) - piece_points, axis=1).max())
        regions.append(CompletionRegion(int(len(faces)), area, height, hull_volume, seated, len(piece_hulls), T.tolist(), model, rotation, shift))
    return hulls, regions


#: a break face (replaceable, not invented) that looks out onto a piece of evidence within this many
#: ``tau`` along its normal joins the piece's hulls: the space between them is the lost part (0: off)
BREAK_REACH = 10.0
#: the mirror image's other face behind a piece of evidence, within this many ``tau``, itself evidence, outside
#: ``O`` and with no surface of ``O`` between, joins the piece's hulls: the piece restores a thin wall (a pot's sherd) across
#: its whole thickness, not only the lens between its surface and the hole's rim (0: off)
FAR_SIDE_REACH = 3.0
#: ... and faces away from it: its normal's cosine with the piece's face's is below this
FAR_SIDE_COS = -0.5
#: bounds of a piece's seating correction: its rotation (degrees) and the
#: shift of its ring's centre (``tau`` s)
SEAT_MAX_DEG = 3.0
SEAT_MAX_SHIFT = 1.0
#: fewest ring faces that can seat a piece
SEAT_MIN_FACES = 30
#: the motions a piece may be seated by ("rigid", a free rigid motion, can be
#: added: on a narrow ring it overfits, docs/repair.md §5)
SEAT_MODELS = ("translation", "damped")
#: share of the ring's loss a motion must remove to be kept: a clear fit, not
#: the fitting of a reconstruction's own small asymmetry
SEAT_MIN_GAIN = 0.1
#: a ring closer than this (RMS residual, ``tau`` s) already fits: an exactly
#: symmetric object's mirror image is left exactly where the mirror puts it
SEAT_MIN_RESIDUAL = 0.05


def seat_piece(O_V, O_F, R_V, R_F, faces, d_real_R, on_original, tau, ring_width, surface=None, O_normals=None, O_original=None, iterations=20):
    """A small rigid correction seating one piece of the mirror image on the real surface around it.

    The aligned mirror image fits the object as a whole; an approximately
    symmetric object (a face, a posed figure) or a plane a degree off leaves
    it a little off the real surface where a missing part begins, so the
    piece stands out of or sinks into the object beyond its rim.  The *ring*
    — the faces of ``R`` within ``ring_width`` of the piece that lie on
    original surface (within ``tau`` of a real point, and ``on_original``) —
    is registered to the original faces of ``O`` by Tukey-weighted
    point-to-plane steps (scale ``tau``), and the piece moves with it.

    A ring is a narrow band, so a rotation about it is weakly determined and
    swings the far end of the piece: no free rotation is fitted.  Two
    motions are — a translation, and a rigid motion damped by the piece's
    own displacement (the mean squared displacement of its vertices costs as
    much as the ring's weighted mean squared residual) — and the one whose
    ring has the lowest Tukey loss is kept if it removes at least
    ``SEAT_MIN_GAIN`` of the loss, turns the piece by at most
    ``SEAT_MAX_DEG`` and moves the ring's centre by at most
    ``SEAT_MAX_SHIFT * tau``.  A ring already within ``SEAT_MIN_RESIDUAL``
    tau of the surface (RMS) is not moved.

    Parameters
    ----------
    O_V, O_F : arrays
        The object.
    R_V, R_F : arrays
        The aligned reflection.
    faces : (k,) int
        The piece's faces of ``R``.
    d_real_R : (len(R_F),) float
        Distance of each face of ``R`` to the nearest real input point.
    on_original : (len(R_F),) bool
        Faces of ``R`` over original surface of ``O`` (in :func:`completion_regions`:
        neither their closest point nor the point beneath them on a
        replaceable face, and farther than ``tau`` from every replaceable
        face's centroid).
    tau : float
        Tukey scale of the residuals and unit of the shift bound.
    ring_width : float
        How far from the piece the ring reaches.
    surface : chrepair.backends.SurfaceQueries, optional
        Of ``O`` (built once per object).
    O_normals : (len(O_F), 3) float, optional
        Unit face normals of ``O``, when the caller has them.
    O_original : (len(O_F),) bool, optional
        Faces of ``O`` that are original surface (default: all); a ring face
        whose closest point falls elsewhere (on the break it borders) counts
        for nothing in that step.

    Returns
    -------
    T : (4, 4) float
        Proper rigid transform; the identity when the ring is too small or no
        motion within the bounds brings it closer.
    model : str or None
        Which motion was kept.

    Example
    -------
    A box's "mirror image" raised by 0.004: the piece (its right side) is lowered back.

    >>> import manifold3d
    >>> from chrepair import backends
    >>> V, F = backends.from_manifold(manifold3d.Manifold.cube([2, 2, 2], True).refine(8))
    >>> R_V = V + [0, 0, 0.004]
    >>> C = R_V[F].mean(axis=1)
    >>> T, model = seat_piece(V, F, R_V, F, np.flatnonzero(C[:, 0] > 0.9), np.zeros(len(F)), C[:, 0] < 0.9, 0.01, 0.5)
    >>> model, T[:3, 3].round(6).tolist()
    ('translation', [0.0, 0.0, -0.004])
    """
    identity = np.eye(4)
    C = R_V[R_F].mean(axis=1)
    candidates = np.flatnonzero((d_real_R <= tau) & on_original)
    if len(candidates) < SEAT_MIN_FACES:
        return identity, None
    near = cKDTree(R_V[np.unique(R_F[faces])]).query(C[candidates], distance_upper_bound=ring_width)[0] <= ring_width
    ring = candidates[near]
    if len(ring) < SEAT_MIN_FACES:
        return identity, None
    if surface is None:
        surface = _backends.SurfaceQueries(O_V, O_F)
    O_N = _mesh.face_normals_and_areas(O_V, O_F)[0] if O_normals is None else O_normals
    _, area = _mesh.face_normals_and_areas(R_V, R_F[ring])
    P = C[ring]
    centre = (P * area[:, None]).sum(axis=0) / area.sum()
    X = R_V[np.unique(R_F[faces])] - centre

    def residuals(T):
        Q = apply_transform(P, T)
        q, f, _ = surface.closest(Q, signed=False)
        n = O_N[f]
        r = ((Q - q) * n).sum(axis=1)
        if O_original is not None:
            r = np.where(O_original[f], r, 2.0 * tau)  # beyond the Tukey scale: no weight, the full loss
        return Q, r, n

    def loss(r):
        # Tukey's biweight: a residual beyond tau costs what tau costs
        u = np.minimum((r / tau) ** 2, 1.0)
        return float((area * (1.0 - (1.0 - u) ** 3)).sum())

    _, r0, _ = residuals(identity)
    if np.sqrt((area * r0 * r0).sum() / area.sum()) < SEAT_MIN_RESIDUAL * tau:
        return identity, None
    best, best_loss, best_model = identity, (1.0 - SEAT_MIN_GAIN) * loss(r0), None
    for model in SEAT_MODELS:
        T = identity
        for _ in range(iterations):
            Q, r, n = residuals(T)
            w = area * np.where(np.abs(r) < tau, (1.0 - (r / tau) ** 2) ** 2, 0.0)
            if w.sum() <= 0:
                break
            J = np.hstack([np.cross(Q - centre, n), n])
            A = (J * w[:, None]).T @ J
            b = -(J * w[:, None]).T @ r
            if model == "translation":
                A3 = A[3:, 3:] + 1e-9 * max(np.trace(A[3:, 3:]), 1e-300) * np.eye(3)
                x = np.concatenate([np.zeros(3), np.linalg.solve(A3, b[3:])])
            else:
                if model == "damped":
                    # the cost of the piece's displacement from where the mirror put it
                    Y = apply_transform(X + centre, T)
                    D = Y - (X + centre)
                    weight = w.sum() / len(X)
                    A = A + weight * _displacement_gram(Y - centre)
                    b = b - weight * np.concatenate([np.cross(Y - centre, D).sum(axis=0), D.sum(axis=0)])
                A = A + 1e-9 * max(np.trace(A), 1e-300) * np.eye(6)
                x = np.linalg.solve(A, b)
            step = np.eye(4)
            step[:3, :3] = _rotation(x[:3])
            step[:3, 3] = centre - step[:3, :3] @ centre + x[3:]
            T = step @ T
            if np.linalg.norm(x[:3]) < 1e-7 and np.linalg.norm(x[3:]) < 1e-5 * tau:
                break
        angle = rotation_deg(T[:3, :3])
        shift = float(np.linalg.norm(apply_transform(centre[None], T)[0] - centre))
        if angle > SEAT_MAX_DEG or shift > SEAT_MAX_SHIFT * tau:
            continue
        candidate_loss = loss(residuals(T)[1])
        if candidate_loss < best_loss:
            best, best_loss, best_model = T, candidate_loss, model
    return best, best_model


def _displacement_gram(X):
    """``J^T J`` of the displacements ``w x X + t`` of the points ``X`` with respect to ``(w, t)``, ``(6, 6)``."""
    n = len(X)
    S = X.T @ X  # sum of x x^T
    s = X.sum(axis=0)
    G = np.zeros((6, 6))
    # |w x x|^2 summed: w^T (|x|^2 I - x x^T) w
    G[:3, :3] = np.trace(S) * np.eye(3) - S
    # cross terms: (w x x) . t = w . (x x t) -> sum is [s]_x
    K = np.array([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
    G[:3, 3:] = K
    G[3:, :3] = K.T
    G[3:, 3:] = n * np.eye(3)
    return G


def _rotation(w):
    """Rotation matrix of the rotation vector ``w`` (Rodrigues)."""
    theta = float(np.linalg.norm(w))
    if theta < 1e-15:
        return np.eye(3)
    k = w / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * K @ K


def bulging_over_original(faces, over_replaceable, height, min_height):
    """Which faces of a seated piece are its edge bulging over original surface, not what fills the missing part.

    Where the object is only approximately symmetric, a piece of the mirror
    image that fills a missing part runs on past the break, a little above
    the real surface beside it (an ear posed a little differently on the
    other side).  Those faces -- over original surface (neither their
    closest point of ``O`` nor the point beneath them on a replaceable face)
    and lower than ``min_height`` above the data, as a piece of the object's
    asymmetry is -- are left out of the piece's hulls, so the replica keeps
    the real surface there.  A piece with nothing else is kept whole.

    Parameters
    ----------
    faces : (k,) int
        The piece's faces of ``R``.
    over_replaceable : (l,) bool
        Per face of ``R``: over a replaceable face of ``O``.
    height : (l,) float
        Per face of ``R``: distance of its centroid to the nearest real input point.
    min_height : float

    Returns
    -------
    (k,) bool

    Example
    -------
    >>> bulging_over_original(np.array([0, 1, 2]), np.array([True, False, False]), np.array([0.5, 0.01, 0.5]), 0.03).tolist()
    [False, True, False]
    """
    bulging = ~over_replaceable[faces] & (height[faces] < min_height)
    return bulging if not bulging.all() else np.zeros(len(faces), bool)


def _covered_caps(faces, nearest_face, invented_O, invented_idx, invented_labels):
    """The invented faces of ``O`` in the caps (connected invented regions) that a piece of evidence lies over."""
    hit = np.unique(nearest_face[faces])
    hit = hit[invented_O[hit]]
    if not len(hit):
        return np.zeros(0, int)
    cap_labels = np.unique(invented_labels[np.searchsorted(invented_idx, hit)])
    return invented_idx[np.isin(invented_labels, cap_labels)]


def _far_side(surface, R_surface, R_centroids, R_normals, faces, evidence, reach):
    """Where the mirror image's solid behind ``faces`` (along their inward normals) ends on another face of
    evidence within ``reach`` that faces away, outside ``O``, with no surface of ``O`` crossed on the way:
    ``(faces, points)``."""
    inward = -R_normals[faces]
    origin = R_centroids[faces] + 1e-3 * reach * inward  # inside the solid: a ray from the face itself may hit it
    t_R, hit = R_surface.first_hits(origin, inward)
    t_O, _ = surface.first_hits(origin, inward)
    hit_ = np.maximum(hit, 0)
    facing_away = np.einsum("ij,ij->i", R_normals[hit_], R_normals[faces]) < FAR_SIDE_COS  # a wall's two faces
    keep = (hit >= 0) & (t_R <= reach) & evidence[hit_] & facing_away & ~(t_O < t_R)
    points = origin[keep] + t_R[keep, None] * inward[keep]
    # out in the air, where the wall is missing: not under a bridge inside the object
    outside = surface.closest(points, signed=True)[2] > 0 if len(points) else np.zeros(0, bool)
    return faces[keep][outside], points[outside]


def _patch_hulls(surface, O_V, O_F, R_V, R_F, faces, overlap, patch_size, cap_faces, far_side=None):
    """Convex hulls filling the space between one piece of evidence and ``O``, a hull per grid cell.

    The faces of the piece are grouped by the grid cell (edge
    ``patch_size``) of their centroid.  Each group's hull holds its
    vertices, their closest points on ``O`` pushed ``overlap`` past it (so
    the hull overlaps ``O`` in volume instead of touching it, which would
    leave pinched geometry), and the invented cap faces of ``O`` nearest to
    the group, and the points ``far_side`` gives for its faces (``(faces,
    points)``: the mirror image's other face behind them).  Neighbouring
    groups share the vertices of the edges between them, so their hulls meet.  One hull for the whole piece would reach
    across concave parts of the object and replace original surface there.
    """
    C = R_V[R_F[faces]].mean(axis=1)
    _, group = _mesh.unique_rows(np.floor(C / patch_size).astype(np.int64), return_inverse=True)
    verts, corner = np.unique(R_F[faces], return_inverse=True)
    corner = corner.reshape(-1, 3)
    closest, _, _ = surface.closest(R_V[verts], signed=False)
    step = closest - R_V[verts]
    length = np.linalg.norm(step, axis=1, keepdims=True)
    below = closest + overlap * step / np.maximum(length, 1e-300)
    cap_group = group[cKDTree(C).query(O_V[O_F[cap_faces]].mean(axis=1))[1]] if len(cap_faces) else np.zeros(0, int)
    far_group, far_points = np.zeros(0, int), np.zeros((0, 3))
    if far_side is not None and len(far_side[0]):
        far_group, far_points = group[np.searchsorted(faces, far_side[0])], far_side[1]
    hulls = []
    for g in range(int(group.max()) + 1):
        ids = np.unique(corner[group == g])
        pts = [R_V[verts[ids]], below[ids], O_V[np.unique(O_F[cap_faces[cap_group == g]])], far_points[far_group == g]]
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


def compose_replica(O_V, O_F, reflections, real_points, tau, min_height, min_area, weld_tolerance=None, invented_O=None, replaceable_O=None, seat=True):
    """``(O − K) ∪ (R ∩ K)`` for each aligned reflection ``R`` in turn.

    Parameters
    ----------
    O_V, O_F : arrays
        Watertight, outward object.
    reflections : list of (V, F)
        Aligned reflections (outward).
    real_points, tau, min_height, min_area, invented_O, replaceable_O, seat
        See :func:`completion_regions`.

    Returns
    -------
    V, F : arrays
        The replica (checked by manifold3d).
    regions : list of list of CompletionRegion
        Per reflection.
    info : dict
        Clean-up done on the boolean result, and per reflection the pieces of
        evidence left out as not seated (``not_seated``: dicts of
        :class:`CompletionRegion`).

    Raises
    ------
    UnionError
        When manifold3d rejects an input or the result.
    """
    if weld_tolerance is None:
        weld_tolerance = WELD_TOLERANCE * _mesh.bbox_diagonal(O_V)
    grow = 0.1 * tau
    try:
        replica = merged = _backends.to_manifold(O_V, O_F, "merged mesh")
        surface = _backends.SurfaceQueries(O_V, O_F)
        all_regions, not_seated = [], []
        for k, (R_V, R_F) in enumerate(reflections):
            R = _backends.to_manifold(R_V, R_F, f"reflection {k}")
            left_out = []
            hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, invented_O=invented_O, replaceable_O=replaceable_O, seat=seat, surface=surface, not_seated=left_out)
            not_seated.append([r.to_dict() for r in left_out])
            all_regions.append(regions)
            if not hulls:
                continue
            # the pieces seated by the same correction (the unseated ones: none) are filled together
            groups = {}
            start = 0
            for region in regions:
                key = tuple(np.asarray(region.seat, float).ravel())
                groups.setdefault(key, []).extend(hulls[start:start + region.patches])
                start += region.patches
            for key, group in groups.items():
                T = np.asarray(key, float).reshape(4, 4)
                R_T = R if np.array_equal(T, np.eye(4)) else R.transform(T[:3])
                # neighbouring hulls share faces; grown a little they overlap in
                # volume instead, and their union has no coincident inner faces
                K = _backends.manifold_union([_grown(h, 0.2 * grow) for h in group])
                # R is clipped by a slightly larger K, so the mirrored piece
                # overlaps the remaining object in a thin shell instead of
                # sharing K's faces with it (shared faces leave pinched seams).
                K_big = _backends.manifold_union([_grown(h, grow) for h in group])
                replica = (replica - K) + (R_T ^ K_big)
    except MeshError as exc:
        raise UnionError(str(exc)) from None
    import manifold3d

    # Booleans of near-coincident surfaces (the mirror image of a symmetric
    # object lies on it) leave sliver triangles whose vertices are a rounding
    # error apart; simplifying within a negligible tolerance removes them, so
    # welding by position (as slicers do) keeps the mesh 2-manifold.
    replica = replica.simplify(weld_tolerance) if weld_tolerance > 0 else replica
    replica, dropped, small_parts = _backends.drop_sliver_shells(replica, inputs=[merged])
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
    return V, F, all_regions, {"sliver_shells_removed": dropped, "small_parts_removed": small_parts, "weld_tolerance": weld_tolerance,
                               "pinched_vertices_separated": int(pinched), "not_seated": not_seated}
