import json
import math

import numpy as np
import pytest
import trimesh

from chrepair import damage
from chrepair.damage import damage_cases
from chrepair.io import load_mesh
from chrepair.planes import plane_angle_deg, plane_errors as _plane_errors, reflect_points, reflection_matrix, to_normalized_frame
from chrepair.symmetry import Ablation, DetectorParams, detect_symmetry
from chrepair.symmetry.candidates import pair_candidate_planes
from chrepair.symmetry.features import VotingSamples
from chrepair.symmetry.registration import MirrorRegistration
from chrepair.symmetry.revolution import revolution_axis, rotational_samples
from chrepair.symmetry.voting import plane_support, vote, vote_brute_force


def plane_errors(plane, ref, V):
    return _plane_errors(plane.n, plane.d, ref["normal"], ref["offset"], V)


BILATERAL = ["cow.obj", "spot.obj", "homer.obj", "cheburashka.obj"]


def _box(extents=(1.0, 1.6, 2.3), offset=(0.0, 0.0, 0.0)):
    b = trimesh.creation.box(extents=extents)
    for _ in range(4):
        b = b.subdivide()
    return b.vertices + np.asarray(offset), b.faces


def test_reflection_is_an_involution_with_det_minus_one():
    n = np.array([1.0, 2.0, 2.0]) / 3.0
    T = reflection_matrix(n, 0.7)
    assert np.isclose(np.linalg.det(T[:3, :3]), -1.0)
    P = np.random.default_rng(0).normal(size=(50, 3))
    assert np.allclose(reflect_points(reflect_points(P, n, 0.7), n, 0.7), P)
    assert np.allclose(reflect_points(P, n, 0.7), P @ T[:3, :3].T + T[:3, 3])


def test_box_with_three_side_lengths_has_exactly_three_planes():
    V, F = _box(offset=(3.0, -2.0, 7.0))
    # the paper's ratio 0.8; below about 0.76, planes parallel to a mid-plane
    # that map the four side walls onto themselves join (docs/algorithm.md §5)
    res = detect_symmetry(V, F, rule="all")
    assert len(res.planes) == 3
    axes = sorted(int(np.argmax(np.abs(p.n))) for p in res.planes)
    assert axes == [0, 1, 2]
    for p in res.planes:
        k = int(np.argmax(np.abs(p.n)))
        assert plane_angle_deg(p.n, np.eye(3)[k]) < 0.5
        # the plane passes through the box centre
        assert abs(p.n @ np.array([3.0, -2.0, 7.0]) + p.d) < 1e-3
        assert p.mirror_error < 0.01


def test_mirrored_mesh_has_zero_mirror_error(mesh_path):
    # a mesh united with its own mirror image is exactly symmetric about that plane
    V, F = load_mesh(mesh_path("suzanne.obj"))
    res = detect_symmetry(V, F)
    p = res.planes[0]
    assert plane_angle_deg(p.n, [1, 0, 0]) < 0.5
    Vr = reflect_points(V, p.n, p.d)
    # every reflected vertex lands on a vertex of the original
    from scipy.spatial import cKDTree

    gap, _ = cKDTree(V).query(Vr)
    assert np.percentile(gap, 99) / np.linalg.norm(V.max(0) - V.min(0)) < 1e-3


@pytest.mark.parametrize("weights", ["mirror", "paper"])
def test_fast_vote_equals_brute_force_all_pairs(mesh_path, reference_planes, weights):
    V, F = load_mesh(mesh_path("suzanne.obj"))
    from chrepair import mesh as M

    center, scale = 0.5 * (V.max(0) + V.min(0)), M.bbox_diagonal(V)
    Vn = (V - center) / scale
    N = M.vertex_normals(Vn, F)
    H = np.random.default_rng(1).uniform(0.3, 1.0, len(Vn))
    E = M.edges_unique(F)
    spacing = float(np.linalg.norm(Vn[E[:, 0]] - Vn[E[:, 1]], axis=1).mean())
    samples = VotingSamples(Vn, N, H, spacing)
    params = DetectorParams(ablation=Ablation(weights=weights))
    ref = reference_planes["suzanne.obj"]
    true_plane = to_normalized_frame(np.asarray(ref["normal"]), ref["offset"], center, scale)
    rng = np.random.default_rng(2)
    planes = [true_plane]
    for _ in range(12):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        planes.append((n, float(rng.uniform(-0.1, 0.1))))
    votes = []
    for n, d in planes:
        fast, _ = vote(samples, Vn, n, d, params)
        slow, _ = vote_brute_force(samples, Vn, n, d, params)
        assert math.isclose(fast, slow, rel_tol=1e-9, abs_tol=1e-9)
        votes.append(fast)
    # the comparison is not between zeros, and the exact mirror plane of the
    # mesh gathers the most votes
    assert sum(v > 0 for v in votes) >= 5
    assert votes[0] == max(votes) > 0


def test_vote_grid_stays_small_for_clusters_far_apart_and_equals_brute_force():
    # two mirror-image clusters of samples with a spacing 1e-5 of their distance: cells of half
    # the vote's radius would number ~1e14; the grid widens its cells and the vote stays exact
    rng = np.random.default_rng(3)
    left = rng.normal(scale=2e-4, size=(300, 3)) + [-0.5, 0.0, 0.0]
    X = np.vstack([left, left * [-1.0, 1.0, 1.0]])
    N = np.vstack([np.tile([-1.0, 0.0, 0.0], (300, 1)), np.tile([1.0, 0.0, 0.0], (300, 1))])
    samples = VotingSamples(X, N, np.full(600, 0.5), 1e-5)
    params = DetectorParams()
    radius = params.ablation.mirror_radius * samples.spacing
    origin, dims, order, start, cell = samples.grid(radius)
    assert np.prod(dims) <= 64 * len(X) + 4096 and cell > 0.5 * radius
    assert sorted(order.tolist()) == list(range(len(X)))
    fast, _ = vote(samples, X, np.array([1.0, 0.0, 0.0]), 0.0, params)
    slow, _ = vote_brute_force(samples, X, np.array([1.0, 0.0, 0.0]), 0.0, params)
    assert fast > 0 and math.isclose(fast, slow, rel_tol=1e-9)


