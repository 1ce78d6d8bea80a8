"""Print checks and edge counts on crafted meshes whose answers are known."""
import numpy as np
import pytest

from chrepair import mesh as M
from chrepair.check import check_mesh, is_solid

TETRA_V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TETRA_F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])  # outward


def test_tetrahedron_is_a_closed_solid_of_volume_one_sixth():
    assert M.EdgeTable(TETRA_F).counts() == (0, 0, 0)
    r = check_mesh(TETRA_V, TETRA_F)
    assert r.watertight and r.solid and r.printable and r.parts == 1
    assert r.volume == pytest.approx(1 / 6) and r.size == [1.0, 1.0, 1.0] and r.faces == 4
    assert r.self_intersecting_faces == 0 and r.manifold3d_status == "NoError"


def test_one_triangle_has_three_open_edges():
    assert M.EdgeTable([[0, 1, 2]]).counts() == (3, 0, 0)
    r = check_mesh(TETRA_V[:3], [[0, 1, 2]])
    assert r.open_edges == 3 and not r.watertight and not r.solid


def test_a_fin_of_three_faces_on_one_edge_is_one_non_manifold_edge():
    V = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]])
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    open_edges, non_manifold, reversed_faces = M.EdgeTable(F).counts()
    assert (open_edges, non_manifold) == (6, 1)
    assert check_mesh(V, F).non_manifold_edges == 1


def test_one_flipped_face_of_a_tetrahedron_disagrees_with_all_its_neighbours():
    F = TETRA_F.copy()
    F[3] = F[3, ::-1]
    # its three edges are traversed the same way by both faces: all 4 faces touch one
    assert M.EdgeTable(F).counts() == (0, 0, 4)
    r = check_mesh(TETRA_V, F)
    assert r.reversed_facets == 4 and not r.watertight and not r.solid


def test_two_separate_tetrahedra_are_two_parts_and_coincident_vertices_are_welded():
    V = np.concatenate([TETRA_V, TETRA_V + [5.0, 0, 0]])
    F = np.concatenate([TETRA_F, TETRA_F + 4])
    r = check_mesh(V, F)
    assert r.parts == 2 and r.solid and r.volume == pytest.approx(2 / 6)
    # the same tetrahedron with its vertices stored once per face, as STL does
    Vs = TETRA_V[TETRA_F].reshape(-1, 3)
    Fs = np.arange(12).reshape(4, 3)
    r = check_mesh(Vs, Fs)
    assert r.coincident_vertices == 8 and r.watertight and r.parts == 1


def test_interpenetrating_tetrahedra_are_watertight_but_self_intersecting():
    V = np.concatenate([TETRA_V, TETRA_V + [0.3, 0.3, 0.3]])
    F = np.concatenate([TETRA_F, TETRA_F + 4])
    r = check_mesh(V, F)
    assert r.watertight and r.self_intersecting_faces > 0 and not r.printable
    solid, fields = is_solid(V, F)
    assert fields["open_edges"] == 0 and fields["parts"] == 2


def test_edge_table_pairs_faces_across_shared_edges():
    # a square of two triangles and a separate triangle
    F = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6]])
    t = M.EdgeTable(F)
    assert t.face_pairs().tolist() == [[0, 1]]
    assert t.edges().tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [2, 3], [4, 5], [4, 6], [5, 6]]
    idx, labels = M.face_components(F, np.array([True, True, True]))
    assert labels[0] == labels[1] != labels[2]
    idx, labels = M.face_components(F, np.array([True, False, True]))
    assert idx.tolist() == [0, 2] and labels[0] != labels[1]


#: 17 faces of the ogre's scan with its holes capped (the completion benchmark's cut-10): faces 11 and
#: 16 lie in one plane side by side, touching nowhere; MeshLab's test, run in a fresh process, says no
#: face crosses another
_SIDE_BY_SIDE_V = np.array([
    [0.5116999745368958, 25.65999984741211, 1.503999948501587], [0.5152142704676939, 25.630155005263475, 1.4787271687515307],
    [0.526199996471405, 25.65999984741211, 1.625], [0.5448826720410482, 25.616269756349794, 1.5229847611646947],
    [0.5476999878883362, 25.639999389648438, 1.6510000228881836], [0.5482043850498675, 25.614782237188912, 1.5282715305027026],
    [0.5615589257355246, 25.610000610351562, 1.5475665588148757], [0.5979999899864197, 25.65999984741211, 1.5440000295639038],
    [0.6033999919891357, 25.639999389648438, 1.5379999876022339], [0.6046645071699505, 25.639999389648438, 1.5355714452076528],
    [0.6082000136375427, 25.65999984741211, 1.524999976158142], [0.6116161599631332, 25.653366389283903, 1.5196933203608203],
    [0.6165000200271606, 25.690000534057617, 1.4639999866485596], [0.6166816315370325, 25.659730842498494, 1.5136421018281556],
    [0.6202991261289302, 25.66487863296124, 1.5093882462458637]])
_SIDE_BY_SIDE_F = np.array([[14, 13, 10], [11, 10, 13], [11, 9, 10], [10, 9, 8], [10, 8, 7], [1, 5, 3], [1, 0, 4], [1, 4, 5], [5, 4, 6],
                            [0, 2, 4], [1, 3, 12], [3, 5, 13], [5, 6, 13], [3, 13, 12], [11, 13, 6], [12, 13, 14], [11, 6, 9]])


def test_meshlabs_crossing_test_gives_a_fresh_processs_answer_however_many_repairs_ran_before():
    # MeshLab's hole closing and coherent orientation each take a face flag bit from a counter of the
    # whole process and keep it; run here, two of chrepair's repairs used the counter up, and the
    # crossing test then took these two faces side by side for a crossing (the ogre's cut-10 merged
    # with 19 more crossing faces in a benchmark's process than alone, and mirrored about another plane)
    import trimesh

    from chrepair import backends

    assert not backends.self_intersecting_mask(_SIDE_BY_SIDE_V, _SIDE_BY_SIDE_F).any()
    sphere = trimesh.creation.icosphere(subdivisions=2)
    for _ in range(6):
        V, F = backends.meshlab_repair_manifold(sphere.vertices, sphere.faces[4:])  # a hole closed, the faces oriented
        assert len(M.open_half_edges(F)) == 0 and M.signed_volume(V, F) > 0
    assert not backends.self_intersecting_mask(_SIDE_BY_SIDE_V, _SIDE_BY_SIDE_F).any()
