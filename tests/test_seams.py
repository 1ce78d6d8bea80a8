import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from chrepair import backends
from chrepair import mesh as M
from chrepair.io import load_mesh
from chrepair.seams import ISLAND_FACES, ISLAND_SPAN, REFILL_MAX_MOVE, clean_seams, cut_islands, rim_pinches, widened_cut


def _crossing_boxes():
    """Two closed boxes that pass through each other, as one mesh: faces of each cross faces of the other."""
    a = trimesh.creation.box(extents=(2.0, 2.0, 2.0)).subdivide().subdivide()
    b = trimesh.creation.box(extents=(1.0, 1.0, 3.0)).subdivide().subdivide()
    b.vertices += [0.6, 0.3, 0.2]
    V = np.vstack([a.vertices, b.vertices])
    F = np.vstack([a.faces, b.faces + len(a.vertices)])
    return V, F, (np.asarray(a.vertices), np.asarray(a.faces))


def test_crossings_the_input_already_has_are_left_alone_and_counted_apart():
    V, F, _ = _crossing_boxes()
    crossing = int(backends.self_intersecting_mask(V, F).sum())
    assert crossing > 0
    V2, F2, report = clean_seams(V, F, 4.0, original=(V, F))
    assert report.rounds == 0 and report.crossing_before == report.crossing_after == crossing
    assert report.inherited == crossing and report.original_crossing == crossing
    # cutting the crossing faces out and filling the holes would reshape the boxes (15 % of the
    # diagonal): not kept
    assert report.refill_steps == 0 and report.refilled_crossing == 0
    assert len(F2) == len(F) and np.allclose(np.sort(V2, axis=0), np.sort(V, axis=0))


def test_a_scans_own_fold_is_cut_out_and_filled_so_the_replica_can_be_printed(mesh_path):
    # the shared cow crosses itself along its middle (82 faces, 1.8 % of its surface): a fold no
    # remeshing held near the surface undoes; cut out and filled, the mesh is a closed 2-manifold
    # crossing itself nowhere, and all but a sliver of its surface stays where it was
    V, F = load_mesh(mesh_path("cow.obj"))
    V, F = M.weld(V, F)
    diag = M.bbox_diagonal(V)
    crossing = int(backends.self_intersecting_mask(V, F).sum())
    assert crossing == 82
    V2, F2, report = clean_seams(V, F, diag, original=(V, F))
    assert report.refilled_crossing == report.refilled_inherited == crossing and report.refill_steps >= 1
    assert report.crossing_after == 0 and report.inherited == 0
    assert M.EdgeTable(F2).counts() == (0, 0, 0) and not backends.self_intersecting_mask(V2, F2).any()
    assert 0 < report.refill_moved <= REFILL_MAX_MOVE
    assert abs(M.signed_volume(V2, F2) / M.signed_volume(V, F) - 1) < 2e-3
    P, _, _ = M.sample_surface(V2, F2, 20000)
    assert np.mean(backends.closest_on_surface(V, F, P, signed=False)[2] > 0.0025 * diag) < 0.01
    # the filling runs in a fresh process: the same input gives the same mesh
    V3, F3, _ = clean_seams(V, F, diag, original=(V, F))
    assert np.array_equal(V3, V2) and np.array_equal(F3, F2)


def test_crossings_the_input_does_not_have_are_seams_and_remeshed(monkeypatch):
    import chrepair.seams as seams

    # the remeshing rounds only: the refill after them (12 s of steps on these boxes, none kept) is the other tests'
    monkeypatch.setattr(seams, "REFILL_RINGS", ())
    V, F, box_a = _crossing_boxes()
    _, _, report = clean_seams(V, F, 4.0, original=box_a)  # the input: box a alone, which crosses nothing
    assert report.original_crossing == 0 and report.inherited == 0
    assert report.rounds >= 1 and report.crossing_before > 0


