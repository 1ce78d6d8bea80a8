"""Cleaning the seams the booleans leave, so the written replica passes MeshLab's self-intersection test.

Where the union cuts through the object and its mirror image, which lie on
each other near the data, manifold3d returns a valid solid whose seams hold
needle and sliver triangles.  Rounded to float32 (as STL stores them) and
welded by position (as slicers weld them), some of these cross their
neighbours.  The faces MeshLab flags, and a few rings of faces around them,
are remeshed isotropically (MeshLab's explicit remeshing, held within a
small distance of the surface), and the mesh is tested again; up to three
rounds, each wider, and a round that would leave the mesh not closed and
2-manifold, or crossing itself no less, is not kept.  A round that would
remesh more than :data:`REMESH_MAX_FACES` faces is not tried: it would
take minutes, and on the seams of a noisy 2.5M-face scan, the one case
measured that large, no such round was kept.

Faces that cross because the input already crossed itself there (a scan's
own defect) are not seams: the remeshing leaves them alone, and they are
counted apart.  What still crosses after the rounds — a fold of the scan, or
its mirror image, which a remeshing held within a small distance of the
surface cannot undo — is cut out, with rings of faces around it where that is
not enough (and, where the filling leaves a hole open, the small pieces such a
cut leaves apart and the faces around the vertices where its holes meet),
and the holes are closed (MeshLab's hole filling, and where faces still
cross after that, its filling that prevents self-intersections), as a
MeshLab user prepares a scan for printing; never where that would move the
surface by more than :data:`REFILL_MAX_MOVE`.  The report says how far it
moved.
"""
import dataclasses
import itertools

import numpy as np
from scipy.spatial import cKDTree

from . import backends as _backends
from . import mesh as _mesh

#: per round: rings of faces around the flagged ones remeshed with them, and the largest
#: distance (bbox diagonals) the remeshed surface may move from the original
ROUNDS = ((3, 1e-4), (5, 3e-4), (7, 3e-4))
#: the most faces a remeshing round may remesh (the seams and the rings around them): MeshLab's
#: remeshing takes about 0.6 ms a face remeshed (scan-like homer at 187k faces: 2,173 / 4,965 /
#: 8,663 faces in 1.6 / 3.4 / 4.9 s), and the rounds kept remeshed at most 900; on the noisy seams
#: of a 2.5M-face scan the rounds remeshed 82k / 132k / 183k faces in 200 / 252 / 421 s, none kept
REMESH_MAX_FACES = 50_000
#: a crossing face whose centroid lies this close (bbox diagonals) to the centroid of a
#: crossing face of the original is the original's (float32 rounding moves it by ~1e-7)
INHERITED_DISTANCE = 1e-5
#: rings of faces cut out around the faces still crossing, step after step, each on what the
#: last left crossing: the smallest cut first, so that as little of the surface as possible is
#: replaced by the filling
REFILL_RINGS = (0, 1, 1, 2, 2, 3, 3)
#: the fillings the refill's steps use, one after the other, each through all of REFILL_RINGS on
#: what the last left crossing: MeshLab's plain hole filling, then, only where faces still cross
#: (a replica that would otherwise not print), its filling with "prevent self-intersections" and
#: what that leaves open filled plainly.  On a noisy scan the plain filling crosses the surface
#: beside its holes (the 2.5M-face scan-like max-planck: 373 faces left after six steps kept); the
#: prevented one did not (373 -> 25 -> 14 -> 0 in three steps), and it comes second so that what
#: the plain filling makes printable stays as it is
REFILL_FILLINGS = ("plain", "prevented")
#: the refill may move the surface by at most this (bbox diagonals, both ways): a fold of a scan
#: is shallow (the shared cow's, along its middle, 1.6 %); where a part passes through another
#: the filling would reshape the object (two boxes through each other: 15 %), and is not kept
REFILL_MAX_MOVE = 0.02
#: a piece of the surface that a cut leaves joined to the rest by no edge, beside the cut and of
#: fewer faces than this, is cut out with it (the size under which MeshLab's "remove isolated
#: pieces" removes a piece by default): a face left alone between cut faces keeps a rim of three
#: edges around it that no filling closes
ISLAND_FACES = 25
#: ... or spanning less than this (its bounding box's diagonal, in bbox diagonals of the mesh): the
#: filling closes the rims of such a piece on their own into a shell apart (on the 2.5M-face
#: scan-like max-planck, two pieces of 56 faces, 0.36 % of the diagonal across); cut out, the
#: surface there moves by about as much, well within REFILL_MAX_MOVE, which the step checks anyway
ISLAND_SPAN = 0.01
#: processor seconds a refill step may take, plus as many per million faces (the cow's and the
#: horse's take under 1 s): MeshLab's hole filling can loop without end on some rims (the horse's
#: broken half, cut out along its seam: over 8 minutes); the refill then stops.  Processor time,
#: not time on the clock, so that a replica's printability does not depend on the machine's load
REFILL_TIMEOUT = 20.0


