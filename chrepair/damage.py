"""Simulated damage: remove a known share of a mesh's surface, or break it into fragments.

Used by the tests and benchmarks to make partial meshes with a known ground
truth, as in the paper's Fig. 5: a boolean cut (manifold3d) keeps a closed
mesh watertight; open meshes lose the faces inside the removed region.
:func:`damage_cases` is the detection benchmark's set of cases and
:func:`fragment_case` the completion benchmark's fragment set.  No shared
mesh is a pot: :func:`vessel` is a thin-walled jar and
:func:`knock_out_sherd` breaks a piece out of such a wall.
"""
import numpy as np

from . import backends as _backends
from . import mesh as _mesh
from .planes import in_plane_axes


def _solid(V, F):
    """The closed mesh as a ``manifold3d.Manifold``, wound outwards first: a mesh wound inwards (the
    shared horse) is a solid of negative volume to manifold3d, and its booleans come out crossing
    themselves."""
    return _backends.to_manifold(V, _mesh.wound_outwards(V, F))


def tilted(normal, degrees, seed=None):
    """A unit direction ``degrees`` away from ``normal``.

    The tilt is towards a fixed perpendicular (``seed=None``) or a random one
    drawn with ``seed``.
    """
    n = np.asarray(normal, float)
    if seed is None:
        other = [0.0, 1.0, 0.0] if abs(n[1]) < 0.9 else [1.0, 0.0, 0.0]
    else:
        other = np.random.default_rng(seed).normal(size=3)
    perp = np.cross(n, other)
    perp /= np.linalg.norm(perp)
    return np.cos(np.radians(degrees)) * n + np.sin(np.radians(degrees)) * perp


def halfspace_region(V, F, normal, share, samples=40000, seed=1):
    """The half-space ``normal . x > c`` holding ``share`` of the surface area.

    Returns
    -------
    normal : (3,) float
        Unit normal (the removed side).
    c : float
    """
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    P, _, _ = _mesh.sample_surface(V, F, samples, seed)
    proj = P @ n
    c = float(np.quantile(proj, 1.0 - share))
    return n, c


def sphere_region(V, F, center, share, samples=40000, seed=1):
    """Radius of the ball around ``center`` holding ``share`` of the surface area."""
    P, _, _ = _mesh.sample_surface(V, F, samples, seed)
    dist = np.linalg.norm(P - np.asarray(center, float), axis=1)
    return float(np.quantile(dist, share))


def cut_halfspace(V, F, normal, share):
    """Remove ``share`` of the surface on the side ``normal`` points to.

    Closed meshes are cut with a boolean (the cut is capped, the result stays
    watertight); open meshes lose the faces whose centroid is removed.

    Returns
    -------
    V, F : arrays
        The damaged mesh.
    region : dict
        ``{"type": "halfspace", "normal": [...], "offset": c}`` (removed where
        ``normal . x > offset``).
    """
    n, c = halfspace_region(V, F, normal, share)
    region = {"type": "halfspace", "normal": n.tolist(), "offset": c}
    if share <= 0:
        return V, F, region
    try:
        m = _solid(V, F)
    except ValueError:
        keep = (V[F].mean(axis=1) @ n) <= c
        return (*_mesh.clean(V, F[keep]), region)
    out = m.trim_by_plane((-n).tolist(), -c)
    return (*_backends.from_manifold(out), region)