@pytest.mark.parametrize("shape", ["cow", "boxes"])
def test_the_originals_crossings_tested_near_the_faces_asked_about_equal_the_whole_test(mesh_path, shape):
    # a fast path equal to the brute-force one: which faces of the original cross it, tested only near
    # the points asked about, against the whole test; asked about the crossing faces' centroids (moved
    # by half and by twice INHERITED_DISTANCE too) and a few hundred others
    from chrepair.seams import INHERITED_DISTANCE, _OriginalCrossings, crossing_of_faces

    V, F = M.weld(*load_mesh(mesh_path("cow.obj"))) if shape == "cow" else _crossing_boxes()[:2]
    diag = M.bbox_diagonal(V)
    whole = backends.self_intersecting_mask(V, F)
    assert 0 < whole.sum() < len(F)
    rng = np.random.default_rng(0)
    asked = np.union1d(np.flatnonzero(whole), rng.choice(len(F), min(300, len(F) // 2), replace=False))
    C = V[F].mean(axis=1)
    step = rng.normal(size=(len(asked), 3))
    step *= INHERITED_DISTANCE * diag / np.linalg.norm(step, axis=1)[:, None]
    points = np.vstack([C[asked], C[asked] + 0.5 * step, C[asked] + 2.0 * step])
    expected = np.isfinite(cKDTree(C[whole]).query(points, distance_upper_bound=INHERITED_DISTANCE * diag)[0])
    originals = _OriginalCrossings(V, F, diag)
    assert np.array_equal(originals.near_crossing(points), expected)
    assert expected[: 2 * len(asked)].sum() >= 2 * whole.sum() and not expected[2 * len(asked):].all()
    if shape == "cow":
        assert originals.known.sum() < 0.2 * len(F)  # the test ran near the points asked about only
    assert originals.count() == whole.sum()
    faces = np.sort(rng.choice(len(F), len(F) // 3, replace=False))
    assert np.array_equal(crossing_of_faces(V, F, faces), whole[faces])


def test_a_refill_that_does_not_finish_in_time_is_stopped_and_reported(mesh_path, monkeypatch):
    # MeshLab's hole filling can loop without end on some rims (the horse's broken half): the step's
    # process is killed after its time, the mesh is left as it was and the report says so
    import chrepair.seams as seams

    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    mask = backends.self_intersecting_mask(V, F)
    assert backends.refill_faces(V, F, mask, 0, cpu_seconds=1e-3) is None
    monkeypatch.setattr(seams, "REFILL_TIMEOUT", 1e-3)
    V2, F2, report = clean_seams(V, F, M.bbox_diagonal(V), original=(V, F))
    assert report.refill_timed_out and report.refill_steps == 0 and report.crossing_after == 82
    assert len(F2) == len(F)


def test_a_refill_steps_limit_counts_processor_time_not_the_clock(mesh_path):
    # on a machine busy with other work, a step that needs less processor time than its limit
    # finishes, however long it takes on the clock: printability must not depend on the load
    import os
    import subprocess
    import sys
    import time

    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    mask = backends.self_intersecting_mask(V, F)
    t0 = time.perf_counter()
    alone = backends.refill_faces(V, F, mask, 0)
    # alone, the step's one thread runs on an idle core: its processor time is at most its time on the clock
    limit = 1.5 * (time.perf_counter() - t0)
    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(8 * (os.cpu_count() or 1))]
    try:
        t0 = time.perf_counter()
        loaded = backends.refill_faces(V, F, mask, 0, cpu_seconds=limit)
        wall = time.perf_counter() - t0
    finally:
        for p in busy:
            p.kill()
            p.wait()
    assert wall > limit, (wall, limit)  # the clock passed the limit: a limit on it would have stopped the step
    assert loaded is not None and np.array_equal(loaded[0], alone[0]) and np.array_equal(loaded[1], alone[1])


@pytest.mark.parametrize("prevented", [False, True])
def test_the_refill_fills_only_the_cut_out_holes_and_keeps_the_rest_of_the_mesh_as_it_was(mesh_path, prevented):
    # the filling runs on a patch around the cut-out faces; put back, the mesh is the input
    # without those faces, in order, and the new faces after them, closed (with MeshLab's
    # "prevent self-intersections" first too, what it leaves open filled in a second pass)
    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    mask = backends.self_intersecting_mask(V, F)
    V2, F2 = backends.refill_faces(V, F, mask, 1, prevented=prevented)
    cut = M.grown_faces(F, len(V), mask, 1)
    kept = F[~cut]
    assert np.array_equal(V2[F2[: len(kept)]], V[kept])
    assert M.EdgeTable(F2).counts() == (0, 0, 0) and len(F2) > len(kept)
    # the new faces lie where the cut-out ones were
    new = V2[F2[len(kept):]].mean(axis=1)
    assert cKDTree(V[F[cut]].mean(axis=1)).query(new)[0].max() < 0.02 * M.bbox_diagonal(V)


def test_faces_grown_by_rings_are_those_meshlabs_selection_dilation_selects(mesh_path):
    # the seam cleaning sizes a remeshing round in numpy (REMESH_MAX_FACES) before MeshLab's process
    # grows the same selection: both must select the same faces
    import pymeshlab

    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    C = V[F].mean(axis=1)
    mask = backends.self_intersecting_mask(V, F) | (np.linalg.norm(C - C[100], axis=1) < 0.02 * M.bbox_diagonal(V))
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=V, face_matrix=F.astype(np.int32), f_scalar_array=mask.astype(np.float64)))
    ms.compute_selection_by_scalar_per_face(minq=0.5, maxq=1.5)
    sizes = []
    for rings in range(1, 5):
        ms.apply_selection_dilatation()
        grown = M.grown_faces(F, len(V), mask, rings)
        assert np.array_equal(grown, ms.current_mesh().face_selection_array())
        sizes.append(int(grown.sum()))
    assert mask.sum() < sizes[0] < sizes[1] < sizes[2] < sizes[3] < len(F)


def test_a_remeshing_round_that_would_remesh_too_many_faces_is_not_tried(monkeypatch):
    import chrepair.seams as seams

    V, F, box_a = _crossing_boxes()
    Vw, Fw = M.weld(V, F)
    seam = backends.self_intersecting_mask(Vw, Fw)
    # the first round remeshes the seams and 3 rings around them; with the limit just below that,
    # no round is tried (the later ones are wider still) and the crossings stay, reported
    monkeypatch.setattr(seams, "REMESH_MAX_FACES", int(M.grown_faces(Fw, len(Vw), seam, 3).sum()) - 1)
    monkeypatch.setattr(seams, "REFILL_RINGS", ())  # the rounds only (the refill after them is the other tests')
    calls = []
    monkeypatch.setattr(backends, "remesh_faces", lambda *a, **k: calls.append(a[3]))
    _, F2, report = clean_seams(V, F, 4.0, original=box_a)
    assert calls == [] and report.rounds == 0 and report.rounds_too_wide == len(seams.ROUNDS)
    assert report.crossing_before == report.crossing_after == int(seam.sum()) > 0 and report.inherited == 0
    assert len(F2) == len(Fw)


def test_a_refill_step_not_kept_is_not_repeated_on_the_same_mesh(monkeypatch):
    # the two boxes' crossings cut out and filled would reshape them (15 % of the diagonal): no step is
    # kept, so each number of rings in REFILL_RINGS is tried once with each filling (REFILL_FILLINGS);
    # the same step again would give the same mesh (MeshLab's process is deterministic)
    import chrepair.seams as seams

    V, F, _ = _crossing_boxes()
    Vw, Fw = M.weld(V, F)
    mask = backends.self_intersecting_mask(Vw, Fw)
    first, again = backends.refill_faces(Vw, Fw, mask, 1), backends.refill_faces(Vw, Fw, mask, 1)
    assert np.array_equal(first[0], again[0]) and np.array_equal(first[1], again[1])
    calls, refill = [], backends.refill_faces
    monkeypatch.setattr(backends, "refill_faces",
                        lambda V, F, m, rings, **k: calls.append((rings, k["prevented"], np.array_equal(m, mask))) or refill(V, F, m, rings, **k))
    _, _, report = clean_seams(V, F, 4.0, original=(V, F))
    assert report.refill_steps == 0 and report.crossing_after == int(mask.sum())
    # the steps' fillings of the crossing faces; the others are the same steps' cuts with the pieces they left apart
    assert seams.REFILL_FILLINGS == ("plain", "prevented")
    steps = [(rings, prevented) for prevented in (False, True) for rings in sorted(set(seams.REFILL_RINGS))]
    assert [(rings, prevented) for rings, prevented, of_crossing in calls if of_crossing] == steps
    assert all(rings == 0 for rings, _, of_crossing in calls if not of_crossing)


def test_a_face_a_cut_leaves_alone_is_cut_out_with_it_so_the_filling_closes_the_hole():
    # faces around one face of a sphere cut out: the face left alone between them keeps a rim of
    # three edges that MeshLab's filling does not close (a piece apart, open); cut out with them,
    # the hole closes into one closed 2-manifold, the sphere's volume kept
    s = trimesh.creation.icosphere(subdivisions=3)
    V, F = np.asarray(s.vertices), np.asarray(s.faces)
    one = np.arange(len(F)) == 0
    around = M.grown_faces(F, len(V), one, 1) & ~one
    V1, F1 = M.weld(*backends.refill_faces(V, F, around, 0))
    assert M.EdgeTable(F1).counts()[0] == 3 and M.part_count(F1, len(V1)) == 2
    assert np.array_equal(cut_islands(V, F, around, M.bbox_diagonal(V)), one) and not around[0]
    V2, F2 = M.weld(*backends.refill_faces(V, F, around | one, 0))
    assert M.EdgeTable(F2).counts() == (0, 0, 0) and M.part_count(F2, len(V2)) == 1
    assert abs(M.signed_volume(V2, F2) / M.signed_volume(V, F) - 1) < 1e-2
    # a small part apart that the cut does not touch stays, and so do pieces of 25 faces or more
    far = trimesh.creation.icosphere(subdivisions=0).apply_translation((5.0, 0, 0))
    Vb, Fb = M.concatenate([(V, F), (far.vertices, far.faces)])
    ring = np.zeros(len(Fb), bool)
    ring[: len(F)] = M.grown_faces(F, len(V), M.grown_faces(F, len(V), one, 3), 1) & ~M.grown_faces(F, len(V), one, 3)
    kept_inside = int(M.grown_faces(F, len(V), one, 3).sum())
    assert kept_inside >= ISLAND_FACES and len(far.faces) < ISLAND_FACES
    assert not cut_islands(Vb, Fb, ring, M.bbox_diagonal(Vb)).any()


def test_a_refill_step_whose_filling_stays_open_is_filled_again_without_the_piece_left_apart():
    # the refill given the faces around one face of a sphere as its crossing faces: the first
    # filling leaves the lone face's rim open; the step is filled again with it cut out too, and kept
    import chrepair.seams as seams

    s = trimesh.creation.icosphere(subdivisions=3)
    V, F = np.asarray(s.vertices), np.asarray(s.faces)
    one = np.arange(len(F)) == 0
    around = M.grown_faces(F, len(V), one, 1) & ~one
    failed = []
    V2, F2, crossing, _, info = seams._refilled(V, F, around, around, 2.0, lambda V, F, c: c, failed)
    assert info["refill_steps"] == 1 and info["refill_rings"] == 0 and info["refill_island_faces"] == 1
    assert not crossing.any() and not failed
    assert M.EdgeTable(F2).counts() == (0, 0, 0) and M.part_count(F2, len(V2)) == 1 and not backends.self_intersecting_mask(V2, F2).any()


def test_a_step_meshlab_fails_on_is_counted_with_its_reason_and_not_kept():
    # two crossing boxes and a third sharing an edge with one of them: the welded edge has four faces,
    # which MeshLab's hole filling refuses; the crossings must stay reported, not raise or vanish
    a = trimesh.creation.box()
    b = trimesh.creation.box().apply_translation((0.5, 0.5, 0.5))
    c = trimesh.creation.box().apply_translation((-1.0, -1.0, 0.0))
    m = trimesh.util.concatenate([a, b, c])
    assert M.EdgeTable(M.weld(m.vertices, m.faces)[1]).counts()[1] > 0  # a non-manifold edge
    V, F, report = clean_seams(m.vertices, m.faces, 3.0)
    assert report.meshlab_failed > 0 and "meshing_close_holes" in report.meshlab_reason
    assert report.crossing_after == report.crossing_before > 0 and report.refill_steps == 0
    assert len(F) == len(m.faces)  # nothing of it kept


def test_the_remeshing_given_only_the_selections_neighbourhood_remeshes_as_on_the_whole_mesh(mesh_path, tmp_path):
    # a fast path equal to the brute-force one: MeshLab's remeshing of a few faces of the cow, run on
    # the faces around them (chrepair._remesh_process.REMESH_PATCH_RINGS), against the same filter on
    # the whole mesh, in a fresh process as the repair's own runs (MeshLab's state in this process
    # depends on the tests before)
    import io
    import subprocess
    import sys

    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    diag = M.bbox_diagonal(V)
    C = V[F].mean(axis=1)
    mask = np.linalg.norm(C - C[100], axis=1) < 0.03 * diag
    edges = M.edges_unique(F)
    target = 0.5 * float(np.median(np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)))
    V2, F2 = backends.remesh_faces(V, F, mask, 3, target, 1e-4 * diag)
    whole_mesh = (
        "import io, sys\nimport numpy as np\nimport pymeshlab\n"
        "a = np.load(io.BytesIO(sys.stdin.buffer.read()))\n"
        "ms = pymeshlab.MeshSet()\n"
        "ms.add_mesh(pymeshlab.Mesh(vertex_matrix=a['V'], face_matrix=a['F'].astype(np.int32), f_scalar_array=a['mask'].astype(np.float64)))\n"
        "ms.compute_selection_by_scalar_per_face(minq=0.5, maxq=1.5)\n"
        "for _ in range(3):\n    ms.apply_selection_dilatation()\n"
        "ms.meshing_isotropic_explicit_remeshing(iterations=5, selectedonly=True, targetlen=pymeshlab.PureValue(float(a['target'])), "
        "featuredeg=60.0, maxsurfdist=pymeshlab.PureValue(float(a['maxsurfdist'])))\n"
        "np.savez(sys.argv[1], V=ms.current_mesh().vertex_matrix(), F=ms.current_mesh().face_matrix())\n"
    )
    buf = io.BytesIO()
    np.savez(buf, V=V, F=F, mask=mask, target=target, maxsurfdist=1e-4 * diag)
    subprocess.run([sys.executable, "-c", whole_mesh, str(tmp_path / "whole.npz")], input=buf.getvalue(), capture_output=True, check=True)
    result = np.load(tmp_path / "whole.npz")
    Vr, Fr = M.weld(result["V"], result["F"])
    V2, F2 = M.weld(V2, F2)
    assert len(F2) == len(Fr) > len(F) and M.EdgeTable(F2).counts() == (0, 0, 0)
    assert V2.shape == Vr.shape and np.abs(V2 - Vr).max() < 1e-12 * diag
    assert {tuple(sorted(f)) for f in F2.tolist()} == {tuple(sorted(f)) for f in Fr.tolist()}
    # the faces beyond the patch are the mesh's own
    far = np.linalg.norm(C - C[100], axis=1) > 0.2 * diag
    kept = {tuple(sorted(map(tuple, V[f]))) for f in F[far]}
    assert kept <= {tuple(sorted(map(tuple, V2[f]))) for f in F2}


def test_the_crossing_test_near_a_change_equals_the_test_of_the_whole_mesh(mesh_path, monkeypatch):
    # a fast path equal to the brute-force one, on changes the seam cleaning makes: the cow's fold (82
    # crossing faces) cut out and filled; a patch far from the fold remeshed, the fold's answers carried
    # over; some crossing faces of two boxes through each other remeshed, the new faces crossing the others
    from chrepair.seams import crossing_after_change

    V, F = M.weld(load_mesh(mesh_path("cow.obj"))[0].astype(np.float32).astype(np.float64), load_mesh(mesh_path("cow.obj"))[1])
    diag = M.bbox_diagonal(V)
    crossing = backends.self_intersecting_mask(V, F)
    C = V[F].mean(axis=1)
    patch = np.linalg.norm(C - C[100], axis=1) < 0.03 * diag
    assert crossing.sum() == 82 and not (patch & crossing).any()
    edges = M.edges_unique(F)
    target = 0.5 * float(np.median(np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)))
    a = trimesh.creation.box(extents=(2.0, 2.0, 2.0)).subdivide_to_size(0.1)
    b = trimesh.creation.box(extents=(1.0, 1.0, 3.0)).subdivide_to_size(0.1).apply_translation([0.6, 0.3, 0.2])
    Vb, Fb = M.concatenate([(a.vertices, a.faces), (b.vertices, b.faces)])
    Vb, Fb = M.weld(Vb.astype(np.float32).astype(np.float64), Fb)
    crossing_b = backends.self_intersecting_mask(Vb, Fb)
    Cb = Vb[Fb].mean(axis=1)
    some_b = crossing_b & (np.linalg.norm(Cb - Cb[np.flatnonzero(crossing_b)[0]], axis=1) < 0.3)
    cases = [((V, F, crossing), backends.refill_faces(V, F, crossing, 1)),
             ((V, F, crossing), backends.remesh_faces(V, F, patch, 3, target, 1e-4 * diag)),
             ((Vb, Fb, crossing_b), backends.remesh_faces(Vb, Fb, some_b, 0, 0.05, 1e-3))]
    tested = []
    whole_test = backends.self_intersecting_mask
    monkeypatch.setattr(backends, "self_intersecting_mask", lambda V, F: tested.append(len(F)) or whole_test(V, F))
    answers = []
    for (V0, F0, crossing0), (V2, F2) in cases:
        V2, F2 = M.weld(V2.astype(np.float32).astype(np.float64), F2)
        tested.clear()
        fast = crossing_after_change(V0, F0, crossing0, V2, F2)
        assert len(tested) == 1 and tested[0] < 0.5 * len(F2)  # a submesh was tested, not the whole mesh
        whole = whole_test(V2, F2)
        assert np.array_equal(fast, whole)
        answers.append(int(whole.sum()))
    assert answers[0] < 82 and answers[1] == 82 and answers[2] > 0