@dataclasses.dataclass
class SeamReport:
    """What :func:`clean_seams` found and did."""

    crossing_before: int
    crossing_after: int
    rounds: int
    inherited: int = 0
    #: faces of the original that cross it, counted when the cleaned mesh still crosses itself (else None)
    original_crossing: object = None
    #: faces crossing before the cut-out refill (0: none was needed or none was kept), how many of
    #: them were the input's own, the refill's steps kept and the most rings cut out around them in
    #: one, and the largest distance (diagonals) between the surface before and after it
    refilled_crossing: int = 0
    refilled_inherited: int = 0
    refill_steps: int = 0
    refill_rings: int = 0
    refill_moved: float = 0.0
    #: faces of pieces the kept steps' cuts left apart, cut out with them (ISLAND_FACES)
    refill_island_faces: int = 0
    #: faces around the vertices where the holes of the kept steps' cuts met, cut out with them
    refill_pinch_faces: int = 0
    #: of the steps kept, those filled with MeshLab's "prevent self-intersections" (REFILL_FILLINGS)
    refill_prevented_steps: int = 0
    #: the refill stopped because a step's hole filling did not finish in REFILL_TIMEOUT
    refill_timed_out: bool = False
    #: remeshing rounds not tried because they would remesh more than REMESH_MAX_FACES faces
    rounds_too_wide: int = 0
    #: remeshing rounds and refill steps MeshLab failed on (not kept), and MeshLab's reason for the last
    meshlab_failed: int = 0
    meshlab_reason: str = ""

    def to_dict(self):
        return dataclasses.asdict(self)


#: share of a mesh's faces changed beyond which :func:`crossing_after_change` tests the whole mesh
WHOLE_TEST_SHARE = 0.25


