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


def test_chrepairs_repairs_leave_meshlabs_crossing_test_as_in_a_fresh_process():
    # MeshLab's hole closing and coherent orientation each take a face flag bit from a counter of the
    # whole process and keep it; run here, two of chrepair's repairs used the counter up, and the
    # crossing test then took two faces side by side for a crossing (the ogre's cut-10 merged with
    # 19 more crossing faces in a benchmark's process than alone, and mirrored about another plane)
    import trimesh

    from chrepair import backends

    assert backends.crossing_test_is_fresh()
    sphere = trimesh.creation.icosphere(subdivisions=2)
    for _ in range(6):
        V, F = backends.meshlab_repair_manifold(sphere.vertices, sphere.faces[4:])  # a hole closed, the faces oriented
        assert len(M.open_half_edges(F)) == 0 and M.signed_volume(V, F) > 0
    assert backends.crossing_test_is_fresh()
    # a filter failing in MeshLab's process is one of the errors the merge's callers fall back on with the reason
    assert backends.MeshLabError in backends.meshlab_errors()


def test_a_process_whose_meshlab_spent_its_flag_bits_still_gets_a_fresh_processs_crossing_test():
    # a program that ran MeshLab's hole closing itself before calling chrepair (in a process of its own here,
    # so that this one keeps its bits): the test then runs in MeshLab's own process, with the same answer
    import subprocess
    import sys

    code = """
import numpy as np, trimesh
from chrepair import backends, mesh as M
a, b = trimesh.creation.box(), trimesh.creation.box()
b.apply_translation([0.5, 0.5, 0.5])
V, F = M.concatenate([(a.vertices, a.faces), (b.vertices, b.faces)])
fresh = backends.self_intersecting_mask(V, F)
for _ in range(6):
    backends.to_pymeshlab(a.vertices, a.faces[2:]).meshing_close_holes()
assert not backends.crossing_test_is_fresh()
assert not backends.self_intersecting_mask(backends.CANARY_V, backends.CANARY_F).any()
assert fresh.sum() > 0 and np.array_equal(backends.self_intersecting_mask(V, F), fresh)
print("ok")
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stderr[-2000:]
