"""Conversions between plain ``(V, F)`` arrays and library objects.

This is the only module that builds pymeshlab, open3d or manifold3d objects
from arrays or back, and the one that calls fast-simplification.  Library
objects never leave the stage that created them (they do not pickle, and
pymeshlab is not thread-safe); stages exchange arrays.  ``open3d.visualization`` is never imported (no display).
"""
import contextlib

import numpy as np

from . import mesh as _mesh
from .errors import MeshError


def to_manifold(V, F, source="<array>"):
    """A ``manifold3d.Manifold`` from a closed, 2-manifold, outward-wound mesh.

    Vertices are welded first (manifold3d needs shared vertices); the
    manifold's status is checked.

    Raises
    ------
    MeshError
        When manifold3d rejects the mesh; the message names the status
        (e.g. ``NotManifold``).
    """
    result, status = manifold_with_status(V, F, source)
    if status != "NoError":
        raise MeshError(source, f"manifold3d rejected the mesh: {status} (it must be closed, 2-manifold and consistently wound)")
    return result


def manifold_with_status(V, F, source="<array>"):
    """The ``manifold3d.Manifold`` of a welded mesh and manifold3d's status name (``"NoError"`` when valid)."""
    import manifold3d

    V, F = _mesh.clean(V, F, source)
    mesh = manifold3d.Mesh64(vert_properties=np.ascontiguousarray(V, np.float64), tri_verts=np.ascontiguousarray(F, np.uint64))
    result = manifold3d.Manifold(mesh)
    return result, result.status().name


def from_manifold(manifold):
    """``(V, F)`` arrays of a ``manifold3d.Manifold`` (float64, int64)."""
    mesh = manifold.to_mesh64()
    V = np.asarray(mesh.vert_properties, np.float64)[:, :3]
    F = np.asarray(mesh.tri_verts, np.int64)
    return np.ascontiguousarray(V), np.ascontiguousarray(F)


def to_open3d_mesh(V, F, normals=True):
    """An ``open3d.geometry.TriangleMesh`` (with vertex normals computed)."""
    import open3d as o3d

    m = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(np.asarray(V, float)), o3d.utility.Vector3iVector(np.asarray(F, np.int32)))
    if normals:
        m.compute_vertex_normals()
    return m


@contextlib.contextmanager
def open3d_single_thread():
    """Run open3d on one thread inside the block (its parallel reductions sum in varying order)."""
    import open3d as o3d

    before = o3d.utility.get_max_threads()
    o3d.utility.set_max_threads(1)
    try:
        yield
    finally:
        o3d.utility.set_max_threads(before)


def to_open3d_points(P, N=None):
    """An ``open3d.geometry.PointCloud`` from ``(k, 3)`` points and optional normals."""
    import open3d as o3d

    pc = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.asarray(P, float)))
    if N is not None:
        pc.normals = o3d.utility.Vector3dVector(np.asarray(N, float))
    return pc


def ball_pivoting(P, N, radii):
    """Open3d's ball-pivoting triangulation of oriented points, on one thread.

    Parameters
    ----------
    P : (k, 3) float
    N : (k, 3) float
        Outward normals (the faces are wound to agree with them).
    radii : sequence of float
        Ball radii, smallest first.

    Returns
    -------
    F : (m, 3) int
        Triangles on the points themselves (indices into ``P``); points the
        balls never reach are in none.

    Example
    -------
    >>> import numpy as np
    >>> g = np.stack(np.meshgrid(np.arange(10.0), np.arange(10.0)), -1).reshape(-1, 2)
    >>> P = np.column_stack([g, np.zeros(len(g))])
    >>> F = ball_pivoting(P, np.tile([0.0, 0.0, 1.0], (len(P), 1)), [1.0, 2.0])
    >>> len(F)  # the 9 x 9 squares, two triangles each
    162
    """
    import open3d as o3d

    pc = to_open3d_points(P, N)
    with open3d_single_thread():
        mesh = o3d.geometry.TriangleMesh.create_from_point_cloud_ball_pivoting(pc, o3d.utility.DoubleVector([float(r) for r in radii]))
    return np.asarray(mesh.triangles, np.int64).reshape(-1, 3)


