"""Completion where data is missing, on a shape whose missing part is known exactly.

The object is a 2 x 2 x 2 box with a 1 x 1 x 1 wing on its left (x < -1);
its mirror image across x = 0 brings the wing on the right, which is missing
when the box's right face (x = 1) is where it broke off, and is asymmetry of
the object when that face is original surface.
"""
import manifold3d
import numpy as np
import pytest
from scipy.spatial import cKDTree

from chrepair import backends, breaks, union
from chrepair import mesh as M
from chrepair.align import reflect_mesh
from chrepair.union import completion_regions, compose_replica, replaceable_faces, seat_piece


def _box(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return manifold3d.Manifold.cube((hi - lo).tolist()).translate(lo.tolist())


def _winged(wing_length):
    body = _box([-1, -1, -1], [1, 1, 1])
    wing = _box([-1 - wing_length, -0.5, -0.5], [-1, 0.5, 0.5])
    return backends.from_manifold(body + wing)


def _right_face(V, F):
    """The faces on the box's right side, x = 1: where the missing wing broke off."""
    return np.abs(V[F][:, :, 0] - 1.0).max(axis=1) < 1e-9


def _lengths(V):
    diag = M.bbox_diagonal(V)
    return {"tau": 0.01 * diag, "min_height": 0.03 * diag}


def test_the_missing_wing_is_one_region_and_the_replica_has_both_wings():
    O_V, O_F = _winged(1.0)
    real, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    min_area = 0.002 * M.surface_area(O_V, O_F)
    broken = _right_face(O_V, O_F)
    hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], min_area, replaceable_O=broken)
    assert len(regions) == 1
    region = regions[0]
    assert region.patches == len(hulls) > 1
    # the wing's end and four sides (area 5), reaching 1 beyond the data
    assert region.area == pytest.approx(5.0, rel=0.05) and region.height == pytest.approx(1.0, rel=0.05)
    V, F, _, info = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], min_area, replaceable_O=broken)
    backends.to_manifold(V, F)
    assert M.signed_volume(V, F) == pytest.approx(10.0, rel=1e-4)  # body 8, two wings
    lo, hi = V.min(axis=0), V.max(axis=0)
    assert np.allclose(lo, [-2, -1, -1], atol=1e-6) and np.allclose(hi, [2, 1, 1], atol=1e-6)
    # the left half is the input, untouched
    left = V[:, 0] < -0.1
    _, _, d = backends.closest_on_surface(O_V, O_F, V[left], signed=False)
    assert d.max() < 1e-6


def test_a_wing_over_original_surface_is_asymmetry_and_is_never_mirrored_in():
    O_V, O_F = _winged(1.0)
    real, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], 0.0)
    assert hulls == [] and regions == []
    # only part of the right face broken: the piece is not seated on it, nothing is added
    C = O_V[O_F].mean(axis=1)
    corner = _right_face(O_V, O_F) & (C[:, 1] > 0.4) & (C[:, 2] > 0.4)
    hulls, _ = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], 0.0, replaceable_O=corner)
    assert hulls == []
    V, F, _, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.0, replaceable_O=corner)
    assert M.signed_volume(V, F) == pytest.approx(M.signed_volume(O_V, O_F), rel=1e-9)


def test_the_mirror_image_of_invented_surface_is_no_evidence():
    # the wing is a reconstruction's cap over missing data, not data: its mirror image brings nothing
    # to restore on the right, even over the broken right face (and the box's mirrored flat right face,
    # data, replaces the invented wing)
    O_V, O_F = _winged(1.0)
    wing = O_V[O_F].mean(axis=1)[:, 0] < -1.0 + 1e-9
    real, _, _ = M.sample_surface(O_V, O_F[~wing], 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    replaceable = wing | _right_face(O_V, O_F)
    V, F, _, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.0, invented_O=wing, replaceable_O=replaceable)
    backends.to_manifold(V, F)
    assert V[:, 0].max() < 1.0 + 1e-6  # no mirrored wing
    assert M.signed_volume(V, F) == pytest.approx(8.0, rel=1e-3)  # the box: the invented wing is gone too
    # the same wing as data is mirrored in (the first test)
    real_all, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    _, regions = completion_regions(O_V, O_F, R_V, R_F, real_all, L["tau"], L["min_height"], 0.0, replaceable_O=_right_face(O_V, O_F))
    assert len(regions) == 1