def test_a_meshlab_process_whose_output_is_not_its_result_is_a_meshlab_failure():
    # a process that finished but printed something else, or nothing: a MeshLabError (a failed round or
    # step, counted in the report), not a traceback from reading it
    import io
    import subprocess
    import sys

    import pytest

    for code in ("print('a message of MeshLab')", "pass", "import sys; sys.stdout.buffer.write(b'PK' + bytes(40))"):
        proc = subprocess.run([sys.executable, "-c", code], capture_output=True)
        assert proc.returncode == 0
        with pytest.raises(backends.MeshLabError, match="could not be read"):
            backends._process_result("remeshing", proc, ("V", "F"))
    # the process's own output stays readable when MeshLab prints: its result has a descriptor of its own
    V, F = M.weld(trimesh.creation.box().vertices, trimesh.creation.box().faces)
    code = ("import chrepair._remesh_process as r\nreal = r.crossing_mask\n"
            "def noisy(V, F):\n    print('noise from MeshLab', flush=True); return real(V, F)\n"
            "r.crossing_mask = noisy\nr.main()")
    buf = io.BytesIO()
    np.savez(buf, V=V, F=F, crossing=np.array([1]))
    proc = subprocess.run([sys.executable, "-c", code], input=buf.getvalue(), capture_output=True)
    assert proc.returncode == 0 and b"noise from MeshLab" in proc.stderr
    assert not backends._process_result("self-intersection test", proc, ("mask",))[0].any()