def to_pymeshlab(V, F=None, normals=None):
    """A ``pymeshlab.MeshSet`` holding one mesh (or point cloud when ``F`` is None)."""
    import pymeshlab

    kwargs = {"vertex_matrix": np.asarray(V, np.float64)}
    if F is not None:
        kwargs["face_matrix"] = np.asarray(F, np.int32)
    if normals is not None:
        kwargs["v_normals_matrix"] = np.asarray(normals, np.float64)
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(**kwargs))
    return ms


def from_pymeshlab(ms):
    """``(V, F)`` arrays of the current mesh of a ``pymeshlab.MeshSet``."""
    m = ms.current_mesh()
    return np.asarray(m.vertex_matrix(), np.float64), np.asarray(m.face_matrix(), np.int64)


def _raycasting_scene(V, F):
    import open3d as o3d

    # built on one thread: a scene built on several can break ties between
    # equally close faces differently from run to run (outputs would differ
    # in their last bits); measured 0.26 s against 0.21 s at 346k faces
    scene = o3d.t.geometry.RaycastingScene(nthreads=1)
    scene.add_triangles(
        o3d.core.Tensor(np.ascontiguousarray(V, np.float32)), o3d.core.Tensor(np.ascontiguousarray(F, np.uint32))
    )
    return scene


def ray_hits(V, F, origins, directions):
    """Distance along each ray to the first hit on ``(V, F)`` (``inf`` where none), ``(k,) float``."""
    return first_hits(V, F, origins, directions)[0]


def decimate(V, F, reduction):
    """``(V, F)`` quadric-decimated (fast-simplification) by the share ``reduction`` of its faces, then :func:`chrepair.mesh.clean`.

    The decimation runs in float32 / int32, as the library does.

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=4)
    >>> V, F = decimate(s.vertices, s.faces, 0.75)
    >>> abs(len(F) - len(s.faces) // 4) < 0.02 * len(s.faces)
    True
    """
    import fast_simplification

    Vd, Fd = fast_simplification.simplify(np.asarray(V).astype(np.float32), np.asarray(F).astype(np.int32), target_reduction=reduction)
    return _mesh.clean(Vd.astype(np.float64), Fd.astype(np.int64))


def decimate_preserving(V, F, faces):
    """``(V, F)`` decimated to about ``faces`` faces by MeshLab's quadric edge collapse, no collapse
    allowed to turn a face over or change the topology (``preservenormal``, ``preservetopology``),
    then :func:`chrepair.mesh.clean`.

    Slower than :func:`decimate` (about 2 s against 0.2 s at 190k faces), but
    a collapse that would fold a face is refused, so a surface that crossed
    itself nowhere seldom does afterwards (fast-simplification's result of a
    depth-8 Poisson surface crossed itself at 2--10 faces).

    Example
    -------
    >>> import trimesh
    >>> s = trimesh.creation.icosphere(subdivisions=4)
    >>> V, F = decimate_preserving(s.vertices, s.faces, 1280)
    >>> len(F)
    1280
    """
    ms = to_pymeshlab(V, F)
    ms.meshing_decimation_quadric_edge_collapse(targetfacenum=int(faces), preservetopology=True, preservenormal=True)
    return _mesh.clean(*from_pymeshlab(ms))