def crossing_after_change(V, F, crossing, V2, F2):
    """MeshLab's crossing test of ``(V2, F2)``, a change of ``(V, F)`` whose crossing faces are ``crossing``.

    Equal to :func:`chrepair.backends.self_intersecting_mask` of ``(V2,
    F2)``, which tests every face (4.4 s on a 2M-face mesh), by testing
    only near what changed.  MeshLab tests each pair of faces whose boxes
    meet once, the earlier one first, and the answer depends on the two
    triangles and the vertices they share alone.  A face both meshes hold
    (the same three positions, and after the same faces it came after)
    whose box meets no face that changed (gone from ``F``, new in ``F2``, or
    moved in the order) keeps its answer.  The others, the faces
    near a change and the new ones, are tested on the submesh of every face
    whose box meets theirs, in the faces' order, with their shared vertices:
    each of their pairs is tested as in the whole mesh.  Boxes are found
    through the spheres around them, a superset.  When a quarter of the
    faces or more changed, or a face's three positions are not unique to it,
    the whole mesh is tested.

    Parameters
    ----------
    V, F : arrays
        The mesh before, welded by position.
    crossing : (len(F),) bool
        Its crossing faces.
    V2, F2 : arrays
        The mesh after, welded by position.

    Returns
    -------
    (len(F2),) bool

    Example
    -------
    >>> import trimesh
    >>> a, b = trimesh.creation.box(), trimesh.creation.box()
    >>> _ = b.apply_translation([0.5, 0.5, 0.5])
    >>> c = trimesh.creation.box().apply_translation([3.0, 0, 0])
    >>> V, F = _mesh.concatenate([(a.vertices, a.faces), (c.vertices, c.faces)])
    >>> V2, F2 = _mesh.concatenate([(a.vertices, a.faces), (b.vertices, b.faces)])
    >>> before = _backends.self_intersecting_mask(V, F)
    >>> bool(np.array_equal(crossing_after_change(V, F, before, V2, F2), _backends.self_intersecting_mask(V2, F2)))
    True
    """
    old_key, old_corners = _face_keys(V, F)
    new_key, new_corners = _face_keys(V2, F2)
    order = np.argsort(old_key, kind="stable")
    old_sorted = old_key[order]
    if len(old_sorted) and (np.diff(old_sorted) == 0).any() or len(np.unique(new_key)) != len(new_key):
        return _backends.self_intersecting_mask(V2, F2)
    at = np.minimum(np.searchsorted(old_sorted, new_key), max(len(old_sorted) - 1, 0))
    kept_new = old_sorted[at] == new_key if len(old_sorted) else np.zeros(len(F2), bool)
    source = order[at[kept_new]]
    if not np.array_equal(old_corners[source], new_corners[kept_new]):  # two faces whose keys collide
        return _backends.self_intersecting_mask(V2, F2)
    gone = np.ones(len(F), bool)
    gone[source] = False
    # a kept face that now comes after a face it came before is tested with its pairs again: MeshLab
    # tests a pair earlier face first, and a face beside the other tests one way round only. Every
    # such pair holds a face whose old index is below the largest before it
    moved = np.zeros(len(F2), bool)
    if len(source) > 1:
        moved[np.flatnonzero(kept_new)[1:]] = source[1:] < np.maximum.accumulate(source)[:-1]
    changed = ~kept_new | moved
    if int(changed.sum()) + int(gone.sum()) > WHOLE_TEST_SHARE * len(F2):
        return _backends.self_intersecting_mask(V2, F2)
    result = np.zeros(len(F2), bool)
    result[kept_new] = crossing[source]
    c_old, r_old = _face_spheres(V, F[gone])
    c_new, r_new = _face_spheres(V2, F2)
    near = np.flatnonzero(changed)
    near = np.union1d(near, _meeting(c_new, r_new, np.vstack([c_old, c_new[near]]), np.concatenate([r_old, r_new[near]])))
    if not len(near):
        return result
    result[near] = crossing_of_faces(V2, F2, near, (c_new, r_new))
    return result


def crossing_of_faces(V, F, faces, spheres=None):
    """MeshLab's crossing test's answer for some faces of ``(V, F)``, tested near them only.

    Equal to ``self_intersecting_mask(V, F)[faces]``: the faces are tested on
    the submesh of every face whose box may meet theirs, in the faces' order,
    with their shared vertices, so each of their pairs is tested as in the
    whole mesh (:func:`crossing_after_change`).

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    faces : (k,) int
        Sorted, unique face indices.
    spheres : ((m, 3) float, (m,) float), optional
        :func:`_face_spheres` of ``(V, F)``, when the caller has them.

    Returns
    -------
    (k,) bool

    Example
    -------
    >>> import trimesh
    >>> a, b = trimesh.creation.box(), trimesh.creation.box()
    >>> _ = b.apply_translation([0.5, 0.5, 0.5])
    >>> V, F = _mesh.concatenate([(a.vertices, a.faces), (b.vertices, b.faces)])
    >>> faces = np.arange(0, len(F), 5)
    >>> bool(np.array_equal(crossing_of_faces(V, F, faces), _backends.self_intersecting_mask(V, F)[faces]))
    True
    """
    faces = np.asarray(faces, np.int64)
    if not len(faces):
        return np.zeros(0, bool)
    centres, radii = _face_spheres(V, F) if spheres is None else spheres
    tested = np.union1d(faces, _meeting(centres, radii, centres[faces], radii[faces]))
    used, local = np.unique(F[tested], return_inverse=True)
    mask = _backends.self_intersecting_mask(V[used], local.reshape(-1, 3))
    return mask[np.searchsorted(tested, faces)]


