"""A replica of fragments merged by screened Poisson, given back the fragments' own surface.

Fragments whose union is not a clean solid (pieces cut by software share
their break planes exactly and pinch along them; pieces with gaps between
them) are merged by screened Poisson, which smooths the scanned detail
everywhere.  The replica is built and judged on that surface.  Here, once
it is built, the fragments' real surface is put back wherever the two
agree to within :data:`TOLERANCE`: the replica is cut on a grid of cells
of :data:`CELL`, and the cells where either surface lies farther than that
from the other (what the mirror added, Poisson's bridges over gaps and
breaks, the pinched joins, what Poisson smoothed most) keep the replica's
solid, grown by :data:`GROWTH` cells; every other cell is the fragments'
union.  The two solids overlap by one more cell, so that they join by a
boolean rather than touch.  The result lies within about the tolerance of
the judged replica everywhere, and is checked to.  The samples mark where
the two surfaces part, not the volume between them; when a result strays
from the replica (a pit between surfaces far apart, a core of the wrong
solid), the cells where the two solids part deeply are added and the
result is made again.
"""
import time

import numpy as np
from scipy import ndimage

from . import backends as _backends
from . import mesh as _mesh
from .errors import MeshError

#: where the fragments' surface and the replica's lie within this of each other (bbox diagonals), the fragments' is kept:
#: the strict fidelity of issue 10's completion benchmark
TOLERANCE = 0.0025
#: the grid's cell (bbox diagonals)
CELL = 0.0025
#: cells around a disagreement that keep the replica's solid
GROWTH = 1
#: at most this many samples of each surface
MAX_SAMPLES = 1_500_000
#: at most this share of the replica's surface may lie farther than the tolerance from the fragments'
MAX_APART = 0.5
#: samples of the result measured against the replica and the fragments
CHECK_SAMPLES = 200_000
#: the result may lie at most this many tolerances from the judged replica
MAX_DEVIATION = 2.0
#: when it does not, or its parts change, cells this many rings around the first ones where the two solids part deeply are added
DEEP_RINGS = 4
#: a cell's 26 neighbours and itself, for growing cell sets
_NEIGHBOURS = np.ones((3, 3, 3), bool)


def well_composed(grid):
    """``grid`` with cells added until its boundary is a 2-manifold: no two cells meet at only an edge or a corner.

    A set of cells whose boundary has an edge of four faces or a corner
    where two sheets meet (two cells sharing only that edge or corner) is
    not a solid manifold3d accepts.  The critical 2x2 squares get their two
    other cells, the critical 2x2x2 blocks (two opposite corners filled and
    nothing else, or all but two opposite corners) all eight, until none is
    left (the set only grows, so this ends).

    Parameters
    ----------
    grid : (a, b, c) bool

    Returns
    -------
    (a, b, c) bool

    Example
    -------
    >>> g = np.zeros((4, 4, 4), bool)
    >>> g[1, 1, 1] = g[2, 2, 1] = True  # two cells sharing one edge
    >>> int(well_composed(g).sum())
    4
    """
    g = np.array(grid, bool)
    n = [s - 1 for s in g.shape]
    while True:
        before = int(g.sum())
        for a in range(3):
            b, c = [x for x in range(3) if x != a]

            def square(db, dc):
                s = [slice(None)] * 3
                s[b], s[c] = slice(db, n[b] + db), slice(dc, n[c] + dc)
                return tuple(s)

            g00, g10, g01, g11 = g[square(0, 0)], g[square(1, 0)], g[square(0, 1)], g[square(1, 1)]
            critical = (g00 & g11 & ~g10 & ~g01) | (g10 & g01 & ~g00 & ~g11)
            if critical.any():
                for db in (0, 1):
                    for dc in (0, 1):
                        g[square(db, dc)] |= critical
        corner = {(i, j, k): g[i:i + n[0], j:j + n[1], k:k + n[2]] for i in (0, 1) for j in (0, 1) for k in (0, 1)}
        count = sum(v.astype(np.int8) for v in corner.values())
        critical = np.zeros(n, bool)
        for i, j, k in [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]:
            p, q = corner[(i, j, k)], corner[(1 - i, 1 - j, 1 - k)]
            critical |= ((count == 2) & p & q) | ((count == 6) & ~p & ~q)
        if critical.any():
            for i, j, k in corner:
                g[i:i + n[0], j:j + n[1], k:k + n[2]] |= critical
        if int(g.sum()) == before:
            return g


