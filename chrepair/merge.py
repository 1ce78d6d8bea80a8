"""Merging aligned fragments (or one partial scan) into one watertight mesh.

Screened Poisson reconstruction (pymeshlab) of an oriented point set sampled
from the inputs.  Choices, all checked:

- normals come from the meshes' outward faces; point clouds without normals
  get estimated, consistently oriented normals; the result's volume sign is
  checked and the surface flipped when the normals were inward;
- fracture faces (faces of a fragment that touch a neighbouring fragment with
  opposite normals: the flat break surfaces) are dropped by default, so
  Poisson closes the gap smoothly instead of reproducing flat break planes;
- Poisson's density is not trimmed (trimming opens holes); instead connected
  components that lie far from every input point (spurious blobs) are removed.
  The largest-component rule is never used: with a middle piece missing, real
  parts of the object are disconnected;
- the octree depth follows the input's resolution: 7, or 8 for a scan whose
  edges are finer than half a depth-7 cell, that surface then decimated to
  depth 7's face count (:func:`poisson_depth`);
- the result is checked to be closed and 2-manifold (manifold3d accepts it);
  otherwise the run fails with the reason;
- when every fragment is a closed mesh and they join without gaps, their
  exact union replaces Poisson's smoothed surface (:func:`exact_union`);
  pieces a scanner left holes in are capped first
  (:func:`fragments_holes_closed`);
- one open mesh (a scan with holes, a cut whose cap is missing) has its holes
  capped, its own faces kept exactly (:func:`holes_closed`); Poisson's
  surface only where that fails, with the reason in ``info["exact_reason"]``;
- the samples of the input that lie on a break surface (a cut's cap, a
  break face no other fragment covers: :mod:`chrepair.breaks`) are flagged,
  for the union to know where the object ends because it was damaged.
"""
import dataclasses
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from . import backends as _backends
from . import mesh as _mesh
from .breaks import break_faces, cloud_triangulation, points_on_breaks
from .errors import MeshError


#: largest distance (bbox diagonals) of a break surface's vertices from its plane
BREAK_TOLERANCE = 1e-4
#: smallest break surface, as a share of its mesh's surface (as small as the
#: smallest completion region, ``RepairOptions.min_area``: a finger's stump counts)
BREAK_MIN_SHARE = 0.002
#: a fragment's uncovered faces are where breaks are expected: an exact flat break counts from
#: this share of the whole set's surface, a spherical or rough one from ``BREAK_MIN_SHARE`` of it;
#: and each from ``BREAK_MIN_SHARE`` of the piece's own (on a small piece of a coarse scan a share
#: of the piece alone is a few triangles of original surface)
FRAGMENT_BREAK_SHARE = 0.0005


def fragment_break_shares(area, total_area):
    """``min_share`` and ``curved_share`` of :func:`chrepair.breaks.break_faces` on a fragment of ``area`` in a set of ``total_area``.

    Example
    -------
    >>> fragment_break_shares(1.0, 1.0), fragment_break_shares(0.01, 1.0)
    ((0.002, 0.002), (0.05, 0.2))
    """
    def share(of_set):
        return min(1.0, max(BREAK_MIN_SHARE, of_set * total_area / max(area, 1e-300)))

    return share(FRAGMENT_BREAK_SHARE), share(BREAK_MIN_SHARE)


class MergeError(RuntimeError):
    """The inputs could not be merged into a valid watertight mesh."""


def is_watertight_manifold(V, F):
    """True when manifold3d accepts the mesh (closed, 2-manifold, consistent winding)."""
    try:
        _backends.to_manifold(V, F)
        return True
    except MeshError:
        return False


def fracture_faces(fragments, tolerance):
    """Per fragment, a boolean mask of its faces (a point cloud: its points) lying on a neighbour with opposite normals.

    A face is a fracture face when its centroid is within ``tolerance`` of
    another fragment's surface (exact closest point) and the neighbour's face
    there points the other way (cos < -0.5): the two sides of a break touch.
    A point cloud's points are tested as a mesh's centroids, with their own
    normals (None when the cloud has none: nothing is dropped from it).
    Point-cloud neighbours are tested against their points and normals.
    """
    normals = [(_mesh.face_normals_and_areas(f.V, f.F)[0] if f.is_mesh else f.N) for f in fragments]
    trees = [(None if f.is_mesh else cKDTree(f.V)) for f in fragments]
    masks = []
    for i, frag in enumerate(fragments):
        if not frag.is_mesh and frag.N is None:
            masks.append(None)
            continue
        C = frag.V[frag.F].mean(axis=1) if frag.is_mesh else frag.V
        mask = np.zeros(len(C), bool)
        for j, other in enumerate(fragments):
            if j == i:
                continue
            if other.is_mesh:
                _, face, dist = _backends.closest_on_surface(other.V, other.F, C, signed=False)
                other_normal = normals[j][face]
            else:
                dist, idx = trees[j].query(C)
                other_normal = other.N[idx] if other.N is not None else np.zeros_like(C)
            opposed = np.einsum("ij,ij->i", normals[i], other_normal) < -0.5
            mask |= (dist <= tolerance) & opposed
        masks.append(mask)
    return masks


#: a point cloud's points stand for the surface within this many of their median nearest-neighbour
#: spacings: of a surface sampled uniformly at random, 99 % lies within 2.6 spacings of a sample and
#: 99.9 % within 3.1 (spot's, 3k-60k samples)
CLOUD_COVER = 3.0


@dataclasses.dataclass
class MergeResult:
    """The merged mesh and what was done to get it.

    Attributes
    ----------
    V, F : arrays
        The watertight merged mesh.
    real_points : (k, 3) float
        Samples of the real input surface (fracture faces excluded): where
        data exists.  Later stages use it to tell real from invented surface.
    on_break : (k,) bool
        Which of ``real_points`` lie on a break surface of the input
        (:func:`chrepair.breaks.break_faces`: a cut's cap, a break face no
        other fragment covers), where the object ends because it was damaged.
    real_surface : (V, F) or None
        The real input surface itself, the mesh fragments without their
        fracture faces (None when every input is a point cloud): exact
        distances to it tell what a replica added.
    skipped : bool
        The input was one watertight mesh and was used as is.
    info : dict
        Depth, point count, dropped fracture faces, removed blobs, checks.
    filled : (m,) bool or None
        Faces of ``F`` the merge added where the input has no surface (the
        caps over one open mesh's holes), known exactly; None when the merge
        does not know them face by face (Poisson's bridges are found by
        their distance to ``real_points``).
    pieces : list of (V, F) or None
        The fragments as closed, outward-wound meshes (scanner holes capped)
        when Poisson's surface stands for them although every one is closed:
        their union pinches where they touch, or leaves gaps.  Once the
        replica is built on Poisson's surface, their own surface is put back
        where the two agree (:mod:`chrepair.resurface`).  None otherwise.
    cover : float
        How far from a real point the input still has surface, in the
        input's units: :data:`CLOUD_COVER` median spacings of the point
        clouds' points, 0 when every input is a mesh (its samples are dense).
        Surface nearer than this to a real point is data, however small the
        later stages' distances are.
    """

    V: np.ndarray
    F: np.ndarray
    real_points: np.ndarray
    skipped: bool
    info: dict
    real_surface: object = None
    on_break: object = None
    filled: object = None
    pieces: object = None
    cover: float = 0.0

    def __post_init__(self):
        if self.on_break is None:
            self.on_break = np.zeros(len(self.real_points), bool)
        if np.shape(self.on_break) != (len(self.real_points),):
            raise ValueError("MergeResult: on_break must be one flag per real point")
        if self.filled is not None and np.shape(self.filled) != (len(self.F),):
            raise ValueError("MergeResult: filled must be one flag per face")


