"""Fracture faces on fragments whose break surfaces are known."""
import numpy as np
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
    assert masks[1] is None  # nothing to drop from a point cloud
    x = left[0][left[1]].mean(axis=1)[:, 0]
    assert masks[0][np.abs(x) < 1e-9].all() and not masks[0][x < -0.2].any()