def cut_rough(V, F, normal, share, amplitude=0.005, seed=0, resolution=96, grain=0.0):
    """Break off ``share`` of the surface along a rough fracture instead of a plane.

    The cut of :func:`cut_halfspace`, made by a slab whose near face is
    displaced along ``normal`` by a smooth random relief (a sum of 12 plane
    waves of wavelengths around a sixth of the diagonal, RMS ``amplitude``
    diagonals), as a scanned stone or ceramic fracture is rough where a saw
    cut is flat (:func:`chrepair.breaks.fracture_regions` finds such faces).
    ``grain`` (diagonals) adds an independent random displacement of that
    RMS to every vertex of the relief: a fracture jagged at the scale of its
    faces (``resolution`` cells across twice the diagonal).  The mesh must be
    closed (a boolean cut).

    Returns
    -------
    V, F : arrays
        The broken mesh.
    region : dict
        The plane cut's region (the fracture lies within a few ``amplitude``
        of it).

    Example
    -------
    An ellipsoid broken flat has a flat break surface; broken rough, it has
    none, but a rough fracture face:

    >>> import trimesh
    >>> from chrepair import breaks
    >>> egg = trimesh.creation.icosphere(subdivisions=4)
    >>> egg.vertices *= [1.0, 0.8, 0.6]
    >>> Vc, Fc, _ = cut_halfspace(egg.vertices, egg.faces, [0, 0, 1.0], 0.3)
    >>> bool(breaks.flat_regions(Vc, Fc).any())
    True
    >>> Vb, Fb, region = cut_rough(egg.vertices, egg.faces, [0, 0, 1.0], 0.3, resolution=32)
    >>> bool(breaks.flat_regions(Vb, Fb).any()), bool(breaks.fracture_regions(Vb, Fb).any())
    (False, True)
    """
    import manifold3d

    n, c = halfspace_region(V, F, normal, share)
    region = {"type": "halfspace", "normal": n.tolist(), "offset": c, "rough": float(amplitude)}
    diag = _mesh.bbox_diagonal(V)
    m = _solid(V, F)
    u, w = in_plane_axes(n)
    size = 2.0 * diag
    slab = manifold3d.Manifold.cube([size, size, size], True).refine(resolution).to_mesh()
    P = np.asarray(slab.vert_properties, float)[:, :3]
    rng = np.random.default_rng(seed)
    k = rng.normal(size=(12, 2)) * 6.0 / diag
    phase = rng.uniform(0, 2 * np.pi, 12)
    weight = rng.normal(size=12)
    relief = np.sin(P[:, :2] @ k.T + phase) @ weight / np.sqrt(12)
    depth = P[:, 2] + 0.5 * size  # 0 on the slab's near face
    along = depth + amplitude * diag * relief * np.clip(1.0 - 4.0 * depth / size, 0.0, 1.0)
    if grain > 0:
        along = along + grain * diag * rng.normal(size=len(P)) * np.clip(1.0 - 4.0 * depth / size, 0.0, 1.0)
    center = 0.5 * (V.min(axis=0) + V.max(axis=0))
    base = center + (c - center @ n) * n
    Q = base + P[:, :1] * u + P[:, 1:2] * w + along[:, None] * n
    tri = np.asarray(slab.tri_verts, np.int64)
    if np.linalg.det(np.stack([u, w, n], axis=1)) < 0:
        tri = tri[:, ::-1]
    cutter = _backends.to_manifold(Q, tri, "rough cutter")
    return (*_backends.from_manifold(m - cutter), region)


def cut_spheres(V, F, centers, shares):
    """Remove balls around ``centers``, each holding its ``shares`` of the surface."""
    import manifold3d

    regions = []
    balls = []
    for center, share in zip(centers, shares):
        r = sphere_region(V, F, center, share)
        regions.append({"type": "sphere", "center": np.asarray(center, float).tolist(), "radius": r})
        balls.append((np.asarray(center, float), r))
    try:
        m = _solid(V, F)
    except ValueError:
        keep = np.ones(len(F), bool)
        cen = V[F].mean(axis=1)
        for c, r in balls:
            keep &= np.linalg.norm(cen - c, axis=1) > r
        return (*_mesh.clean(V, F[keep]), regions)
    for c, r in balls:
        ball = manifold3d.Manifold.sphere(r, 96).translate(c.tolist())
        m = m - ball
    return (*_backends.from_manifold(m), regions)