def _oriented_points(fragments, masks, budget):
    """Oriented samples of the real input surface (without the fracture faces ``masks``), which lie on a break surface, and that surface as meshes."""
    # a cloud's points, without those on another fragment's break (``masks``), and its break surfaces,
    # found on those points triangulated (breaks.cloud_triangulation)
    kept = {k: (f.V, f.N) if mask is None else (f.V[~mask], f.N[~mask]) for k, (f, mask) in enumerate(zip(fragments, masks)) if not f.is_mesh}
    clouds = {k: cloud_triangulation(P, N) for k, (P, N) in kept.items()}
    cloud_area = {k: _mesh.surface_area(Q, F) for k, (_, Q, F) in clouds.items()}
    total_area = (sum(_mesh.surface_area(f.V, f.F) for f in fragments if f.is_mesh) + sum(cloud_area.values())) or 1.0
    Ps, Ns, Bs, surfaces = [], [], [], []
    for k, (frag, mask) in enumerate(zip(fragments, masks)):
        if frag.is_mesh:
            F = frag.F
            if _mesh.signed_volume(frag.V, F) < 0:
                F = _mesh.flip_winding(F)
            if mask is not None:
                F = F[~mask]
                if len(F) == 0:
                    continue
            area = _mesh.surface_area(frag.V, F)
            count = max(500, int(budget * area / total_area))
            P, N, face = _mesh.sample_surface(frag.V, F, count, seed=5)
            flat_share, curved_share = fragment_break_shares(area, total_area)
            Bs.append(break_faces(frag.V, F, tolerance=BREAK_TOLERANCE * _mesh.bbox_diagonal(frag.V), min_share=flat_share, curved_share=curved_share)[face])
            surfaces.append((frag.V, F))
        else:
            P, N = kept[k]
            if len(P) == 0:
                continue
            index, Q, F = clouds[k]
            on_break = np.zeros(len(F), bool)
            if len(F):
                flat_share, curved_share = fragment_break_shares(cloud_area[k], total_area)
                on_break = break_faces(Q, F, tolerance=BREAK_TOLERANCE * _mesh.bbox_diagonal(Q), min_share=flat_share, curved_share=curved_share,
                                       crease_rings=2)
            Bs.append(points_on_breaks(P, index, F, on_break))
        Ps.append(P)
        Ns.append(N)
    return np.concatenate(Ps), np.concatenate(Ns), np.concatenate(Bs), surfaces


def estimate_normals(P, k=16, given=None):
    """Consistently oriented normals for a point cloud (open3d), pointing away from the centroid on average.

    ``given`` (n, 3): normals whose directions are kept and only their signs
    made consistent (a cloud whose normals were computed without orientation);
    the overall sign is then the one most of them had.
    """
    pc = _backends.to_open3d_points(P)
    import open3d as o3d

    if given is None:
        pc.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(knn=k))
    else:
        pc.normals = o3d.utility.Vector3dVector(np.asarray(given, float))
    pc.orient_normals_consistent_tangent_plane(k)
    N = np.asarray(pc.normals)
    if given is not None:
        return N if np.einsum("ij,ij->i", N, given).sum() >= 0 else -N
    if np.mean(np.einsum("ij,ij->i", P - P.mean(axis=0), N)) < 0:
        N = -N
    return N


#: Share of neighbouring points whose normals point opposite ways (dot < -0.5) above which a
#: cloud's normals count as not oriented: oriented normals disagree so only across thin parts
#: (the shared meshes' true normals, 5k-100k samples: at most 0.079, the ogre's mouth at 5k),
#: random signs for half the pairs, one normal in ten turned for 0.18.
UNORIENTED_SHARE = 0.15


def opposed_normals_share(P, N, k=8):
    """Share of each point's ``k`` nearest neighbours whose normal points opposite to its own (dot < -0.5).

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(3)
    >>> N = s.vertex_normals.copy()
    >>> round(opposed_normals_share(s.vertices, N), 3)
    0.0
    >>> N[::2] *= -1
    >>> opposed_normals_share(s.vertices, N) > 0.3
    True
    """
    P, N = np.asarray(P, float), np.asarray(N, float)
    _, idx = cKDTree(P).query(P, k=min(k + 1, len(P)))
    dots = np.einsum("ij,ikj->ik", N, N[idx[:, 1:]])
    return float((dots < -0.5).mean())


def _oriented_clouds(fragments):
    """Point clouds with normals estimated where they have none and made consistent where their signs disagree
    (:data:`UNORIENTED_SHARE`), and ``{"normals_reoriented": {name: share of opposed neighbours}}`` for the latter."""
    out, reoriented = [], {}
    for f in fragments:
        if not f.is_mesh:
            if f.N is None:
                f = dataclasses.replace(f, N=estimate_normals(f.V))
            else:
                share = opposed_normals_share(f.V, f.N)
                if share > UNORIENTED_SHARE:
                    f = dataclasses.replace(f, N=estimate_normals(f.V, given=f.N))
                    reoriented[f.name] = share
        out.append(f)
    return out, ({"normals_reoriented": reoriented} if reoriented else {})


