"""Break surfaces: rough fracture faces found where they are, and nowhere on whole objects."""
import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from chrepair import breaks, damage
from chrepair import mesh as M
from chrepair.io import load_mesh


def _fracture_truth(V, F, Vb, Fb):
    """Faces of the broken mesh not on the whole one's surface (the fracture), and their areas."""
    return damage.break_surface(V, F, Vb, Fb), M.face_normals_and_areas(Vb, Fb)[1]


@pytest.mark.parametrize("share", [0.25, 0.4])
def test_a_rough_fracture_of_an_ellipsoid_is_found_whole_and_alone(share):
    egg = trimesh.creation.icosphere(subdivisions=5)
    V, F = egg.vertices * [1.0, 0.8, 0.6], egg.faces
    Vb, Fb, _ = damage.cut_rough(V, F, [0.3, 0.2, 1.0], share)
    truth, A = _fracture_truth(V, F, Vb, Fb)
    found = breaks.fracture_regions(Vb, Fb)
    assert not breaks.flat_regions(Vb, Fb).any()  # no exact plane: the relief is real
    assert A[found & truth].sum() > 0.97 * A[truth].sum()
    assert A[found & ~truth].sum() < 0.005 * A.sum()


def test_two_rough_breaks_meeting_at_an_edge_are_both_found():
    egg = trimesh.creation.icosphere(subdivisions=5)
    V, F = egg.vertices * [1.0, 0.8, 0.6], egg.faces
    Vb, Fb, _ = damage.cut_rough(V, F, [0.0, 0.0, 1.0], 0.2, seed=1)
    Vb, Fb, _ = damage.cut_rough(Vb, Fb, [1.0, 0.0, 0.0], 0.2, seed=2)
    truth, A = _fracture_truth(V, F, Vb, Fb)
    found = breaks.fracture_regions(Vb, Fb)
    N, _ = M.face_normals_and_areas(Vb, Fb)
    for axis in (0, 2):  # the break facing +x and the one facing +z, each found
        face = truth & (N[:, axis] > 0.9)
        assert A[found & face].sum() > 0.95 * A[face].sum()
    assert A[found & ~truth].sum() < 0.005 * A.sum()


@pytest.mark.parametrize("name", ["cow.obj", "homer.obj", "stanford-bunny.obj", "armadillo.obj", "max-planck.obj", "teapot.obj"])
def test_no_fracture_on_a_whole_object(mesh_path, name):
    V, F = load_mesh(mesh_path(name))
    assert not breaks.fracture_regions(V, F).any()


def test_a_region_bounded_smoothly_is_no_fracture():
    # a flattened ellipsoid's broad sides lie within the band of a plane over a large area, but
    # turn away from it smoothly: no crease, no fracture
    egg = trimesh.creation.icosphere(subdivisions=5)
    V = egg.vertices * [1.0, 1.0, 0.08]
    assert not breaks.fracture_regions(V, egg.faces).any()
    # it is the rim that tells: without the crease test the sides are taken
    assert breaks.fracture_regions(V, egg.faces, crease_share=0.0).any()


def test_a_jagged_fracture_is_found_whole():
    # a fracture jagged at the scale of its faces: its steepest faces fall out of the region and
    # leave holes, which are not its rim; its own edges up to 45 deg do not split it
    egg = trimesh.creation.icosphere(subdivisions=5)
    V, F = egg.vertices * [1.0, 0.8, 0.6], egg.faces
    Vb, Fb, _ = damage.cut_rough(V, F, [0.3, 0.2, 1.0], 0.25, resolution=192, grain=0.001)
    truth, A = _fracture_truth(V, F, Vb, Fb)
    N, _ = M.face_normals_and_areas(Vb, Fb)
    pairs = M.face_adjacency(Fb)
    inner = pairs[truth[pairs].all(axis=1)]
    dihedral = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", N[inner[:, 0]], N[inner[:, 1]]), -1.0, 1.0)))
    assert np.percentile(dihedral, 90) > 15.0  # jagged indeed
    found = breaks.fracture_regions(Vb, Fb)
    assert A[found & truth].sum() > 0.9 * A[truth].sum()
    assert A[found & ~truth].sum() < 0.005 * A.sum()


def test_a_flat_open_sheet_is_no_fracture():
    # the whole sheet lies on one plane and has no rim with the rest of a surface: not a break
    # (and no error; an open scan of a flat tile is a valid input)
    g = np.linspace(0.0, 1.0, 30)
    X, Y = np.meshgrid(g, g)
    V = np.c_[X.ravel(), Y.ravel(), np.zeros(900)]
    a = (np.arange(29)[:, None] * 30 + np.arange(29)[None, :]).ravel()
    F = np.r_[np.c_[a, a + 1, a + 31], np.c_[a, a + 31, a + 30]]
    assert not breaks.fracture_regions(V, F).any()
    assert breaks.break_faces(V, F).all()  # an exact plane: flat_regions' job