@pytest.mark.parametrize("case", ["surface", "flat", "clusters"])
def test_registration_nearest_samples_equal_a_kd_tree_bit_for_bit(case):
    # the registration's grid search must return what cKDTree returns: the same distances to the
    # last bit and the same samples, bounded or not, for queries near the samples, far from them
    # and outside their box
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(5)
    if case == "surface":
        P = rng.normal(size=(3000, 3))
        P /= np.linalg.norm(P, axis=1)[:, None] * [1.0, 2.0, 3.0]  # an ellipsoid's surface
    elif case == "flat":
        P = np.column_stack([rng.random((2000, 2)), np.zeros(2000)])  # no thickness at all
    else:
        P = np.vstack([rng.normal(scale=1e-4, size=(500, 3)) + c for c in ([-1.0, 0, 0], [1.0, 0, 0], [0, 3.0, 0])])
    registration = MirrorRegistration(P, np.tile([0.0, 0.0, 1.0], (len(P), 1)))
    tree = cKDTree(P)
    near = far = 0
    for n, d in (([1.0, 0.0, 0.0], 0.0), ([0.3, 0.9, 0.1], 0.2), ([0.0, 0.1, 1.0], -1.5)):
        n = np.asarray(n) / np.linalg.norm(n)
        for bound in (np.inf, 1.0, 0.05, 0.002):
            Pr, _, dist, idx = registration.residuals(n, d, bound=bound)
            want, want_idx = tree.query(reflect_points(P, n, d), distance_upper_bound=bound)
            assert np.array_equal(Pr, reflect_points(P, n, d))
            np.testing.assert_array_equal(dist, want)
            found = np.isfinite(want)
            np.testing.assert_array_equal(idx[found], want_idx[found])
            assert (idx[~found] == 0).all()
            if bound == 0.05:
                near, far = near + found.sum(), far + (~found).sum()
    assert near > 0 and far > 0  # both the scan and the early answer are tested


def test_nearest_samples_break_ties_as_the_kd_tree_and_match_it_on_the_direction_lattice():
    from scipy.spatial import cKDTree

    from chrepair.planes import hemisphere_directions
    from chrepair.symmetry.nearest import NearestSamples

    # a lattice queried at the centres of its cubes: eight samples exactly as near each time
    X = np.array([[x, y, z] for x in range(5) for y in range(5) for z in range(5)], float)
    Q = np.array([[x, y, z] for x in np.arange(-0.5, 5) for y in np.arange(0.5, 4) for z in np.arange(0.5, 4)])
    Q = np.vstack([Q, [[60.0, 2.3, 1.1], [-7.0, -9.0, 30.0], [2.2, 2.1, -40.0]]])  # far outside the samples' box
    for bound in (np.inf, 60.0, 0.9, 0.8):
        dist, idx = NearestSamples(X).query(Q, bound)
        want, want_idx = cKDTree(X).query(Q, distance_upper_bound=bound)
        np.testing.assert_array_equal(dist, want)
        np.testing.assert_array_equal(idx, want_idx)
    # the sample pairs' Hough directions: unit vectors against the hemisphere lattice
    D = hemisphere_directions(4000)
    m = np.random.default_rng(2).normal(size=(20000, 3))
    m /= np.linalg.norm(m, axis=1)[:, None]
    m[m[:, 2] < 0] *= -1.0
    dist, idx = NearestSamples(D).query(m)
    want, want_idx = cKDTree(D).query(m)
    np.testing.assert_array_equal(dist, want)
    np.testing.assert_array_equal(idx, want_idx)


def test_pair_planes_equal_the_numpy_tests_bit_for_bit():
    from chrepair.planes import bisector_planes
    from chrepair.symmetry.kernels import pair_planes

    rng = np.random.default_rng(7)
    X = rng.normal(size=(400, 3))
    X[:200, 0] = -X[200:, 0]  # mirror pairs across x = 0, so many pass the normal test
    N = rng.normal(size=(400, 3))
    N /= np.linalg.norm(N, axis=1)[:, None]
    N[:200] = N[200:] * [-1.0, 1.0, 1.0]
    H = rng.random(400)
    i, j = rng.integers(0, 400, 50000), rng.integers(0, 400, 50000)
    i[:200], j[:200] = np.arange(200), np.arange(200, 400)
    H[:200] = H[200:]
    m, d = pair_planes(X, N, H, i, j, 0.3, 0.02, 0.9)
    keep = (np.abs(H[i] - H[j]) <= 0.3) & (np.linalg.norm(X[i] - X[j], axis=1) > 0.02)
    a, b = i[keep], j[keep]
    want_m, want_d = bisector_planes(X[a], X[b])
    mirrored = N[a] - 2.0 * np.einsum("ij,ij->i", N[a], want_m)[:, None] * want_m
    agree = np.einsum("ij,ij->i", mirrored, N[b]) > 0.9
    assert agree.sum() >= 200
    np.testing.assert_array_equal(m, want_m[agree])
    np.testing.assert_array_equal(d, want_d[agree])


def test_compiled_scans_refuse_arrays_that_do_not_fit_their_grid():
    from chrepair.symmetry import _scan, kernels

    X = np.random.default_rng(3).random((50, 3))
    origin, dims, order, start = kernels.cell_grid(X, 0.25)
    assert start[-1] == 50 and sorted(order.tolist()) == list(range(50))
    empty = np.zeros(tuple(dims))
    with pytest.raises(ValueError, match="grid"):  # a grid of another cell width
        kernels.nearest_within(X, X[order], 1.0, origin, dims, start[:-1], 0.25, empty)
    with pytest.raises(TypeError, match="float64"):  # the C code reads raw buffers: wrong types never reach it
        _scan.nearest_within(X.astype(np.float32), X, 1.0, origin, dims, start, 0.25, empty, np.empty(50), np.empty(50, np.int64), np.empty(50, bool))
    with pytest.raises(ValueError, match="outside the grid"):
        _scan.cell_grid_fill(X + 1.0, 0.25, origin, dims, np.empty(50, np.int64), np.empty(len(start), np.int64))
    with pytest.raises(ValueError, match="non-empty"):
        kernels.cell_grid(np.zeros((0, 3)), 0.25)
    shuffled = start.copy()
    shuffled[1:-1] = shuffled[1:-1][::-1]  # cell starts that decrease: reads outside a cell
    assert (np.diff(shuffled) < 0).any()
    with pytest.raises(IndexError, match="starts"):
        kernels.nearest_within(X, X[order], 1.0, origin, dims, shuffled, 0.25, empty)
    with pytest.raises(IndexError, match="outside the samples"):
        kernels.mirror_vote_sum(X, np.ones(50), np.zeros(50), X[:, 0] - 0.5, np.ones(50, bool), np.arange(5), np.array([1.0, 0, 0]), 0.1,
                                origin, dims, order + 50, start, 0.25, 1.0, 1.0, 0.0, 1.0, 1.0)


