"""Mesh operations against answers known by construction."""
import numpy as np
import trimesh

from chrepair import mesh as M
from chrepair.io import load_mesh


def test_faces_wound_at_random_are_turned_coherent_and_closed_parts_outwards(mesh_path):
    rng = np.random.default_rng(4)
    # an open scan (the ogre): the winding most faces had is kept
    V, F = load_mesh(mesh_path("ogre.obj"))
    assert M.EdgeTable(F).counts()[2] == 0
    G = F.copy()
    flip = rng.random(len(F)) < 0.4
    G[flip] = G[flip][:, ::-1]
    G2, turned = M.coherent_winding(V, G)
    assert np.array_equal(G2, F) and np.array_equal(turned, flip)
    # two closed parts: one wound inwards as a whole, the other with a few faces turned; each comes out outwards
    a, b = trimesh.creation.icosphere(2), trimesh.creation.box().apply_translation((3.0, 0.0, 0.0))
    Va, Fa = np.vstack([a.vertices, b.vertices]), np.vstack([a.faces[:, ::-1], b.faces + len(a.vertices)])
    Fa[len(a.faces):len(a.faces) + 3] = Fa[len(a.faces):len(a.faces) + 3, ::-1]
    Fb, turned = M.coherent_winding(Va, Fa)
    assert M.EdgeTable(Fb).counts() == (0, 0, 0) and turned.sum() == len(a.faces) + 3
    labels = M.component_labels(Fb, len(Va))[Fb[:, 0]]
    assert all(M.signed_volume(Va, Fb[labels == k]) > 0 for k in np.unique(labels))
    # a coherent mesh is returned as given, even wound inwards (wound_outwards is the caller's)
    inward = a.faces[:, ::-1]
    assert np.array_equal(M.coherent_winding(a.vertices, inward)[0], inward)


def test_boundary_loops_run_each_rim_as_its_faces_run_their_open_edges():
    import trimesh

    sphere = trimesh.creation.icosphere(3)
    up, down = sphere.triangles_center[:, 2] > 0.7, sphere.triangles_center[:, 2] < -0.7
    F = sphere.faces[~(up | down)]
    loops = M.boundary_loops(F)
    assert len(loops) == 2
    half = {tuple(h) for h in F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2).tolist()}
    for loop in loops:
        assert all((a, b) in half and (b, a) not in half for a, b in zip(loop, np.roll(loop, -1)))
    assert sum(len(loop) for loop in loops) == M.EdgeTable(F).counts()[0]
    assert sorted(np.sign(sphere.vertices[loop, 2]).mean() for loop in loops) == [-1.0, 1.0]  # one rim at each pole
    assert M.boundary_loops(sphere.faces) == []
    # two triangles touching at one vertex: two rims through it, no single loop
    assert M.boundary_loops(np.array([[0, 1, 2], [0, 3, 4]])) is None