@pytest.mark.parametrize("flip", [False, True])
def test_a_ball_cut_from_a_coarse_scan_is_found_whole(mesh_path, flip, monkeypatch):
    # max-planck's 40 % ball: on a scan this coarse most of the cap lies within two rings of its
    # rim, where the vertices' 2-ring fits take in the bust; the fitted cap grows over them
    V, F = load_mesh(mesh_path("max-planck.obj"))
    P, _, _ = M.sample_surface(V, F, 2000, seed=7)
    Vb, Fb, _ = damage.cut_spheres(V, F, [P[np.random.default_rng(40).integers(len(P))]], [0.4])
    if flip:  # wound inwards: concavity read against the volume's sign
        Fb = Fb[:, ::-1]
    truth, A = _fracture_truth(V, F, Vb, Fb)
    found = breaks.spherical_regions(Vb, Fb)
    assert A[found & truth].sum() > 0.97 * A[truth].sum()
    assert A[found & ~truth].sum() < 0.001 * A.sum()
    # without the growth (no face's normal lies exactly along its radius) most of the cap is lost
    monkeypatch.setattr(breaks, "SPHERE_GROW_DEG", 0.0)
    assert A[breaks.spherical_regions(Vb, Fb) & truth].sum() < 0.8 * A[truth].sum()


def test_a_convex_dome_is_not_grown_over_the_object(mesh_path, reference_planes, monkeypatch):
    # the teapot cut across its plane: its lid's dome, original surface, fits a sphere over 2-3 %
    # of the surface; it is not a ball's cap and is not grown over the body's curve around it
    V, F = load_mesh(mesh_path("teapot.obj"))
    (_, Vc, Fc), = [c for c in damage.damage_cases(V, F, reference_planes["teapot.obj"], 40) if c[0] == "oblique-90"]
    _, A = M.face_normals_and_areas(Vc, Fc)
    share = A[breaks.spherical_regions(Vc, Fc)].sum() / A.sum()
    assert 0.02 < share < 0.03
    monkeypatch.setattr(breaks, "SPHERE_CONCAVE_COS", -1.0)  # every region taken for a cap: grown
    assert A[breaks.spherical_regions(Vc, Fc)].sum() / A.sum() > 0.06


def test_a_fracture_through_two_limbs_is_found_in_both(mesh_path, reference_planes, monkeypatch):
    # the armadillo broken 20 deg from its plane (25 %, seed 0): one fracture plane through two
    # parts of the body; the smaller part holds under the 2 % minimum and is found as a part of
    # the accepted break's plane, with its own crease rim
    V, F = load_mesh(mesh_path("armadillo.obj"))
    Vb, Fb, _ = damage.cut_rough(V, F, damage.tilted(reference_planes["armadillo.obj"]["normal"], 20.0), 0.25, seed=0)
    truth, A = _fracture_truth(V, F, Vb, Fb)
    assert A[breaks.fracture_regions(Vb, Fb) & truth].sum() > 0.95 * A[truth].sum()
    assert A[breaks.fracture_regions(Vb, Fb) & ~truth].sum() < 0.002 * A.sum()
    monkeypatch.setattr(breaks, "FRACTURE_PART_SHARE", np.inf)  # the larger region alone
    assert A[breaks.fracture_regions(Vb, Fb) & truth].sum() < 0.6 * A[truth].sum()


@pytest.mark.parametrize("cut", ["halfspace", "rough", "ball"])
def test_a_mesh_wound_inwards_is_cut_as_the_solid_it_bounds(cut):
    # manifold3d takes a mesh wound inwards (as the shared horse is) for a solid of negative volume,
    # and its booleans then came out crossing themselves (the horse's 25 % broken half at 1227 faces)
    egg = trimesh.creation.icosphere(subdivisions=4)
    V, F = egg.vertices * [1.0, 0.8, 0.6], egg.faces
    make = {
        "halfspace": lambda F: damage.cut_halfspace(V, F, [0.3, 0.2, 1.0], 0.25)[:2],
        "rough": lambda F: damage.cut_rough(V, F, [0.3, 0.2, 1.0], 0.25, resolution=32)[:2],
        "ball": lambda F: damage.cut_spheres(V, F, [V[0]], [0.25])[:2],
    }[cut]
    Vo, Fo = make(F)
    Vi, Fi = make(F[:, ::-1])  # the cut's offset is sampled from the surface: equal to 0.1 %
    assert M.signed_volume(Vi, Fi) == pytest.approx(M.signed_volume(Vo, Fo), rel=1e-3)
    assert M.signed_volume(Vo, Fo) > 0