def test_plane_support_of_a_box_is_the_smaller_extent_on_either_side():
    corners = np.array([[x, y, z] for x in (-1.0, 3.0) for y in (0.0, 2.0) for z in (-5.0, 5.0)])
    # x = 0.5: 1.5 to the left, 2.5 to the right
    assert plane_support(corners, np.array([1.0, 0, 0]), -0.5) == pytest.approx(1.5)
    assert plane_support(corners, np.array([-1.0, 0, 0]), 0.5) == pytest.approx(1.5)
    # a plane outside the box supports nothing on one side: the smaller distance is to its near face
    assert plane_support(corners, np.array([0, 0, 1.0]), -7.0) == pytest.approx(2.0)
    # diagonal plane through the centre: the farthest corners on both sides
    n = np.array([1.0, 1.0, 0.0]) / math.sqrt(2.0)
    assert plane_support(corners, n, -float(n @ [1.0, 1.0, 0.0])) == pytest.approx(3.0 / math.sqrt(2.0))


def test_suzanne_within_half_a_degree(mesh_path, reference_planes):
    V, F = load_mesh(mesh_path("suzanne.obj"))
    res = detect_symmetry(V, F)
    angle, offset = plane_errors(res.planes[0], reference_planes["suzanne.obj"], V)
    assert angle < 0.5 and offset < 0.005


def test_teapot_open_mesh_uncut(mesh_path, reference_planes):
    V, F = load_mesh(mesh_path("teapot.obj"))
    res = detect_symmetry(V, F)
    angle, offset = plane_errors(res.planes[0], reference_planes["teapot.obj"], V)
    assert angle < 3.0 and offset < 0.01


@pytest.mark.parametrize("name", BILATERAL)
def test_bilateral_meshes_complete(mesh_path, reference_planes, name):
    V, F = load_mesh(mesh_path(name))
    res = detect_symmetry(V, F)
    angle, offset = plane_errors(res.planes[0], reference_planes[name], V)
    assert angle < 3.0 and offset < 0.01
    p = res.planes[0]
    # voted and refined planes are both reported; refinement never makes it worse
    v_angle = plane_angle_deg(p.voted_normal, reference_planes[name]["normal"])
    assert angle <= v_angle + 0.05
    # none of them is taken for a body of revolution
    assert res.stats["revolution_share"] < 0.3


@pytest.mark.parametrize("name", BILATERAL)
def test_bilateral_meshes_with_a_quarter_cut_away_on_one_side(mesh_path, reference_planes, name):
    V, F = load_mesh(mesh_path(name))
    ref = reference_planes[name]
    Vc, Fc, region = damage.cut_halfspace(V, F, damage.tilted(ref["normal"], 60.0), 0.25)
    assert abs(damage.removed_share(V, F, [region]) - 0.25) < 0.01
    cut = trimesh.Trimesh(Vc, Fc)
    assert cut.is_watertight  # a boolean cut, as in the paper's Fig. 5
    res = detect_symmetry(Vc, Fc)
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 3.0 and offset < 0.01


def test_same_planes_after_scaling_and_moving_far(mesh_path):
    V, F = load_mesh(mesh_path("spot.obj"))
    base = detect_symmetry(V, F).planes[0]
    for scale, shift in ((1000.0, 1e5), (1e-3, -50.0)):
        W = V * scale + shift
        p = detect_symmetry(W, F).planes[0]
        assert plane_angle_deg(p.n, base.n) < 1e-3
        # same plane: map the base plane into the new frame
        d_expected = base.d * scale - shift * base.n.sum()
        sign = np.sign(p.n @ base.n)
        assert abs(sign * p.d - d_expected) < 1e-4 * scale * np.linalg.norm(V.max(0) - V.min(0))
        assert np.isclose(p.weight, base.weight, rtol=1e-3)  # float rounding far from the origin


def test_large_mesh_runs_on_a_proxy(mesh_path, reference_planes):
    V, F = load_mesh(mesh_path("horse.ply"))
    res = detect_symmetry(V, F)
    assert res.stats["proxy_vertices"] <= 4100 < res.stats["vertices"]
    angle, offset = plane_errors(res.planes[0], reference_planes["horse.ply"], V)
    assert angle < 3.0 and offset < 0.01


def test_keypoint_plane_bisects_its_keypoints_mapped_back_to_the_full_mesh(mesh_path):
    # the paper's order (select by votes among keypoint candidates only): the
    # winner is a keypoint plane, voted as the bisector of its two keypoints
    V, F = load_mesh(mesh_path("horse.ply"))
    from chrepair import mesh as M

    res = detect_symmetry(V, F, params=DetectorParams(ablation=Ablation(rescore=0, pair_candidates=0)))
    p = res.planes[0]
    assert p.source == "keypoints" and len(p.keypoints) == 2
    K = np.asarray(p.keypoints)
    for kpt in K:  # vertices of the full mesh, not of the 4000-vertex proxy
        assert np.min(np.linalg.norm(V - kpt, axis=1)) == 0.0
    # the voted plane reflects one keypoint onto the other, up to the proxy's
    # spacing (keypoints are moved to the nearest full-mesh vertex)
    n, d = np.asarray(p.voted_normal), p.voted_offset
    gap = np.linalg.norm(reflect_points(K[:1], n, d)[0] - K[1]) / M.bbox_diagonal(V)
    assert gap < 0.02
    assert abs(np.dot(K[0] - K[1], n)) / np.linalg.norm(K[0] - K[1]) > 0.99