class _OriginalCrossings:
    """Which faces of the original (the merged input) cross it, tested where asked.

    The seam cleaning asks only about the original's faces whose centroid
    lies within :data:`INHERITED_DISTANCE` of a crossing face of the
    replica; those are tested near them (:func:`crossing_of_faces`, the same
    answers as the whole test), which spares the whole test (5.9 s on a
    190k-face scan cut by a plane, whose cap's long faces meet many others).
    The whole original is tested only for its count.
    """

    def __init__(self, V, F, diag):
        self.V, self.F = V, F
        self.radius = INHERITED_DISTANCE * diag
        self.tree = cKDTree(V[F].mean(axis=1))
        self.spheres = _face_spheres(V, F)
        self.known = np.zeros(len(F), bool)
        self.crossing = np.zeros(len(F), bool)

    def near_crossing(self, points):
        """``(k,) bool``: whether a crossing face of the original has its centroid nearer than :data:`INHERITED_DISTANCE` to each point."""
        points = np.asarray(points, np.float64).reshape(-1, 3)
        if not len(points):
            return np.zeros(0, bool)
        lists = self.tree.query_ball_point(points, self.radius)
        owner = np.repeat(np.arange(len(points)), [len(c) for c in lists])
        faces = np.fromiter((f for c in lists for f in c), np.int64, count=len(owner))
        # strictly nearer, as a k-d tree query bounded by the distance counts
        close = np.linalg.norm(self.tree.data[faces] - points[owner], axis=1) < self.radius
        owner, faces = owner[close], faces[close]
        untested = np.unique(faces[~self.known[faces]])
        if len(untested):
            self.crossing[untested] = crossing_of_faces(self.V, self.F, untested, self.spheres)
            self.known[untested] = True
        result = np.zeros(len(points), bool)
        result[owner[self.crossing[faces]]] = True
        return result

    def count(self):
        """How many faces of the original cross it (the whole test)."""
        return int(_backends.self_intersecting_mask(self.V, self.F).sum())


def _mixed(h):
    """A 64-bit mix of each value (splitmix64's finaliser): every input bit moves every output bit."""
    h = h ^ (h >> np.uint64(30))
    h = h * np.uint64(0xBF58476D1CE4E5B9)
    h = h ^ (h >> np.uint64(27))
    h = h * np.uint64(0x94D049BB133111EB)
    return h ^ (h >> np.uint64(31))


def _face_keys(V, F):
    """A hash of each face's three positions, whatever their order, ``(m,) uint64``; and the
    positions, in the order of their hashes, ``(m, 9) float``, to tell colliding keys apart."""
    bits = np.ascontiguousarray(V, np.float64).view(np.uint64)
    with np.errstate(over="ignore"):
        vertex = _mixed(_mixed(_mixed(bits[:, 0]) ^ bits[:, 1]) ^ bits[:, 2])
        corners = np.take_along_axis(F, np.argsort(vertex[F], axis=1, kind="stable"), axis=1)
        h = vertex[corners]
        key = _mixed(_mixed(_mixed(h[:, 0]) ^ h[:, 1]) ^ h[:, 2])
    return key, V[corners].reshape(-1, 9)


def _face_spheres(V, F):
    """Centre and radius of a sphere around each face's bounding box."""
    a, b, c = (_mesh.corner(V, F, k) for k in range(3))
    lo, hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
    return (lo + hi) / 2.0, np.linalg.norm(hi - lo, axis=1) / 2.0