class SurfaceQueries:
    """Closest points, inside tests and ray hits on one surface, its open3d scene built once.

    For many queries on the same surface (a scene costs about 0.2 s at 350k
    faces); :func:`closest_on_surface` and :func:`first_hits` build one per call.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> surface = SurfaceQueries(box.vertices, box.faces)
    >>> _, _, d = surface.closest(np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]]))
    >>> d.round(3).tolist()   # signed: negative inside
    [-0.5, 1.5]
    >>> t, _ = surface.first_hits(np.array([[2.0, 0, 0]]), np.array([[-1.0, 0, 0]]))
    >>> t.round(3).tolist()
    [1.5]
    """

    def __init__(self, V, F):
        self._scene = _raycasting_scene(V, F)

    def closest(self, Q, signed=True):
        """Exact closest points of ``Q``: see :func:`closest_on_surface`."""
        import open3d as o3d

        q = o3d.core.Tensor(np.ascontiguousarray(Q, np.float32))
        ans = self._scene.compute_closest_points(q)
        points = ans["points"].numpy().astype(np.float64)
        face = ans["primitive_ids"].numpy().astype(np.int64)
        dist = np.linalg.norm(points - np.asarray(Q, float), axis=1)
        if signed:
            # a ray-parity occupancy test decides the sign; it is robust on closed meshes
            occ = self._scene.compute_occupancy(q, nsamples=3).numpy() > 0.5
            dist = np.where(occ, -dist, dist)
        return points, face, dist

    def first_hits(self, origins, directions):
        """The first face each ray hits: see :func:`first_hits`."""
        import open3d as o3d

        rays = np.concatenate([origins, directions], axis=1).astype(np.float32)
        hit = self._scene.cast_rays(o3d.core.Tensor(rays))
        t = hit["t_hit"].numpy().astype(np.float64)
        face = hit["primitive_ids"].numpy().astype(np.int64)
        return t, np.where(np.isfinite(t), face, -1)


def first_hits(V, F, origins, directions):
    """The first face each ray hits on ``(V, F)`` and the distance to it.

    Returns
    -------
    t : (k,) float
        ``inf`` where the ray hits nothing.
    face : (k,) int
        ``-1`` where the ray hits nothing.
    """
    return SurfaceQueries(V, F).first_hits(origins, directions)


def closest_on_surface(V, F, Q, signed=True):
    """Exact closest points of ``Q`` on the surface ``(V, F)`` (open3d RaycastingScene).

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    Q : (k, 3) float
        Query points.
    signed : bool
        Also return signed distances (negative inside; needs a closed mesh).

    Returns
    -------
    points : (k, 3) float
    face : (k,) int
        Index of the closest face.
    distance : (k,) float
        Unsigned distance, or signed when ``signed``.
    """
    return SurfaceQueries(V, F).closest(Q, signed)


def manifold_hull(points):
    """Convex hull of points as a ``manifold3d.Manifold``."""
    import manifold3d

    return manifold3d.Manifold.hull_points(np.ascontiguousarray(points, np.float64))


def manifold_union(parts):
    """Union of a list of manifolds (empty list: an empty manifold)."""
    import manifold3d

    if not parts:
        return manifold3d.Manifold()
    return manifold3d.Manifold.batch_boolean(list(parts), manifold3d.OpType.Add)


def united(pieces, source="<array>"):
    """``(V, F)`` of the union of closed, 2-manifold, outward-wound meshes (manifold3d), as manifold3d returns it.

    Pieces that touch without overlapping can leave pinched sheets along
    where they touch, so the result may not be 2-manifold once welded by position.

    Raises
    ------
    MeshError
        When manifold3d rejects a piece or returns an invalid or empty solid.

    Example
    -------
    >>> import trimesh
    >>> a, b = trimesh.creation.box(), trimesh.creation.box().apply_translation([0.5, 0.0, 0.0])
    >>> V, F = united([(a.vertices, a.faces), (b.vertices, b.faces)])
    >>> round(float(_mesh.signed_volume(V, F)), 6)
    1.5
    """
    import manifold3d

    result = manifold_union([to_manifold(V, F, source) for V, F in pieces])
    if result.status() != manifold3d.Error.NoError or result.is_empty():
        raise MeshError(source, f"uniting {len(pieces)} pieces: manifold3d returned {result.status().name}{' (empty)' if result.is_empty() else ''}")
    return from_manifold(result)