def exact_union(fragments, poisson_parts):
    """The closed mesh fragments united exactly (manifold3d), or None with the reason it cannot stand for them.

    Screened Poisson smooths the scanned detail everywhere.  Where every
    fragment is a closed mesh and they overlap or touch where they join,
    their union is the object's real surface exactly.  It is not used when it
    falls into more parts than the Poisson surface ``poisson_parts`` (the
    fragments leave gaps between them, which Poisson bridges), or when,
    welded by position as an STL reader welds it, it crosses itself more
    than the fragments do (a boolean of fragments that share their break
    planes exactly can leave pinched sheets along the joins).

    Returns
    -------
    (V, F) or None
    info : dict
        ``exact``: whether the union is used; ``exact_reason`` when not.
    """
    if not all(f.is_mesh and is_watertight_manifold(f.V, f.F) for f in fragments):
        return None, {"exact": False, "exact_reason": "not every fragment is a closed mesh"}
    try:
        parts = [_backends.to_manifold(f.V, _mesh.wound_outwards(f.V, f.F), f.name) for f in fragments]
    except MeshError as exc:
        return None, {"exact": False, "exact_reason": str(exc)}
    import manifold3d

    union, slivers, small_parts = _backends.drop_sliver_shells(_backends.manifold_union(parts), inputs=parts)
    if union.status() != manifold3d.Error.NoError or union.is_empty():
        return None, {"exact": False, "exact_reason": f"manifold3d: {union.status().name}"}
    pieces = len(union.decompose())
    if pieces > poisson_parts:
        return None, {"exact": False, "exact_reason": f"the fragments leave gaps: their union has {pieces} parts, the Poisson surface bridging them {poisson_parts}"}
    V, F = _backends.from_manifold(union)
    Vw, Fw = _mesh.weld(V, F)
    open_edges, non_manifold, reversed_faces = _mesh.EdgeTable(Fw).counts()
    if open_edges or non_manifold or reversed_faces:
        return None, {"exact": False, "exact_reason": f"welded by position the union has {open_edges} open and {non_manifold} non-manifold edges, {reversed_faces} reversed faces"}
    crossing = int(_backends.self_intersecting_mask(Vw, Fw).sum())
    own = sum(int(_backends.self_intersecting_mask(f.V, f.F).sum()) for f in fragments)
    if crossing > own:
        return None, {"exact": False, "exact_reason": f"the union has {crossing} self-intersecting faces, the fragments {own}"}
    return (V, F), {"exact": True, "sliver_shells_removed": slivers, "small_parts_removed": small_parts}


#: a sample of the input farther than this (bbox diagonals) from Poisson's surface counts as smoothed
#: away (the strict fidelity of issue 10's completion benchmark); ``info["input_surface_moved"]``
SMOOTHED_DISTANCE = 0.0025
def _loop_cap(V, loop):
    """Faces over one hole's rim ``loop``: its corners projected on their best-fit plane and triangulated, wound
    against the rim's open edges (so they close it), or None for a rim of fewer than three corners."""
    if len(loop) < 3:
        return None
    P = V[loop] - V[loop].mean(axis=0)
    u, v = np.linalg.svd(P, full_matrices=False)[2][:2]
    ring = loop[::-1]  # the cap runs each open edge the other way
    xy = np.c_[P[::-1] @ u, P[::-1] @ v]
    x, y = xy[:, 0], xy[:, 1]
    if np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y) < 0:
        xy[:, 1] = -y  # counter-clockwise, as the triangulation takes it, the corners' order kept
    return ring[_backends.triangulate_polygon(xy)]


#: rounds of trimming a hole's rim where its cap crosses the faces there (:func:`holes_closed`)
RIM_TRIM_ROUNDS = 3
#: a crossing face within this many rings of a hole's rim is the rim's, which a trim may remove;
#: one farther away means the mesh crosses itself there, which no cap causes
RIM_RINGS = 2


def _pinched_rim_vertices(F, n):
    """``(n,) bool``: the vertices two open edges start from (two holes, or a hole's rim with itself, touching there)."""
    return np.bincount(_mesh.open_half_edges(F)[:, 0], minlength=n) > 1


def _near_rims(V, F, loops):
    """``(m,) bool``: the faces whose corners all lie within :data:`RIM_RINGS` rings of a rim in ``loops``."""
    rim = np.zeros(len(V), bool)
    rim[np.concatenate(loops)] = True
    near = rim.copy()
    near[_mesh.ring_adjacency(F, len(V), RIM_RINGS)[np.flatnonzero(rim)].indices] = True
    return near[F].all(axis=1)