def _meeting(centres, radii, query_centres, query_radii):
    """Indices (sorted) of the spheres ``centres, radii`` that may meet a query sphere: a superset.

    Spheres and queries are taken in classes of radius within a factor of
    two, so that a few large faces do not widen the search around every
    query; within a pair of classes, a sphere is kept when the nearest query
    centre lies within its radius plus the class's largest query radius."""
    if not len(query_centres) or not len(centres):
        return np.zeros(0, np.int64)
    slack = 1e-9 * (float(np.ptp(centres, axis=0).max()) + float(radii.max()))
    classes = np.floor(np.log2(np.maximum(radii, 1e-300))).astype(np.int64)
    query_classes = np.floor(np.log2(np.maximum(query_radii, 1e-300))).astype(np.int64)
    members_of = {c: np.flatnonzero(classes == c) for c in np.unique(classes)}
    meets = np.zeros(len(centres), bool)
    for qc in np.unique(query_classes):
        Q = query_centres[query_classes == qc]
        reach = float(query_radii[query_classes == qc].max()) + slack
        tree, lo, hi = cKDTree(Q), Q.min(axis=0), Q.max(axis=0)
        for members in members_of.values():
            members = members[~meets[members]]
            if not len(members):
                continue
            bound = float(radii[members].max()) + reach
            members = members[((centres[members] >= lo - bound) & (centres[members] <= hi + bound)).all(axis=1)]
            if len(members):
                d = tree.query(centres[members], distance_upper_bound=2.0 * bound)[0]
                meets[members[d <= radii[members] + reach]] = True
    return np.flatnonzero(meets)


def clean_seams(V, F, diag, original=None):
    """Remesh the self-intersecting faces of a closed mesh (and rings around them) until none is left.

    Each round (:data:`ROUNDS`) remeshes a wider neighbourhood, a little more
    freely; a round is kept only when it leaves the mesh closed and 2-manifold
    and crossing itself less.

    Parameters
    ----------
    V : (n, 3) float
        Float32-representable coordinates (the written replica).
    F : (m, 3) int
    diag : float
        The object's bounding-box diagonal, in the units of ``V``.
    original : ((k, 3) float, (l, 3) int), optional
        The surface the replica keeps where nothing was missing (the
        merged input), in the units of ``V``.  When the replica crosses
        itself, the original is tested too, near the crossing faces, and
        crossing faces that are its own (:data:`INHERITED_DISTANCE`) are
        neither remeshed nor counted as seams.

    Returns
    -------
    V, F : arrays
        Welded by position; coordinates rounded to float32.
    report : SeamReport
        ``crossing_before`` / ``crossing_after``: every crossing face, the
        inherited ones (``inherited``, after) included; ``original_crossing``:
        the original's own count, when the cleaned mesh still crosses
        itself (else None); ``refill_*``: the
        cut-out refill after the rounds, when one was kept.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> V, F, report = clean_seams(box.vertices, box.faces, 1.7)
    >>> report.crossing_before, report.crossing_after, report.rounds
    (0, 0, 0)
    """
    V, F = _mesh.weld(V, F)
    crossing = _backends.self_intersecting_mask(V, F)
    before = int(crossing.sum())
    originals = _OriginalCrossings(*_mesh.weld(*original), diag) if before and original is not None else None

    def seams_of(V, F, crossing):
        if originals is None:
            return crossing
        seam = crossing.copy()
        seam[np.flatnonzero(crossing)[originals.near_crossing(V[F[crossing]].mean(axis=1))]] = False
        return seam

    seam = seams_of(V, F, crossing)
    rounds, too_wide, failed = 0, 0, []
    for rings, max_distance in ROUNDS:
        if not seam.any():
            break
        if np.count_nonzero(_mesh.grown_faces(F, len(V), seam, rings)) > REMESH_MAX_FACES:
            too_wide += 1
            continue
        edges = _mesh.edges_unique(F)
        target = float(np.median(np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)))
        rounds += 1
        try:
            V2, F2 = _backends.remesh_faces(V, F, seam, rings, 0.5 * target, max_distance * diag)
        except _backends.MeshLabError as exc:  # not kept, as a round that broke the surface; counted in the report
            failed.append(exc.detail)
            continue
        V2, F2 = _mesh.weld(V2.astype(np.float32).astype(np.float64), F2)
        if _mesh.EdgeTable(F2).counts() != (0, 0, 0):
            continue  # the remeshing broke the surface: this round is not kept
        crossing2 = crossing_after_change(V, F, crossing, V2, F2)
        seam2 = seams_of(V2, F2, crossing2)
        if seam2.sum() < seam.sum():
            V, F, crossing, seam = V2, F2, crossing2, seam2
    refill = {}
    if crossing.any():
        V, F, crossing, seam, refill = _refilled(V, F, crossing, seam, diag, seams_of, failed)
    original_crossing = originals.count() if originals is not None and crossing.any() else None
    return V, F, SeamReport(before, int(crossing.sum()), rounds, int(crossing.sum() - seam.sum()), original_crossing, **refill,
                            rounds_too_wide=too_wide, meshlab_failed=len(failed), meshlab_reason=failed[-1] if failed else "")