def test_result_serialises_to_json(mesh_path):
    V, F = load_mesh(mesh_path("cow.obj"))
    res = detect_symmetry(V, F, rule="all")
    data = json.loads(json.dumps(res.to_dict()))
    assert data["planes"] and "reason" not in data
    weights = [p["weight"] for p in data["planes"]]
    assert weights == sorted(weights, reverse=True)
    first = data["planes"][0]
    assert np.isclose(np.linalg.norm(first["normal"]), 1.0)
    assert set(["normal", "offset", "weight", "support", "keypoints", "voted_normal", "voted_offset"]) <= set(first)
    assert set(data["timings"]) >= {"spectrum", "keypoints", "voting", "refinement", "total"}


def test_sphere_is_featureless():
    s = trimesh.creation.icosphere(subdivisions=4, radius=3.0)
    res = detect_symmetry(s.vertices, s.faces)
    assert res.planes == [] and "featureless" in res.reason


def test_flat_sheet_has_no_symmetry(mesh_path):
    V, F = load_mesh(mesh_path("woody.obj"))
    res = detect_symmetry(V, F)
    assert res.planes == [] and "flat" in res.reason


def test_bad_arrays_raise_mesh_error():
    from chrepair.errors import MeshError

    with pytest.raises(MeshError, match="faces must be"):
        detect_symmetry(np.zeros((3, 3)), np.zeros((1, 4), int))
    with pytest.raises(MeshError, match="non-finite"):
        detect_symmetry(np.full((3, 3), np.nan), [[0, 1, 2]])
    with pytest.raises(MeshError, match="out of range"):
        detect_symmetry(np.eye(3), [[0, 1, 5]])


def test_sample_pairs_vote_for_the_mirror_plane_of_a_mirrored_point_set():
    rng = np.random.default_rng(3)
    n = np.array([1.0, 2.0, 3.0]) / math.sqrt(14.0)
    d = 0.05
    X = rng.uniform(-0.4, 0.4, (300, 3))
    X = X[X @ n + d > 0.02]
    N = rng.normal(size=X.shape)
    N /= np.linalg.norm(N, axis=1)[:, None]
    H = rng.random(len(X))
    # the mirror images, with mirrored normals and the same feature, plus clutter
    Xm = reflect_points(X, n, d)
    Nm = N - 2.0 * (N @ n)[:, None] * n
    clutter = rng.uniform(-0.4, 0.4, (100, 3))
    Nc = rng.normal(size=clutter.shape)
    Nc /= np.linalg.norm(Nc, axis=1)[:, None]
    samples = VotingSamples(np.vstack([X, Xm, clutter]), np.vstack([N, Nm, Nc]), np.concatenate([H, H, rng.random(100)]), 0.01)
    normals, offsets, counts = pair_candidate_planes(samples, beta=0.05, cos_min=math.cos(math.radians(20)), top=4)
    assert len(normals) >= 1 and counts[0] > 2 * counts[1:].max(initial=0)
    assert plane_angle_deg(normals[0], n) < 3.0
    sign = np.sign(normals[0] @ n)
    assert abs(sign * offsets[0] - d) < 0.01


def test_forty_percent_of_one_side_of_suzanne_gone(mesh_path, reference_planes):
    # the broken half at 40 %: both keypoints of the symmetric pairs rarely survive,
    # the sample-pair candidates and the consistency score find the plane
    V, F = load_mesh(mesh_path("suzanne.obj"))
    ref = reference_planes["suzanne.obj"]
    cases = {kind: (Vc, Fc) for kind, Vc, Fc in damage_cases(V, F, ref, 40)}
    Vc, Fc = cases["broken-half-30"]
    from chrepair import mesh as M

    assert 0.55 < M.surface_area(Vc, Fc) / M.surface_area(V, F) < 0.65
    res = detect_symmetry(Vc, Fc)
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 3.0 and offset < 0.01


@pytest.mark.parametrize(
    "bad",
    [{"score": "votes"}, {"weights": "uniform"}, {"pair_candidates": -1}, {"rescore": -2}, {"revolution_share": 1.5},
     {"ignore_caps": "yes"}, {"cap_max_share": -0.1}, {"multistart": -1}, {"multistart_offsets": -1}, {"score_weighting": "soft"},
     {"polish_iterations": -1}, {"refine_scale_start": 0.0}, {"screen_stride": 0}, {"narrow_scale_start": -0.01}, {"break_air_distance": 0.0}],
)
def test_bad_ablation_raises_value_error_naming_the_field(bad):
    with pytest.raises(ValueError, match=f"Ablation: {next(iter(bad))}"):
        Ablation(**bad)


@pytest.mark.parametrize("bad", [{"n_eigen": 0}, {"proxy_vertices": 0}, {"beta": 0.0}, {"all_ratio": 1.5}, {"ablation": {"rescore": 1}}])
def test_bad_detector_parameters_raise_value_error_naming_the_field(bad):
    with pytest.raises(ValueError, match=f"DetectorParams: {next(iter(bad))}"):
        DetectorParams(**bad)


def test_vase_with_a_handle_axis_and_rotational_samples():
    from scipy.spatial import cKDTree

    # a vase about the axis (1, 2, 0) + t (0, 0, 1), and a box handle on one side
    z = np.linspace(0.0, 2.0, 40)
    profile = np.stack([0.6 + 0.3 * np.sin(2.5 * z), z], axis=1)
    vase = trimesh.creation.revolve(profile, sections=256)
    handle = trimesh.creation.box(extents=(0.3, 0.15, 0.8))
    handle.apply_translation((0.95, 0.0, 1.0))
    shape = trimesh.util.concatenate([vase, handle])
    shape.apply_translation((1.0, 2.0, 0.0))
    P, face = trimesh.sample.sample_surface(shape, 6000, seed=1)
    N = shape.face_normals[face]
    u, a, _ = revolution_axis(P, N, tolerance=0.01)
    assert abs(u[2]) > 0.999
    assert np.linalg.norm((a - [1.0, 2.0, 0.0])[:2]) < 0.01
    rotational = rotational_samples(P, N, cKDTree(P), u, a, distance=0.03)
    on_handle = face >= len(vase.faces)
    assert rotational[~on_handle].mean() > 0.9
    assert rotational[on_handle].mean() < 0.05