def meshlab_errors():
    """The exception types MeshLab's filters raise, in this process (pymeshlab's own) or in MeshLab's own
    process (:class:`MeshLabError`), for a caller that falls back on them with the reason."""
    import pymeshlab

    return (pymeshlab.PyMeshLabException, MeshLabError)


def replaced_in_balls(V, F, V2, F2, centres, radii, overlap, source="<array>"):
    """The solid ``(V, F)`` with the balls ``centres, radii`` cut out and filled from the solid ``(V2, F2)``.

    The filling reaches ``overlap`` beyond each ball, so that the two solids
    overlap there rather than meet on the sphere (a boolean of solids that
    share a surface exactly can pinch along it).

    Parameters
    ----------
    V, F : (n, 3) float, (m, 3) int
        Closed and 2-manifold; it may cross itself inside the balls.
    V2, F2 : (k, 3) float, (l, 3) int
        Closed, 2-manifold, crossing itself nowhere.
    centres : (b, 3) float
    radii : (b,) float
    overlap : float

    Returns
    -------
    V, F : arrays
        manifold3d's result.

    Raises
    ------
    MeshError
        When manifold3d rejects an input or returns an invalid or empty solid.

    Example
    -------
    >>> import trimesh
    >>> box, ball = trimesh.creation.box(), trimesh.creation.icosphere(3, radius=0.6)
    >>> V, F = replaced_in_balls(box.vertices, box.faces, ball.vertices, ball.faces, [[0.5, 0.5, 0.5]], [0.3], 0.05)
    >>> bool(float(_mesh.signed_volume(V, F)) < 1.0)  # the box's corner replaced by the ball's surface there
    True
    """
    import manifold3d

    solid, filling = to_manifold(V, F, source), to_manifold(V2, F2, source)
    centres, radii = np.asarray(centres, float).reshape(-1, 3), np.asarray(radii, float).ravel()
    segments = 48  # the sphere's facets are far smaller than the balls' margin around what they replace
    holes = manifold_union([manifold3d.Manifold.sphere(float(r), segments).translate(tuple(c)) for c, r in zip(centres, radii)])
    reach = manifold_union([manifold3d.Manifold.sphere(float(r + overlap), segments).translate(tuple(c)) for c, r in zip(centres, radii)])
    return _replaced(solid, filling, holes, reach, f"{len(radii)} balls", source)


def _replaced(solid, filling, holes, reach, what, source, slivers_dropped=False):
    """``(solid − holes) ∪ (filling ∩ reach)`` of manifolds, as arrays; :class:`MeshError` naming ``what`` when invalid or empty.

    ``slivers_dropped``: shells of no volume left where the two solids overlap are removed, and closed cavities filled
    (:func:`chrepair.mesh.without_sliver_shells`).
    """
    import manifold3d

    result = manifold_union([solid - holes, filling ^ reach])
    if result.status() != manifold3d.Error.NoError or result.is_empty():
        raise MeshError(source, f"replacing {what}: manifold3d returned {result.status().name}{' (empty)' if result.is_empty() else ''}")
    V, F = from_manifold(result)
    return _mesh.without_sliver_shells(V, F)[:2] if slivers_dropped else (V, F)