def test_the_horse_broken_does_not_cross_itself(mesh_path, reference_planes, tmp_path):
    from chrepair import backends

    V, F = load_mesh(mesh_path("horse.ply"))
    assert M.signed_volume(V, F) < 0  # the shared horse is wound inwards
    (_, Vc, Fc), = [c for c in damage.damage_cases(V, F, reference_planes["horse.ply"], 25) if c[0] == "broken-half-15"]
    trimesh.Trimesh(Vc, Fc, process=False).export(tmp_path / "horse-broken.ply")  # as the benchmarks write it
    Vb, Fb = load_mesh(tmp_path / "horse-broken.ply")
    assert M.signed_volume(Vb, Fb) > 0
    assert not backends.self_intersecting_mask(Vb, Fb).any()  # 1227 faces before it was wound outwards


@pytest.mark.parametrize("step", [0.0, 0.01])
def test_a_flat_cut_through_two_limbs_is_found_in_both(step):
    # a thick and a thin leg (an arm and a torso) cut by one plane: the thin leg's cap holds
    # 0.6 % of the surface, under the 2 % minimum, and counts as another part of the thick leg's
    # plane; cut 0.01 higher it lies on no accepted plane and stays original surface
    import manifold3d

    from chrepair.backends import from_manifold

    thick = manifold3d.Manifold.cube([1.0, 1.0, 2.0]).translate([0.0, 0.0, -2.0])
    thin = manifold3d.Manifold.cube([0.3, 0.3, 2.0 + step]).translate([2.0, 0.0, -2.0])
    base = manifold3d.Manifold.cube([2.3, 1.0, 0.2]).translate([0.0, 0.0, -2.2])
    V, F = from_manifold(thick + thin + base)
    N, A = M.face_normals_and_areas(V, F)
    C = V[F].mean(axis=1)
    thin_cap = (N[:, 2] > 0.999) & (C[:, 0] > 1.5) & (C[:, 2] > -0.5)
    thick_cap = (N[:, 2] > 0.999) & (C[:, 0] < 1.5) & (C[:, 2] > -0.5)
    assert 0.005 < A[thin_cap].sum() / A.sum() < 0.02 < A[thick_cap].sum() / A.sum()
    found = breaks.flat_regions(V, F, 0.02)
    assert found[thick_cap].all()
    assert found[thin_cap].all() if step == 0.0 else not found[thin_cap].any()


def _cloud_breaks(V, F, count=20000, max_points=breaks.CLOUD_POINTS, noise=0.0):
    """``count`` oriented samples of ``(V, F)`` (moved by N(0, ``noise``)), the faces they were drawn from,
    and which of them :func:`chrepair.breaks.points_on_breaks` puts on a break, as the merge finds a cloud's."""
    from chrepair.merge import BREAK_TOLERANCE

    P, N, face = M.sample_surface(V, F, count, seed=3)
    P = P + np.random.default_rng(0).normal(0.0, noise, P.shape) if noise else P
    index, Q, T = breaks.cloud_triangulation(P, N, max_points)
    assert len(index) == min(count, max_points)
    on_face = breaks.break_faces(Q, T, tolerance=BREAK_TOLERANCE * M.bbox_diagonal(P), min_share=0.002, crease_rings=2)
    return P, face, breaks.points_on_breaks(P, index, T, on_face)


def _assert_found_on_the_break(P, on_break, Vb, Fb, truth_faces, face, noise=0.0, found=0.9):
    """The share ``found`` of the break's points found; any other point found lies at the break's rim, within
    two spacings (and four times the noise) of it (a sample of the original surface there is on both within
    the cloud's resolution)."""
    from chrepair.backends import closest_on_surface

    truth = truth_faces[face]
    spacing = np.median(cKDTree(P).query(P, k=2)[0][:, 1])
    assert (on_break & truth).sum() > found * truth.sum()
    stray = on_break & ~truth
    assert stray.sum() < 0.01 * on_break.sum()
    if stray.any():
        assert closest_on_surface(Vb, Fb[truth_faces], P[stray], signed=False)[2].max() < 2.0 * spacing + 4.0 * noise