def test_a_stub_lower_than_min_height_is_a_lost_chip_over_a_break_and_asymmetry_elsewhere():
    O_V, O_F = _winged(0.05)  # 0.05 long, min_height is 0.03 x diagonal (about 0.09)
    real, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    # over the box's right side, a break: the stub's twin broke off there, thin as a chip
    broken = _right_face(O_V, O_F)
    V, F, regions, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.0, replaceable_O=broken)
    assert len(regions[0]) == 1 and regions[0][0].seated > 0.9
    assert M.signed_volume(V, F) == pytest.approx(M.signed_volume(O_V, O_F) + 0.05, rel=1e-3)
    # over original surface it is the object's asymmetry: nothing added
    hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], 0.0, replaceable_O=np.zeros(len(O_F), bool))
    assert hulls == [] and regions == []
    V, F, all_regions, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.0, replaceable_O=np.zeros(len(O_F), bool))
    assert all_regions == [[]] and M.signed_volume(V, F) == pytest.approx(M.signed_volume(O_V, O_F), rel=1e-9)


def test_a_symmetric_object_gets_nothing_added():
    O_V, O_F = backends.from_manifold(_box([-1, -1, -1], [1, 1, 1]) + _box([-2, -0.5, -0.5], [2, 0.5, 0.5]))
    real, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    everywhere = np.ones(len(O_F), bool)
    hulls, _ = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], 0.0, replaceable_O=everywhere)
    assert hulls == []


def _bumped_ellipsoid():
    """An ellipsoid (semi-axes 2, 1, 1) with a bump on its upper left: symmetric across x = 0 but for the bump."""
    body = manifold3d.Manifold.sphere(1.0, 96).scale([2.0, 1.0, 1.0])
    bump = manifold3d.Manifold.sphere(1.0, 48).scale([0.35, 0.3, 0.4]).translate([-0.8, 0.0, 0.9])
    return body + bump


def test_a_cut_end_is_restored_and_the_bump_over_original_surface_is_not_mirrored():
    whole = _bumped_ellipsoid()
    cut = whole - _box([1.4, -2, -2], [3, 2, 2])  # the right end broken off: a flat cap at x = 1.4
    O_V, O_F = backends.from_manifold(cut)
    real, _, face = M.sample_surface(O_V, O_F, 60000, seed=1)
    on_break = breaks.break_faces(O_V, O_F, tolerance=1e-4 * M.bbox_diagonal(O_V))
    # the cap is the only break surface: neither the ellipsoid nor the bump is a sphere
    C = O_V[O_F].mean(axis=1)
    assert on_break[np.abs(C[:, 0] - 1.4) < 1e-9].all() and not on_break[C[:, 0] < 1.3].any()
    L = _lengths(O_V)
    invented, replaceable = replaceable_faces(O_V, O_F, real, on_break[face], L["tau"])
    assert not invented.any()
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    V, F, regions, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.002 * M.surface_area(O_V, O_F),
                                       invented_O=invented, replaceable_O=replaceable)
    backends.to_manifold(V, F)
    assert len(regions[0]) == 1 and regions[0][0].seated > 0.9
    # the end is back: the replica is the whole object, with one bump
    assert M.signed_volume(V, F) == pytest.approx(whole.volume(), rel=2e-3)
    assert V[:, 0].max() == pytest.approx(2.0, abs=0.01)
    right_top = V[(V[:, 0] > 0.45) & (V[:, 0] < 1.15)][:, 2].max()
    assert right_top < 1.0 * np.sqrt(1 - (0.45 / 2.0) ** 2) + 0.01  # no bump mirrored onto the right