def replaced_in_region(pieces, V2, F2, region, reach, source="<array>"):
    """The union of the closed ``pieces`` with a region cut out and filled from the solid ``(V2, F2)`` there.

    As :func:`replaced_in_balls`, for any region: the filling reaches over
    ``reach`` (a solid holding ``region``) so that the two solids overlap
    rather than meet on the region's boundary.

    Parameters
    ----------
    pieces : list of ((n, 3) float, (m, 3) int)
        Closed, 2-manifold, wound outwards; they may touch or overlap.
    V2, F2 : (k, 3) float, (l, 3) int
        Closed and 2-manifold.
    region, reach : ((p, 3) float, (q, 3) int)
        Closed, 2-manifold, wound outwards.

    Returns ``V, F`` and raises :class:`MeshError` as :func:`replaced_in_balls`; shells of no volume
    left where the two solids overlap are removed, and closed cavities filled.

    Example
    -------
    >>> import trimesh
    >>> box, ball = trimesh.creation.box(), trimesh.creation.icosphere(3, radius=0.6)
    >>> corner = trimesh.creation.box(bounds=[[0.2, 0.2, 0.2], [0.6, 0.6, 0.6]])
    >>> reach = trimesh.creation.box(bounds=[[0.1, 0.1, 0.1], [0.7, 0.7, 0.7]])
    >>> V, F = replaced_in_region([(box.vertices, box.faces)], ball.vertices, ball.faces, (corner.vertices, corner.faces), (reach.vertices, reach.faces))
    >>> bool(float(_mesh.signed_volume(V, F)) < 1.0)  # the box's corner replaced by the ball's surface there
    True
    """
    solid = manifold_union([to_manifold(V, F, source) for V, F in pieces])
    return _replaced(solid, to_manifold(V2, F2, source), to_manifold(*region, source), to_manifold(*reach, source), "a region", source,
                     slivers_dropped=True)


#: shells under this share of the whole's volume are removed by :func:`drop_sliver_shells`
SLIVER_SHARE = 1e-5


def drop_sliver_shells(manifold, relative=SLIVER_SHARE, inputs=()):
    """Remove shells whose volume is a negligible share of the whole.

    Booleans of touching or overlapping solids (fragments united along their
    break faces, an object and a mirrored piece overlapping in a thin shell)
    can leave shells of no volume and microscopic cavities (inverted shells
    of ~1e-6 of the object); they are removed or filled.  Real parts and real
    cavities are far larger, but for specks: a separate shell of the input
    under ``relative`` of the volume (a scanner's debris, a chip of a
    fragment) is removed too, and counted apart so that the report can say
    so.

    Parameters
    ----------
    manifold : manifold3d.Manifold
    relative : float
    inputs : sequence of manifold3d.Manifold
        The solids the booleans started from: a removed shell of positive
        volume that is one of their shells, untouched by the booleans (the
        same volume to 0.1 % and bounding box to 10⁻⁴ of the diagonal), is
        one of ``solid_parts``.

    Returns
    -------
    manifold : manifold3d.Manifold
    removed : int
        Shells removed.
    solid_parts : dict
        ``count``, ``volume`` (all of them) and ``largest`` (the widest
        one's bounding-box diagonal) of the input's shells removed, in the
        manifold's units.

    Example
    -------
    >>> import manifold3d
    >>> body, speck = manifold3d.Manifold.cube((10.0, 10.0, 10.0)), manifold3d.Manifold.sphere(0.05, 16).translate((20.0, 0.0, 0.0))
    >>> kept, removed, solid_parts = drop_sliver_shells(body + speck, inputs=[body, speck])
    >>> removed, solid_parts["count"], round(kept.volume(), 6)
    (1, 1, 1000.0)
    """
    import manifold3d

    parts = manifold.decompose()
    nothing = {"count": 0, "volume": 0.0, "largest": 0.0}
    if len(parts) <= 1:
        return manifold, 0, nothing
    total = sum(abs(p.volume()) for p in parts)
    keep = [p for p in parts if abs(p.volume()) > relative * total]
    removed = [p for p in parts if 0.0 < p.volume() <= relative * total]
    solids = []  # (volume, bounding-box diagonal) of the removed shells that are the input's own
    if removed and len(inputs):
        lo, hi = np.asarray(manifold.bounding_box()).reshape(2, 3)
        # the booleans' simplification may move a speck's vertices by a weld tolerance (1e-5 of the diagonal)
        tolerance = 1e-4 * float(np.linalg.norm(hi - lo))
        own = [(q.volume(), np.asarray(q.bounding_box())) for m in inputs for q in m.decompose() if 0.0 < q.volume() <= relative * total]
        for p in removed:
            box = np.asarray(p.bounding_box())
            if any(abs(v - p.volume()) <= 1e-3 * v and np.abs(b - box).max() <= tolerance for v, b in own):
                solids.append((p.volume(), float(np.linalg.norm(box[3:] - box[:3]))))
    solid_parts = {"count": len(solids), "volume": float(sum(v for v, _ in solids)), "largest": max((d for _, d in solids), default=0.0)}
    return manifold3d.Manifold.compose(keep), len(parts) - len(keep), solid_parts