def _neighbours(F):
    """The faces' shared edges: the two faces of each and the start vertex of each face's half-edge along it."""
    table = _mesh.EdgeTable(F)
    i, rim = table.paired(), table.open()
    return np.c_[table.face[i], table.face[i + 1]], np.c_[table.half[i, 0], table.half[i + 1, 0]], table.face[rim], table.half[rim, 0]


def cut_islands(V, F, cut, diag, neighbours=None):
    """The pieces of the surface a cut leaves apart: joined to the rest by no edge, beside the cut, and of fewer than
    :data:`ISLAND_FACES` faces or spanning less than :data:`ISLAND_SPAN` of ``diag``.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    cut : (m,) bool
        The faces cut out.
    diag : float
        The mesh's bounding-box diagonal.
    neighbours : tuple, optional
        ``_neighbours(F)``, when it is at hand.

    Returns
    -------
    (m,) bool
        Faces of such pieces (none of ``cut``).

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=2)
    >>> V, F = np.asarray(s.vertices), np.asarray(s.faces)
    >>> one = np.arange(len(F)) == 0
    >>> around = _mesh.grown_faces(F, len(V), one, 1) & ~one
    >>> np.flatnonzero(cut_islands(V, F, around, 2 * 3 ** 0.5)).tolist()  # face 0, left alone
    [0]
    """
    V, F, cut = np.asarray(V), np.asarray(F), np.asarray(cut, bool)
    islands = np.zeros(len(F), bool)
    if not cut.any() or cut.all():
        return islands
    faces = (neighbours or _neighbours(F))[0]
    labels = _mesh.face_labels(len(F), faces[~cut[faces[:, 0]] & ~cut[faces[:, 1]]])
    beside = np.zeros(len(V), bool)
    beside[F[cut].ravel()] = True
    touching = ~cut & beside[F].any(axis=1)
    candidates = np.zeros(labels.max() + 1, bool)
    candidates[labels[touching]] = True
    candidates[labels[cut]] = False  # a cut face is a component of its own
    sizes = np.bincount(labels, minlength=len(candidates))
    apart = candidates & (sizes < ISLAND_FACES)
    # a piece whose faces beside the cut already span ISLAND_SPAN is not narrow: the large rest of
    # the surface is told apart without its bounding box
    wide = np.zeros(len(candidates), bool)
    wide[labels[touching][_spans(V, F, np.flatnonzero(touching), labels) >= ISLAND_SPAN * diag]] = True
    rest = np.flatnonzero(~cut & (candidates & ~apart & ~wide)[labels])
    apart[labels[rest][_spans(V, F, rest, labels) < ISLAND_SPAN * diag]] = True
    islands[~cut & apart[labels]] = True
    return islands