def _random_cut(F, share, seed):
    # faces cut at random, grown by a ring here and there: many small pieces apart, many rims that meet
    rng = np.random.default_rng(seed)
    cut = rng.random(len(F)) < share
    return cut | (M.grown_faces(F, int(F.max()) + 1, cut & (rng.random(len(F)) < 0.3), 1))


def test_the_pieces_a_cut_leaves_apart_are_those_a_brute_force_count_finds(mesh_path):
    # a fast path equal to the brute-force one: every edge-connected piece of the faces kept, one by
    # one, with its faces and its bounding box; the second cut is measured against a diagonal 30
    # times the cow's, so that pieces of 25 faces and more are small enough by their span
    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    for seed, share, scale in ((0, 0.2, 1.0), (1, 0.35, 30.0)):
        diag = scale * M.bbox_diagonal(V)
        cut = _random_cut(F, share, seed)
        beside = np.zeros(len(V), bool)
        beside[F[cut].ravel()] = True
        idx, labels = M.face_components(F, ~cut)
        expected = np.zeros(len(F), bool)
        by_span = 0
        for label in np.unique(labels):
            piece = idx[labels == label]
            corners = V[F[piece].ravel()]
            narrow = np.linalg.norm(corners.max(0) - corners.min(0)) < ISLAND_SPAN * diag
            if (len(piece) < ISLAND_FACES or narrow) and beside[F[piece]].any():
                expected[piece] = True
                by_span += len(piece) >= ISLAND_FACES
        assert expected.sum() > 100 and np.array_equal(cut_islands(V, F, cut, diag), expected)
        assert by_span > 0 if scale > 1 else by_span == 0


