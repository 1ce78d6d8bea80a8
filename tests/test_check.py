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