def cells_boundary(grid, origin, size):
    """The boundary of a set of grid cells as a closed mesh wound outwards (two triangles per cell face).

    Parameters
    ----------
    grid : (a, b, c) bool
        Well composed (:func:`well_composed`), with no cell on the grid's border.
    origin : (3,) float
        The corner of cell ``(0, 0, 0)``.
    size : float
        The cells' edge length.

    Returns
    -------
    V : (n, 3) float
    F : (m, 3) int

    Example
    -------
    >>> g = np.zeros((4, 4, 4), bool)
    >>> g[1:3, 1, 1] = True  # two cells side by side
    >>> V, F = cells_boundary(g, [0.0, 0.0, 0.0], 0.5)
    >>> len(F), round(float(_mesh.signed_volume(V, F)), 9)
    (20, 0.25)
    """
    grid = np.asarray(grid, bool)
    lattice = np.array(grid.shape) + 1
    axes = np.eye(3, dtype=np.int64)
    quads = []
    for a in range(3):
        b, c = (a + 1) % 3, (a + 2) % 3  # e_b x e_c = e_a: the quad below runs anticlockwise seen from +a
        lower, upper = [slice(None)] * 3, [slice(None)] * 3
        lower[a], upper[a] = slice(0, -1), slice(1, None)
        here, next_ = grid[tuple(lower)], grid[tuple(upper)]
        for facing_up, mask in ((True, here & ~next_), (False, ~here & next_)):
            p = np.argwhere(mask)
            p[:, a] += 1
            q = np.stack([p, p + axes[b], p + axes[b] + axes[c], p + axes[c]], axis=1)
            quads.append(q if facing_up else q[:, ::-1])
    q = np.concatenate(quads)
    ids = (q[..., 0] * lattice[1] + q[..., 1]) * lattice[2] + q[..., 2]
    used, index = np.unique(ids, return_inverse=True)
    index = index.reshape(-1, 4)
    F = np.concatenate([index[:, [0, 1, 2]], index[:, [0, 2, 3]]])
    ijk = np.stack([used // (lattice[1] * lattice[2]), (used // lattice[2]) % lattice[1], used % lattice[2]], axis=1)
    return np.asarray(origin, float) + ijk * size, F


def _samples(V, F, spacing, seed, least=10_000):
    area = _mesh.surface_area(V, F)
    count = int(min(MAX_SAMPLES, max(least, area / spacing**2)))
    return _mesh.sample_surface(V, F, count, seed=seed)[0]


def resurfaced(V, F, pieces, source="<replica>", also=None):
    """The replica ``(V, F)`` with the fragments' own surface wherever it agrees with the replica's.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        The replica: closed, 2-manifold, wound outwards.
    pieces : list of ((k, 3) float, (l, 3) int)
        The fragments, each closed, 2-manifold and wound outwards, in the replica's frame.
    source : str
        Named in the reason.
    also : ((p, 3) float, (q, 3) int), optional
        Faces whose cells keep the replica's solid too: where a first
        result's seams crossed themselves once written (:func:`chrepair.repair.repair`).

    Returns
    -------
    (V, F) or None
        None when more than :data:`MAX_APART` of the replica's surface lies
        farther than the tolerance from the fragments', when manifold3d
        fails, or when the result is not a closed 2-manifold of as many
        parts or lies farther than :data:`MAX_DEVIATION` tolerances from the
        replica.
    info : dict
        ``cells`` (replaced), ``kept_exactly`` (the share of the result's
        surface on the fragments' surface), ``deviation`` (p99 and maximum
        distance from the replica, bbox diagonals), ``seconds``; ``reason``
        when None; ``deep_cells`` when a first result strayed from the
        replica or changed its parts, and cells where the two solids part
        deeply (:func:`deep_disagreement`, :data:`DEEP_RINGS` rings) were
        added for a second.

    Example
    -------
    >>> import trimesh
    >>> ball = trimesh.creation.icosphere(4)
    >>> smooth = trimesh.creation.icosphere(4, radius=0.999)  # a surface smoothed by a thousandth
    >>> (Vr, Fr), info = resurfaced(smooth.vertices, smooth.faces, [(ball.vertices, ball.faces)])
    >>> round(info["kept_exactly"], 2), info["cells"]  # nothing disagrees: the ball's own surface throughout
    (1.0, 0)
    """
    t0 = time.perf_counter()
    V, F = np.asarray(V, float), np.asarray(F)
    diag = _mesh.bbox_diagonal(V)
    tol, size = TOLERANCE * diag, CELL * diag
    try:
        Ev, Ef = _backends.united(pieces, source)
    except MeshError as exc:
        return None, {"reason": str(exc)}
    replica, exact = _backends.SurfaceQueries(V, F), _backends.SurfaceQueries(Ev, Ef)
    on_pieces = _samples(Ev, Ef, size / 2, seed=11)
    on_replica = _samples(V, F, size / 2, seed=12)
    # where the two differ: the replica's additions and bridges, the fragments' break walls, pinches and what was smoothed away
    replica_apart = exact.closest(on_replica, signed=False)[2] > tol
    if replica_apart.mean() > MAX_APART:
        return None, {"reason": f"{source}: {replica_apart.mean():.0%} of its surface lies farther than {TOLERANCE:.2%} of the diagonal "
                                f"from the fragments' (at most {MAX_APART:.0%}): it does not stand for their surface"}
    apart = [on_pieces[replica.closest(on_pieces, signed=False)[2] > tol], on_replica[replica_apart]]
    # the joins where the union pinches (edges of more than two faces once welded) or crosses itself: the faces there,
    # wherever they lie
    Wv, Wf = _mesh.weld(Ev, Ef)
    table = _mesh.EdgeTable(Wf)
    joins = np.zeros(len(Wf), bool)
    joins[table.face[(table.count != 2)[table.edge]]] = True
    joins |= _backends.self_intersecting_mask(Wv, Wf)
    if joins.any():
        apart.append(_samples(Wv, Wf[joins], size / 4, seed=13, least=100 * int(joins.sum())))
    if also is not None and len(also[1]):
        apart.append(_samples(also[0], also[1], size / 4, seed=16, least=100 * len(also[1])))
    apart = np.concatenate(apart)
    low = np.minimum(V.min(axis=0), Ev.min(axis=0))
    high = np.maximum(V.max(axis=0), Ev.max(axis=0))
    pad = GROWTH + 3
    # the grid is shifted off round coordinates, so that no cell face lies in a CAD model's axis-aligned plane
    origin = low - (pad + 0.3183098861837907) * size
    shape = np.ceil((high - origin) / size).astype(int) + pad + 1
    grid = np.zeros(shape, bool)
    if len(apart):
        idx = np.floor((apart - origin) / size).astype(int)
        grid[idx[:, 0], idx[:, 1], idx[:, 2]] = True
    cells = well_composed(ndimage.binary_dilation(grid, _NEIGHBOURS, iterations=GROWTH) if GROWTH and grid.any() else grid)
    Vr, Fr = _mesh.weld(V, F)
    parts_before = _mesh.part_count(Fr, len(Vr))
    result, info = _put_back(pieces, V, F, cells, origin, size, replica, exact, parts_before, Ev, Ef, source)
    if result is None and info.get("strays"):
        # the surfaces' samples mark where they part, not the volume between them: where that is
        # thicker than a few cells, cells in it with no sample left a pit or a core of the wrong solid
        deep = deep_disagreement(cells, origin, size, replica, exact, tol, DEEP_RINGS)
        # (an occupancy test's stray answer outside both solids must not reach the grid's border)
        border = np.ones(shape, bool)
        border[pad:-pad, pad:-pad, pad:-pad] = False
        deep &= ~border
        if deep.any():
            grown = well_composed(cells | ndimage.binary_dilation(deep, _NEIGHBOURS, iterations=GROWTH))
            result, info = _put_back(pieces, V, F, grown, origin, size, replica, exact, parts_before, Ev, Ef, source)
            info["deep_cells"] = int(deep.sum())
    info.pop("strays", None)
    if result is None:
        return None, info
    info["seconds"] = time.perf_counter() - t0
    return result, info


def deep_disagreement(cells, origin, size, inside_a, inside_b, depth, rings=None):
    """Cells reached from ``cells`` through cells whose centre lies inside exactly one of two closed surfaces,
    farther than ``depth`` from both: the volume between two surfaces that part by more than that.

    Parameters
    ----------
    cells : (a, b, c) bool
        Where to start: the cells the search grows from, one ring at a time.
    origin : (3,) float
    size : float
    inside_a, inside_b : chrepair.backends.SurfaceQueries
        Of closed meshes wound outwards.
    depth : float
    rings : int, optional
        At most this many rings of cells beyond ``cells``.

    Returns
    -------
    (a, b, c) bool
        The cells found, none of ``cells``.

    Example
    -------
    >>> import trimesh
    >>> from chrepair import backends
    >>> big, small = trimesh.creation.box(extents=(1, 1, 1)), trimesh.creation.box(extents=(1, 1, 0.3))
    >>> start = np.zeros((12, 12, 12), bool); start[:, :, 0] = True  # a layer of cells below both boxes
    >>> deep = deep_disagreement(start, np.full(3, -0.6), 0.1, backends.SurfaceQueries(big.vertices, big.faces),
    ...                          backends.SurfaceQueries(small.vertices, small.faces), 0.04)
    >>> # inside the big box only, off both surfaces, below the small box: the layers above it are not reached through it
    >>> int(deep.sum()), sorted({int(k) for k in np.argwhere(deep)[:, 2]})
    (300, [1, 2, 3])
    """
    seen = np.array(cells, bool)
    found = np.zeros_like(seen)
    front = ndimage.binary_dilation(seen, _NEIGHBOURS) & ~seen
    ring = 0
    while front.any() and (rings is None or ring < rings):
        ring += 1
        idx = np.argwhere(front)
        centres = np.asarray(origin, float) + (idx + 0.5) * size
        da = inside_a.closest(centres, signed=True)[2]
        db = inside_b.closest(centres, signed=True)[2]
        hit = idx[((da < 0) != (db < 0)) & (np.minimum(np.abs(da), np.abs(db)) > depth)]
        seen |= front
        front = np.zeros_like(seen)
        if len(hit):
            found[tuple(hit.T)] = True
            low, high = np.maximum(hit.min(axis=0) - 1, 0), hit.max(axis=0) + 2
            box = tuple(slice(a, b) for a, b in zip(low, high))
            new = np.zeros_like(seen)
            new[tuple(hit.T)] = True
            front[box] = ndimage.binary_dilation(new[box], _NEIGHBOURS) & ~seen[box]
    return found


def _put_back(pieces, V, F, cells, origin, size, replica, exact, parts_before, Ev, Ef, source):
    """``(E − cells) ∪ (replica ∩ cells grown by one)`` checked (:func:`resurfaced`): ``(V, F)`` or None, and the info.

    ``info["strays"]`` is set when the result was refused for its parts or its distance from the replica.
    """
    diag = _mesh.bbox_diagonal(V)
    reach = well_composed(ndimage.binary_dilation(cells, _NEIGHBOURS))
    info = {"cells": int(cells.sum())}
    try:
        if cells.any():
            Vn, Fn = _backends.replaced_in_region(pieces, V, F, cells_boundary(cells, origin, size), cells_boundary(reach, origin, size), source)
        else:
            Vn, Fn = Ev, Ef
    except MeshError as exc:
        return None, {**info, "reason": str(exc)}
    Vw, Fw = _mesh.weld(Vn, Fn)
    open_edges, non_manifold, reversed_faces = _mesh.EdgeTable(Fw).counts()
    parts = _mesh.part_count(Fw, len(Vw))
    if open_edges or non_manifold or reversed_faces or parts != parts_before:
        return None, {**info, "strays": parts != parts_before,
                      "reason": f"{source}: with the fragments' surface put back, welded by position it has {open_edges} open and "
                                f"{non_manifold} non-manifold edges, {reversed_faces} reversed faces, {parts} parts (the replica {parts_before})"}
    check = _mesh.sample_surface(Vn, Fn, CHECK_SAMPLES, seed=14)[0]
    off = replica.closest(check, signed=False)[2] / diag
    on = exact.closest(check, signed=False)[2] / diag
    info.update(kept_exactly=float((on < 1e-6).mean()), deviation={"p99": float(np.percentile(off, 99)), "max": float(off.max())})
    if off.max() > MAX_DEVIATION * TOLERANCE:
        return None, {**info, "strays": True,
                      "reason": f"{source}: with the fragments' surface put back it lies up to {off.max():.2%} of the diagonal "
                                f"from the replica (at most {MAX_DEVIATION * TOLERANCE:.2%})"}
    return (Vn, Fn), info