def test_the_vertices_where_holes_meet_are_those_with_two_open_half_edges_leaving_them(mesh_path):
    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    for seed in (0, 1):
        cut = _random_cut(F, 0.2, seed)
        starts = M.open_half_edges(F[~cut])[:, 0]
        expected = np.bincount(starts, minlength=len(V)) > 1
        assert expected.sum() > 100 and np.array_equal(rim_pinches(F, len(V), cut), expected)


def test_a_widened_cut_leaves_holes_with_simple_rims_that_the_filling_closes_into_one_closed_manifold(mesh_path):
    # scattered faces of the cow cut out: holes that meet at vertices and pieces between them, which
    # MeshLab's filling leaves open and with edges of more than two faces; widened, no two holes
    # meet, nothing is apart, and the filling closes it into one closed 2-manifold
    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    diag = M.bbox_diagonal(V)
    rng = np.random.default_rng(0)
    centre = V[F[rng.integers(len(F))]].mean(axis=0)
    near = np.linalg.norm(V[F].mean(axis=1) - centre, axis=1) < 0.04 * diag
    cut = near & (rng.random(len(F)) < 0.3)
    assert rim_pinches(F, len(V), cut).any() and cut_islands(V, F, cut, diag).any()
    V1, F1 = M.weld(*backends.refill_faces(V, F, cut, 0))
    assert M.EdgeTable(F1).counts()[:2] != (0, 0)
    wider, island_faces, pinch_faces = widened_cut(V, F, cut, diag)
    assert (wider >= cut).all() and int(wider.sum()) == int(cut.sum()) + island_faces + pinch_faces
    assert not rim_pinches(F, len(V), wider).any() and not cut_islands(V, F, wider, diag).any()
    assert not wider[~M.grown_faces(F, len(V), cut, 3)].any()  # widened near the cut only
    V2, F2 = M.weld(*backends.refill_faces(V, F, wider, 0))
    assert M.EdgeTable(F2).counts() == (0, 0, 0) and M.part_count(F2, len(V2)) == 1
    assert abs(M.signed_volume(V2, F2) / M.signed_volume(V, F) - 1) < 1e-2