def vessel(height=2.0, wall=0.05, segments=128, samples=60):
    """A thin-walled jar: a surface of revolution about ``z`` with a flat base, open at the top.

    No shared mesh is a vessel, the commonest object of an archaeological
    collection; this one has a wall ``wall`` thick (1.6 % of its diagonal by
    default), a base as thick, and a flat lip.

    Returns
    -------
    V : (n, 3) float
    F : (m, 3) int
        Closed and outward.

    Example
    -------
    >>> V, F = vessel()
    >>> from chrepair import mesh
    >>> round(mesh.signed_volume(V, F), 3)
    0.527
    """
    import manifold3d

    z = np.linspace(0.0, height, samples)
    outer = 0.55 + 0.3 * np.sin(0.6 * np.pi * z / height) + 0.025 * z
    inner = outer - wall
    above = z >= wall
    profile = np.vstack([[0.0, 0.0], np.c_[outer, z], np.c_[inner[above], z[above]][::-1], [0.0, wall]])
    pot = manifold3d.Manifold.revolve(manifold3d.CrossSection([profile]), segments)
    return _backends.from_manifold(pot)


def knock_out_sherd(V, F, center, radius, roughness=0.05, seed=0):
    """Knock a sherd out of a thin wall: a rough-edged piece around the surface point nearest ``center``.

    The cutter is a prism along the surface's normal there, ``radius`` deep
    on either side (through the wall, not across the object), whose outline
    is a circle of ``radius`` made uneven, and whose sides are pushed in and
    out by up to ``roughness`` x ``radius`` across the wall (a fracture's
    relief), with a fixed ``seed``.

    Returns
    -------
    V, F : arrays
        The vessel without the sherd.
    sherd : (V, F)
        The piece knocked out.

    Example
    -------
    >>> Vp, Fp = vessel()
    >>> Vb, Fb, (Vs, Fs) = knock_out_sherd(Vp, Fp, [1.0, 0.0, 1.0], 0.3)
    >>> from chrepair import mesh
    >>> bool(abs(mesh.signed_volume(Vb, Fb) + mesh.signed_volume(Vs, Fs) - mesh.signed_volume(Vp, Fp)) < 1e-9)
    True
    """
    import manifold3d

    rng = np.random.default_rng(seed)
    point, face, _ = _backends.closest_on_surface(V, F, np.asarray(center, float)[None], signed=False)
    point, n = point[0], _mesh.face_normals_and_areas(V, F[face])[0][0]
    u, w = in_plane_axes(n)
    k = 40
    angle = np.linspace(0.0, 2.0 * np.pi, k, endpoint=False)
    r = radius * (1.0 + 0.15 * np.sin(3.0 * angle + rng.uniform(0.0, 2.0 * np.pi)) + 0.08 * rng.uniform(-1.0, 1.0, k))
    outline = manifold3d.CrossSection([np.c_[r * np.cos(angle), r * np.sin(angle)]])
    prism = manifold3d.Manifold.extrude(outline, 2.0 * radius, n_divisions=60).refine_to_length(radius / 25.0)
    phase = rng.uniform(0.0, 2.0 * np.pi, 3)
    relief = roughness * radius

    def rough(p):
        x, y, depth = p
        theta = np.arctan2(y, x)
        t = depth / radius
        push = relief * (np.sin(7 * theta + 12 * t + phase[0]) + 0.6 * np.sin(13 * theta - 7.5 * t + phase[1]) + 0.4 * np.sin(23 * theta + 18 * t + phase[2])) / 2.0
        s = np.hypot(x, y) + 1e-300
        return (x + push * x / s, y + push * y / s, depth)

    prism = prism.warp(rough)
    origin = point - radius * n
    prism = prism.transform(np.c_[u, w, n, origin])
    solid = _solid(V, F)
    return (*_backends.from_manifold(solid - prism), _backends.from_manifold(solid ^ prism))


def removed_share(V, F, regions, samples=40000, seed=2):
    """Share of the surface of ``(V, F)`` inside the removed regions."""
    P, _, _ = _mesh.sample_surface(V, F, samples, seed)
    inside = np.zeros(len(P), bool)
    for reg in regions:
        if reg["type"] == "halfspace":
            inside |= P @ np.asarray(reg["normal"]) > reg["offset"]
        else:
            inside |= np.linalg.norm(P - np.asarray(reg["center"]), axis=1) < reg["radius"]
    return float(inside.mean())