def holes_closed(V, F, source="<array>", folds=False, own_crossings=False):
    """One open mesh closed by capping its holes, every face of it kept exactly, or None with the reason it cannot be.

    Screened Poisson at the merge's depth smooths a detailed scan
    everywhere (the ogre: 12 % of its surface moved by more than 0.25 % of
    the diagonal, up to 4 %).  A MeshLab user closes a scan's holes
    instead.  Each hole's rim is projected on its best-fit plane and
    triangulated there (manifold3d's ear clipping): a flat-ish cap, as a
    cut leaves, which the mirror image may replace.  The result must be
    closed and 2-manifold, and cross itself nowhere.  Where a jagged rim's
    cap crosses the faces along the rim, those faces are trimmed off the
    rim and the hole capped again (up to :data:`RIM_TRIM_ROUNDS` times), as
    a MeshLab user trims a scan's ragged border before filling its holes;
    a crossing farther from every rim (:data:`RIM_RINGS`) is the mesh's own,
    and it is not capped (with ``folds`` it is, for :func:`folds_patched`).
    Where two holes touch at a vertex (or one rim touches itself), each rim
    runs through it from one fan of faces to the other
    (:func:`chrepair.mesh.boundary_loops` with ``through_pinches``), so the
    caps make the vertex a manifold one; where they cannot (more than two
    fans there, or the caps so made close no 2-manifold), the faces at
    that vertex are trimmed as a crossing rim's are.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        Coherently wound; open.
    source : str
        Named in the reason.
    folds : bool
        When the capped mesh crosses itself away from its rims before any
        rim was trimmed, return it as it is, with ``crosses_itself``: the
        caller unites the shells and patches what still crosses, the scan's
        own folds.
    own_crossings : bool
        The faces that cross each other in the open mesh already are left
        crossing: only what the caps add is tested.  A fragment of a set is
        capped so (:func:`fragments_holes_closed`): a closed fragment that
        crosses itself is united as it is, and the union is refused when it
        crosses itself more than its fragments (:func:`exact_union`).

    Returns
    -------
    (V, F, filled) or None
        The closed mesh, wound outwards (the input's faces first, in their
        order, less those trimmed off a rim), and which of its faces the caps added.
    info : dict
        ``holes_filled`` (the holes, their open edges, the faces added and
        the input's faces trimmed off the rims), and with ``folds``
        ``crosses_itself`` (the crossing faces) when it is returned crossing;
        or ``exact_reason`` when it cannot stand for the input.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> closed, info = holes_closed(box.vertices, box.faces[2:])  # one side of the box open
    >>> V, F, filled = closed
    >>> len(F), int(filled.sum()), info["holes_filled"]
    (12, 2, {'holes': 1, 'open_edges': 4, 'faces_added': 2, 'faces_trimmed': 0})
    """
    open_edges, non_manifold, reversed_faces = _mesh.EdgeTable(F).counts()
    if non_manifold or reversed_faces:
        return None, {"exact_reason": f"{source}: {non_manifold} non-manifold edges, {reversed_faces} edges wound both ways: its holes cannot be capped as they are"}
    F = np.asarray(F, np.int64)
    holes, crosses_itself = None, 0
    parts = _mesh.part_count(F, len(V))
    kept, kept_index = F, np.arange(len(F))
    tested = []

    def crossed_before(index):
        """Which faces ``index`` of the open mesh cross another already: its own crossings (tested once)."""
        if not tested:
            tested.append(_backends.self_intersecting_mask(*_mesh.weld(V, F)))
        return tested[0][index]

    for trim in range(RIM_TRIM_ROUNDS + 1):
        loops = _mesh.boundary_loops(kept, through_pinches=True)
        if loops is None:
            pinched = _pinched_rim_vertices(kept, len(V))
            if trim == RIM_TRIM_ROUNDS or not pinched.any():
                return None, {"exact_reason": f"{source}: two holes touch at a vertex{' once its rims were trimmed' if trim else ''}: their rims are no separate loops to cap"}
            at_pinch = pinched[kept].any(axis=1)  # the faces at a vertex where two rims meet go: one rim runs past it
            kept, kept_index = kept[~at_pinch], kept_index[~at_pinch]
            continue
        holes = len(loops) if holes is None else holes
        caps = [_loop_cap(V, loop) for loop in loops]
        if any(c is None for c in caps):
            return None, {"exact_reason": f"{source}: a hole's rim has fewer than three corners"}
        added = np.concatenate(caps) if caps else np.zeros((0, 3), np.int64)
        Fc = np.r_[kept, added]
        if not is_watertight_manifold(V, Fc) or (trim and _mesh.part_count(Fc, len(V)) != parts):
            pinched = _pinched_rim_vertices(kept, len(V))
            if pinched.any() and trim < RIM_TRIM_ROUNDS:  # capped through its pinches it is no 2-manifold: trimmed there instead
                at_pinch = pinched[kept].any(axis=1)
                kept, kept_index = kept[~at_pinch], kept_index[~at_pinch]
                continue
            return None, {"exact_reason": f"{source}: capping its {holes} holes did not close it into a 2-manifold{' of as many parts' if trim else ''}"}
        # a mesh that crosses itself is no solid to print or unite (Poisson's surface crosses nowhere);
        # shells passing through each other are not united here (:func:`folds_patched` does, given Poisson's surface)
        crossing = _backends.self_intersecting_mask(*_mesh.weld(V, Fc))
        if own_crossings and crossing.any():
            crossing[: len(kept)] &= ~crossed_before(kept_index)
        if not crossing.any():
            break
        near_faces = _near_rims(V, kept, loops)
        own = crossing[: len(kept)]
        far = (own & ~near_faces).any()
        if folds and far and not trim:
            # capped as it is: what the caps cross is the union's to clear (other shells through them) or
            # the patches' (their own rims; a trim there split the teapot and the ogre's cuts in parts)
            crosses_itself = int(crossing.sum())
            break
        if trim == RIM_TRIM_ROUNDS or far:
            return None, {"exact_reason": f"{source}: closed by capping its {holes} holes, it has {int(crossing.sum())} self-intersecting faces"}
        caps_crossing = crossing[len(kept):]
        # what the caps cross, and the faces at the corners of caps that cross each other, go
        at_crossing_caps = np.zeros(len(V), bool)
        at_crossing_caps[added[caps_crossing].ravel()] = True
        drop = own | (near_faces & at_crossing_caps[kept].any(axis=1))
        kept, kept_index = kept[~drop], kept_index[~drop]
    filled = np.r_[np.zeros(len(kept), bool), np.ones(len(added), bool)]
    info = {"holes_filled": {"holes": holes, "open_edges": int(open_edges), "faces_added": int(len(added)), "faces_trimmed": int(len(F) - len(kept))}}
    if crosses_itself:
        info["crosses_itself"] = crosses_itself
    V = np.asarray(V, float)
    if len(kept) < len(F):  # the trimmed faces' own corners are left out
        used, Fc = np.unique(Fc, return_inverse=True)
        V, Fc = V[used], Fc.reshape(-1, 3)
    return (V, _mesh.wound_outwards(V, Fc), filled), info


#: more shells, or overlapping pairs of shells' bounding boxes, than this: the crossings are counted on the whole mesh
OVERLAP_BOXES = 64


def united_shells(V, F, source="<array>"):
    """A closed mesh whose shells pass through each other, united into one solid where that clears the crossings.

    A scan or a model may hold several closed shells that overlap (a tail
    modelled into a body, a piece a cut severed that still reaches into the
    rest): each is clean, but the surfaces cross where they meet, and no
    printer or boolean takes that.  Their union (manifold3d) keeps every face
    outside the others and removes what lies inside; it is used when it
    crosses itself less than the mesh did where the shells' bounding boxes
    overlap (elsewhere they cannot cross each other).  Shells wound inwards (a cavity)
    and meshes of one shell are left as they are.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        Closed, 2-manifold, wound outwards.
    source : str
        Named in errors.

    Returns
    -------
    V, F : arrays
        The union, or the input unchanged.
    info : dict
        ``shells_united`` (the number of shells), ``parts_after`` (the
        union's parts: shells apart from the others stay apart) and
        ``shell_crossings`` (the crossing faces before and after, where the
        shells' bounding boxes overlap) when the union was used; empty otherwise.

    Example
    -------
    >>> import trimesh
    >>> a, b = trimesh.creation.box(), trimesh.creation.box().apply_translation([0.5, 0.3, 0.2])
    >>> V, F = np.r_[a.vertices, b.vertices], np.r_[a.faces, b.faces + 8]
    >>> V2, F2, info = united_shells(V, F)
    >>> info, round(float(_mesh.signed_volume(V2, F2)), 6)  # two unit cubes sharing 0.5 x 0.7 x 0.8
    ({'shells_united': 2, 'parts_after': 1, 'shell_crossings': [12, 0]}, 1.72)
    """
    Vw, Fw = _mesh.weld(V, F)
    if len(Fw) == 0:
        return V, F, {}
    # shells numbered in the order of their first face (the union's output, and so the whole
    # repair downstream, depends on the order the shells are given in)
    _, first, label = np.unique(_mesh.component_labels(Fw, len(Vw))[Fw[:, 0]], return_index=True, return_inverse=True)
    label = np.argsort(np.argsort(first))[label.ravel()]
    count = int(label.max()) + 1
    if count < 2:
        return V, F, {}
    a, b, c = Vw[Fw[:, 0]], Vw[Fw[:, 1]], Vw[Fw[:, 2]]
    if (np.bincount(label, _mesh.face_volume_terms(Vw, Fw), count) <= 0).any():
        return V, F, {}  # a shell wound inwards: a cavity, not a shell to unite
    order = np.argsort(label, kind="stable")
    shells = np.split(order, np.cumsum(np.bincount(label, minlength=count))[:-1])
    # shells can cross only where their bounding boxes overlap: the crossings are counted on the
    # faces there (a severed fingertip beside a body: a few hundred faces, not the whole scan)
    lo, hi = np.minimum(np.minimum(a, b), c), np.maximum(np.maximum(a, b), c)
    regions = None  # many shells (a raw scan's specks): the whole mesh is tested
    if count <= OVERLAP_BOXES:
        box_lo = np.array([lo[faces].min(axis=0) for faces in shells])
        box_hi = np.array([hi[faces].max(axis=0) for faces in shells])
        i, j = np.triu_indices(count, 1)
        meet = (box_lo[i] <= box_hi[j]).all(axis=1) & (box_lo[j] <= box_hi[i]).all(axis=1)
        if not meet.any():
            return V, F, {}
        regions = np.c_[np.maximum(box_lo[i[meet]], box_lo[j[meet]]), np.minimum(box_hi[i[meet]], box_hi[j[meet]])]
        if len(regions) > OVERLAP_BOXES:
            regions = None

    def crossing_near_overlaps(Vm, Fm):
        if regions is None:
            return int(_backends.self_intersecting_mask(Vm, Fm).sum())
        p, q, r = Vm[Fm[:, 0]], Vm[Fm[:, 1]], Vm[Fm[:, 2]]
        flo, fhi = np.minimum(np.minimum(p, q), r), np.maximum(np.maximum(p, q), r)
        near = np.zeros(len(Fm), bool)
        for box in regions:
            near |= (flo <= box[3:]).all(axis=1) & (fhi >= box[:3]).all(axis=1)
        return int(_backends.self_intersecting_mask(Vm, Fm[near]).sum()) if near.any() else 0

    crossing = crossing_near_overlaps(Vw, Fw)
    if not crossing:
        return V, F, {}
    try:
        union = _backends.manifold_union([_backends.to_manifold(Vw, Fw[faces], source) for faces in shells])
    except MeshError:
        return V, F, {}
    import manifold3d

    if union.status() != manifold3d.Error.NoError or union.is_empty():
        return V, F, {}
    Vu, Fu = _backends.from_manifold(union)
    after = crossing_near_overlaps(*_mesh.weld(Vu, Fu))
    if after >= crossing:
        return V, F, {}
    return Vu, Fu, {"shells_united": count, "parts_after": len(union.decompose()), "shell_crossings": [crossing, after]}