def test_teapot_with_forty_percent_of_one_side_gone(mesh_path, reference_planes):
    # a body of revolution: every plane through the axis maps most of what is
    # left onto itself; only spout and handle decide
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "teapot.obj", 40, "broken-half-15")
    res = detect_symmetry(Vc, Fc)
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 3.0 and offset < 0.01
    assert res.stats["revolution_share"] > 0.4
    assert abs(res.stats["revolution_axis"]["direction"][1]) > 0.99  # the teapot stands on y


def test_max_planck_with_a_ball_of_forty_percent_cut_away(mesh_path, reference_planes):
    # the wide Tukey scale's optimum is pulled 7 deg off by the missing ball; the narrow
    # registrations of the voted candidates stay in the symmetry's basin (docs/algorithm.md §6)
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "max-planck.obj", 40, "sphere-a")
    res = detect_symmetry(Vc, Fc)
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 2.0 and offset < 0.005


def test_candidate_copies_keep_plane_vote_and_source():
    from chrepair.symmetry.candidates import Candidates, SAMPLE_PAIR

    cand = Candidates(normals=np.eye(3), offsets=np.array([0.1, 0.2, 0.3]), weights=np.array([3.0, 2.0, 1.0]),
                      supports=np.array([0.5, 0.6, 0.7]), pairs=np.array([[0, 1], [SAMPLE_PAIR, SAMPLE_PAIR], [2, 3]]), keypoint_points=np.zeros((4, 3)),
                      n_keypoint=1, extreme_points=np.zeros((4, 3)))
    copies = cand.copy_rows([2, 1])
    assert copies.tolist() == [3, 4]
    assert np.array_equal(cand.normals[3:], np.eye(3)[[2, 1]]) and cand.offsets[3:].tolist() == [0.3, 0.2]
    assert cand.weights[3:].tolist() == [1.0, 2.0] and cand.supports[3:].tolist() == [0.7, 0.6]
    assert [cand.source(c) for c in copies] == ["keypoints", "sample-pairs"]


def _damaged(mesh_path, reference_planes, name, level, kind):
    V, F = load_mesh(mesh_path(name))
    ref = reference_planes[name]
    Vc, Fc = next((Vc, Fc) for k, Vc, Fc in damage_cases(V, F, ref, level) if k == kind)
    return V, ref, Vc, Fc


@pytest.mark.regression
@pytest.mark.parametrize(
    "name, kind, ablation, min_angle",
    [
        # a plane through the axis at another angle wins (docs/algorithm.md §5)
        pytest.param("teapot.obj", "broken-half-15", {"revolution": False}, 30.0, id="teapot-without-revolution"),
        # the wide scale's optimum, pulled 7 deg off by the missing ball (§6)
        pytest.param("max-planck.obj", "sphere-a", {"narrow_scale_start": 0.0}, 5.0, id="max-planck-ball-without-narrow-scale"),
        # used, the cap turns the wide registration toward a plane perpendicular to it (the narrow
        # registrations of §6 stay at the true plane even then: they are off here)
        pytest.param("cow.obj", "broken-half-15", {"ignore_caps": "off", "narrow_scale_start": 0.0}, 30.0, id="cow-with-the-cap-used"),
        # no voted candidate comes near the true plane (§3, multi-start)
        pytest.param("horse.ply", "broken-half-30", {"multistart": 0}, 30.0, id="horse-without-multistart"),
        # started through the centroid of what is left, 0.06 off the plane, every multi-start plane
        # converges into another basin (§3, the multi-start plane's offset)
        pytest.param("homer.obj", "broken-half-15", {"multistart_offsets": 1}, 30.0, id="homer-multistart-through-the-centroid"),
    ],
)
def test_regression_forty_percent_cut_without_a_design_choice(mesh_path, reference_planes, name, kind, ablation, min_angle):
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, name, 40, kind)
    without = detect_symmetry(Vc, Fc, params=DetectorParams(ablation=Ablation(**ablation)))
    assert plane_errors(without.planes[0], ref, V)[0] > min_angle


def test_cut_caps_are_found_flat_and_spherical(mesh_path, reference_planes):
    from chrepair import mesh as M
    from chrepair.breaks import flat_regions, spherical_regions

    # a half-space cut leaves one flat cap, in the cutting plane
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "cheburashka.obj", 40, "broken-half-15")
    flat = flat_regions(Vc, Fc)
    _, A = M.face_normals_and_areas(Vc, Fc)
    assert 0.1 < A[flat].sum() / A.sum() < 0.3
    Nf, _ = M.face_normals_and_areas(Vc, Fc)
    assert np.all(np.abs(Nf[flat] @ Nf[flat][0]) > 0.9999)
    assert not flat_regions(V, load_mesh(mesh_path("cheburashka.obj"))[1]).any()
    # a ball cut leaves a spherical cap: its vertices lie on one sphere
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "cow.obj", 40, "sphere-a")
    cap = spherical_regions(Vc, Fc)
    _, A = M.face_normals_and_areas(Vc, Fc)
    assert 0.03 < A[cap].sum() / A.sum() < 0.2
    assert not spherical_regions(V, load_mesh(mesh_path("cow.obj"))[1]).any()
    X = Vc[np.unique(Fc[cap])]
    q = np.linalg.lstsq(np.c_[2 * X, np.ones(len(X))], (X**2).sum(axis=1), rcond=None)[0]
    r = np.sqrt(q[3] + q[:3] @ q[:3])
    assert np.abs(np.linalg.norm(X - q[:3], axis=1) - r).max() < 0.01 * r


def test_cow_broken_half_ignores_the_flat_cap(mesh_path, reference_planes):
    # the planar cap maps onto itself under every plane perpendicular to it:
    # used, it turns the refinement toward one of those
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "cow.obj", 40, "broken-half-15")
    res = detect_symmetry(Vc, Fc)
    assert res.stats["cap_share"] > 0.05
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 3.0 and offset < 0.01


def test_horse_broken_half_found_by_multistart(mesh_path, reference_planes):
    # no voted candidate comes near the true plane; a registration started
    # from a fixed direction does
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "horse.ply", 40, "broken-half-30")
    res = detect_symmetry(Vc, Fc)
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 5.0 and offset < 0.02  # the horse is only approximately symmetric
    assert res.planes[0].source == "multi-start"


