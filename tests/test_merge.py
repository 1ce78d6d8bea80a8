"""Merging fragments: fracture faces on fragments whose break surfaces are known, and the exact union of closed fragments."""
import re

import numpy as np
import pytest
import trimesh

from chrepair.io import Fragment
from chrepair.merge import fracture_faces


def _box(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    b = trimesh.creation.box(extents=hi - lo).subdivide()
    return np.asarray(b.vertices) + 0.5 * (lo + hi), np.asarray(b.faces)


def test_the_faces_where_two_halves_of_a_box_touch_are_fracture_faces_and_no_others():
    left = _box([-1, -1, -1], [0, 1, 1])
    right = _box([0, -1, -1], [1, 1, 1])
    far = _box([5, -1, -1], [6, 1, 1])
    frags = [Fragment("left", *left), Fragment("right", *right), Fragment("far", *far)]
    masks = fracture_faces(frags, tolerance=0.01)
    for (V, F), mask, side in zip((left, right), masks, (1.0, -1.0)):
        C = V[F].mean(axis=1)
        on_break = np.abs(C[:, 0]) < 1e-9
        assert on_break.sum() > 0 and np.array_equal(mask, on_break)
        # they face the other piece
        N = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
        assert np.all(np.sign(N[mask, 0]) == side)
    assert not masks[2].any()


def test_touching_faces_that_point_the_same_way_are_not_a_break():
    # a thin plate lying on a box: touching, but a face of the plate meets the
    # box's top face with opposite normals only where they really meet
    box = _box([-1, -1, -1], [1, 1, 0])
    apart = _box([-1, -1, 0.05], [1, 1, 0.1])  # 0.05 above: beyond the tolerance
    masks = fracture_faces([Fragment("box", *box), Fragment("plate", *apart)], tolerance=0.01)
    assert not masks[0].any() and not masks[1].any()
    masks = fracture_faces([Fragment("box", *box), Fragment("plate", *apart)], tolerance=0.06)
    top = box[0][box[1]].mean(axis=1)[:, 2] > -1e-9
    assert np.array_equal(masks[0], top)


def test_a_point_cloud_neighbour_is_tested_against_its_points_and_normals():
    left = _box([-1, -1, -1], [0, 1, 1])
    right = trimesh.creation.box(extents=(1.0, 2.0, 2.0))
    right.apply_translation((0.5, 0.0, 0.0))
    P, face = trimesh.sample.sample_surface(right, 100000, seed=3)
    masks = fracture_faces([Fragment("left", *left), Fragment("points", np.asarray(P), None, right.face_normals[face])], tolerance=0.03)
    x = left[0][left[1]].mean(axis=1)[:, 0]
    assert masks[0][np.abs(x) < 1e-9].all() and not masks[0][x < -0.2].any()
    # and the cloud's own points on the break, tested with their normals against the box's faces
    px = np.asarray(P)[:, 0]
    assert masks[1][np.abs(px) < 1e-9].all() and not masks[1][px > 0.03].any()
    # a cloud without normals keeps every point: which way it faces is not known
    assert fracture_faces([Fragment("left", *left), Fragment("points", np.asarray(P), None, None)], tolerance=0.03)[1] is None


def _ball_pieces(gap):
    """An ellipsoid cut by the plane x = 0 into two closed halves, the right one moved ``gap`` to the right."""
    import manifold3d

    from chrepair import backends

    ball = manifold3d.Manifold.sphere(1.0, 64).scale([1.5, 1.0, 0.8])
    left, right = ball.split_by_plane([-1.0, 0.0, 0.0], 0.0)
    return backends.from_manifold(left), backends.from_manifold(right.translate([gap, 0.0, 0.0])), ball.volume()


def test_closed_fragments_keep_their_surface_exactly():
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import merge

    left, right, _ = _ball_pieces(-0.002)  # overlapping a little where they join, as scanned pieces do
    union = backends.manifold_union([backends.to_manifold(*left), backends.to_manifold(*right)])
    result = merge([Fragment("left", *left), Fragment("right", *right)], depth=6)
    assert result.info["exact"] and result.info["components"] == 1
    # every vertex of the merged mesh is on a fragment, and the volume is their union's
    _, _, d_left = backends.closest_on_surface(*left, result.V, signed=False)
    _, _, d_right = backends.closest_on_surface(*right, result.V, signed=False)
    assert np.minimum(d_left, d_right).max() < 1e-6  # float32 closest points
    assert M.signed_volume(result.V, result.F) == pytest.approx(union.volume(), rel=1e-9)
    backends.to_manifold(result.V, result.F)
    # Poisson alone smooths the surface: this is what exact=False gives
    smooth = merge([Fragment("left", *left), Fragment("right", *right)], depth=6, exact=False)
    _, _, d = backends.closest_on_surface(*left, smooth.V[smooth.V[:, 0] < -0.2], signed=False)
    assert "exact" not in smooth.info and d.max() > 1e-3


def test_fragments_with_a_slit_between_them_are_bridged_by_poisson_and_say_so():
    from chrepair import backends
    from chrepair.merge import merge

    left, right, _ = _ball_pieces(0.01)  # a slit of 0.25 % of the diagonal
    result = merge([Fragment("left", *left), Fragment("right", *right)], depth=7)
    assert not result.info["exact"] and "gaps" in result.info["exact_reason"]
    assert result.info["components"] == 1  # Poisson closed the slit
    backends.to_manifold(result.V, result.F)


def test_pieces_with_a_slit_get_their_own_surface_back_and_poissons_bridge_across_the_slit():
    from chrepair import backends, resurface
    from chrepair import mesh as M
    from chrepair.merge import merge

    left, right, _ = _ball_pieces(0.01)  # a slit of 0.25 % of the diagonal: Poisson bridges it
    merged = merge([Fragment("left", *left), Fragment("right", *right)], depth=7)
    assert not merged.info["exact"] and merged.pieces is not None
    (V, F), info = resurface.resurfaced(merged.V, merged.F, merged.pieces)
    Vw, Fw = M.weld(V, F)
    assert M.EdgeTable(Fw).counts() == (0, 0, 0) and M.part_count(Fw, len(Vw)) == 1
    diag = M.bbox_diagonal(V)
    on_pieces = np.minimum(backends.closest_on_surface(*left, V, signed=False)[2], backends.closest_on_surface(*right, V, signed=False)[2])
    away = np.abs(V[:, 0] - 0.005) > 0.1  # farther than ten cells from the slit
    assert on_pieces[away].max() < 1e-6 * diag  # the pieces' own surface there, not Poisson's
    assert (on_pieces[~away] > 1e-4 * diag).any()  # Poisson's bridge over the slit
    assert info["kept_exactly"] > 0.8
    assert backends.closest_on_surface(V, F, [[0.005, 0.0, 0.0]], signed=True)[2][0] < -0.5  # solid across the slit
    assert info["deviation"]["max"] <= resurface.MAX_DEVIATION * resurface.TOLERANCE
    assert M.signed_volume(V, F) == pytest.approx(M.signed_volume(merged.V, merged.F), rel=5e-3)


def test_a_replica_far_from_the_pieces_is_not_given_their_surface():
    from chrepair import resurface
    from chrepair import mesh as M
    from chrepair.merge import merge

    left, right, _ = _ball_pieces(0.01)
    merged = merge([Fragment("left", *left), Fragment("right", *right)], depth=7)
    shifted = merged.V + [0.0, 0.0, 0.02 * M.bbox_diagonal(merged.V)]  # 8 tolerances off the pieces
    result, info = resurface.resurfaced(shifted, merged.F, merged.pieces, "shifted")
    share = re.match(r"shifted: (\d+)% of its surface lies farther than 0.25% of the diagonal from the fragments'", info["reason"])
    assert result is None and int(share.group(1)) > 50 and info["reason"].endswith("it does not stand for their surface")


def _cow_broken_half(mesh_path, reference_planes, tmp_path):
    """The cow's 25 % broken half as the refusal benchmark writes it (a PLY, read back): the cut severs
    the tip of the tail, which reaches into the body, so the mesh is two closed shells passing through
    each other."""
    from chrepair import damage
    from chrepair.io import load_mesh

    V, F = load_mesh(mesh_path("cow.obj"))
    (_, Vc, Fc), = [c for c in damage.damage_cases(V, F, reference_planes["cow.obj"], 25) if c[0] == "broken-half-15"]
    trimesh.Trimesh(Vc, Fc, process=False).export(tmp_path / "cow-broken.ply")
    return load_mesh(tmp_path / "cow-broken.ply")


def test_closed_shells_passing_through_each_other_are_united(mesh_path, reference_planes, tmp_path):
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import merge

    Vc, Fc = _cow_broken_half(mesh_path, reference_planes, tmp_path)
    Vw, Fw = M.weld(Vc, Fc)
    assert M.part_count(Fw, len(Vw)) == 2
    crossing = backends.self_intersecting_mask(Vw, Fw)
    label = M.face_labels(len(Fw), M.face_adjacency(Fw))
    assert crossing[label == 0].any() and crossing[label == 1].any()  # the shells cross each other
    merged = merge([Fragment("cow-broken", Vc, Fc)])
    assert merged.skipped and merged.info["shells_united"] == 2 and merged.info["parts_after"] == 1
    before, after = merged.info["shell_crossings"]
    assert before > 0 and after == 0
    Vm, Fm = M.weld(merged.V, merged.F)
    assert M.part_count(Fm, len(Vm)) == 1
    # the union's surface is the input's: every vertex on it, the volume between the larger shell's and the sum
    diag = M.bbox_diagonal(Vc)
    _, _, d = backends.closest_on_surface(Vc, Fc, merged.V, signed=False)
    assert d.max() < 1e-6 * diag
    volumes = [M.signed_volume(Vw, Fw[label == k]) for k in range(2)]
    assert max(volumes) < M.signed_volume(merged.V, merged.F) < sum(volumes) - 1e-3 * min(volumes)


def test_separate_shells_are_left_as_they_are():
    from chrepair.merge import united_shells

    a, b = trimesh.creation.box(), trimesh.creation.box().apply_translation([3.0, 0, 0])
    V, F = np.r_[a.vertices, b.vertices], np.r_[a.faces, b.faces + 8]
    V2, F2, info = united_shells(V, F)
    assert info == {} and V2 is V and F2 is F


def test_specks_beside_crossing_shells_stay_apart():
    # a raw scan's many loose specks (more shells than are compared box by box) beside two shells
    # passing through each other: the two are united, every speck stays a part of its own
    from chrepair import mesh as M
    from chrepair.merge import OVERLAP_BOXES, united_shells

    specks = [trimesh.creation.box(extents=[0.1] * 3).apply_translation([3.0 * k, 0, 0]) for k in range(OVERLAP_BOXES + 10)]
    pair = [trimesh.creation.box().apply_translation([0, 5, 0]), trimesh.creation.box().apply_translation([0.5, 5.3, 0.2])]
    meshes = specks + pair
    V = np.concatenate([m.vertices for m in meshes])
    F = np.concatenate([m.faces + 8 * k for k, m in enumerate(meshes)])
    V2, F2, info = united_shells(V, F)
    assert info["shells_united"] == len(meshes) and info["parts_after"] == len(specks) + 1
    assert info["shell_crossings"][1] == 0
    assert M.signed_volume(V2, F2) == pytest.approx(len(specks) * 0.001 + 1.72)


def test_a_small_piece_of_a_coarse_scan_keeps_its_original_surface(mesh_path, reference_planes):
    # cheburashka broken into 12 pieces: the smallest hold under 100 faces, each triangle more
    # than 0.2 % of its piece; a break counts by its share of the whole set's surface too
    # (merge.fragment_break_shares), so their original surface is no break (37 % of the flagged
    # samples with the piece's own share alone)
    from chrepair import damage
    from chrepair import mesh as M
    from chrepair.backends import closest_on_surface
    from chrepair.io import load_mesh
    from chrepair.merge import merge

    V, F = load_mesh(mesh_path("cheburashka.obj"))
    ref = reference_planes["cheburashka.obj"]
    pieces, _ = damage.fragment_set(V, F, np.asarray(ref["normal"], float), float(ref["offset"]), seed=1)
    assert min(len(Fp) for _, Fp in pieces) < 100
    result = merge([Fragment(f"p{k}", Vp, Fp) for k, (Vp, Fp) in enumerate(pieces)], depth=6, exact=False)
    on_original = closest_on_surface(V, F, result.real_points, signed=False)[2] < 1e-4 * M.bbox_diagonal(V)
    assert result.on_break.any()
    assert (result.on_break & on_original).sum() < 0.01 * result.on_break.sum()


def _sphere_with_hole(height=0.6, subdivisions=4):
    """A unit icosphere with the faces above ``z = height`` removed: an open mesh with one round hole of
    radius about ``sqrt(1 - height**2)``."""
    s = trimesh.creation.icosphere(subdivisions)
    keep = s.triangles_center[:, 2] < height
    return s.vertices, s.faces[keep]


def test_one_open_mesh_is_closed_by_filling_its_hole_and_keeps_every_face():
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import merge

    V, F = _sphere_with_hole()
    assert M.EdgeTable(F).counts()[0] > 0
    merged = merge([Fragment("open-sphere", V, F)], depth=7, points=20000)
    assert merged.info["exact"] and not merged.skipped and "depth" not in merged.info  # no Poisson
    assert merged.info["holes_filled"]["open_edges"] == M.EdgeTable(F).counts()[0]
    backends.to_manifold(merged.V, merged.F)
    # every input face is in the merged mesh, bit for bit, and the faces marked filled are the others
    key = lambda Vx, Fx: {tuple(sorted(map(tuple, Vx[f]))) for f in Fx}
    kept = key(merged.V, merged.F[~merged.filled])
    assert kept == key(V, F) and merged.filled.sum() == len(merged.F) - len(F)
    # the filling is a cap over the hole: its area is the hole's disc, within the rim's tessellation
    _, A = M.face_normals_and_areas(merged.V, merged.F)
    r = np.sqrt(1 - merged.V[merged.F[merged.filled]][:, :, 2].mean() ** 2)
    assert A[merged.filled].sum() == pytest.approx(np.pi * r**2, rel=0.08)
    assert merged.V[merged.F[merged.filled]][:, :, 2].min() > 0.5  # over the hole, nowhere else
    # the real points are samples of the input's own surface only
    _, _, d = backends.closest_on_surface(V, F, merged.real_points, signed=False)
    assert d.max() < 1e-6  # float32 closest points
    assert "input_surface_moved" not in merged.info
    # Poisson's surface instead: on a smooth sphere it moves nothing by 0.25 % of the diagonal
    smooth = merge([Fragment("open-sphere", V, F)], depth=7, points=20000, exact=False)
    moved = smooth.info["input_surface_moved"]
    assert moved["share"] == 0.0 and 0 < moved["p99"] <= moved["max"] < 0.0025


def test_filled_faces_are_not_data_however_near_the_data():
    from chrepair import mesh as M
    from chrepair.merge import merge
    from chrepair.union import replaceable_faces

    V, F = _sphere_with_hole()
    merged = merge([Fragment("open-sphere", V, F)], depth=7, points=20000)
    tau = 0.01 * M.bbox_diagonal(merged.V)
    by_distance, _ = replaceable_faces(merged.V, merged.F, merged.real_points, merged.on_break, tau)
    invented, replaceable = replaceable_faces(merged.V, merged.F, merged.real_points, merged.on_break, tau, merged.filled)
    assert (by_distance & merged.filled).sum() < merged.filled.sum()  # the distance alone misses the rim's filling
    assert (invented == (by_distance | merged.filled)).all() and replaceable[merged.filled].all()
    with pytest.raises(ValueError, match="filled must be one flag per face"):
        replaceable_faces(merged.V, merged.F, merged.real_points, merged.on_break, tau, merged.filled[:-1])


def test_an_open_mesh_whose_shells_pass_through_each_other_is_capped_and_united_without_poisson():
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import holes_closed, merge

    V, F = _sphere_with_hole()
    bead = trimesh.creation.icosphere(2, radius=0.2)  # through the sphere's wall
    V2, F2 = np.r_[V, bead.vertices + [1.0, 0.0, 0.0]], np.r_[F, bead.faces + len(V)]
    merged = merge([Fragment("beaded", V2, F2)], depth=6, points=20000)
    assert merged.info["exact"] and merged.info["shells_united"] == 2 and merged.info["parts_after"] == 1
    assert "depth" not in merged.info and "folds_patched" not in merged.info  # no Poisson surface was made
    # the capped sphere and the bead, united: the volume of their union, crossing nowhere
    (Vc, Fc, _), _ = holes_closed(V, F)
    union = backends.manifold_union([backends.to_manifold(Vc, Fc), backends.to_manifold(bead.vertices + [1.0, 0.0, 0.0], bead.faces)])
    assert abs(M.signed_volume(merged.V, merged.F) - union.volume()) < 1e-9
    assert not backends.self_intersecting_mask(*M.weld(merged.V, merged.F)).any()
    # the cap, and only the cap, is marked as added: it spans the hole's jagged rim (z = 0.59-0.62)
    C = merged.V[merged.F].mean(axis=1)
    assert merged.filled.any() and (np.abs(C[merged.filled, 2] - 0.6) < 0.03).all()
    assert merged.filled.sum() == len(Fc) - len(F)


def test_an_open_mesh_that_crosses_itself_broadly_is_merged_by_poisson_and_says_why():
    from chrepair import backends
    from chrepair.merge import merge

    V, F = _sphere_with_hole()
    V = V.copy()
    V[V[:, 0] > 0.5, 0] -= 1.4  # a third of the sphere pushed through the rest: no fold to patch
    merged = merge([Fragment("dented", V, F)], depth=6, points=20000)
    assert "more than folds to patch" in merged.info["exact_reason"] and merged.info["depth"] == 6
    assert merged.filled is None
    assert merged.info["input_surface_moved"]["share"] > 0.01  # where the dent passed through the wall
    backends.to_manifold(merged.V, merged.F)


def test_a_fold_through_a_thin_slab_is_replaced_by_poissons_surface_and_the_rest_is_kept_exactly(folded_slab):
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import FOLD_OVERLAP, merge

    V, F = folded_slab
    assert backends.self_intersecting_mask(V, F).any()
    merged = merge([Fragment("slab", V, F)], points=40000)
    folds = merged.info["folds_patched"]
    assert merged.info["exact"] and folds["folds"] >= 1 and folds["crossing_after"] == 0 and folds["share"] < 0.05
    Vw, Fw = M.weld(merged.V, merged.F)
    assert M.EdgeTable(Fw).counts() == (0, 0, 0) and M.part_count(Fw, len(Vw)) == 1
    assert not backends.self_intersecting_mask(Vw, Fw).any()
    # the fold poked out of the bottom by 0.02; what is left of it stands out by a third of that
    assert -0.1 - 0.007 < merged.V[:, 2].min() and merged.V[:, 2].max() < 0.1 + 0.007
    # nothing added beyond the slab but those bumps, and the fold's dent (a cylinder of 0.0044) not filled up or out
    assert 0.8 - 0.01 < M.signed_volume(merged.V, merged.F) < 0.8
    # every vertex of the slab away from the fold is kept bit for bit
    used = np.unique(F)
    away = used[np.hypot(V[used, 0], V[used, 1]) > 0.2 + 2 * FOLD_OVERLAP * M.bbox_diagonal(V)]
    kept = {tuple(v) for v in merged.V}
    assert len(away) > 0.9 * len(used) and all(tuple(v) in kept for v in V[away])
    # only the scanner's hole is marked as added: the fold's patch stands for scanned surface
    C = merged.V[merged.F].mean(axis=1)
    assert merged.filled.any() and (np.hypot(C[merged.filled, 0] - 0.7, C[merged.filled, 1]) < 0.11).all()


def test_folds_with_no_input_points_around_them_are_not_patched_and_say_why(folded_slab):
    from chrepair import mesh as M
    from chrepair.merge import folds_patched, holes_closed, united_shells

    (V, F, _), _ = holes_closed(*folded_slab, folds=True)
    V, F, _ = united_shells(V, F)
    far = np.array([[5.0, 5.0, 5.0], [5.1, 5.0, 5.0], [5.0, 5.1, 5.0]])  # a cloud nowhere near the fold
    patched, info = folds_patched(*M.weld(V, F), far, np.tile([0.0, 0.0, 1.0], (3, 1)), 7, "slab")
    assert patched is None and "with 0 of the input's points around them: too few" in info["exact_reason"]


def test_the_ogre_scan_is_kept_exactly_where_it_does_not_fold(mesh_path):
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.io import load_mesh
    from chrepair.merge import merge

    # capped, the ogre's 44 shells cross each other at 8763 faces; united, its own folds at 627
    V, F = load_mesh(mesh_path("ogre.obj"))
    merged = merge([Fragment("ogre.obj", V, F)])
    assert merged.info["exact"] and merged.info["shells_united"] == 44 and merged.info["folds_patched"]["folds"] > 0
    backends.to_manifold(merged.V, merged.F)
    P, _, _ = M.sample_surface(V, F, 20000, seed=3)
    d = backends.closest_on_surface(merged.V, merged.F, P, signed=False)[2] / M.bbox_diagonal(V)
    # Poisson's surface of it (the test below) keeps 7 % within 1e-5 of the diagonal and 96 % within 0.25 %
    assert (d < 1e-5).mean() > 0.90 and (d < 0.0025).mean() > 0.97


def test_an_open_mesh_with_a_non_manifold_edge_is_merged_by_poisson_and_says_why():
    from chrepair.merge import merge

    V, F = _sphere_with_hole()
    # a fin: a third face on one edge of the sphere
    a, b = F[0][:2]
    V2 = np.r_[V, [V[a] + V[b] + 0.1]]
    F2 = np.r_[F, [[a, b, len(V)]]]
    merged = merge([Fragment("fin", V2, F2)], depth=6, points=20000)
    assert "1 non-manifold edges" in merged.info["exact_reason"] and merged.info["depth"] == 6


def _ball_pieces_with_holes():
    """The overlapping ellipsoid halves of :func:`_ball_pieces`, the left one with two scanner holes on its
    round side (faces within 0.12 of two points deleted), the right one closed."""
    from chrepair import damage
    from chrepair import mesh as M

    left, right, _ = _ball_pieces(-0.002)
    V, F = left
    on_break = np.abs(V[F].mean(axis=1)[:, 0]) < 1e-9  # the flat face of the cut
    F_holed = damage.scan_holes(V, F, count=2, radius=0.12 / M.bbox_diagonal(V), keep=on_break, seed=3)
    return (V, F_holed), right, (V, F)


def test_fragments_with_scanner_holes_are_capped_and_united_exactly():
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import merge

    (V, F), right, (_, F_whole) = _ball_pieces_with_holes()
    open_edges = M.EdgeTable(F).counts()[0]
    assert open_edges > 0 and len(M.boundary_loops(F)) == 2
    merged = merge([Fragment("left.ply", V, F), Fragment("right.ply", *right)], depth=6, points=40000)
    assert merged.info["exact"], merged.info.get("exact_reason")
    assert merged.info["holes_filled"] == {"left.ply": {"holes": 2, "open_edges": open_edges, "faces_added": merged.info["holes_filled"]["left.ply"]["faces_added"], "faces_trimmed": 0}}
    backends.to_manifold(merged.V, merged.F)
    # the pieces' own surface is kept: every vertex of the union lies on a piece (the caps add none)
    real = M.concatenate([(V, F), right])
    assert backends.closest_on_surface(*real, merged.V, signed=False)[2].max() < 1e-6  # float32 closest points
    # the faces marked filled are exactly the caps: their area is the deleted faces' (flattened), nothing else
    _, A = M.face_normals_and_areas(merged.V, merged.F)
    _, A_whole = M.face_normals_and_areas(V, F_whole)
    deleted_area = A_whole.sum() - M.surface_area(V, F)
    assert A[merged.filled].sum() == pytest.approx(deleted_area, rel=0.05)
    # the holed piece's faces are in the union bit for bit (but where the other piece overlaps it), none marked filled
    key = lambda Vx, Fx: {tuple(sorted(map(tuple, Vx[f]))) for f in Fx}
    away = (V[F][:, :, 0] < -0.01).all(axis=1)  # off the break, which the other piece overlaps
    own, marked, unmarked = key(V, F[away]), key(merged.V, merged.F[merged.filled]), key(merged.V, merged.F[~merged.filled])
    assert not key(V, F) & marked and own <= unmarked
    _, _, d_missing = backends.closest_on_surface(V, F_whole, merged.V[merged.F[merged.filled]].mean(axis=1), signed=False)
    assert d_missing.max() < 0.02  # the caps lie over the holes, near the surface the scanner missed
    assert "input_surface_moved" not in merged.info  # no Poisson surface stands for the input


def test_a_fragment_whose_holes_cannot_be_capped_is_merged_by_poisson_and_named():
    from chrepair.merge import merge

    (V, F), right, _ = _ball_pieces_with_holes()
    a, b = F[0][:2]  # a fin on one edge: a non-manifold edge
    V2, F2 = np.r_[V, [V[a] + V[b]]], np.r_[F, [[a, b, len(V)]]]
    merged = merge([Fragment("left.ply", V2, F2), Fragment("right.ply", *right)], depth=6, points=40000)
    assert not merged.info["exact"] and merged.info["exact_reason"].startswith("left.ply: 1 non-manifold edges")
    assert merged.filled is None and "holes_filled" not in merged.info


def test_a_jagged_rim_whose_cap_crosses_it_is_trimmed_and_capped_again(mesh_path, reference_planes, monkeypatch, tmp_path):
    # homer's second piece of the completion benchmark's holed fragment set: the flat cap over one of
    # its scanner holes crosses faces along the hole's jagged rim; trimmed off, the hole is capped cleanly
    from chrepair import backends, damage
    from chrepair import merge as merge_module
    from chrepair import mesh as M
    from chrepair.io import load_mesh

    V, F = load_mesh(mesh_path("homer.obj"))
    ref = reference_planes["homer.obj"]
    pieces, _ = damage.fragment_case(V, F, np.asarray(ref["normal"]), ref["offset"])
    Vp, Fp = pieces[1]
    Fh = damage.scan_holes(Vp, Fp, count=2, radius=0.015 * M.bbox_diagonal(V) / M.bbox_diagonal(Vp), keep=damage.break_surface(V, F, Vp, Fp), seed=1)
    path = tmp_path / "piece-1.ply"  # written and read back as the benchmark's piece (float32, welded)
    trimesh.Trimesh(Vp, Fh, process=False).export(path)
    Vp, Fh = load_mesh(path)
    monkeypatch.setattr(merge_module, "RIM_TRIM_ROUNDS", 0)
    closed, info = merge_module.holes_closed(Vp, Fh, "piece-1.ply")
    assert closed is None and "self-intersecting faces" in info["exact_reason"]
    monkeypatch.undo()
    (Vc, Fc, filled), info = merge_module.holes_closed(Vp, Fh, "piece-1.ply")
    trimmed = info["holes_filled"]["faces_trimmed"]
    assert 0 < trimmed < 50 and len(Fc) - filled.sum() == len(Fh) - trimmed
    backends.to_manifold(Vc, Fc)
    assert not backends.self_intersecting_mask(*M.weld(Vc, Fc)).any()
    # what was kept is the scan's own faces, bit for bit
    key = lambda Vx, Fx: {tuple(sorted(map(tuple, Vx[f]))) for f in Fx}
    assert key(Vc, Fc[~filled]) <= key(Vp, Fh)


def _vertex_is_manifold(F, v):
    """Whether the faces around vertex ``v`` form one fan (one disc about it)."""
    from chrepair import mesh as M

    return len(set(M._fans(np.asarray(F), v).values())) == 1


def _icosphere_fan():
    """An icosphere (3 subdivisions), a vertex ``v`` of six faces, those faces (``fan``) and the same in order about it (each shares an edge at it with the next)."""
    sphere = trimesh.creation.icosphere(subdivisions=3)
    V, F = sphere.vertices, sphere.faces
    v = int(np.flatnonzero(np.bincount(F.ravel()) == 6)[0])
    fan = np.flatnonzero((F == v).any(axis=1))
    order = [int(fan[0])]
    while len(order) < len(fan):
        last = set(F[order[-1]].tolist())
        order.append(next(int(f) for f in fan if f not in order and len(last & set(F[f].tolist())) == 2 and (len(order) < 2 or f != order[-2])))
    return V, F, v, fan, order


def test_two_holes_touching_at_a_vertex_are_capped_through_it_and_the_sphere_comes_back_face_for_face():
    # a ground truth: two faces of one vertex's fan deleted, not neighbours, leave two triangular holes that touch at
    # that vertex; capping each rim through it gives back the two faces, where trimming the rims lost the vertex's fan
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import holes_closed

    V, F, v, fan, order = _icosphere_fan()
    deleted = [order[0], order[3]]  # opposite sides of the fan
    Fh = np.delete(F, deleted, axis=0)
    assert M.boundary_loops(Fh) is None
    loops = M.boundary_loops(Fh, through_pinches=True)
    assert sorted(len(loop) for loop in loops) == [3, 3] and all(v in loop for loop in loops)
    assert not _vertex_is_manifold(Fh, v)
    (Vc, Fc, filled), info = holes_closed(V, Fh)
    assert info["holes_filled"] == {"holes": 2, "open_edges": 6, "faces_added": 2, "faces_trimmed": 0}
    assert len(Vc) == len(V) and _vertex_is_manifold(Fc, v)
    rotations = lambda G: {tuple(np.roll(f, -int(np.argmin(f))).tolist()) for f in G}  # a face as wound, from its lowest corner
    assert rotations(Fc[filled]) == rotations(F[deleted]) and rotations(Fc) == rotations(F)
    backends.to_manifold(Vc, Fc)


def test_a_hole_whose_rim_touches_itself_at_a_vertex_is_capped_through_it():
    # two faces of one vertex's fan deleted, and a strip of faces joining them away from the vertex: one hole,
    # its rim running through the vertex twice; capped as one loop, the vertex joins the two fans left about it
    from collections import deque

    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import holes_closed

    V, F, v, fan, order = _icosphere_fan()
    neighbours = {}
    for a, b in M.EdgeTable(F).face_pairs_and_edges()[0]:
        neighbours.setdefault(int(a), []).append(int(b))
        neighbours.setdefault(int(b), []).append(int(a))
    start, end = (next(f for f in neighbours[order[k]] if f not in fan) for k in (0, 3))
    previous, queue = {start: None}, deque([start])
    while end not in previous:  # the shortest strip of faces from one to the other that keeps off the vertex
        f = queue.popleft()
        for g in neighbours[f]:
            if g not in previous and g not in fan:
                previous[g] = f
                queue.append(g)
    strip, f = [], end
    while f is not None:
        strip.append(f)
        f = previous[f]
    Fh = np.delete(F, [order[0], order[3], *strip], axis=0)
    (loop,) = M.boundary_loops(Fh, through_pinches=True)
    assert np.count_nonzero(loop == v) == 2 and M.boundary_loops(Fh) is None
    (Vc, Fc, filled), info = holes_closed(V, Fh)
    assert info["holes_filled"]["holes"] == 1 and info["holes_filled"]["faces_trimmed"] == 0
    assert M.EdgeTable(Fc).counts() == (0, 0, 0) and M.part_count(Fc, len(Vc)) == 1 and _vertex_is_manifold(Fc, v)
    assert not backends.self_intersecting_mask(Vc, Fc).any()
    assert M.signed_volume(Vc, Fc) == pytest.approx(M.signed_volume(V, F), rel=0.02)   # the caps lie near the sphere

def test_a_fragment_that_crosses_itself_away_from_its_hole_is_capped_with_its_own_crossings_only_when_asked():
    # two balls through each other in one mesh, a hole far from where they cross: the cap crosses nothing, the balls'
    # crossing is the mesh's own; a single scan is not closed so (its folds are the merge's to patch), a fragment is
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.merge import holes_closed

    a, b = trimesh.creation.icosphere(subdivisions=2), trimesh.creation.icosphere(subdivisions=2).apply_translation([1.2, 0, 0])
    V, F = M.concatenate([(a.vertices, a.faces), (b.vertices, b.faces)])
    crossing = backends.self_intersecting_mask(V, F)
    assert crossing.sum() > 10
    far_side = int(np.argmin(V[F].mean(axis=1)[:, 0]))  # the face at -x on the first ball, far from the second
    Fh = np.delete(F, far_side, axis=0)
    closed, info = holes_closed(V, Fh, "two-balls.ply")
    assert closed is None and info["exact_reason"] == f"two-balls.ply: closed by capping its 1 holes, it has {int(crossing.sum())} self-intersecting faces"
    (Vc, Fc, filled), info = holes_closed(V, Fh, "two-balls.ply", own_crossings=True)
    assert info["holes_filled"] == {"holes": 1, "open_edges": 3, "faces_added": 1, "faces_trimmed": 0}
    assert M.EdgeTable(Fc).counts() == (0, 0, 0)
    # the crossings are the closed mesh's own, none added: the cap is the deleted face
    assert np.array_equal(backends.self_intersecting_mask(Vc, Fc)[~filled], np.delete(crossing, far_side))
    assert not backends.self_intersecting_mask(Vc, Fc)[filled].any()


def test_a_cow_piece_whose_scanner_holes_touch_and_whose_own_surface_crosses_itself_is_capped_exactly(mesh_path, reference_planes, tmp_path):
    # the cow's second piece of the completion benchmark's holed fragment set: its two holes' rims touch at vertices
    # and the cow's own surface crosses itself in it (82 faces); trimming the rims cut a horn-sized part off
    # (169 faces), so the set was merged by Poisson and kept 2 % of its surface exactly
    from chrepair import backends, damage
    from chrepair import mesh as M
    from chrepair.io import load_mesh
    from chrepair.merge import fragments_holes_closed, holes_closed

    V, F = load_mesh(mesh_path("cow.obj"))
    ref = reference_planes["cow.obj"]
    pieces, _ = damage.fragment_case(V, F, np.asarray(ref["normal"]), ref["offset"])
    Vp, Fp = pieces[1]
    Fh = damage.scan_holes(Vp, Fp, count=2, radius=0.015 * M.bbox_diagonal(V) / M.bbox_diagonal(Vp), keep=damage.break_surface(V, F, Vp, Fp), seed=1)
    path = tmp_path / "piece-1.ply"  # written and read back as the benchmark's piece (float32, welded)
    trimesh.Trimesh(Vp, Fh, process=False).export(path)
    Vp, Fh = load_mesh(path)
    assert M.boundary_loops(Fh) is None
    own = backends.self_intersecting_mask(*M.weld(Vp, Fh))
    assert own.sum() == 82
    capped, caps, info = fragments_holes_closed([Fragment("piece-1.ply", Vp, Fh)])
    assert info["holes_filled"]["piece-1.ply"]["faces_trimmed"] == 0, info
    (Vc, Fc), filled = (capped[0].V, capped[0].F), caps[0]
    assert M.EdgeTable(Fc).counts() == (0, 0, 0) and M.part_count(Fc, len(Vc)) == M.part_count(Fh, len(Vp)) == 1
    crossing = backends.self_intersecting_mask(*M.weld(Vc, Fc))
    assert not crossing[filled].any() and crossing[~filled].sum() == 82
    key = lambda Vx, Fx: {tuple(sorted(map(tuple, Vx[f]))) for f in Fx}
    assert key(Vc, Fc[~filled]) == key(Vp, Fh)  # every face of the scan kept, bit for bit
    # a single scan is not capped so: its crossings are its folds, for the merge to patch
    assert holes_closed(Vp, Fh, "piece-1.ply")[0] is None


def test_a_scan_finer_than_the_default_octree_is_merged_at_the_finer_depth_and_keeps_more_of_its_surface(mesh_path):
    from chrepair import backends
    from chrepair import mesh as M
    from chrepair.io import load_mesh
    from chrepair.merge import DEFAULT_DEPTH, FINE_DEPTH, SMOOTHED_DISTANCE, merge

    # Poisson's surface of the ogre (a repair keeps its own surface, patched where it folds: the test above)
    V, F = load_mesh(mesh_path("ogre.obj"))
    fine = merge([Fragment("ogre.obj", V, F)], exact=False)
    assert fine.info["depth"] == FINE_DEPTH and fine.info["depth_chosen"] == "from the input's spacing"
    # decimated to the default depth's density (a quarter), still a closed 2-manifold crossing itself nowhere
    decimated = fine.info["decimated"]
    assert "kept_because" not in decimated and len(fine.F) == decimated["faces"] <= 1.01 * decimated["faces_before"] / 4
    backends.to_manifold(fine.V, fine.F)
    assert not backends.self_intersecting_mask(fine.V, fine.F).any()
    coarse = merge([Fragment("ogre.obj", V, F)], depth=DEFAULT_DEPTH, exact=False)
    assert coarse.info["depth_chosen"] == "given" and "decimated" not in coarse.info
    # the scan's own samples, measured the same way for both
    P, _, _ = M.sample_surface(V, F, 20000, seed=3)
    diag = M.bbox_diagonal(V)
    moved = [(backends.closest_on_surface(m.V, m.F, P, signed=False)[2] > SMOOTHED_DISTANCE * diag).mean() for m in (fine, coarse)]
    assert moved[0] < 0.06 and moved[1] > 0.10, moved