#: the margin (bbox diagonals) beyond a fold's crossing faces that its patch of Poisson's surface covers
FOLD_MARGIN = 0.005
#: the patch reaches this far (bbox diagonals) past the ball cut out around a fold, so that the scan
#: and the patch overlap rather than meet on the sphere (where they would pinch)
FOLD_OVERLAP = 0.002
#: the balls around the folds may hold at most this share of the surface: a crossing wider than that is
#: no fold of a scan but parts through each other, which Poisson's surface would reshape
FOLD_MAX_SHARE = 0.05
#: Poisson's surface of a fold is made from the input's points within this many times its patch's
#: radius: far enough that the surface within the patch is the points', not the cloud's edge
FOLD_CLOUD = 2.5
#: fewer of the input's points than this around the folds give no surface to patch them from
FOLD_MIN_POINTS = 100


def folds_patched(V, F, P, N, depth, source="<array>", crossing=None, caps=None):
    """A closed mesh that crosses itself in a few folds, each fold and a margin around it replaced by Poisson's surface.

    A scan's thin parts can fold through themselves (the two sheets of a
    thin part, facing away from each other, passing through each other):
    the ogre's capped and united scan crosses itself at 627 faces in 32
    places.  No printer or boolean takes that, and Poisson's
    surface of the whole scan, which crosses nowhere, smooths all of it.
    Here Poisson's surface (of the input's points near the folds only, at the
    cell size of ``depth`` over the whole input) is used only within a ball
    around each fold (its crossing faces, and :data:`FOLD_MARGIN` beyond
    them); everywhere else the scan is kept exactly.  A MeshLab user would
    cut the folds out and bridge the holes by hand.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        Closed, 2-manifold, wound outwards, its shells united (:func:`united_shells`).
    P, N : (k, 3) float
        Oriented samples of the input surface.
    depth : int
        Poisson's octree depth for the bounding box of ``P``.
    source : str
        Named in the reason.
    crossing : (m,) bool, optional
        The faces of the welded mesh that cross others, when known.
    caps : (m,) bool, optional
        The faces that cap holes (flat, and as long as the hole is wide):
        where a cap crosses the scan, the crossing lies on the scan's face
        as well, so the ball is drawn around that face; around a cap only
        where caps cross each other.

    Returns
    -------
    (V, F) or None
        The mesh welded, its folds replaced; None when it cannot be.
    info : dict
        ``folds_patched`` (the folds, their crossing faces, the share of the
        surface the balls held, the faces crossing after, which the
        replica's seam cleaning takes) when a fold was replaced;
        ``exact_reason`` when None.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> (V, F), info = folds_patched(box.vertices, box.faces, box.vertices, box.vertex_normals, 7)
    >>> len(F), info  # nothing crosses: nothing to patch
    (12, {})
    """
    V, F = _mesh.weld(V, F)
    crossing = _backends.self_intersecting_mask(V, F) if crossing is None else np.asarray(crossing, bool)
    if not crossing.any():
        return (V, F), {}
    diag = _mesh.bbox_diagonal(V)
    in_balls = crossing
    if caps is not None and (crossing & caps).any():
        crossing_caps = np.flatnonzero(crossing & np.asarray(caps, bool))
        in_balls = crossing & ~np.asarray(caps, bool)
        in_balls[crossing_caps[_backends.self_intersecting_mask(V, F[crossing_caps])]] = True
        if not in_balls.any():
            in_balls = crossing
    folded = F[in_balls]
    fold = np.unique(_mesh.component_labels(folded, len(V))[folded[:, 0]], return_inverse=True)[1].ravel()
    centres = np.array([V[folded[fold == k]].reshape(-1, 3).mean(axis=0) for k in range(fold.max() + 1)])
    radii = np.array([np.linalg.norm(V[folded[fold == k]].reshape(-1, 3) - c, axis=1).max() for k, c in enumerate(centres)]) + FOLD_MARGIN * diag

    def within(X, scale=1.0, reach=0.0):
        inside = np.zeros(len(X), bool)
        for c, r in zip(centres, radii):
            inside |= np.einsum("ij,ij->i", X - c, X - c) < (scale * r + reach) ** 2
        return inside

    area = _mesh.face_normals_and_areas(V, F)[1]
    share = float(area[within(V[F].mean(axis=1))].sum() / area.sum())
    where = f"it crosses itself at {int(crossing.sum())} faces in {len(radii)} places"
    if share > FOLD_MAX_SHARE:
        return None, {"exact_reason": f"{source}: {where}, in balls holding {share:.1%} of its surface: more than folds to patch"}
    near = within(P, FOLD_CLOUD, FOLD_OVERLAP * diag)
    if near.sum() < FOLD_MIN_POINTS:
        return None, {"exact_reason": f"{source}: {where}, with {int(near.sum())} of the input's points around them: too few to patch them from"}
    # the cloud's box is smaller than the input's: the depth that gives the same cell size
    extent = np.ptp(P, axis=0).max() / max(np.ptp(P[near], axis=0).max(), 1e-12)
    local_depth = max(int(depth) - int(np.floor(np.log2(extent))), 4)
    try:
        Vp, Fp, _ = _poisson_surface(P[near], N[near], local_depth)
        if not is_watertight_manifold(Vp, Fp):
            Vp, Fp = _backends.meshlab_repair_manifold(Vp, Fp)
        Vp, Fp = _backends.replaced_in_balls(V, F, Vp, Fp, centres, radii, FOLD_OVERLAP * diag, source)
    except (MeshError, MergeError, *_backends.meshlab_errors()) as exc:
        return None, {"exact_reason": f"{source}: {where}; patched: {exc}"}
    # a part wholly within the patches is Poisson's, not the scan's: a lens it made of a fold's
    # contradicting samples (a sheet pushed through another, its normals facing the wrong way)
    part = _mesh.component_labels(Fp, len(Vp))
    in_patch = np.bincount(part, ~within(Vp, reach=FOLD_OVERLAP * diag), minlength=part.max() + 1) == 0
    lenses = int(in_patch[np.unique(part[Fp[:, 0]])].sum())
    if lenses:
        used, Fp = np.unique(Fp[~in_patch[part[Fp[:, 0]]]], return_inverse=True)
        Vp, Fp = Vp[used], Fp.reshape(-1, 3)
    Vp, Fp = _mesh.weld(Vp, Fp)
    open_edges, non_manifold, reversed_faces = _mesh.EdgeTable(Fp).counts()
    if open_edges or non_manifold or reversed_faces or _mesh.part_count(Fp, len(Vp)) > _mesh.part_count(F, len(V)):
        return None, {"exact_reason": f"{source}: {where}; patched, welded by position, it has {open_edges} open and {non_manifold} non-manifold edges, "
                                      f"{reversed_faces} reversed faces, {_mesh.part_count(Fp, len(Vp))} parts"}
    # the rest of the surface is the mesh's own, which crossed nowhere: the test is on the balls' faces
    # and those beside them (a patch can cross only what lies within its reach)
    beside = within(Vp[Fp].mean(axis=1), reach=2 * FOLD_OVERLAP * diag)
    left = int(_backends.self_intersecting_mask(Vp, Fp[beside]).sum()) if beside.any() else 0
    if left >= crossing.sum():
        return None, {"exact_reason": f"{source}: {where}; patched, it crosses itself at {left} faces"}
    info = {"folds": int(len(radii)), "crossing_faces": int(crossing.sum()), "share": share, "crossing_after": left,
            "depth": local_depth, "points": int(near.sum()), "lenses_dropped": lenses}
    return (Vp, Fp), {"folds_patched": info}