def _cut_ellipsoid_and_its_mirror_image(lift):
    """The bumped ellipsoid with its right end broken off, and its mirror image across x = 0 raised by ``lift`` tau."""
    whole = _bumped_ellipsoid()
    O_V, O_F = backends.from_manifold(whole - _box([1.4, -2, -2], [3, 2, 2]))
    real, _, face = M.sample_surface(O_V, O_F, 60000, seed=1)
    on_break = breaks.break_faces(O_V, O_F, tolerance=1e-4 * M.bbox_diagonal(O_V))
    L = _lengths(O_V)
    invented, replaceable = replaceable_faces(O_V, O_F, real, on_break[face], L["tau"])
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    return whole, (O_V, O_F), (R_V + [0.0, 0.0, lift * L["tau"]], R_F), real, invented, replaceable, L


@pytest.mark.parametrize("seat", [True, False])
def test_a_mirror_image_slightly_off_is_seated_on_the_surface_around_the_missing_end(seat):
    # the mirror image of an object lies a little off it (a plane a fraction of a degree off, an
    # approximate symmetry); the restored end is moved with the mirrored surface around it
    whole, (O_V, O_F), (R_V, R_F), real, invented, replaceable, L = _cut_ellipsoid_and_its_mirror_image(0.4)
    V, F, regions, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.002 * M.surface_area(O_V, O_F),
                                       invented_O=invented, replaceable_O=replaceable, seat=seat)
    backends.to_manifold(V, F)
    (region,) = regions[0]
    W_V, W_F = backends.from_manifold(whole)
    end = V[:, 0] > 1.55
    _, _, d = backends.closest_on_surface(W_V, W_F, V[end], signed=False)
    lift = 0.4 * L["tau"]
    if seat:
        assert region.seat_model in ("translation", "damped", "rigid") and region.seat_rotation_deg < 0.5
        assert region.seat_displacement == pytest.approx(lift, rel=0.3)
        assert d.max() < 0.15 * lift  # on the whole object
    else:
        assert region.seat_model is None and d.max() > 0.7 * lift  # where the mirror put it


@pytest.mark.parametrize("lift", [2.0, 4.0])
def test_a_piece_is_never_seated_beyond_its_bounds(lift):
    # farther than tau from the surface around it, a piece may only be nudged, a proper rotation
    # within SEAT_MAX_DEG that moves its ring's centre by at most SEAT_MAX_SHIFT tau
    _, (O_V, O_F), (R_V, R_F), real, invented, replaceable, L = _cut_ellipsoid_and_its_mirror_image(lift)
    C = R_V[R_F].mean(axis=1)
    d_real = cKDTree(real).query(C)[0]
    _, nearest, _ = backends.closest_on_surface(O_V, O_F, C, signed=False)
    piece = np.flatnonzero(C[:, 0] > 1.45)
    T, _ = seat_piece(O_V, O_F, R_V, R_F, piece, d_real, ~replaceable[nearest], L["tau"], 2 * L["min_height"])
    assert np.linalg.det(T[:3, :3]) == pytest.approx(1.0, abs=1e-12)
    assert np.degrees(np.arccos(np.clip((np.trace(T[:3, :3]) - 1) / 2, -1, 1))) <= union.SEAT_MAX_DEG
    ring = (C[:, 0] > 1.45 - 2 * L["min_height"]) & (C[:, 0] < 1.4) & (d_real <= L["tau"])
    centre = C[ring].mean(axis=0)
    assert np.linalg.norm(T[:3, :3] @ centre + T[:3, 3] - centre) <= 1.05 * union.SEAT_MAX_SHIFT * L["tau"]
    # a ring too small to tell where the piece sits: it stays
    T, model = seat_piece(O_V, O_F, R_V, R_F, piece, np.zeros(len(R_F)), np.arange(len(R_F)) < union.SEAT_MIN_FACES - 1, L["tau"], 2 * L["min_height"])
    assert model is None and np.array_equal(T, np.eye(4))


