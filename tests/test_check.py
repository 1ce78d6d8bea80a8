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


def _orient(a, b, c, d):
    """The sign of det[b - a, c - a, d - a], exactly (coordinates as Fractions)."""
    u, v, w = ([q[i] - a[i] for i in range(3)] for q in (b, c, d))
    det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])
    return (det > 0) - (det < 0)


def _triangles_cross(T, U):
    """Whether an edge of either triangle meets the other, in exact arithmetic (None: an edge in the other's plane)."""
    seen = []
    for X, Y in ((T, U), (U, T)):
        for i in range(3):
            p, q = X[i], X[(i + 1) % 3]
            s1, s2 = _orient(*Y, p), _orient(*Y, q)
            if s1 == s2 == 0:
                seen.append(None)
            elif s1 == s2:
                seen.append(False)
            else:
                t = [_orient(p, q, Y[j], Y[(j + 1) % 3]) for j in range(3)]
                seen.append(all(x >= 0 for x in t) or all(x <= 0 for x in t))
    return True if True in seen else None if None in seen else False


def test_meshlabs_crossing_test_agrees_with_exact_arithmetic_on_the_samples_replica(sample_run):
    # open3d's test (double precision, with a tolerance) flags face pairs of the replica that MeshLab's
    # passes; decided exactly, none of them crosses (the same on the armadillo's and max-planck's
    # fragment replicas: docs/benchmarks.md, "Which crossing test is right")
    from fractions import Fraction

    import open3d as o3d
    import trimesh

    from chrepair import backends
    from chrepair.io import load_mesh

    out, _ = sample_run
    V, F = M.weld(*load_mesh(out / "replica.stl"))
    pairs = np.asarray(o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V), o3d.utility.Vector3iVector(F)).get_self_intersecting_triangles())
    exact = lambda f: [[Fraction(float(x)) for x in V[k]] for k in F[f]]  # noqa: E731
    assert len(pairs) > 0   # measured 6: near misses the tolerance takes for crossings
    assert [_triangles_cross(exact(a), exact(b)) for a, b in pairs] == [False] * len(pairs)
    assert not backends.self_intersecting_mask(V, F).any()
    # the exact test itself: two boxes through each other cross at every pair open3d names
    box = trimesh.creation.box()
    Vb, Fb = M.concatenate([(box.vertices, box.faces), (box.vertices + [0.5, 0.3, 0.2], box.faces)])
    pairs = np.asarray(o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(Vb), o3d.utility.Vector3iVector(Fb)).get_self_intersecting_triangles())
    exact = lambda f: [[Fraction(float(x)) for x in Vb[k]] for k in Fb[f]]  # noqa: E731
    assert len(pairs) > 10 and all(_triangles_cross(exact(a), exact(b)) is True for a, b in pairs)