def test_homer_broken_half_found_by_multistart_with_its_offset_searched(mesh_path, reference_planes):
    # 40 % broken off one side: the centroid of what is left lies 0.06 diagonals off the plane, and no
    # voted candidate is near it; a multi-start plane whose offset is searched first converges to it
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "homer.obj", 40, "broken-half-15")
    res = detect_symmetry(Vc, Fc)
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 1.0 and offset < 0.005   # measured 0.28 deg, 0.000
    assert res.planes[0].source == "multi-start"


def test_the_offset_search_finds_a_broken_objects_plane_where_its_centroid_is_far_off_it():
    # the ellipsoid (symmetric about x = 0) with 40 % broken off one side: the centroid of what is
    # left is 0.17 diagonals off the plane; the offset of most mirror support is the plane's own
    from chrepair import mesh as M
    from chrepair.breaks import flat_regions

    E = trimesh.creation.icosphere(subdivisions=5).apply_scale((1.0, 0.7, 0.5))
    V, F = np.asarray(E.vertices), np.asarray(E.faces)
    Vc, Fc = dict((kind, (Vc, Fc)) for kind, Vc, Fc in damage_cases(V, F, {"normal": [1.0, 0.0, 0.0], "offset": 0.0}, 40))["broken-half-15"]
    P, N, face = M.sample_surface(Vc, Fc, 4000, seed=0)
    keep = ~flat_regions(Vc, Fc)[face]   # the cap is no evidence
    diag = M.bbox_diagonal(Vc)
    reg = MirrorRegistration(P[keep] / diag, N[keep])
    centroid = P[keep].mean(axis=0) / diag
    assert -centroid[0] > 0.15   # measured 0.169
    n = np.array([1.0, 0.0, 0.0])
    # 21 offsets 0.02 apart: the one nearest the plane's
    assert abs(reg.best_offset(n, centroid, 0.2, 21, 0.03)) < 0.01 + 1e-9
    assert reg.support(n, 0.0, 0.03) > 3.0 * reg.support(n, -float(n @ centroid), 0.03)
    # the one query over all offsets picks what one support per offset picks (a fast path equal to the slow one)
    rng = np.random.default_rng(3)
    for m in rng.normal(size=(20, 3)):
        m /= np.linalg.norm(m)
        offsets = -float(m @ centroid) + np.linspace(-0.2, 0.2, 21)
        slow = offsets[int(np.argmax([reg.support(m, d, 0.03) for d in offsets]))]
        assert reg.best_offset(m, centroid, 0.2, 21, 0.03) == slow


def test_tukey_score_counts_close_matches_more_than_loose_ones():
    # a point set and its exact mirror image: the true plane maps every sample
    # onto a sample; a plane moved by 0.3 c still matches every sample within
    # c (the count cannot tell), but each match is looser (Tukey can)
    rng = np.random.default_rng(5)
    n, d, c = np.array([0.0, 0.0, 1.0]), 0.0, 0.015
    X = rng.uniform(-0.5, 0.5, (4000, 3))
    X[:, 2] = 0.2 + 0.05 * np.sin(4 * X[:, 0])  # a wavy sheet above the plane
    grad = np.stack([-0.2 * np.cos(4 * X[:, 0]), np.zeros(len(X)), np.ones(len(X))], axis=1)
    N = grad / np.linalg.norm(grad, axis=1)[:, None]
    P = np.vstack([X, reflect_points(X, n, d)])
    Nm = np.vstack([N, N * [1.0, 1.0, -1.0]])
    reg = MirrorRegistration(P, Nm)
    assert reg.score(n, d, "overlap", c, weighting="tukey") == pytest.approx(1.0)
    moved = d - 0.3 * c / 2  # the reflection moves by twice the plane's shift
    assert reg.score(n, moved, "overlap", c, weighting="count") == pytest.approx(1.0)
    loose = reg.score(n, moved, "overlap", c, weighting="tukey")
    # residual 0.3 c along the normals (cos ~ 1): biweight (1 - 0.09)^2 = 0.83
    assert 0.78 < loose < 0.84
    with pytest.raises(ValueError, match="weighting"):
        reg.score(n, d, weighting="soft")


def test_rocker_arm_cut_on_both_sides_needs_the_tukey_weighting(mesh_path, reference_planes):
    # a plane across the part maps about as many samples as the true one, but
    # loosely; counting every match alike picks it
    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "rocker-arm.obj", 40, "both-sides")
    res = detect_symmetry(Vc, Fc)
    angle, offset = plane_errors(res.planes[0], ref, V)
    assert angle < 3.0 and offset < 0.01