def break_surface(V, F, Vd, Fd, tolerance=1e-4):
    """Faces of the damaged mesh ``(Vd, Fd)`` off the whole one's surface ``(V, F)``: the break a cut made.

    A boolean cut keeps the whole mesh's faces where they were; the faces
    whose centroid lies farther than ``tolerance`` diagonals of ``V`` from
    its surface are the cap or fracture (the ground truth of a break test).

    Returns
    -------
    broken : (md,) bool

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> Vd, Fd, _ = cut_halfspace(box.vertices, box.faces, [1.0, 0, 0], 0.2)
    >>> int(break_surface(box.vertices, box.faces, Vd, Fd).sum())  # the cut's square cap
    2
    """
    _, _, d = _backends.closest_on_surface(V, F, np.asarray(Vd)[np.asarray(Fd)].mean(axis=1), signed=False)
    return d > tolerance * _mesh.bbox_diagonal(V)


def damage_cases(V, F, ref, level):
    """The damaged versions of one mesh at one level (share of surface removed).

    Parameters
    ----------
    V, F : arrays
        The complete mesh.
    ref : dict
        Its reference plane, ``{"normal": [...], "offset": d}``.
    level : int
        Percent of the surface removed (0: the complete mesh only).

    Yields ``(kind, V, F)``.  Kinds: ``broken-half-15/30`` (half-space cut with
    its normal 15/30 deg from the symmetry normal: one side alone loses
    geometry), ``oblique-60/90`` (half-space cuts at 60/90 deg), ``rough-15``
    (the 15 deg cut along a rough fracture, :func:`cut_rough`; closed meshes
    only), ``sphere-a/b``
    (a ball around a surface point) and ``both-sides`` (two balls, one on each
    side of the plane, at unrelated places).
    """
    share = level / 100.0
    n_ref = np.asarray(ref["normal"], float)
    if share == 0:
        yield "complete", V, F
        return
    for kind, tilt, seed in (("broken-half-15", 15, 1), ("broken-half-30", 30, 2), ("oblique-60", 60, 3), ("oblique-90", 90, 4)):
        direction = tilted(n_ref if seed % 2 else -n_ref, tilt, seed)
        Vc, Fc, _ = cut_halfspace(V, F, direction, share)
        yield kind, Vc, Fc
    try:
        Vc, Fc, _ = cut_rough(V, F, tilted(n_ref, 15, 5), share)
    except ValueError:  # an open mesh: a boolean cannot break it
        pass
    else:
        yield "rough-15", Vc, Fc
    P, _, _ = _mesh.sample_surface(V, F, 2000, seed=7)
    side = P @ n_ref + ref["offset"]
    rng = np.random.default_rng(level)
    for kind in ("sphere-a", "sphere-b"):
        center = P[rng.integers(len(P))]
        Vc, Fc, _ = cut_spheres(V, F, [center], [share])
        yield kind, Vc, Fc
    pos, neg = P[side > 0.05 * _mesh.bbox_diagonal(V)], P[side < -0.05 * _mesh.bbox_diagonal(V)]
    centers = [pos[rng.integers(len(pos))], neg[rng.integers(len(neg))]]
    Vc, Fc, _ = cut_spheres(V, F, centers, [share / 2, share / 2])
    yield "both-sides", Vc, Fc


def fragment_case(V, F, n_ref, d_ref):
    """Four pieces from two planes (one parallel to the symmetry plane, off-centre), one dropped.

    Returns
    -------
    kept : list of (V, F)
        The three kept pieces (closed meshes).
    dropped : (V, F)
        The dropped piece: beyond the off-centre plane parallel to the
        symmetry plane and beyond the second, perpendicular plane.
    """
    diag = _mesh.bbox_diagonal(V)
    m = _solid(V, F)
    c = 0.5 * (V.min(axis=0) + V.max(axis=0))
    n1 = np.asarray(n_ref, float)
    off1 = float(-d_ref + 0.06 * diag)
    perp = np.cross(n1, [0.0, 1.0, 0.0] if abs(n1[1]) < 0.9 else [1.0, 0.0, 0.0])
    perp /= np.linalg.norm(perp)
    off2 = float(perp @ c + 0.1 * diag)
    a, b = m.split_by_plane(n1.tolist(), off1)
    pieces = [*a.split_by_plane(perp.tolist(), off2), *b.split_by_plane(perp.tolist(), off2)]
    dropped = pieces[0]  # side of n1 beyond off1 and of perp beyond off2
    kept = [_backends.from_manifold(p) for p in pieces[1:] if not p.is_empty()]
    return kept, _backends.from_manifold(dropped)