@pytest.mark.parametrize("kind", ["flat", "rough", "noisy flat"])
def test_a_clouds_break_is_found_on_its_own_points_and_its_original_surface_is_not(kind, mesh_path, reference_planes):
    # a scan delivered as points: the detectors run on the points joined by ball pivoting, which keeps
    # the break's sharp rim (Poisson's surface rounds it); the triangles across a rim split its angle,
    # so a rough break's crease is measured one face beyond (crease_rings=2); a scanner's noise of
    # 0.05 % of the diagonal is taken out first (the noise's own creases were taken for fractures)
    V, F = load_mesh(mesh_path("spot.obj"))
    noise, found = 0.0, 0.9
    if kind == "noisy flat":  # spot's broken half at 25 %: 0.43 of its break found without the noise taken out
        (_, Vb, Fb), = [c for c in damage.damage_cases(V, F, reference_planes["spot.obj"], 25) if c[0] == "broken-half-15"]
        noise, found = 0.0005 * M.bbox_diagonal(V), 0.8
    else:
        Vb, Fb, _ = (damage.cut_rough if kind == "rough" else damage.cut_halfspace)(V, F, [0.9, 0.0, -0.43], 0.25)
    P, face, on_break = _cloud_breaks(Vb, Fb, noise=noise)
    _assert_found_on_the_break(P, on_break, Vb, Fb, damage.break_surface(V, F, Vb, Fb), face, noise, found)
    _, _, whole = _cloud_breaks(V, F, noise=noise)
    assert not whole.any()


def test_a_clouds_break_is_found_on_a_fixed_subsample_of_a_large_cloud(mesh_path):
    # more points than the triangulation takes: the detectors see a fixed subsample, the others take
    # their nearest subsampled point's flag
    V, F = load_mesh(mesh_path("spot.obj"))
    Vb, Fb, _ = damage.cut_halfspace(V, F, [0.9, 0.0, -0.43], 0.25)
    P, face, on_break = _cloud_breaks(Vb, Fb, 24000, max_points=12000)
    _assert_found_on_the_break(P, on_break, Vb, Fb, damage.break_surface(V, F, Vb, Fb), face)


@pytest.fixture(scope="module")
def jar():
    return damage.vessel()


def _normalised(V, F):
    return (V - V.mean(axis=0)) / M.bbox_diagonal(V), F


@pytest.mark.parametrize("roughness", [0.0, 0.05])
def test_a_sherd_knocked_out_of_a_thin_wall_is_found_and_nothing_else_but_the_lip(jar, roughness):
    V, F = jar
    Vb, Fb, _ = damage.knock_out_sherd(V, F, [1.0, 0.0, 1.0], 0.3, roughness=roughness, seed=1)
    truth, A = _fracture_truth(V, F, Vb, Fb)
    found = breaks.break_faces(Vb, Fb, tolerance=1e-4 * M.bbox_diagonal(Vb), min_share=0.002)
    assert A[found & truth].sum() > 0.98 * A[truth].sum()
    wall = breaks.wall_regions(*_normalised(Vb, Fb), min_share=0.002)
    lip = Vb[Fb].min(axis=1)[:, 2] > 2.0 - 1e-6
    assert wall[truth].mean() > 0.98
    # anything else is the lip, or a sliver at the band's crease closer to the wall than the truth's tolerance
    other = wall & ~truth & ~lip
    reach = cKDTree(Vb[Fb[truth]].mean(axis=1)).query(Vb[Fb[other]].mean(axis=1))[0]
    assert (reach < 0.005 * M.bbox_diagonal(Vb)).all()
    # without the wall detector the band is too narrow for the others: it was left as original surface
    assert A[found & truth & ~wall].sum() < 0.05 * A[truth].sum()


def test_a_whole_jar_and_an_engraved_groove_have_no_break_through_a_wall(jar):
    V, F = jar
    wall = breaks.wall_regions(*_normalised(V, F), min_share=0.002)
    assert wall.any() and (V[F[wall]][:, :, 2] > 2.0 - 1e-6).all()  # its flat lip, as a break through the wall would be
    import manifold3d

    from chrepair.backends import from_manifold

    slab = manifold3d.Manifold.cube([2.0, 2.0, 0.3], True)
    groove = manifold3d.Manifold.cube([1.2, 0.04, 0.1], True).translate([0.0, 0.0, 0.15])
    Vg, Fg = from_manifold(slab - groove)
    assert not breaks.wall_regions(*_normalised(Vg, Fg), min_share=0.002).any()  # its walls join faces looking the same way


@pytest.mark.parametrize("name, noise", [("cow.obj", 0.0), ("spot.obj", 0.0), ("armadillo.obj", 0.0), ("ogre.obj", 0.0005)])
def test_no_break_through_a_wall_on_a_whole_object(mesh_path, name, noise):
    # the cow's hooves are flat ends of thin limbs, as wide as long, and its coarse horns' facets turn
    # like a band's; the noisy ogre's fingers, split by the noise's creases, looked like two bands
    # (1,026 faces) before a surface with creases everywhere was left alone
    V, F = load_mesh(mesh_path(name))
    V = V + np.random.default_rng(0).normal(0.0, noise * M.bbox_diagonal(V), V.shape)
    assert not breaks.wall_regions(*_normalised(V, F), min_share=0.002).any()