def fragments_holes_closed(fragments):
    """Each open mesh fragment with its holes capped (:func:`holes_closed`), so the set can be united exactly.

    A scanner leaves holes in each piece where it could not see (an
    underside, a deep crevice); the pieces are otherwise closed.  Capped,
    they unite exactly (:func:`exact_union`) and keep their scanned surface,
    where Poisson's surface would smooth it everywhere.

    Parameters
    ----------
    fragments : list of Fragment

    Returns
    -------
    capped : list of Fragment or None
        The fragments, open meshes replaced by their capped copies (closed
        ones and point clouds as given); None when a piece cannot be capped.
    caps : list of (m_i,) bool
        Per fragment, which of its faces a cap added (none for a closed
        piece or a point cloud).
    info : dict
        ``holes_filled``: per capped piece, its holes, open edges and faces
        added (empty when every piece was closed); ``exact_reason`` when a
        piece cannot be capped.

    Example
    -------
    >>> import trimesh
    >>> from chrepair.io import Fragment
    >>> a, b = trimesh.creation.box(), trimesh.creation.box().apply_translation([0.5, 0, 0])
    >>> capped, caps, info = fragments_holes_closed([Fragment("a.ply", a.vertices, a.faces), Fragment("b.ply", b.vertices, b.faces[2:])])
    >>> [int(c.sum()) for c in caps], info
    ([0, 2], {'holes_filled': {'b.ply': {'holes': 1, 'open_edges': 4, 'faces_added': 2, 'faces_trimmed': 0}}})
    """
    capped, caps, filled_info = [], [], {}
    for f in fragments:
        if not f.is_mesh or is_watertight_manifold(f.V, f.F):
            capped.append(f)
            caps.append(np.zeros(len(f.F) if f.is_mesh else 0, bool))
            continue
        name = Path(f.name).name
        closed, info = holes_closed(f.V, f.F, name, own_crossings=True)
        if closed is None:
            return None, [], {"exact_reason": info["exact_reason"]}
        V, F, filled = closed
        capped.append(dataclasses.replace(f, V=V, F=F))
        caps.append(filled)
        filled_info[name] = info["holes_filled"]
    return capped, caps, ({"holes_filled": filled_info} if filled_info else {})


def faces_on_caps(V, F, fragments, caps):
    """Which faces of a union of capped fragments lie on a cap rather than on a fragment's own surface.

    A face of the union is a piece of one input face, so its centroid lies
    on that face: it is a cap's when a cap is nearer to the centroid than
    every face the fragments had of their own.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        The union.
    fragments : list of Fragment
        The capped fragments.
    caps : list of (m_i,) bool
        Per fragment, its cap faces (:func:`fragments_holes_closed`).

    Returns
    -------
    (m,) bool
    """
    meshes = [(f, c) for f, c in zip(fragments, caps) if f.is_mesh]
    if not any(c.any() for _, c in meshes):
        return np.zeros(len(F), bool)
    own = _mesh.concatenate([(f.V, f.F[~c]) for f, c in meshes])
    cap = _mesh.concatenate([(f.V, f.F[c]) for f, c in meshes if c.any()])
    centroids = np.asarray(V, float)[np.asarray(F)].mean(axis=1)
    return _backends.closest_on_surface(*cap, centroids, signed=False)[2] < _backends.closest_on_surface(*own, centroids, signed=False)[2]


def _coherently_wound(fragments):
    """The fragments with each mesh's faces wound coherently (:func:`chrepair.mesh.coherent_winding`), and
    ``{"faces_reoriented": {name: count}}`` for those that had faces turned (empty when none had)."""
    out, turned = [], {}
    for f in fragments:
        if f.is_mesh:
            F, flipped = _mesh.coherent_winding(f.V, f.F)
            if flipped.any():
                f = dataclasses.replace(f, F=F)
                turned[f.name] = int(flipped.sum())
        out.append(f)
    return out, ({"faces_reoriented": turned} if turned else {})