#: 17 faces of the ogre's scan with its holes capped: faces 11 and 16 lie side by side in one plane, and
#: MeshLab's crossing test flags none of them unless the process has run out of face flag bits
#: (:func:`crossing_test_is_fresh`)
CANARY_V = np.array([
    [0.5116999745368958, 25.65999984741211, 1.503999948501587], [0.5152142704676939, 25.630155005263475, 1.4787271687515307],
    [0.526199996471405, 25.65999984741211, 1.625], [0.5448826720410482, 25.616269756349794, 1.5229847611646947],
    [0.5476999878883362, 25.639999389648438, 1.6510000228881836], [0.5482043850498675, 25.614782237188912, 1.5282715305027026],
    [0.5615589257355246, 25.610000610351562, 1.5475665588148757], [0.5979999899864197, 25.65999984741211, 1.5440000295639038],
    [0.6033999919891357, 25.639999389648438, 1.5379999876022339], [0.6046645071699505, 25.639999389648438, 1.5355714452076528],
    [0.6082000136375427, 25.65999984741211, 1.524999976158142], [0.6116161599631332, 25.653366389283903, 1.5196933203608203],
    [0.6165000200271606, 25.690000534057617, 1.4639999866485596], [0.6166816315370325, 25.659730842498494, 1.5136421018281556],
    [0.6202991261289302, 25.66487863296124, 1.5093882462458637]])
CANARY_F = np.array([[14, 13, 10], [11, 10, 13], [11, 9, 10], [10, 9, 8], [10, 8, 7], [1, 5, 3], [1, 0, 4], [1, 4, 5], [5, 4, 6],
                     [0, 2, 4], [1, 3, 12], [3, 5, 13], [5, 6, 13], [3, 13, 12], [11, 13, 6], [12, 13, 14], [11, 6, 9]])


def _meshlab_crossing_mask(V, F):
    """MeshLab's crossing test in this process: the filter MeshLab's own process runs (:func:`chrepair._remesh_process.crossing_mask`)."""
    from ._remesh_process import crossing_mask

    mask = crossing_mask(V, F)
    if mask.shape != (len(F),):
        raise RuntimeError("pymeshlab changed the face count while testing self-intersections")
    return mask


def crossing_test_is_fresh():
    """Whether MeshLab's crossing test in this process answers as in a fresh one.

    A MeshLab filter that needs a scratch bit on the faces takes one from a
    counter the whole process shares; MeshLab's hole closing and coherent
    orientation keep theirs.  Once the counter has run past the last bit,
    the crossing test tests each pair of faces both ways round and takes
    faces side by side in one plane for crossings.  chrepair runs those
    filters in MeshLab's own process (:func:`meshlab_repair_manifold`); a
    program that runs them itself before calling chrepair spends the bits.
    The test: :data:`CANARY_V`, :data:`CANARY_F`, in which a fresh process
    flags no face.
    """
    return not _meshlab_crossing_mask(CANARY_V, CANARY_F).any()


def self_intersecting_mask(V, F):
    """Which faces intersect another face (MeshLab's per-face self-intersection test), ``(m,) bool``.

    The answer of a fresh MeshLab process: when this process's MeshLab has
    run out of face flag bits (:func:`crossing_test_is_fresh`), the test runs
    in MeshLab's own process.

    Example
    -------
    >>> import trimesh
    >>> a = trimesh.creation.box()
    >>> b = trimesh.creation.box()
    >>> _ = b.apply_translation([0.5, 0.5, 0.5])
    >>> int(self_intersecting_mask(*_mesh.concatenate([(a.vertices, a.faces), (b.vertices, b.faces)])).sum()) > 0
    True
    """
    if crossing_test_is_fresh():
        return _meshlab_crossing_mask(V, F)
    return _in_meshlab_process("self-intersection test", V, F, returns=("mask",), crossing=np.array([1], np.int64))[0]