def test_a_mesh_above_the_face_bound_is_detected_on_its_decimation(mesh_path, reference_planes, monkeypatch):
    from chrepair.symmetry import detector

    V, F = load_mesh(mesh_path("cow.obj"))
    invented = np.zeros(len(F), bool)
    invented[F[:, 0] % 7 == 0] = True
    Vd, Fd, inv = detector._bounded(V, F, invented, max_faces=len(F) // 2)
    assert abs(len(Fd) - len(F) // 2) < 0.02 * len(F) and inv.dtype == bool and len(inv) == len(Fd)
    assert 0.05 < inv.mean() < 0.3  # carried over from the nearest input faces (1 in 7 of them)
    full = detect_symmetry(V, F)
    monkeypatch.setattr(detector, "DETECT_MAX_FACES", len(F) // 2)
    bounded = detect_symmetry(V, F)
    assert bounded.stats["detected_faces"] < len(F) and bounded.stats["faces"] == len(F)
    ref = reference_planes["cow.obj"]
    assert plane_errors(full.planes[0], ref, V)[0] < 1.0 and plane_errors(bounded.planes[0], ref, V)[0] < 1.0


def test_two_processes_find_the_same_planes_as_one_bit_for_bit(mesh_path, reference_planes, monkeypatch):
    # the helper process votes, registers and refines part of the candidates:
    # the same functions on the same arrays, so the split changes nothing;
    # "2 again" takes the helper the first "2" left idle
    from chrepair.symmetry.helper import _IDLE, stop_helper

    V, ref, Vc, Fc = _damaged(mesh_path, reference_planes, "spot.obj", 25, "broken-half-15")
    stop_helper()
    results, pids = {}, {}
    for processes in ("1", "2", "2 again"):
        monkeypatch.setenv("CHREPAIR_DETECT_PROCESSES", processes.split()[0])
        res = detect_symmetry(Vc, Fc, rule="all")
        results[processes] = ([p.to_dict() for p in res.planes], {k: v for k, v in res.stats.items()})
        pids[processes] = _IDLE._proc.pid if _IDLE._proc is not None else None
    assert results["1"] == results["2"] == results["2 again"]
    assert pids["1"] is None and pids["2"] is not None and pids["2 again"] == pids["2"]
    # neither process holds the finished detection's arrays: the screening's block cache and the map's arguments are dropped
    from chrepair.symmetry import voting
    from chrepair.symmetry.helper import Helper

    assert voting._LAST_BLOCK[0] is None
    with Helper(2) as helper:
        assert helper._proc.pid == pids["2"]
        held = "(__import__('chrepair.symmetry.voting', fromlist=['_'])._LAST_BLOCK[0], __import__('chrepair.symmetry.helper', fromlist=['_'])._CONTEXT)"
        assert helper.submit(eval, held).result() == (None, ())
    assert plane_errors(detect_symmetry(Vc, Fc).planes[0], ref, V)[0] < 1.0


def test_helper_imports_the_chrepair_that_starts_it_whatever_the_current_folder(tmp_path, monkeypatch):
    import pkgutil

    import chrepair
    from chrepair.symmetry.helper import Helper, stop_helper

    # another chrepair in the current folder, whose helper would fail to start
    fake = tmp_path / "chrepair" / "symmetry"
    fake.mkdir(parents=True)
    (tmp_path / "chrepair" / "__init__.py").write_text("")
    (fake / "__init__.py").write_text("")
    (fake / "_helper_process.py").write_text("raise SystemExit(7)\n")
    monkeypatch.chdir(tmp_path)
    stop_helper()
    with Helper(2) as helper:
        assert helper.submit(math.hypot, 3.0, 4.0).result() == 5.0
        where = helper.submit(pkgutil.resolve_name, "chrepair:__file__").result()
    stop_helper()
    assert where == chrepair.__file__


def test_helper_process_errors_and_death_are_raised_and_only_a_clean_helper_is_kept():
    import os
    import threading
    import time

    from chrepair.symmetry.helper import _IDLE, Helper, HelperError, start_helper, stop_helper

    stop_helper()
    with Helper(2) as helper:
        pid = helper._proc.pid
        failing = helper.submit(math.sqrt, -1.0)
        assert helper.map(math.hypot, [3.0, 5.0, 8.0, 7.0], 4.0) == [5.0, math.hypot(5.0, 4.0), math.hypot(8.0, 4.0), math.hypot(7.0, 4.0)]
        with pytest.raises(ValueError, match="math domain error"):  # its own type, raised here
            failing.result()
        import importlib

        with pytest.raises(HelperError, match="does not pickle"):  # a module cannot come back
            helper.submit(importlib.import_module, "math").result()
        assert helper.submit(math.hypot, 6.0, 8.0).result() == 10.0  # and the helper works on
        dead = helper.submit(os._exit, 3)
        with pytest.raises(HelperError, match="died"):
            dead.result()
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    assert _IDLE._proc is None
    # a helper whose work is all done is kept, idle, and the next one takes it
    with Helper(2) as helper:
        pid = helper._proc.pid
        assert helper.submit(abs, -1).result() == 1  # started up: the map's items are shared
        assert helper.map(math.hypot, [3.0, 6.0, 7.0, 9.0], 4.0) == [math.hypot(x, 4.0) for x in (3.0, 6.0, 7.0, 9.0)]
    os.kill(pid, 0)
    with Helper(2) as helper:
        assert helper._proc.pid == pid and helper.submit(abs, -2).result() == 2
    stop_helper()
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    # started ahead, it is taken; a forked child leaves its parent's alone
    start_helper()
    pid = _IDLE._proc.pid
    child = os.fork()
    if child == 0:
        os._exit(0 if _IDLE.take() is None else 1)
    assert os.waitstatus_to_exitcode(os.waitpid(child, 0)[1]) == 0
    with Helper(2) as helper:
        assert helper._proc.pid == pid and helper.submit(abs, -3).result() == 3
    # one started by a thread that has ended was killed with that thread: a new one is started
    stop_helper()
    starter = threading.Thread(target=start_helper)
    starter.start()
    starter.join()
    pid = _IDLE._proc.pid
    with Helper(2) as helper:
        assert helper._proc.pid != pid and helper.submit(abs, -4).result() == 4
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    # nor one left by an exception (a reply may have been read in part)
    with pytest.raises(KeyError):
        with Helper(2) as helper:
            pid = helper._proc.pid
            assert helper.submit(abs, -5).result() == 5
            raise KeyError("out of the block")
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    assert _IDLE._proc is None
    # a helper left with work pending is stopped at once, not waited for, and not kept
    helper = Helper(2).__enter__()
    pid = helper._proc.pid
    helper.submit(time.sleep, 30.0)
    t0 = time.monotonic()
    helper.close()
    assert time.monotonic() - t0 < 2.0
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)
    assert _IDLE._proc is None
    with pytest.raises(ValueError, match="processes must be 1 or 2"):
        Helper(3)


def test_what_is_missing_does_not_bury_the_mirror_image_a_wrong_plane_does():
    # an ellipsoid (semi-axes 1, 0.7, 0.5, symmetric about x = 0) with 40 % of its surface broken off
    # one side by a cut 15 deg from the plane: the lost part lowers the true plane's score, but its
    # mirror image lands in the air where the part was, never inside the material that is left
    from chrepair.symmetry import plane_evidence, planes_evidence

    E = trimesh.creation.icosphere(subdivisions=5).apply_scale((1.0, 0.7, 0.5))
    V, F = np.asarray(E.vertices), np.asarray(E.faces)
    cases = dict((kind, (Vc, Fc)) for kind, Vc, Fc in damage_cases(V, F, {"normal": [1.0, 0.0, 0.0], "offset": 0.0}, 40))
    turned = [math.cos(math.radians(30)), math.sin(math.radians(30)), 0.0]
    # the true plane; one 0.15 off the middle (the long side's far end reflects into the short side's
    # material); one turned 30 deg about the z axis through the centre (the ends reflect inside the body)
    complete, shifted, turned = planes_evidence(V, F, [([1.0, 0.0, 0.0], 0.0), ([1.0, 0.0, 0.0], -0.15), (turned, 0.0)])
    broken = plane_evidence(*cases["broken-half-15"], [1.0, 0.0, 0.0], 0.0)
    assert complete["buried_share"] == 0.0 and broken["buried_share"] == 0.0
    assert broken["score"] < complete["score"] - 0.3   # measured 0.58 against 1.00
    assert shifted["buried_share"] > 0.15 and turned["buried_share"] > 0.15   # measured 0.25 and 0.22
    # an open surface has no inside: not measured
    open_part = plane_evidence(V, F[V[F].mean(axis=1)[:, 2] > -0.3], [1.0, 0.0, 0.0], 0.0)
    assert math.isnan(open_part["buried_share"])


def _figure_with_an_arm_broken_off():
    """A box body whose left arm runs out from the shoulder and down beside it; the right arm broke off
    at the shoulder, leaving a stub whose end is the break.  Symmetric about x = 0; faces ~0.05 long."""
    import manifold3d

    def box(extents, center):
        return manifold3d.Manifold.cube(extents, center=True).translate(center)

    solid = box((1.0, 0.6, 1.6), (0, 0, 0)) + box((0.5, 0.25, 0.25), (-0.75, 0, 0.6)) + box((0.25, 0.25, 1.4), (-0.875, 0, -0.1))
    solid += box((0.1, 0.25, 0.25), (0.55, 0, 0.6))
    out = solid.to_mesh()
    m = trimesh.Trimesh(np.asarray(out.vert_properties)[:, :3], np.asarray(out.tri_verts), process=False).subdivide_to_size(0.05)
    V, F = np.asarray(m.vertices, float), np.asarray(m.faces, np.int64)
    break_face = (np.abs(V[F].mean(axis=1)[:, 0] - 0.6) < 1e-5) & (m.face_normals[:, 0] > 0.99)
    return V, F, break_face


def test_a_lost_arms_mirror_image_floating_in_the_air_does_not_contradict_the_true_plane():
    # the intact arm's mirror image hangs where the lost arm was, beside the body: the body's side is
    # nearer to most of it than the break at the shoulder, so counted as contradicting, the true plane
    # would fall under the rule's 0.85; in the air it is neither (docs/algorithm.md §5)
    from chrepair.symmetry import planes_evidence
    from chrepair.verdict import Thresholds

    V, F, break_face = _figure_with_an_arm_broken_off()
    assert 0 < break_face.sum() < 200
    planes = [([1.0, 0.0, 0.0], 0.0), ([math.cos(math.radians(15)), 0.0, math.sin(math.radians(15))], 0.0)]
    true, turned = planes_evidence(V, F, planes, breaks=break_face)
    true_counted, _ = planes_evidence(V, F, planes, params=DetectorParams(ablation=Ablation(break_air_distance=math.inf)), breaks=break_face)
    limit = Thresholds().min_checked_agreement
    assert true["checked_agreement"] > 0.9 > limit > true["break_agreement"]   # measured 0.94 and 0.81
    # without the air left out, the checked agreement is the break agreement
    assert true_counted["checked_agreement"] == true_counted["break_agreement"] == true["break_agreement"]
    # a wrong plane's mirror image runs through the body and beside it: it stays far under the limit
    assert turned["checked_agreement"] < 0.6 and turned["break_agreement"] < 0.6   # 0.45 and 0.39
    assert true["buried_share"] < 0.005 < turned["buried_share"]


def test_the_breaks_explain_what_the_true_planes_mirror_image_misses_not_a_wrong_planes():
    # the same broken ellipsoid: the true plane's unmatched mirror image lands just beyond the cut's cap,
    # so of what the breaks do not explain, nearly all matches; a plane turned 30 deg runs past real surface
    from chrepair.breaks import flat_regions
    from chrepair.symmetry import planes_evidence

    E = trimesh.creation.icosphere(subdivisions=5).apply_scale((1.0, 0.7, 0.5))
    V, F = np.asarray(E.vertices), np.asarray(E.faces)
    Vc, Fc = dict((kind, (Vc, Fc)) for kind, Vc, Fc in damage_cases(V, F, {"normal": [1.0, 0.0, 0.0], "offset": 0.0}, 40))["broken-half-15"]
    cap = flat_regions(Vc, Fc)
    assert 0.0 < cap.mean() < 0.2
    turned = [math.cos(math.radians(30)), math.sin(math.radians(30)), 0.0]
    true, wrong, shifted = planes_evidence(Vc, Fc, [([1.0, 0.0, 0.0], 0.0), (turned, 0.0), ([1.0, 0.0, 0.0], -0.15)], breaks=cap)
    assert true["score"] < 0.65 and true["break_agreement"] > 0.95 and true["checked_agreement"] > 0.95   # capped by the loss, the agreements are not (0.58, 0.998)
    assert wrong["break_agreement"] < 0.7 and wrong["checked_agreement"] < 0.7   # measured 0.42 and 0.44
    # a plane moved toward the break sends most of its mirror image beyond it too, but maps little of the
    # surface onto itself: the ratio alone cannot tell, the score's floor under the rule does (0.25)
    from chrepair.verdict import Thresholds

    assert shifted["break_agreement"] > 0.9 and shifted["score"] < Thresholds().min_score_broken - 0.1
    # without the breaks, or on an open surface, it is not measured
    assert math.isnan(planes_evidence(Vc, Fc, [([1.0, 0.0, 0.0], 0.0)])[0]["break_agreement"])
    keep = Vc[Fc].mean(axis=1)[:, 2] > -0.3
    assert math.isnan(planes_evidence(Vc, Fc[keep], [([1.0, 0.0, 0.0], 0.0)], breaks=cap[keep])[0]["break_agreement"])