def _spans(V, F, faces, labels):
    """The diagonal of the bounding box of the faces ``faces`` of each label, for each of those faces."""
    if not len(faces):
        return np.zeros(0)
    order = np.argsort(labels[faces], kind="stable")
    first = np.r_[0, np.flatnonzero(np.diff(labels[faces][order])) + 1]
    corners = V[F[faces[order]]]
    span = np.linalg.norm(np.maximum.reduceat(corners.max(axis=1), first) - np.minimum.reduceat(corners.min(axis=1), first), axis=1)
    out = np.empty(len(faces))
    out[order] = np.repeat(span, np.diff(np.r_[first, len(faces)]))
    return out


def rim_pinches(F, n, cut, neighbours=None):
    """The vertices where the rims of the holes a cut leaves meet: more than one open half-edge of the faces kept leaves them.

    MeshLab's hole filling closes each rim on its own: at such a vertex the
    fillings meet and the mesh is left with an edge of more than two faces, or
    open, and the step is not kept.

    Parameters
    ----------
    F : (m, 3) int
    n : int
        Number of vertices.
    cut : (m,) bool
    neighbours : tuple, optional
        ``_neighbours(F)``, when it is at hand.

    Returns
    -------
    (n,) bool

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=2)
    >>> F = np.asarray(s.faces)
    >>> fan = (F == 0).any(axis=1)  # the faces around vertex 0
    >>> two = fan & (np.cumsum(fan) % 2 == 1)  # every other one: holes that meet at vertex 0
    >>> bool(rim_pinches(F, len(s.vertices), two)[0]), int(rim_pinches(F, len(s.vertices), fan).sum())
    (True, 0)
    """
    F, cut = np.asarray(F), np.asarray(cut, bool)
    faces, starts, open_faces, open_starts = neighbours or _neighbours(F)
    rim = np.r_[starts[:, 0][~cut[faces[:, 0]] & cut[faces[:, 1]]], starts[:, 1][cut[faces[:, 0]] & ~cut[faces[:, 1]]], open_starts[~cut[open_faces]]]
    return np.bincount(rim, minlength=n) > 1


def widened_cut(V, F, cut, diag):
    """A cut widened until MeshLab's filling can close each of its holes: with the pieces it leaves apart (:func:`cut_islands`)
    and the faces around the vertices where its holes meet (:func:`rim_pinches`), until there are none.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    cut : (m,) bool
    diag : float

    Returns
    -------
    wider : (m,) bool
        ``cut`` and the faces added.
    island_faces, pinch_faces : int
        The faces added as pieces apart and around the vertices where holes met.

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=2)
    >>> V, F = np.asarray(s.vertices), np.asarray(s.faces)
    >>> fan = (F == 0).any(axis=1)
    >>> wider, islands, pinches = widened_cut(V, F, fan & (np.cumsum(fan) % 2 == 1), 2 * 3 ** 0.5)
    >>> bool(wider[fan].all()), islands + pinches == int(wider.sum() - 3), int(rim_pinches(F, len(V), wider).sum())
    (True, True, 0)
    """
    F = np.asarray(F)
    neighbours = _neighbours(F)
    wider = np.array(cut, bool)
    island_faces = pinch_faces = 0
    while not wider.all():
        apart = cut_islands(V, F, wider, diag, neighbours)
        wider |= apart
        island_faces += int(apart.sum())
        fans = rim_pinches(F, len(V), wider, neighbours)[F].any(axis=1) & ~wider
        if not apart.any() and not fans.any():
            break
        pinch_faces += int(fans.sum())
        wider |= fans
    return wider, island_faces, pinch_faces


def _filled(V, F, mask, rings, cpu_seconds, prevented=False):
    """:func:`chrepair.backends.refill_faces` welded as written (float32), or None after ``cpu_seconds``."""
    filled = _backends.refill_faces(V, F, mask, rings, cpu_seconds=cpu_seconds, prevented=prevented)
    return None if filled is None else _mesh.weld(filled[0].astype(np.float32).astype(np.float64), filled[1])


