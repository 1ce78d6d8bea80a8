"""Break surfaces: the large flat and spherical regions a cut or a break leaves.

A saw cut, a boolean cut's cap, or a fragment's break face that no other
fragment covers is a large planar region; a ball-shaped cut leaves a large
spherical one.  Such a region is where the object ends because it was
damaged, not where its original surface is: the detector sets it aside
(:mod:`chrepair.symmetry.caps`), and the union may cover it with mirrored
surface, never the object's original surface (:mod:`chrepair.union`).

Exact planes and spheres are found by fitting one surface to a region
(:func:`flat_regions`, :func:`spherical_regions`); a rough fracture face,
which is neither, by its shape and its rim (:func:`fracture_regions`): a
large region lying near one plane whose rim is a sharp crease, where the
object's original surface breaks off (``docs/repair.md``).  A point cloud's
breaks are found on its own points joined by ball pivoting
(:func:`cloud_triangulation`, :func:`points_on_breaks`).
"""
import itertools

import numpy as np
import scipy.sparse as sp

from scipy.spatial import cKDTree

from . import mesh as _mesh


def flat_regions(V, F, min_share=0.02, max_angle_deg=0.5, tolerance=1e-4, pairs=None, face_geometry=None):
    """Faces on large planar regions (a saw cut, a boolean cut's cap, a flat base).

    A region is a set of edge-connected faces whose neighbours' normals differ
    by less than ``max_angle_deg``; it counts when its area is at least
    ``min_share`` of the surface and all its vertices lie within ``tolerance``
    (the mesh's units) of its mean plane, so a finely tessellated curved
    surface, whose neighbouring faces also differ by little, does not.  The
    parts of one plane count together (one cut through two limbs: normals
    within ``max_angle_deg`` of the largest's, every vertex within
    ``tolerance`` of its plane), each from :data:`FLAT_PART_SHARE` x
    ``min_share`` and :data:`FLAT_MIN_FACES` faces.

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
    cos_max = np.cos(np.radians(max_angle_deg))
    smooth = np.einsum("ij,ij->i", Nf[pairs[:, 0]], Nf[pairs[:, 1]]) > cos_max
    flat = np.zeros(len(F), bool)
    if len(F) == 0:
        return flat
    label = _mesh.face_labels(len(F), pairs[smooth])
    area = np.bincount(label, A)
    area[np.bincount(label) < FLAT_MIN_FACES] = 0.0
    total = A.sum()
    # regions flat on their own plane, largest first
    parts = []
    large = np.flatnonzero(area >= FLAT_PART_SHARE * min_share * total)
    for region in large[np.argsort(-area[large], kind="stable")]:
        faces = np.flatnonzero(label == region)
        normal = (Nf[faces] * A[faces, None]).sum(axis=0)
        normal /= np.linalg.norm(normal)
        points = V[np.unique(F[faces])]
        height = points @ normal
        if np.abs(height - height.mean()).max() <= tolerance:
            parts.append((faces, normal, height.mean(), points, area[region]))
    # the parts on one plane count together: a cut through an arm and the torso
    grouped = np.zeros(len(parts), bool)
    normals = np.array([part[1] for part in parts]).reshape(-1, 3)
    for i, (_, normal, height, _, _) in enumerate(parts):
        if grouped[i]:
            continue
        facing = np.flatnonzero(~grouped & (normals @ normal > cos_max))
        group = [j for j in facing[facing >= i] if np.abs(parts[j][3] @ normal - height).max() <= tolerance]
        if sum(parts[j][4] for j in group) >= min_share * total:
            grouped[group] = True
            for j in group:
                flat[parts[j][0]] = True
    return flat


#: a part of a flat region's plane counts from this share of ``min_share`` ...
FLAT_PART_SHARE = 0.25
#: ... and this many faces (one face lies on its own plane; a box's side is two)
FLAT_MIN_FACES = 2


#: a concave spherical region is grown over faces whose normals lie within this of its sphere's radius
SPHERE_GROW_DEG = 10.0
#: area-weighted mean cosine between a region's normals and the direction to its centre above which it is concave
SPHERE_CONCAVE_COS = 0.9
#: a concave region this share of ``min_share`` or larger is grown, and counts when the grown region is large enough
SPHERE_SEED_SHARE = 0.25


#: another part of an accepted fracture's plane counts from this share of ``min_share`` ...
FRACTURE_PART_SHARE = 0.25
#: ... and this many faces
FRACTURE_PART_FACES = 12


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

    A concave region (its faces turned towards the sphere's centre: the cap
    a ball-shaped cut leaves) is then grown over the neighbouring faces that
    lie on its sphere (every vertex within ``2 tolerance`` x radius, the
    normal within :data:`SPHERE_GROW_DEG` of the radius): a 2-ring fit fails
    on the faces within two rings of the cap's rim, which on a coarse scan
    is most of the cap.  Grown this way, a concave region of at least
    :data:`SPHERE_SEED_SHARE` x ``min_share`` counts when its grown area
    reaches ``min_share``.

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
    pairs_all = _mesh.face_adjacency(F) if pairs is None else pairs
    pairs = pairs_all[on_sphere[pairs_all[:, 0]] & on_sphere[pairs_all[:, 1]]]
    pairs = pairs[agree(F[pairs[:, 0], 0], F[pairs[:, 1], 0])]
    Nf, A = _mesh.face_normals_and_areas(V, F) if face_geometry is None else face_geometry
    centroids, outward = None, None
    spherical = np.zeros(len(F), bool)
    for faces in _mesh.large_face_regions(F, A, pairs, SPHERE_SEED_SHARE * min_share):
        if not on_sphere[faces].all():
            continue
        X = V[np.unique(F[faces])]
        origin = X.mean(axis=0)
        q = np.linalg.lstsq(np.c_[2.0 * (X - origin), np.ones(len(X))], np.einsum("ij,ij->i", X - origin, X - origin), rcond=None)[0]
        c, r = origin + q[:3], np.sqrt(q[3] + q[:3] @ q[:3])
        if np.abs(np.linalg.norm(X - c, axis=1) - r).max() > 2.0 * tolerance * r:
            continue
        if centroids is None:  # for the seeds that pass only
            centroids = V[F].mean(axis=1)
            # a mesh whose faces turn inwards (negative volume) has its normals flipped
            outward = -1.0 if _mesh.signed_volume(V, F) < 0 else 1.0

        def radial_of(selected):
            d = centroids[selected] - c
            return d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)

        # concave: the outward normals point at the centre (the cap of a removed ball)
        inward = outward * float(A[faces] @ -np.einsum("ij,ij->i", radial_of(faces), Nf[faces])) / max(float(A[faces].sum()), 1e-300)
        if inward < SPHERE_CONCAVE_COS:
            if A[faces].sum() >= min_share * A.sum():
                spherical[faces] = True
            continue
        radial = radial_of(slice(None))
        near = np.abs(np.linalg.norm(V - c, axis=1) - r) <= 2.0 * tolerance * r
        on = near[F].all(axis=1) & (np.abs(np.einsum("ij,ij->i", radial, Nf)) >= np.cos(np.radians(SPHERE_GROW_DEG)))
        on[faces] = True
        label = _mesh.face_labels(len(F), pairs_all[on[pairs_all[:, 0]] & on[pairs_all[:, 1]]])
        grown = on & np.isin(label, label[faces])
        if A[grown].sum() >= min_share * A.sum():
            spherical |= grown
    return spherical


def _sphere_directions(count):
    """``count`` unit vectors spread evenly over the sphere (a Fibonacci lattice), ``(count, 3)``."""
    k = np.arange(count) + 0.5
    polar = np.arccos(1.0 - 2.0 * k / count)
    azimuth = np.pi * (1.0 + 5.0 ** 0.5) * k
    return np.c_[np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar), np.cos(polar)]


def _grow_near_plane(seed, Nf, A, C, pairs, joinable, free, max_angle_deg, relief, min_relief):
    """The edge-connected region around ``seed`` lying near one plane, refitted four times: faces, normal, offset.

    A face belongs when its normal is within ``max_angle_deg`` of the plane's
    and its centroid within the band of the plane (``relief`` at first, then
    four times the region's RMS distance, at least ``min_relief``); faces
    connect across ``joinable`` pairs only, so the region stops at a sharp
    crease (a jagged fracture's own edges are joinable).
    """
    region = seed
    band = relief
    cos_max = np.cos(np.radians(max_angle_deg))
    for step in range(4):
        n = (Nf[region] * A[region, None]).sum(axis=0)
        n /= np.linalg.norm(n)
        h = C[region] @ n
        d = float((h * A[region]).sum() / A[region].sum())
        if step:
            rms = np.sqrt(((h - d) ** 2 * A[region]).sum() / A[region].sum())
            band = float(np.clip(4.0 * rms, min_relief, relief))
        near = free & (Nf @ n > cos_max) & (np.abs(C @ n - d) < band)
        if not (near & region).any():
            return None, n, d
        idx = np.flatnonzero(near)
        local = np.full(len(near), -1)
        local[idx] = np.arange(len(idx))
        joined = joinable & near[pairs[:, 0]] & near[pairs[:, 1]]
        label = _mesh.face_labels(len(idx), local[pairs[joined]])
        start = region[idx]
        best = np.argmax(np.bincount(label[start], A[idx][start], label.max() + 1))
        region = np.zeros(len(near), bool)
        region[idx[label == best]] = True
    return region, n, d


def _outer_rim(region, pairs, A):
    """Which ``pairs`` join ``region`` to the largest (by area ``A``) edge-connected part of the rest
    that borders it, ``(p,) bool``: not to the holes inside it, nor to other objects of the mesh."""
    inside = region[pairs]
    border = inside[:, 0] != inside[:, 1]
    if not border.any():  # the region is a whole part of the mesh (a flat open sheet): no rim
        return border
    outside = ~region
    label = _mesh.face_labels(len(region), pairs[outside[pairs[:, 0]] & outside[pairs[:, 1]]])
    across = np.where(inside[border, 0], pairs[border, 1], pairs[border, 0])
    area = np.bincount(label[outside], A[outside], label.max() + 1)
    bordering = np.unique(label[across])
    rest = outside & (label == bordering[np.argmax(area[bordering])])
    return (region[pairs[:, 0]] & rest[pairs[:, 1]]) | (region[pairs[:, 1]] & rest[pairs[:, 0]])


def _ring_reach(pairs, m, rings):
    """``(m, m)`` sparse: each face and, for 2 rings, its neighbours; None for 1 ring."""
    if rings == 1:
        return None
    step = sp.csr_matrix((np.ones(2 * len(pairs)), (np.concatenate([pairs[:, 0], pairs[:, 1]]), np.concatenate([pairs[:, 1], pairs[:, 0]]))), shape=(m, m))
    return (step + sp.identity(m, format="csr")).tocsr()


def _crease_cosines(Nf, inside, outside, reach):
    """For face pairs across a rim (``inside`` in the region, ``outside`` beyond it): the cosine of the largest
    angle between the inside face's normal and the normals of the faces ``reach`` gives for the outside one."""
    cos = np.einsum("ij,ij->i", Nf[inside], Nf[outside])
    if reach is None or len(inside) == 0:
        return cos
    rows = reach[outside]
    owner = np.repeat(np.arange(len(outside)), np.diff(rows.indptr))
    wide = np.full(len(outside), np.inf)
    np.minimum.at(wide, owner, np.einsum("ij,ij->i", Nf[inside[owner]], Nf[rows.indices]))
    return np.minimum(cos, wide)


def fracture_regions(V, F, min_share=0.02, max_angle_deg=20.0, relief=0.02, min_relief=0.005, max_rms=0.01, crease_deg=30.0, crease_share=0.6, join_deg=45.0, min_faces=50, directions=400, peaks=24, known=None, table=None, face_geometry=None, crease_rings=1):
    """Faces on rough fracture faces: large regions near one plane, bounded by a sharp crease.

    A break through a stone or a ceramic leaves a face that is rough but lies
    near one plane, and meets the original surface at a sharp edge; original
    surface that lies near a plane over as large an area turns away from it
    smoothly.  Candidate planes are the largest bins of the faces' (normal
    direction, offset) histogram; around each, the faces whose normals lie
    within ``max_angle_deg`` of the plane's and whose centroids lie in a band
    of it, joined across edges whose dihedral angle is below ``join_deg``,
    form a region, refitted a few times.  A region counts when it holds at
    least ``min_share`` of the area and ``min_faces`` faces, its RMS distance
    to its plane is at most ``max_rms``, and at least ``crease_share`` of its
    rim's length is a crease (dihedral above ``crease_deg``).  The rim is the
    region's border with the rest of the surface (the largest part of what
    is not the region among those bordering it): the holes a jagged
    fracture's steepest faces leave inside it are not rim.  The rim a region shares with one already
    accepted does not count (two break faces meeting at an edge are found
    one after the other; original surface next to a break face is not).
    The other parts of an accepted region's plane (within the widest band,
    normals within ``max_angle_deg``; one break through two limbs) count
    from :data:`FRACTURE_PART_SHARE` x ``min_share`` and
    :data:`FRACTURE_PART_FACES` faces, each with its own crease rim and RMS.
    Lengths are relative to the bounding-box diagonal.
    Faces ``known`` as breaks already (exact planes and spheres) are not
    looked at again and count as accepted.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    min_share, max_angle_deg, relief, min_relief, max_rms, crease_deg, crease_share, join_deg, min_faces, directions, peaks
        As above; ``relief`` is the widest band (and the histogram's offset
        bin), ``directions`` the normal bins, ``peaks`` the bins tried.
    known : (m,) bool, optional
        Faces already found on break surfaces.
    table : chrepair.mesh.EdgeTable, optional
        The edge table of ``F``, when already built.
    face_geometry : ((m, 3) float, (m,) float), optional
        :func:`chrepair.mesh.face_normals_and_areas` of ``(V, F)``, when already computed.
    crease_rings : int
        1: a rim edge is a crease when the faces on its two sides meet at
        more than ``crease_deg``; 2: or the region's face and a neighbour
        of the face outside do (a point cloud's triangulation, whose
        triangles across a sharp edge split its angle in two).

    Returns
    -------
    fracture : (m,) bool

    Example
    -------
    An ellipsoid broken along a wavy surface: the break is found, and
    nothing on the whole ellipsoid:

    >>> import numpy as np, trimesh
    >>> from chrepair import damage
    >>> egg = trimesh.creation.icosphere(subdivisions=4)
    >>> egg.vertices *= [1.0, 0.8, 0.6]
    >>> Vb, Fb, region = damage.cut_rough(egg.vertices, egg.faces, [0, 0, 1.0], 0.3, resolution=32)
    >>> found = fracture_regions(Vb, Fb)
    >>> bool(found.any()), bool((Vb[Fb[found]] @ [0, 0, 1.0] > region["offset"] - 0.1).all())
    (True, True)
    >>> bool(fracture_regions(egg.vertices, egg.faces).any())
    False
    """
    V = np.asarray(V, float)
    F = np.asarray(F)
    m = len(F)
    known = np.zeros(m, bool) if known is None else np.asarray(known, bool)
    if known.shape != (m,):
        raise ValueError("fracture_regions: known must be one flag per face")
    fracture = np.zeros(m, bool)
    if m == 0:
        return fracture
    scale = max(_mesh.bbox_diagonal(V), 1e-300)
    relief, min_relief, max_rms = relief * scale, min_relief * scale, max_rms * scale
    Nf, A = _mesh.face_normals_and_areas(V, F) if face_geometry is None else face_geometry
    C = V[F].mean(axis=1)
    pairs, shared = (_mesh.EdgeTable(F) if table is None else table).face_pairs_and_edges()
    edge_length = np.linalg.norm(V[shared[:, 0]] - V[shared[:, 1]], axis=1)
    if crease_rings not in (1, 2):
        raise ValueError("fracture_regions: crease_rings must be 1 or 2")
    cos_pair = np.einsum("ij,ij->i", Nf[pairs[:, 0]], Nf[pairs[:, 1]])
    reach = _ring_reach(pairs, m, crease_rings)
    cos_crease = np.cos(np.radians(crease_deg))
    joinable = cos_pair > np.cos(np.radians(join_deg))
    total = A.sum()

    D = _sphere_directions(directions)
    direction = cKDTree(D).query(Nf)[1]
    offset = np.floor(np.einsum("ij,ij->i", C, D[direction]) / relief).astype(np.int64)
    offset -= offset.min()
    _, bin_of = np.unique(direction * (offset.max() + 1) + offset, return_inverse=True)
    bin_area = np.bincount(bin_of, A)
    free = ~known
    regions = []
    for b in np.argsort(-bin_area, kind="stable")[:peaks]:
        if bin_area[b] < 0.25 * min_share * total:
            break
        seed = (bin_of == b) & free
        if not seed.any():
            continue
        region, n, d = _grow_near_plane(seed, Nf, A, C, pairs, joinable, free, max_angle_deg, relief, min_relief)
        if region is None or A[region].sum() < min_share * total or region.sum() < min_faces:
            continue
        free &= ~region
        h = C[region] @ n - d
        if np.sqrt((h ** 2 * A[region]).sum() / A[region].sum()) <= max_rms:
            regions.append((region, _outer_rim(region, pairs, A), (n, d)))

    def crease_of(region, rim):
        accepted = fracture | known
        rim = np.flatnonzero(rim & ~(accepted[pairs[:, 0]] | accepted[pairs[:, 1]]))
        first_inside = region[pairs[rim, 0]]
        inside = np.where(first_inside, pairs[rim, 0], pairs[rim, 1])
        outside = np.where(first_inside, pairs[rim, 1], pairs[rim, 0])
        crease = _crease_cosines(Nf, inside, outside, reach) <= cos_crease
        length = edge_length[rim]
        return float(length[crease].sum() / max(length.sum(), 1e-300))

    planes = []
    while regions:
        share = [crease_of(region, rim) for region, rim, _ in regions]
        best = int(np.argmax(share))
        if share[best] < crease_share:
            break
        region, _, plane = regions.pop(best)
        fracture |= region
        planes.append(plane)
    # the other parts of an accepted break: one fracture through two limbs (a head and an ear) is
    # two regions on one plane, and the smaller may hold less than min_share; each must have its
    # own crease rim
    cos_max = np.cos(np.radians(max_angle_deg))
    for n, d in planes:
        near = ~(fracture | known) & (Nf @ n > cos_max) & (np.abs(C @ n - d) < relief)
        if not near.any():
            continue
        label = _mesh.face_labels(m, pairs[joinable & near[pairs[:, 0]] & near[pairs[:, 1]]])
        area = np.bincount(label[near], A[near], label.max() + 1)
        count = np.bincount(label[near], minlength=label.max() + 1)
        for part_label in np.flatnonzero((area >= FRACTURE_PART_SHARE * min_share * total) & (count >= FRACTURE_PART_FACES)):
            part = near & (label == part_label)
            h = C[part] @ n - d
            if np.sqrt((h ** 2 * A[part]).sum() / A[part].sum()) <= max_rms and crease_of(part, _outer_rim(part, pairs, A)) >= crease_share:
                fracture |= part
    return fracture


#: widest a break through a thin wall may be (its area over half its rim's length), as a share of the diagonal
WALL_MAX_WIDTH = 0.05
#: a wall face across the break from another when their normals' cosine is below this (they face away from each other)
WALL_OPPOSITE_COS = -0.5
#: share of a region's rim on walls that must face an opposite wall across it
WALL_THROUGH_SHARE = 0.5
#: least angle between a band's face and the wall face beyond its rim for the wall to count as across it
WALL_TURN_DEG = 45.0
#: share of a region's rim beside other regions than narrow ones that must be on walls, not on breaks
WALL_RIM_SHARE = 0.5
#: fewest widths a band of them is long (its rim's length squared over four times its area)
WALL_MIN_ELONGATION = 10.0
#: most of a surface's edges that may be creases: beyond, a noisy scan's or a coarse model's (the cow's 17 %,
#: the ogre with noise of 0.02 % of the diagonal 26 %; clean scans and the jars 0.4-4 %), no band is looked for
WALL_MAX_CREASE_SHARE = 0.1


def wall_regions(V, F, min_share=0.02, crease_deg=30.0, max_width=WALL_MAX_WIDTH, opposite_cos=WALL_OPPOSITE_COS, through_share=WALL_THROUGH_SHARE, known=None, table=None, face_geometry=None):
    """Faces on breaks through a thin wall: narrow bands between two opposite faces of the wall.

    A sherd knocked out of a pot, or a break across a thin part (a rim, an
    ear, a blade), leaves a band as wide as the wall, bounded on each side by
    a sharp crease where it meets one of the wall's two faces, which face
    away from each other.  The surface is split at its creases (dihedral
    above ``crease_deg``) into smooth regions.  A region is *narrow* when its
    area over half its rim's length is at most ``max_width``; its rim edges
    that border a *wall* (a region neither narrow nor ``known``) are
    *through* where the wall face beyond them turns by at least
    :data:`WALL_TURN_DEG` from the region's face and has, beyond another such
    rim edge of the same region and within twice the region's width plus
    twice the edge's length, a wall face whose normal's cosine with its own
    is below ``opposite_cos``.  A narrow region counts when at least
    ``through_share`` of its rim on walls is through and more than
    :data:`WALL_RIM_SHARE` of its rim beside regions that are not narrow is
    on walls (not on breaks); the narrow regions that border only counted
    ones join them (a rough band's inner facets), and each edge-connected
    group of them counts when it holds at least ``min_share`` of the area and
    is at least :data:`WALL_MIN_ELONGATION` times as long as wide (its rim's
    length squared over four times its area).  On a surface with more than
    :data:`WALL_MAX_CREASE_SHARE` of its edges creases (a noisy scan, a
    coarse model) nothing is found.  An engraved groove's walls join faces
    that look the same way and do not count; a vessel's flat lip or a
    coin's edge does, as the break it is indistinguishable from: original
    surface the mirror image replaces only where it brings surface the input
    lacks (:mod:`chrepair.union`).  Lengths are relative to the bounding-box
    diagonal.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    min_share, crease_deg, max_width, opposite_cos, through_share
        As above.
    known : (m,) bool, optional
        Faces found on break surfaces already: not flagged again.
    table : chrepair.mesh.EdgeTable, optional
    face_geometry : ((m, 3) float, (m,) float), optional

    Returns
    -------
    wall : (m,) bool

    Example
    -------
    A thin-walled cup with a square sherd knocked out of its side, meshed
    finely as a scan is (coarser, a third of its edges are creases): the
    sherd's break is found, and none of the cup's faces but its flat lip:

    >>> import manifold3d as m3
    >>> from chrepair.backends import from_manifold
    >>> cup = m3.Manifold.cylinder(2.0, 1.0, 1.0, 96) - m3.Manifold.cylinder(2.0, 0.95, 0.95, 96).translate([0, 0, 0.05])
    >>> V, F = from_manifold((cup - m3.Manifold.cube([1.0, 0.4, 0.4]).translate([0.5, -0.2, 0.8])).refine_to_length(0.1))
    >>> found = wall_regions(V, F, min_share=0.002)
    >>> C = V[F[found]].mean(axis=1)
    >>> bool(found.any()), bool(((C[:, 0] > 0.5) & (abs(C[:, 2] - 1.0) < 0.25) | (C[:, 2] > 1.999)).all())
    (True, True)
    """
    V = np.asarray(V, float)
    F = np.asarray(F)
    m = len(F)
    known = np.zeros(m, bool) if known is None else np.asarray(known, bool)
    if known.shape != (m,):
        raise ValueError("wall_regions: known must be one flag per face")
    wall = np.zeros(m, bool)
    if m == 0:
        return wall
    scale = max(_mesh.bbox_diagonal(V), 1e-300)
    Nf, A = _mesh.face_normals_and_areas(V, F) if face_geometry is None else face_geometry
    C = V[F].mean(axis=1)
    pairs, shared = (_mesh.EdgeTable(F) if table is None else table).face_pairs_and_edges()
    edge_length = np.linalg.norm(V[shared[:, 0]] - V[shared[:, 1]], axis=1)
    crease = np.einsum("ij,ij->i", Nf[pairs[:, 0]], Nf[pairs[:, 1]]) <= np.cos(np.radians(crease_deg))
    if crease.mean() > WALL_MAX_CREASE_SHARE:  # creases everywhere: no band of them stands out
        return wall
    label = _mesh.face_labels(m, pairs[~crease])
    count = int(label.max()) + 1
    area = np.bincount(label, A, count)
    rim_pairs, rim_length = pairs[crease], edge_length[crease]
    first, second = label[rim_pairs[:, 0]], label[rim_pairs[:, 1]]
    apart = first != second
    rim_pairs, rim_length, first, second = rim_pairs[apart], rim_length[apart], first[apart], second[apart]
    rim = np.bincount(first, rim_length, count) + np.bincount(second, rim_length, count)
    width = 2.0 * area / np.maximum(rim, 1e-300)
    narrow = (rim > 0) & (width <= max_width * scale)
    # each rim edge seen from the narrow region it bounds: the face beyond it and that face's region
    owner = np.concatenate([first, second])
    within = np.concatenate([rim_pairs[:, 0], rim_pairs[:, 1]])
    beyond = np.concatenate([rim_pairs[:, 1], rim_pairs[:, 0]])
    beyond_region = np.concatenate([second, first])
    length = np.concatenate([rim_length, rim_length])
    beside = narrow[owner] & ~narrow[beyond_region]  # the rim not on another narrow region
    beside_length = np.bincount(owner[beside], length[beside], count)
    on_wall = beside & ~known[beyond]  # a break is no wall
    owner, within, beyond, length = owner[on_wall], within[on_wall], beyond[on_wall], length[on_wall]
    # a break runs across the wall: it turns sharply off each face (a thin limb's coarse facets turn by less)
    across = np.einsum("ij,ij->i", Nf[within], Nf[beyond]) <= np.cos(np.radians(WALL_TURN_DEG))
    through = np.zeros(len(owner), bool)
    if len(owner):
        Cb, Nb = C[beyond], Nf[beyond]
        near = cKDTree(Cb).query_ball_point(Cb, 2.0 * width[owner] + 2.0 * length, return_sorted=False)
        sizes = np.fromiter(map(len, near), np.int64, len(near))
        other = np.fromiter(itertools.chain.from_iterable(near), np.int64, int(sizes.sum()))
        this = np.repeat(np.arange(len(near)), sizes)
        facing = (owner[other] == owner[this]) & across[other] & (np.einsum("ij,ij->i", Nb[other], Nb[this]) < opposite_cos)
        through = across & (np.bincount(this[facing], minlength=len(near)) > 0)
    wall_length = np.bincount(owner, length, count)
    through_length = np.bincount(owner[through], length[through], count)
    # most of what lies beside a band is wall: a thin slab left between a cut's cap and the surface is no band
    counted = narrow & (through_length >= through_share * np.maximum(wall_length, 1e-300)) & (wall_length > WALL_RIM_SHARE * beside_length)
    # a rough band's inner facets border only its other facets
    inner = narrow & (wall_length == 0)
    neighbours_counted = np.zeros(count, bool)
    np.logical_or.at(neighbours_counted, first, counted[second])
    np.logical_or.at(neighbours_counted, second, counted[first])
    chosen = counted | (inner & neighbours_counted)
    faces = chosen[label] & ~known
    if not faces.any():
        return wall
    both = faces[pairs[:, 0]] & faces[pairs[:, 1]]
    group = _mesh.face_labels(m, pairs[both])
    groups = int(group.max()) + 1
    group_area = np.bincount(group[faces], A[faces], groups)
    # a band is long and narrow (its rim's length squared over four times its area: its length over its
    # width); the flat end of a thin limb (a hoof's sole) is as wide as long (a disc: pi)
    border = faces[pairs[:, 0]] != faces[pairs[:, 1]]
    inside = np.where(faces[pairs[border, 0]], pairs[border, 0], pairs[border, 1])
    group_rim = np.bincount(group[inside], edge_length[border], groups)
    band = group_rim ** 2 >= WALL_MIN_ELONGATION * 4.0 * group_area
    return faces & (group_area[group] >= min_share * A.sum()) & band[group]


def break_faces(V, F, tolerance=1e-4, min_share=0.02, curved_share=None, crease_rings=1):
    """Faces on a break surface: :func:`flat_regions`, :func:`spherical_regions` or :func:`fracture_regions`, ``(m,) bool``.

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
    curved_share : float, optional
        Smallest spherical region or rough fracture face (default
        ``min_share``): weaker cues than an exact plane (a few faces of a
        coarse scan fit a sphere; on a small piece its original surface
        between the break's creases looks like a fracture).
    crease_rings : int
        :func:`fracture_regions`'s (2 on a point cloud's triangulation).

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
    table = _mesh.EdgeTable(Fn)
    pairs = table.face_pairs()
    geometry = _mesh.face_normals_and_areas(Vn, Fn)
    curved_share = min_share if curved_share is None else curved_share
    exact = flat_regions(Vn, Fn, min_share, tolerance=tolerance / diag, pairs=pairs, face_geometry=geometry)
    exact |= spherical_regions(Vn, Fn, curved_share, tolerance=10.0 * tolerance / diag, pairs=pairs, face_geometry=geometry)
    found = exact | fracture_regions(Vn, Fn, curved_share, known=exact, table=table, face_geometry=geometry, crease_rings=crease_rings)
    return found | wall_regions(Vn, Fn, curved_share, known=found, table=table, face_geometry=geometry)


#: most points of a cloud triangulated for the break detectors: more are subsampled to this many
#: (ball pivoting and the detectors take about 9 s and 8 s on 300k points, 0.8 s and 0.5 s on 30k)
CLOUD_POINTS = 100000
#: the balls' radii, in median nearest-neighbour spacings of the points triangulated: the
#: smallest reaches across a uniform sample's gaps, the larger across sparser patches
BALL_RADII = (1.5, 3.0, 6.0)
#: a cloud's noise is measured, and taken out, on the plane of each point's this many nearest points (itself included)
NOISE_NEIGHBOURS = 8
#: median RMS distance of the points from their neighbours' plane, in median spacings, above which a
#: cloud's points are first moved onto that plane: the triangles of noisier points turn by enough
#: to make creases of the noise (a complete spot with noise of 0.05 % of the diagonal: 4 % of it
#: taken for a fracture), while moved, a clean cloud's rough break is lost.  Measured: clean clouds
#: of the shared meshes 0.011-0.075 (the armadillo's the most), noise of 0.02 % of the diagonal
#: 0.095, of 0.03 % 0.13-0.15, of 0.05 % 0.20-0.27
NOISY = 0.12


def _local_planes(Q, idx):
    """Each point's plane through its nearest points ``idx`` ``(s, k)``: centroids ``(s, 3)``, unit normals ``(s, 3)``, RMS distances ``(s,)``."""
    X = Q[idx]
    centroid = X.mean(axis=1)
    D = X - centroid[:, None]
    w, v = np.linalg.eigh(np.einsum("nki,nkj->nij", D, D))
    return centroid, v[:, :, 0], np.sqrt(np.maximum(w[:, 0], 0.0) / idx.shape[1])


def cloud_triangulation(P, N, max_points=CLOUD_POINTS):
    """A point cloud's own surface, for the break detectors: its points joined by ball pivoting, not smoothed.

    A break surface shows on a cloud as on a mesh only where its points are
    not moved: screened Poisson rounds a break's sharp rim and ripples its
    plane, so the detectors run on the points themselves, triangulated.
    A noisy cloud's (:data:`NOISY`) are first moved onto the plane of their
    :data:`NOISE_NEIGHBOURS` nearest points.

    Parameters
    ----------
    P : (k, 3) float
    N : (k, 3) float
        Outward normals.
    max_points : int
        At most this many points are triangulated (a fixed subsample).

    Returns
    -------
    index : (s,) int
        The points triangulated (all, or the subsample), into ``P``.
    Q : (s, 3) float
        Where they were triangulated: ``P[index]``, or moved onto their
        neighbours' planes when the cloud is noisy.
    F : (m, 3) int
        Triangles on ``Q``.

    Example
    -------
    >>> import numpy as np
    >>> g = np.stack(np.meshgrid(np.arange(10.0), np.arange(10.0)), -1).reshape(-1, 2)
    >>> P = np.column_stack([g, np.zeros(len(g))])
    >>> index, Q, F = cloud_triangulation(P, np.tile([0.0, 0.0, 1.0], (len(P), 1)))
    >>> len(index), len(F), bool((Q == P).all())
    (100, 162, True)
    """
    from . import backends as _backends

    P, N = np.asarray(P, float), np.asarray(N, float)
    index = np.arange(len(P))
    if len(P) > max_points:
        index = np.sort(np.random.default_rng(0).choice(len(P), max_points, replace=False))
    Q = P[index]
    if len(Q) < 3:
        return index, Q, np.zeros((0, 3), np.int64)
    # one query for both: the spacing (the nearest other point) and the neighbourhoods the noise is measured on
    distance, idx = cKDTree(Q).query(Q, k=min(NOISE_NEIGHBOURS, len(Q)))
    spacing = float(np.median(distance[:, 1]))
    if not 0 < spacing < np.inf:
        return index, Q, np.zeros((0, 3), np.int64)
    centroid, normal, rms = _local_planes(Q, idx)
    if np.median(rms) > NOISY * spacing:
        Q = Q - np.einsum("ij,ij->i", Q - centroid, normal)[:, None] * normal
    return index, Q, _backends.ball_pivoting(Q, N[index], [r * spacing for r in BALL_RADII])


def points_on_breaks(P, index, F, on_break_face):
    """Which points of a cloud lie on a break, from the break faces of its triangulation.

    A triangulated point is on a break when every face it is in is a break
    face: a point on a break's rim is also the object's original surface,
    which the mirror image may never replace.  Every other point takes the
    flag of its nearest triangulated point.

    Parameters
    ----------
    P : (k, 3) float
    index : (s,) int
    F : (m, 3) int
        :func:`cloud_triangulation` of ``P`` (its ``index`` and ``F``).
    on_break_face : (m,) bool
        :func:`break_faces` of the triangulation.

    Returns
    -------
    on_break : (k,) bool

    Example
    -------
    >>> import numpy as np
    >>> P = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]], float)
    >>> points_on_breaks(P, np.arange(4), np.array([[0, 1, 2], [1, 3, 2]]), np.array([True, False])).tolist()
    [True, False, False, False]
    """
    P, index, F = np.asarray(P, float), np.asarray(index), np.asarray(F)
    on_break_face = np.asarray(on_break_face, bool)
    if on_break_face.shape != (len(F),):
        raise ValueError("points_on_breaks: on_break_face must be one flag per face")
    s = len(index)
    used = np.bincount(F.ravel(), minlength=s) > 0
    not_break = np.bincount(F[~on_break_face].ravel(), minlength=s) > 0
    flags = used & ~not_break
    if len(index) == len(P) and np.array_equal(index, np.arange(len(P))):
        return flags
    return flags[cKDTree(P[index]).query(P)[1]]