def test_faces_the_plain_filling_leaves_crossing_on_a_noisy_scan_are_filled_again_with_crossings_prevented(mesh_path):
    # the cow refined once and displaced along its normals, as a noisy scan: the seams' rounds and the
    # plain filling's steps leave faces crossing (the prevented filling runs only then), and MeshLab's
    # filling with "prevent self-intersections", what it leaves open filled plainly, leaves none
    V, F = M.weld(*load_mesh(mesh_path("cow.obj")))
    V, F = trimesh.remesh.subdivide_loop(V, F)
    rng = np.random.default_rng(0)
    V = V + M.vertex_normals(V, F) * rng.normal(0.0, 2e-3 * M.bbox_diagonal(V), size=(len(V), 1))
    V, F = M.weld(V.astype(np.float32).astype(np.float64), F)
    V2, F2, report = clean_seams(V, F, M.bbox_diagonal(V))
    assert report.crossing_before > 200 and report.refill_prevented_steps >= 1
    assert report.crossing_after == 0 and not backends.self_intersecting_mask(V2, F2).any()
    assert M.EdgeTable(F2).counts() == (0, 0, 0) and M.part_count(F2, len(V2)) == 1
    assert report.refill_moved <= REFILL_MAX_MOVE
    assert abs(M.signed_volume(V2, F2) / M.signed_volume(V, F) - 1) < 1e-2