def test_a_deep_dent_is_restored_whole():
    # a ball-shaped break: its mirror image is nearer the dent's rim (original surface) than the
    # dent's floor it covers, so it is seated by what lies beneath it along its inward normal
    body = manifold3d.Manifold.sphere(1.0, 96).scale([2.0, 1.0, 1.0])
    O_V, O_F = backends.from_manifold(body - manifold3d.Manifold.sphere(0.6, 96).translate([1.0, 0.0, 0.85]))
    real, _, face = M.sample_surface(O_V, O_F, 60000, seed=1)
    on_break = breaks.break_faces(O_V, O_F, tolerance=1e-4 * M.bbox_diagonal(O_V))
    L = _lengths(O_V)
    invented, replaceable = replaceable_faces(O_V, O_F, real, on_break[face], L["tau"])
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    V, F, regions, info = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.002 * M.surface_area(O_V, O_F),
                                          invented_O=invented, replaceable_O=replaceable)
    backends.to_manifold(V, F)
    (region,) = regions[0]
    assert region.seated > 0.9 and info["not_seated"] == [[]]
    assert M.signed_volume(V, F) == pytest.approx(body.volume(), rel=1e-5)
    # exactly symmetric: the mirror image is not moved
    assert region.seat_model is None


def _eared(shrink):
    """The ellipsoid (2, 1, 1) with an ear on each side; the right one's semi-axes ``shrink`` shorter: approximately symmetric."""
    body = manifold3d.Manifold.sphere(1.0, 96).scale([2.0, 1.0, 1.0])
    axes = np.array([0.35, 0.45, 0.55])
    left = manifold3d.Manifold.sphere(1.0, 64).scale(axes.tolist()).translate([-1.2, 0.0, 0.9])
    right = manifold3d.Manifold.sphere(1.0, 64).scale((axes - shrink).tolist()).translate([1.2, 0.0, 0.9])
    return body + left + right


def test_a_restored_part_keeps_the_real_surface_it_runs_on_past_the_break():
    # the right ear is 0.08 smaller than the left (between tau and min_height) and broken off at z = 1:
    # the left ear's mirror image fills the lost top and, below the break, hovers 0.08 over the kept ear
    cut = _eared(0.08) - _box([0.5, -2, 1.0], [2.5, 2, 3])
    O_V, O_F = backends.from_manifold(cut)
    diag = M.bbox_diagonal(O_V)
    real, _, face = M.sample_surface(O_V, O_F, 60000, seed=1)
    on_break = breaks.break_faces(O_V, O_F, tolerance=1e-4 * diag, min_share=0.002)
    C = O_V[O_F].mean(axis=1)
    assert on_break[np.abs(C[:, 2] - 1.0) < 1e-9].all()
    L = _lengths(O_V)
    assert L["tau"] < 0.08 < L["min_height"]
    invented, replaceable = replaceable_faces(O_V, O_F, real, on_break[face], L["tau"])
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    V, F, regions, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.002 * M.surface_area(O_V, O_F),
                                       invented_O=invented, replaceable_O=replaceable)
    backends.to_manifold(V, F)
    assert len(regions[0]) == 1 and regions[0][0].seated > 0.5
    # the lost top is restored as the mirror has it (the left ear's top, z = 0.9 + 0.55) ...
    assert V[(V[:, 0] > 0.7) & (V[:, 2] > 0.55)][:, 2].max() == pytest.approx(1.45, abs=1e-3)
    # ... and below the break the real ear stays: every sample of it lies on the replica, and none of the
    # replica beside it stands out (with the bulge in the hulls: 0 % on it, 53 % farther than tau)
    S, _, _ = M.sample_surface(O_V, O_F, 40000, seed=3)
    ear = S[(np.linalg.norm((S - [1.2, 0, 0.9]) / [0.27, 0.37, 0.47], axis=1) < 1.001) & (S[:, 2] > 0.75) & (S[:, 2] < 0.95)]
    assert len(ear) > 300
    assert backends.closest_on_surface(V, F, ear, signed=False)[2].max() < 1e-4 * diag
    Q, _, _ = M.sample_surface(V, F, 40000, seed=4)
    beside = Q[(Q[:, 0] > 0.7) & (Q[:, 2] > 0.75) & (Q[:, 2] < 0.95)]
    assert backends.closest_on_surface(O_V, O_F, beside, signed=False)[2].max() < 1e-4 * diag