def remesh_faces(V, F, mask, rings, target_length, max_distance, iterations=5):
    """MeshLab's isotropic explicit remeshing of the faces ``mask`` and ``rings`` rings around them.

    It runs in a new Python process: in a process where other libraries'
    threads have allocated and freed memory, MeshLab's remeshing gave one of
    two results for the same input (2 of 10 runs of one repair differed in
    the 7th digit of the volume), as if it ordered elements by their memory
    address; in a fresh process (:mod:`chrepair._remesh_process`) it gives
    the same result every time.  The process costs about a third of a
    second; only replicas whose seams cross themselves need it.  It is
    given the selection and a few rings of faces around it, not the whole
    mesh (on the whole mesh the filter's cost grew with it: 5.3 s for one
    round on the ogre's 105k-face replica), and puts the rest back unchanged.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    mask : (m,) bool
    rings : int
        Times the selection is dilated by one ring of faces.
    target_length : float
        Edge length aimed at.
    max_distance : float
        Largest distance the remeshed surface may move from the original.

    Returns
    -------
    V, F : arrays
        The whole mesh, the selected part remeshed.
    """
    return _in_meshlab_process("remeshing", V, F, mask, params=np.array([rings, target_length, max_distance, iterations], np.float64))


def refill_faces(V, F, mask, rings, cpu_seconds=None, prevented=False):
    """The faces ``mask`` and ``rings`` rings of faces around them cut out and the holes closed (MeshLab's hole filling).

    For a fold of the surface that crosses itself more than a remeshing held
    near the surface can undo.  It runs in the remeshing's process
    (:func:`remesh_faces`, for the same reason).

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    mask : (m,) bool
    rings : int
    cpu_seconds : float, optional
        Processor time after which the process is stopped and None returned:
        MeshLab's ear cutting can loop without end on some hole rims (the
        horse's broken half, cut out along its seam: over 8 minutes).  The
        limit counts the process's own processor time, not the time on the
        clock, so whether a filling finishes does not depend on what else
        the machine runs.
    prevented : bool
        Fill first with MeshLab's "prevent self-intersections", then what
        that leaves open without it: on a noisy scan the plain filling can
        cross the surface beside the hole.

    Returns
    -------
    V, F : arrays, or None after ``cpu_seconds``
        Check the result: the filling is not guaranteed to close every hole
        or to keep from crossing the rest.
    """
    try:
        return _in_meshlab_process("hole filling", V, F, mask, cpu_seconds=cpu_seconds, refill=np.array([rings, int(prevented)], np.int64))
    except OutOfProcessorTime:
        return None


def triangulate_polygon(points):
    """Triangles over one simple polygon (manifold3d's ear clipping), wound as its edges run.

    Parameters
    ----------
    points : (k, 2) float
        The polygon's corners in order, counter-clockwise.

    Returns
    -------
    (k - 2, 3) int
        Indices into ``points``; each edge ``(p_i, p_i+1)`` of the polygon is
        a half-edge of one triangle.

    Example
    -------
    >>> triangulate_polygon(np.array([[0, 0], [2, 0], [2, 2], [1, 1], [0, 2]], float)).shape
    (3, 3)
    """
    import manifold3d

    return np.asarray(manifold3d.triangulate([np.asarray(points, np.float64)]), np.int64).reshape(-1, 3)