def _refilled(V, F, crossing, seam, diag, seams_of, failed):
    """The faces still crossing cut out and the holes closed, step by step (:data:`REFILL_RINGS`, with each of
    :data:`REFILL_FILLINGS` in turn while faces still cross); a step is kept
    when it leaves the mesh closed, 2-manifold, in as many parts and crossing itself less, within
    :data:`REFILL_MAX_MOVE` of the surface before the first step (both ways).  A step whose filling
    leaves the mesh open or in more parts is filled again with its cut widened (:func:`widened_cut`:
    the pieces it leaves apart and the faces where its holes meet cut out too).  MeshLab's reason
    for each step it failed on is appended to ``failed``."""
    V0, F0, before, inherited = V, F, int(crossing.sum()), int(crossing.sum() - seam.sum())
    original = _backends.SurfaceQueries(V0, F0)
    parts = _mesh.part_count(F0, len(V0))

    def whole(filled):
        # the filling may close the two rims of a band cut out along a seam each on its own: the
        # mesh is closed but falls apart (the cow's 25 % broken half), which the part count tells
        V2, F2 = filled
        return _mesh.EdgeTable(F2).counts() == (0, 0, 0) and _mesh.part_count(F2, len(V2)) == parts

    steps, widest, moved, timed_out, island_faces, pinch_faces, prevented_steps = 0, 0, 0.0, False, 0, 0, 0
    not_kept = None  # the filling and rings of the last step, when it was not kept
    for filling, rings in itertools.product(REFILL_FILLINGS, REFILL_RINGS):
        if not crossing.any():
            break
        if (filling, rings) == not_kept:
            continue  # the same step on the same mesh: MeshLab's process gives the same result, not kept again
        not_kept = filling, rings
        limit, islands, pinches, prevented = REFILL_TIMEOUT * (1.0 + len(F) / 1e6), 0, 0, filling == "prevented"
        try:
            filled = _filled(V, F, crossing, rings, limit, prevented)
            closed = filled is not None and whole(filled)
            if filled is not None and not closed:
                # a piece the cut left apart, or holes that meet at a vertex, may keep a rim open
                # or join two fillings at an edge: cut out with it, filled again
                wider, islands, pinches = widened_cut(V, F, _mesh.grown_faces(F, len(V), crossing, rings), diag)
                if islands or pinches:
                    filled = _filled(V, F, wider, 0, limit, prevented)
                    closed = filled is not None and whole(filled)
        except _backends.MeshLabError as exc:
            failed.append(exc.detail)
            continue
        if filled is None:
            timed_out = True
            break
        if not closed:
            continue
        V2, F2 = filled
        crossing2 = crossing_after_change(V, F, crossing, V2, F2)
        if not crossing2.sum() < crossing.sum():
            continue
        # how far the surface moved: both ways, vertex to surface
        moved2 = max(original.closest(V2, signed=False)[2].max(), _backends.closest_on_surface(V2, F2, V0, signed=False)[2].max()) / diag
        if moved2 <= REFILL_MAX_MOVE:
            V, F, crossing, steps, widest, moved = V2, F2, crossing2, steps + 1, max(widest, rings), moved2
            island_faces += islands
            pinch_faces += pinches
            prevented_steps += prevented
            not_kept = None
    if not steps:
        return V, F, crossing, seam, {"refill_timed_out": timed_out}
    info = {"refilled_crossing": before, "refilled_inherited": inherited, "refill_steps": steps, "refill_rings": widest, "refill_moved": float(moved),
            "refill_island_faces": island_faces, "refill_pinch_faces": pinch_faces, "refill_prevented_steps": prevented_steps,
            "refill_timed_out": timed_out}
    return V, F, crossing, seams_of(V, F, crossing), info