#: Poisson's octree depth when none is given, and the finer one for inputs that sample more detail than its cell holds
DEFAULT_DEPTH = 7
FINE_DEPTH = 8
#: an octree cell (the bounding box's longest side over 2**depth) wider than this many of the input's
#: median edges (point clouds: median spacings) smooths away detail the input has
CELL_EDGES = 2.0


def input_spacing(fragments):
    """The input's resolution: the median edge length of its meshes' faces, or the median
    nearest-neighbour spacing of a point cloud's points (of all fragments together).

    Example
    -------
    >>> import trimesh
    >>> from chrepair.io import Fragment
    >>> box = trimesh.creation.box()  # a unit cube's edges: 12 of length 1, 6 diagonals
    >>> input_spacing([Fragment("box", box.vertices, box.faces)])
    1.0
    """
    lengths = []
    for frag in fragments:
        if frag.is_mesh:
            F = np.asarray(frag.F)
            lengths.append(np.linalg.norm(frag.V[F] - frag.V[np.roll(F, 1, axis=1)], axis=2).ravel())
        elif len(frag.V) > 1:
            lengths.append(cKDTree(frag.V).query(frag.V, k=2)[0][:, 1])
    lengths = np.concatenate(lengths) if lengths else np.zeros(0)
    lengths = lengths[lengths > 0]
    return float(np.median(lengths)) if len(lengths) else 0.0


def poisson_depth(fragments):
    """The octree depth for Poisson's surface: :data:`DEFAULT_DEPTH`, or :data:`FINE_DEPTH` when a cell at
    the default depth is wider than :data:`CELL_EDGES` of the input's spacing (:func:`input_spacing`).

    A scan finer than the default cell keeps detail that Poisson at that depth
    smooths away (the ogre, 124k faces: a cell 2.9 of its median edges wide,
    12 % of its surface moved by more than 0.25 % of the diagonal at depth 7,
    4 % at depth 8).  Depth 8 costs about 2.5x the merge's time (its surface
    is then decimated to the default depth's face count), so coarser inputs
    (every other shared mesh: 0.15--1.4 edges per cell) keep the default;
    depth 9 is left to ``--depth``.

    Example
    -------
    >>> from chrepair.io import Fragment
    >>> def square(n):  # a point cloud on a unit square, n x n points
    ...     u, v = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    ...     return Fragment("square", np.c_[u.ravel(), v.ravel(), np.zeros(n * n)])
    >>> poisson_depth([square(100)]), poisson_depth([square(400)])  # a cell of 1/128 against spacings of 1/99 and 1/399
    (7, 8)
    """
    all_V = np.concatenate([f.V for f in fragments])
    longest = float((all_V.max(axis=0) - all_V.min(axis=0)).max())
    spacing = input_spacing(fragments)
    if spacing <= 0.0 or longest / 2.0**DEFAULT_DEPTH <= CELL_EDGES * spacing:
        return DEFAULT_DEPTH
    return FINE_DEPTH


def _as_dense_as_default(V, F, depth):
    """Poisson's surface at a depth above :data:`DEFAULT_DEPTH` decimated to the faces the default depth
    gives (a quarter per level: the octree's cells halve), where the result stays closed, 2-manifold
    and free of crossings.

    The finer depth is chosen for its more accurate surface, not for more
    faces, and every later stage's cost follows the face count: on the
    ogre the depth-8 surface's 193k faces decimated to 48k keep the same
    share of the scan within 0.25 % of the diagonal (95.8 %).

    Returns
    -------
    V, F : arrays
    decimated : dict
        ``faces_before``, ``faces`` and, when it was kept as it was, ``kept_because``.
    """
    target = int(np.ceil(len(F) / 4.0 ** (depth - DEFAULT_DEPTH)))
    record = {"faces_before": int(len(F)), "faces": int(len(F))}
    Vd, Fd = _backends.decimate_preserving(V, F, target)
    if not is_watertight_manifold(Vd, Fd):
        return V, F, record | {"kept_because": "decimated, it was not closed and 2-manifold"}
    if _backends.self_intersecting_mask(Vd, Fd).any():
        return V, F, record | {"kept_because": "decimated, it crossed itself"}
    return Vd, Fd, record | {"faces": int(len(Fd))}


def _poisson_surface(P, N, depth):
    """Screened Poisson's surface of the oriented points, cleaned and wound outwards, and whether its winding was turned."""
    ms = _backends.to_pymeshlab(P, None, N)
    # one thread: with two, the reconstruction differs in its last bits from run
    # to run (and was not faster on two cores)
    ms.generate_surface_reconstruction_screened_poisson(depth=int(depth), preclean=True, threads=1)
    V, F = _backends.from_pymeshlab(ms)
    if len(F) == 0:
        raise MergeError("Poisson reconstruction produced an empty surface")
    V, F = _mesh.clean(V, F, "<poisson>")
    if _mesh.signed_volume(V, F) < 0:
        return V, _mesh.flip_winding(F), True  # the normals were inward
    return V, F, False