class MeshLabError(RuntimeError):
    """A MeshLab filter run in its own process failed; ``detail`` is MeshLab's last line about why."""

    def __init__(self, what, returncode, stderr):
        lines = [line.strip() for line in stderr.splitlines() if line.strip()]
        # MeshLab's exception names the filter on its first line and may give the details on the next
        start = max((k for k, line in enumerate(lines) if line.startswith("pymeshlab.pmeshlab.PyMeshLabException: ")), default=len(lines) - 1)
        self.detail = " ".join(lines[start:]).removeprefix("pymeshlab.pmeshlab.PyMeshLabException: ") if lines else f"exit {returncode}"
        super().__init__(f"MeshLab's {what} failed in its process (exit {returncode}): {stderr[-800:]}")


class OutOfProcessorTime(RuntimeError):
    """A MeshLab filter run in its own process used up the processor time it was given."""


#: a process given a processor-time limit is also stopped after this many times as long on the
#: clock (plus a minute): only one that waits without computing, which MeshLab's filters do not, meets it
WALL_CLOCK_FACTOR = 10.0


def _in_meshlab_process(what, V, F, mask=None, cpu_seconds=None, returns=("V", "F"), **params):
    import io
    import signal
    import subprocess
    import sys

    buf = io.BytesIO()
    limit = {} if cpu_seconds is None else {"cpu_seconds": np.array([float(cpu_seconds)])}
    selection = {} if mask is None else {"mask": np.asarray(mask, bool)}
    np.savez(buf, V=np.asarray(V, np.float64), F=np.asarray(F, np.int64), **selection, **limit, **params)
    wall = None if cpu_seconds is None else WALL_CLOCK_FACTOR * float(cpu_seconds) + 60.0
    try:
        proc = subprocess.run([sys.executable, "-m", "chrepair._remesh_process"], input=buf.getvalue(), capture_output=True, timeout=wall)
    except subprocess.TimeoutExpired as exc:
        raise OutOfProcessorTime(f"MeshLab's {what} did not finish in {wall:.0f} s on the clock") from exc
    if proc.returncode == -signal.SIGPROF:
        raise OutOfProcessorTime(f"MeshLab's {what} used up its {cpu_seconds:g} s of processor time")
    if proc.returncode != 0:
        raise MeshLabError(what, proc.returncode, proc.stderr.decode(errors="replace"))
    return _process_result(what, proc, returns)


def _process_result(what, proc, returns):
    """The arrays ``returns`` of a finished MeshLab process's ``.npz`` output (``proc``: a
    ``subprocess.CompletedProcess``), or :class:`MeshLabError` when the output is not such a file."""
    import io
    import zipfile

    try:
        out = np.load(io.BytesIO(proc.stdout))
        return tuple(out[name] for name in returns)
    except (EOFError, ValueError, OSError, KeyError, zipfile.BadZipFile) as exc:  # a result cut short, or not one at all
        raise MeshLabError(what, proc.returncode, f"{proc.stderr.decode(errors='replace')}\nits result could not be read: {exc}") from exc


def meshlab_repair_manifold(V, F):
    """MeshLab's repairs towards a closed 2-manifold: weld, drop duplicate faces, remove the
    extra faces of non-manifold edges, split non-manifold vertices, close the holes this
    leaves, orient coherently and outward.

    The filters run in MeshLab's own process (:func:`_in_meshlab_process`):
    its hole closing and its coherent orientation each take a face flag bit
    from a counter shared by the whole process and do not give it back.
    After two such repairs the counter has run past the last bit, and
    MeshLab's self-intersection test (:func:`self_intersecting_mask`), which
    takes a bit too to test each pair of faces once, then tests pairs both
    ways round: faces lying in one plane side by side are taken for
    crossings (19 more faces of 103,534 on the ogre's capped scan).  Here
    this process takes none of those bits.

    Returns
    -------
    V, F : arrays
        Check the result (e.g. :func:`to_manifold`): the repair is not guaranteed.
    """
    V, F = _mesh.clean(V, F)
    V, F = _in_meshlab_process("repairs towards a 2-manifold", V, F, repair=np.array([1], np.int64))
    V, F = _mesh.clean(V, F)
    if _mesh.signed_volume(V, F) < 0:
        F = _mesh.flip_winding(F)
    return V, F