def fragment_set(V, F, normal, offset, cuts=4, drop=2, share=0.3, seed=0):
    """Break a closed mesh into pieces by ``cuts`` random planes and drop pieces across the symmetry plane.

    The cutting planes pass near the centre with random directions (fixed
    ``seed``), giving up to ``2**cuts`` pieces.  Pieces that straddle the
    plane ``normal . x + offset = 0`` are dropped, in random order, at most
    ``drop`` of them, while less than ``share`` of the surface is gone (a
    piece that would take it past 1.5 ``share`` is kept), so the missing part
    lies across the plane, as when a face breaks off.

    Returns
    -------
    kept : list of (V, F)
    dropped : list of (V, F)

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(2.0, 1.0, 1.0))
    >>> kept, dropped = fragment_set(box.vertices, box.faces, [1.0, 0, 0], 0.0, seed=1)
    >>> len(kept) >= 4, 1 <= len(dropped) <= 2
    (True, True)
    """
    V = np.asarray(V, float)
    rng = np.random.default_rng(seed)
    n = np.asarray(normal, float)
    center = 0.5 * (V.min(axis=0) + V.max(axis=0))
    spread = 0.1 * _mesh.bbox_diagonal(V)
    pieces = [_solid(V, F)]
    for _ in range(cuts):
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        point = center + spread * rng.normal(size=3)
        split = []
        for piece in pieces:
            split += [p for p in piece.split_by_plane(direction.tolist(), float(direction @ point)) if not p.is_empty()]
        pieces = split
    meshes = [_backends.from_manifold(p) for p in pieces]
    total = _mesh.surface_area(V, F)
    across = [k for k, (Vp, _) in enumerate(meshes) if (Vp @ n + offset).min() < 0 < (Vp @ n + offset).max()]
    dropped, gone = [], 0.0
    for k in rng.permutation(across):
        if len(dropped) == drop or gone >= share:
            break
        piece = _mesh.surface_area(*meshes[k]) / total
        if gone + piece <= 1.5 * share:  # no more than half again the share asked for
            dropped.append(int(k))
            gone += piece
    return [m for k, m in enumerate(meshes) if k not in dropped], [meshes[k] for k in sorted(dropped)]


def scan_holes(V, F, count=2, radius=0.015, keep=None, seed=0):
    """Open ``count`` holes in a mesh where a scanner saw nothing: the faces near random points deleted.

    A structured-light or photogrammetric scan of a piece is closed but for
    small regions no view reached (an underside, a crevice).  Each hole is
    the faces whose centroid lies within ``radius`` (bbox diagonals of the
    mesh) of a centroid drawn at random among the faces that may go.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    count : int
    radius : float
    keep : (m,) bool, optional
        Faces that stay (a piece's break faces, which a scan of the break sees).
    seed : int

    Returns
    -------
    (k, 3) int
        The faces left, in their order.

    Example
    -------
    >>> import trimesh
    >>> sphere = trimesh.creation.icosphere(3)
    >>> F = scan_holes(sphere.vertices, sphere.faces, count=1, radius=0.1)
    >>> 0 < len(sphere.faces) - len(F) < 100
    True
    """
    V, F = np.asarray(V, float), np.asarray(F)
    C = V[F].mean(axis=1)
    may_go = np.ones(len(F), bool) if keep is None else ~np.asarray(keep, bool)
    rng = np.random.default_rng(seed)
    gone = np.zeros(len(F), bool)
    r = radius * _mesh.bbox_diagonal(V)
    for centre in C[rng.choice(np.flatnonzero(may_go), size=count, replace=False)]:
        gone |= may_go & (np.linalg.norm(C - centre, axis=1) < r)
    return F[~gone]