def merge(fragments, depth=None, force=False, drop_fracture=True, blob_distance=0.03, points=200000, exact=True):
    """Merge fragments into one watertight, 2-manifold mesh.

    Parameters
    ----------
    fragments : list of Fragment
    depth : int, optional
        Poisson octree depth (the paper used 6 and 10; see docs/benchmarks.md);
        None: :func:`poisson_depth` of the input.
    force : bool
        Reconstruct even a single watertight mesh (otherwise it is kept exact).
    drop_fracture : bool
        Drop fracture faces before reconstruction.
    blob_distance : float
        Components whose vertices are all farther than this (bbox diagonals)
        from the input points are removed.
    points : int
        Number of oriented points sampled from mesh fragments.
    exact : bool
        When every fragment is a closed mesh, or one whose holes can be
        capped (:func:`fragments_holes_closed`), and they join without gaps,
        use their union (:func:`exact_union`) instead of Poisson's surface;
        one open mesh, its holes filled (:func:`holes_closed`), and where it
        crosses itself, its shells united and its folds patched
        (:func:`folds_patched`).

    Returns
    -------
    MergeResult
        When Poisson's surface is used, ``info["input_surface_moved"]``: the
        share of the input's samples farther than :data:`SMOOTHED_DISTANCE`
        from it, and their distances' 99th percentile and maximum (bbox
        diagonals).

    Raises
    ------
    MergeError
        Poisson produced nothing, or a mesh that is not closed and 2-manifold.
    """
    all_V = np.concatenate([f.V for f in fragments])
    diag = _mesh.bbox_diagonal(all_V)
    # a scan exported with its faces wound at random is turned coherent first: the normals, the
    # closedness test, Poisson's oriented points and the symmetry's descriptors all read the winding
    fragments, turned = _coherently_wound(fragments)
    fill_failed = {}
    if len(fragments) == 1 and fragments[0].is_mesh and not force:
        frag = fragments[0]
        if is_watertight_manifold(frag.V, frag.F):
            F = _mesh.wound_outwards(frag.V, frag.F)
            V, F, shells = united_shells(frag.V, F, frag.name)
            P, _, face = _mesh.sample_surface(V, F, 100000, seed=5)
            on_break = break_faces(V, F, tolerance=BREAK_TOLERANCE * diag, min_share=BREAK_MIN_SHARE)[face]
            info = {"exact": True, **shells, **turned}  # its surface kept: as it is, or its crossing shells united
            return MergeResult(V, F, P, True, info, (V, F), on_break)
        if exact:
            name = Path(frag.name).name
            closed, fill_info = holes_closed(frag.V, frag.F, name, folds=True)
            if closed is not None and fill_info.pop("crosses_itself", 0):
                # shells through each other are united; what still crosses is the scan's folds
                V, F, filled = closed
                Vu, Fu, shells = united_shells(V, F, name)
                fill_info.update(shells)
                Vu, Fu = _mesh.weld(Vu, Fu)
                crossing = _backends.self_intersecting_mask(Vu, Fu)
                capped = dataclasses.replace(frag, V=V, F=F)
                closed = None
                if not crossing.any():  # its shells passed through each other; united, they cross nowhere
                    closed = Vu, Fu, faces_on_caps(Vu, Fu, [capped], [filled])
                else:
                    # the scan's own folds: each replaced by Poisson's surface of the points around it
                    P, N, on_break, surfaces = _oriented_points(fragments, [None], points)
                    folds_depth = int(depth) if depth is not None else poisson_depth(fragments)
                    on_caps = faces_on_caps(Vu, Fu, [capped], [filled])
                    patched, patch_info = folds_patched(Vu, Fu, P, N, folds_depth, name, crossing, on_caps)
                    if patched is not None:
                        Vp, Fp = patched
                        info = {"exact": True, "components": int(_mesh.part_count(Fp, len(Vp))), **fill_info, **patch_info, **turned}
                        return MergeResult(Vp, Fp, P, False, info, surfaces[0], on_break, faces_on_caps(Vp, Fp, [capped], [filled]))
                    fill_info = patch_info
            if closed is not None:
                V, F, filled = closed
                P, _, on_break, surfaces = _oriented_points(fragments, [None], points)
                info = {"exact": True, "components": int(_mesh.part_count(F, len(V))), **fill_info, **turned}
                return MergeResult(V, F, P, False, info, surfaces[0], on_break, filled)
            fill_failed = fill_info  # Poisson's surface then, and the report says why
    # point clouds without normals get estimated ones, on copies: the caller's fragments stay as given
    fragments, reoriented = _oriented_clouds(fragments)
    depth_given = depth is not None
    depth = int(depth) if depth_given else poisson_depth(fragments)
    masks = fracture_faces(fragments, 0.005 * diag) if drop_fracture and len(fragments) > 1 else [None] * len(fragments)
    dropped = sum(int(m.sum()) for f, m in zip(fragments, masks) if m is not None and f.is_mesh)
    dropped_points = sum(int(m.sum()) for f, m in zip(fragments, masks) if m is not None and not f.is_mesh)
    P, N, on_break, surfaces = _oriented_points(fragments, masks, points)
    V, F, flipped = _poisson_surface(P, N, depth)
    # spurious blobs: components far from every input point
    labels = _mesh.component_labels(F, len(V))
    tree = cKDTree(P)
    dist, _ = tree.query(V)
    keep_comp = [c for c in np.unique(labels) if dist[labels == c].min() <= blob_distance * diag]
    removed = int(len(np.unique(labels)) - len(keep_comp))
    if removed:
        keep_v = np.isin(labels, keep_comp)
        F = F[keep_v[F[:, 0]]]
        V, F = _mesh.clean(V, F, "<poisson>")
    repaired = False
    if not is_watertight_manifold(V, F):
        try:
            V, F = _backends.meshlab_repair_manifold(V, F)
        except _backends.meshlab_errors() as exc:
            raise MergeError(f"Poisson reconstruction is not closed and 2-manifold, and MeshLab's repair of it failed: {exc}") from exc
        repaired = True
        if not is_watertight_manifold(V, F):
            raise MergeError("Poisson reconstruction is not closed and 2-manifold, and MeshLab's repair did not fix it (manifold3d rejected it)")
    info = {
        "depth": int(depth),
        "depth_chosen": "given" if depth_given else "from the input's spacing",
        "points": int(len(P)),
        "fracture_faces_dropped": int(dropped),
        **({"fracture_points_dropped": int(dropped_points)} if any(not f.is_mesh for f in fragments) else {}),
        "blobs_removed": removed,
        "flipped_orientation": flipped,
        "components": int(len(keep_comp)),
        "repaired_to_manifold": repaired,
        **turned,
        **reoriented,
        **fill_failed,
    }
    filled = pieces = None
    if exact and not fill_failed:
        # pieces a scanner left holes in are capped first, so that they can be united as they are
        capped, caps, cap_info = fragments_holes_closed(fragments)
        if capped is None:
            info.update(exact=False, **cap_info)
        else:
            exact_mesh, exact_info = exact_union(capped, len(keep_comp))
            info.update(exact_info)
            if exact_mesh is not None:
                V, F = exact_mesh
                info["components"] = int(len(np.unique(_mesh.component_labels(F, len(V))[np.unique(F)])))
                if cap_info:
                    info.update(cap_info)
                    filled = faces_on_caps(V, F, capped, caps)
            elif len(capped) > 1 and all(f.is_mesh and is_watertight_manifold(f.V, f.F) for f in capped):
                pieces = [(f.V, _mesh.wound_outwards(f.V, f.F)) for f in capped]
    if not info.get("exact") and not depth_given and depth > DEFAULT_DEPTH:
        V, F, info["decimated"] = _as_dense_as_default(V, F, depth)
    if not info.get("exact"):
        # Poisson's surface stands for the input: how far it lies from the real surface is what it smoothed
        moved = _backends.closest_on_surface(V, F, P, signed=False)[2]
        info["input_surface_moved"] = {"share": float((moved > SMOOTHED_DISTANCE * diag).mean()),
                                       "p99": float(np.percentile(moved, 99) / diag), "max": float(moved.max() / diag)}
    every_mesh = all(f.is_mesh for f in fragments)
    cover = 0.0
    if not every_mesh:
        cloud = np.concatenate([f.V for f in fragments if not f.is_mesh])
        spacing = float(np.median(cKDTree(cloud).query(cloud, k=2)[0][:, 1])) if len(cloud) > 1 else 0.0
        info["cloud_spacing"] = spacing / diag  # bbox diagonals, as input_surface_moved
        cover = CLOUD_COVER * spacing
    return MergeResult(V, F, P, False, info, _mesh.concatenate(surfaces) if surfaces and every_mesh else None, on_break, filled, pieces, cover)

