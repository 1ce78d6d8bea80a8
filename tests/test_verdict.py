"""Each refusal rule, end to end, and the rule that nothing is invented on a complete mesh."""
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from chrepair import damage
from chrepair import mesh as M
from chrepair.io import load_mesh
from chrepair.repair import RepairOptions, RepairRefused, repair
from chrepair.verdict import Thresholds, added_parts, alignment_reasons, passes_as_broken, plane_reasons, rival_reasons, separate_objects


def _refused(inputs, out, options=None):
    with pytest.raises(RepairRefused) as info:
        repair(inputs, out, options)
    report = json.loads((out / "report.json").read_text())
    assert report["verdict"]["verdict"] == "refused" and not report["verdict"]["forced"]
    assert sorted(p.name for p in out.iterdir()) == ["report.json"]  # no replica
    assert [r["rule"] for r in report["verdict"]["reasons"]] == [r["rule"] for r in info.value.report.verdict["reasons"]]
    return report


@pytest.fixture(scope="module")
def two_spots(tmp_path_factory, mesh_path):
    V, F = load_mesh(mesh_path("spot.obj"))
    V2, F2 = M.concatenate([(V, F), (V + [1.5, 0.0, 0.0], F)])
    path = tmp_path_factory.mktemp("two") / "two-spots.ply"
    trimesh.Trimesh(V2, F2, process=False).export(path)
    return path


def test_two_objects_in_one_input_are_refused_before_anything_is_mirrored(two_spots, tmp_path):
    report = _refused([two_spots], tmp_path / "out")
    (reason,) = report["verdict"]["reasons"]
    # the plane found maps a copy onto itself for (almost) none of its surface
    assert reason["rule"] == "separate-objects" and reason["value"] < 0.05 and reason["limit"] == Thresholds().min_overlap
    assert len(report["planes"]) == 1 and report["alignments"] in (None, [])  # refused before anything is mirrored
    proc = subprocess.run([sys.executable, "-m", "chrepair", "repair", str(two_spots), "-o", str(tmp_path / "cli")], capture_output=True, text=True)
    assert proc.returncode == 3 and "separate-objects" in proc.stderr and "Traceback" not in proc.stderr


def test_fragments_given_apart_are_refused_with_a_hint_to_align_them(tmp_path):
    # the sample's pieces as a user who forgot to align them might give them: side by side
    sample = Path(__file__).resolve().parents[1] / "samples" / "spot-fragments"
    folder = tmp_path / "apart"
    folder.mkdir()
    for i, path in enumerate(sorted(sample.glob("*.ply"))):
        V, F = load_mesh(path)
        trimesh.Trimesh(V + [1.5 * i, 0.0, 0.0], F, process=False).export(folder / path.name)
    report = _refused([folder], tmp_path / "out")
    (reason,) = report["verdict"]["reasons"]
    assert reason["rule"] == "separate-objects" and "align them in one frame first" in reason["message"]


def test_force_overrides_a_refusal_and_says_so(two_spots, tmp_path):
    report = repair([two_spots], tmp_path / "out", RepairOptions(force=True))
    assert report.verdict["verdict"] == "repaired" and report.verdict["forced"]
    assert "separate-objects" in [r["rule"] for r in report.verdict["reasons"]]
    assert (tmp_path / "out" / "replica.stl").exists()
    assert json.loads((tmp_path / "out" / "report.json").read_text())["verdict"]["forced"] is True


def test_a_hand_plane_the_data_contradicts_is_refused(mesh_path, reference_planes, tmp_path):
    ref = reference_planes["spot.obj"]
    n = damage.tilted(ref["normal"], 60.0)
    report = _refused([mesh_path("spot.obj")], tmp_path / "out", RepairOptions(plane=(*n, 0.0)))
    rules = {r["rule"] for r in report["verdict"]["reasons"]}
    assert rules == {"plane-contradicted"}
    plane = report["planes"][0]
    assert plane["source"] == "given" and plane["score"] < Thresholds().min_score
    # the right plane given by hand is measured the same way and passes
    right = repair([mesh_path("spot.obj")], None, RepairOptions(plane=(*ref["normal"], ref["offset"])))
    assert right.verdict["verdict"] == "repaired" and right.planes[0]["score"] > 0.8


def test_no_symmetry_is_refused_with_the_detectors_reason(tmp_path):
    src = tmp_path / "sphere.stl"
    trimesh.creation.icosphere(subdivisions=4).export(src)
    report = _refused([src], tmp_path / "out", RepairOptions(force=True))  # nothing to force: no plane
    assert report["verdict"]["reasons"][0]["rule"] == "no-symmetry" and "featureless" in report["verdict"]["reasons"][0]["message"]


def test_an_alignment_below_the_fitness_limit_is_refused(mesh_path, tmp_path):
    # homer complete has no break face: the fitness alone decides
    report = _refused([mesh_path("homer.obj")], tmp_path / "out", RepairOptions(thresholds=Thresholds(min_fitness=0.99)))
    (reason,) = report["verdict"]["reasons"]
    assert reason["rule"] == "alignment-maps-too-little" and reason["value"] < 0.99 and report["alignments"]
    assert "break_fitness" not in report["alignments"][0]


def test_a_refusal_removes_the_replica_an_earlier_run_left(sample_run, tmp_path):
    out = tmp_path / "out"
    shutil.copytree(sample_run[0], out)
    assert (out / "replica.stl").exists()
    sphere = tmp_path / "sphere.stl"
    trimesh.creation.icosphere(subdivisions=4).export(sphere)
    _refused([sphere], out)


@pytest.mark.parametrize("name", ["spot.obj", "armadillo.obj"])
def test_nothing_is_invented_on_a_complete_mesh(mesh_path, name):
    # spot is symmetric; the armadillo's pose is not, and its mirror image bulges out of it in five
    # places (up to 9.5 % of the diagonal) over original surface: asymmetry, never mirrored in.
    # The armadillo's plane scores 0.652, under min_score, but its mirror image is buried in the
    # solid for 0.2 % of the surface only: an approximate symmetry, repaired, and nothing may be added
    V, F = load_mesh(mesh_path(name))
    report = repair([mesh_path(name)], None)
    if name == "armadillo.obj":
        plane = report.planes[0]
        assert Thresholds().min_score_unburied < plane["score"] < Thresholds().min_score and plane["deep_buried_share"] < Thresholds().max_deep_buried
        assert any("only approximately symmetric" in w for w in report.warnings)
    assert report.verdict == {"verdict": "repaired", "reasons": [], "forced": False, "printable": True}
    assert report.regions == [[]] and report.areas["added"] == 0.0
    assert report.volumes["replica"] == pytest.approx(M.signed_volume(V, F), rel=1e-6)
    assert any(w.startswith("nothing was mirrored in") for w in report.warnings)  # said, not left to the added area's 0


def test_the_rules_on_their_own():
    th = Thresholds()
    assert plane_reasons({"score": 0.9, "inlier_fraction": 0.6}, th) == []
    assert [r.rule for r in plane_reasons({"score": 0.1, "inlier_fraction": 0.6}, th)] == ["weak-mirror-agreement"]
    assert [r.rule for r in plane_reasons({"score": 0.9, "inlier_fraction": 0.01}, th, hand_given=True)] == ["plane-contradicted"]
    # under min_score, a plane needs its mirror image not buried deep in the solid, and a score from min_score_unburied
    assert plane_reasons({"score": 0.62, "inlier_fraction": 0.6, "buried_share": 0.0, "deep_buried_share": 0.0}, th) == []
    assert plane_reasons({"score": 0.62, "inlier_fraction": 0.6, "buried_share": 0.02, "deep_buried_share": 0.001}, th) == []   # shallow
    assert [r.limit for r in plane_reasons({"score": 0.62, "inlier_fraction": 0.6, "buried_share": 0.02, "deep_buried_share": 0.008}, th)] == [th.min_score]
    assert [r.limit for r in plane_reasons({"score": 0.55, "inlier_fraction": 0.6, "buried_share": 0.0, "deep_buried_share": 0.0}, th)] == [th.min_score_unburied]
    not_closed = plane_reasons({"score": 0.62, "inlier_fraction": 0.6, "buried_share": float("nan"), "deep_buried_share": float("nan")}, th)
    assert [r.rule for r in not_closed] == ["weak-mirror-agreement"] and "not closed" in not_closed[0].message
    assert plane_reasons({"score": 0.9, "inlier_fraction": 0.6, "buried_share": 0.5}, th) == []   # the score alone suffices
    # from min_score_broken, a plane passes when besides that the breaks explain what its mirror image misses
    broken = {"score": 0.55, "inlier_fraction": 0.35, "buried_share": 0.0, "break_agreement": 0.7, "checked_agreement": 0.9}
    assert plane_reasons(broken, th) == []
    assert [r.limit for r in plane_reasons(broken | {"checked_agreement": 0.8}, th)] == [th.min_score_unburied]
    assert [r.limit for r in plane_reasons(broken | {"buried_share": 0.02}, th)] == [th.min_score_unburied]
    assert [r.limit for r in plane_reasons(broken | {"score": 0.45}, th)] == [th.min_score_broken]
    unknown = plane_reasons(broken | {"checked_agreement": float("nan")}, th)
    assert [r.limit for r in unknown] == [th.min_score_unburied] and "not known" in unknown[0].message
    # a rival is none when the breaks explain the best plane's mirror image by min_break_agreement_gap more
    rival = {"score": 0.79, "angle": 76.0, "break_agreement": 0.80}
    assert rival_reasons(0.80, rival, th, best_agreement=0.96) == []
    near = rival_reasons(0.80, rival, th, best_agreement=0.90)
    assert [r.rule for r in near] == ["ambiguous-plane"] and "nor do the breaks: of the mirror image not beyond a break, 80% matches against 90%" in near[0].message
    assert [r.rule for r in rival_reasons(0.80, rival, th)] == ["ambiguous-plane"]   # the best plane's not measured
    # a lower score asks for less of the mirror image buried
    assert [r.limit for r in plane_reasons(broken | {"buried_share": 0.008}, th)] == [th.min_score_unburied]
    # the alignment of a plane the breaks explain passes under min_fitness when the part of its mirror
    # image not beyond a break lies on the surface; any other plane's alignment needs min_fitness
    assert passes_as_broken(broken, th) and not passes_as_broken(broken | {"checked_agreement": 0.8}, th)
    assert alignment_reasons({"fitness": 0.17, "accepted": True, "break_fitness": th.min_break_fitness}, th, explained=True) == []
    assert [r.rule for r in alignment_reasons({"fitness": 0.17, "accepted": True, "break_fitness": 0.9}, th)] == ["alignment-maps-too-little"]
    low = alignment_reasons({"fitness": 0.17, "accepted": True, "break_fitness": 0.3}, th, explained=True)
    assert [r.rule for r in low] == ["alignment-maps-too-little"] and "beyond a break, 30%" in low[0].message
    # the fitness of what is applied counts: the plain reflection's when the correction was refused
    assert alignment_reasons({"fitness": 0.9, "plain_fitness": 0.05, "accepted": False}, th)[0].value == 0.05
    assert alignment_reasons({"fitness": 0.9, "plain_fitness": 0.05, "accepted": True}, th) == []
    # what the mirror image adds: x -> -x, the input a body and a loose ball (its attachment lost)
    body = trimesh.creation.box(extents=(2.0, 1.0, 1.0))
    loose = trimesh.creation.icosphere(radius=0.2).apply_translation((0.6, 0.0, 1.0))
    O = trimesh.util.concatenate([body, loose])
    mirrored = [O.vertices * [-1.0, 1.0, 1.0]]

    def added(*parts):
        R = trimesh.util.concatenate([O, *parts])
        return [(r.rule, r.value) for r in added_parts(O.vertices, O.faces, R.vertices, R.faces, mirrored, 0.02).reasons()]

    assert added() == []
    assert added(loose.copy().apply_translation((-1.2, 0.0, 0.0))) == []  # the ball's mirror twin
    # a ball where no piece of the input mirrors to, and a mirrored chunk of the body floating beside it
    assert added(loose.copy().apply_translation((-1.2, 0.0, 0.8))) == [("detached-addition", 1)]
    assert added(trimesh.creation.box(extents=(0.3, 0.3, 0.3)).apply_translation((-0.9, 0.0, -1.0))) == [("detached-addition", 1)]
    # a loose piece too large to be one (a second object beside the first) has no twin to add
    big = trimesh.creation.box(extents=(1.0, 1.0, 1.0)).apply_translation((0.0, 0.0, 2.0)).apply_scale(1.0)
    O2 = trimesh.util.concatenate([body, big.copy().apply_translation((3.0, 0.0, 0.0))])
    R2 = trimesh.util.concatenate([O2, big.copy().apply_translation((-3.0, 0.0, 0.0))])
    assert [r.rule for r in added_parts(O2.vertices, O2.faces, R2.vertices, R2.faces, [O2.vertices * [-1.0, 1.0, 1.0]], 0.02).reasons()] == ["detached-addition"]
    # a chip of 5 % of the volume beside the object is not a second object
    big = trimesh.creation.box(extents=(2.0, 2.0, 2.0))
    chip = trimesh.creation.box(extents=(0.74, 0.74, 0.74)).apply_translation((3.0, 0.0, 0.0))
    both = trimesh.util.concatenate([big, chip])
    assert separate_objects(both.vertices, both.faces, th) == []
    assert [r.rule for r in separate_objects(both.vertices, both.faces, Thresholds(min_part_share=0.04))] == ["separate-objects"]
    # an object in two pieces (a head and a body, the neck missing), both halved by the plane
    # x = 0.3: each is mirrored onto itself, so it is one object to repair; a plane between them,
    # or one that halves only one of them, mirrors one piece into the other or into nothing
    head = trimesh.creation.icosphere(subdivisions=3, radius=0.6).apply_translation((0.3, 0.0, 2.0))
    body = trimesh.creation.box(extents=(1.6, 1.0, 2.0)).apply_translation((0.3, 0.0, 0.0))
    pieces = trimesh.util.concatenate([head, body])
    assert separate_objects(pieces.vertices, pieces.faces, th) != []  # no plane to judge with
    assert separate_objects(pieces.vertices, pieces.faces, th, planes=[((1.0, 0.0, 0.0), -0.3)]) == []
    between = separate_objects(pieces.vertices, pieces.faces, th, planes=[((0.0, 0.0, 1.0), -1.2)])
    assert [r.rule for r in between] == ["separate-objects"] and between[0].value < 0.1
    assert separate_objects(pieces.vertices, pieces.faces, th, planes=[((1.0, 0.0, 0.0), -0.3), ((0.0, 1.0, 0.0), 0.0)]) == []
    # every plane must map every piece onto itself
    assert separate_objects(pieces.vertices, pieces.faces, th, planes=[((1.0, 0.0, 0.0), -0.3), ((0.0, 0.0, 1.0), -1.2)]) != []
    with pytest.raises(ValueError, match="min_score"):
        Thresholds(min_score=1.5)
    assert rival_reasons(0.80, None, th) == [] and rival_reasons(0.80, {"score": 0.70, "angle": 80.0}, th) == []
    assert [r.rule for r in rival_reasons(0.80, {"score": 0.79, "angle": 76.0}, th)] == ["ambiguous-plane"]


def _repaired_broken_half(mesh_path, reference_planes, tmp_path, name):
    """The shared mesh ``name`` with 40 % cut off one side (``broken-half-15``), repaired with the default
    rules: the complete mesh's vertices, its reference plane and the report."""
    V, F = load_mesh(mesh_path(name))
    ref = reference_planes[name]
    cases = dict((kind, (Vc, Fc)) for kind, Vc, Fc in damage.damage_cases(V, F, ref, 40))
    src = tmp_path / f"{name.split('.')[0]}-broken.ply"
    trimesh.Trimesh(*cases["broken-half-15"], process=False).export(src)
    return V, ref, repair([src], tmp_path / "out")


def test_a_broken_half_whose_lost_limbs_mirror_image_floats_in_the_air_is_repaired(mesh_path, reference_planes, tmp_path):
    # the armadillo without 40 % of one side: the intact arm's and leg's mirror images hang in the air
    # where the lost ones were, nearer the body than the cut; the break agreement counts them against
    # the right plane, the checked agreement does not (docs/repair.md §7, "The mirror image in the air")
    from chrepair.planes import plane_errors

    V, ref, report = _repaired_broken_half(mesh_path, reference_planes, tmp_path, "armadillo.obj")
    plane, th = report.planes[0], Thresholds()
    assert plane_errors(plane["normal"], plane["offset"], ref["normal"], ref["offset"], V)[0] < 5.0   # measured 3.3
    assert plane["score"] < th.min_score_unburied and plane["buried_share"] <= th.max_buried_broken
    assert plane["break_agreement"] < th.min_checked_agreement < plane["checked_agreement"]   # 0.833 and 0.960
    assert report.verdict["verdict"] == "repaired" and report.verdict["reasons"] == [] and report.verdict["printable"]


def _fragment_set_folder(mesh_path, reference_planes, tmp_path, name, seed):
    """The mesh ``(V, F)``, its reference plane, the refusal benchmark's fragment set ``seed`` of it (:func:`chrepair.damage.fragment_set`) and a folder of its pieces."""
    V, F = load_mesh(mesh_path(name))
    ref = reference_planes[name]
    kept, _ = damage.fragment_set(V, F, ref["normal"], ref["offset"], seed=seed)
    folder = tmp_path / f"{Path(name).stem}-fragments-{seed}"
    folder.mkdir()
    for k, (Vp, Fp) in enumerate(kept):
        trimesh.Trimesh(Vp, Fp, process=False).export(folder / f"piece-{k}.ply")
    return V, F, ref, kept, folder


def test_an_approximate_symmetrys_mirror_image_that_dips_under_the_surface_only_shallowly_is_repaired(mesh_path, reference_planes, tmp_path):
    # rocker-arm's first fragment set of the refusal benchmark: the part is only approximately symmetric,
    # its plane scores 0.655 (under min_score) and 1.3 % of its mirror image lies more than 2 % of the
    # diagonal inside the solid (over the 1 % the band's rule allowed until 2026-12-24), but none of it
    # more than 3 %: the asymmetry dips under the surface, it does not run through it (non-symmetric
    # objects in the band: 0.8-6.8 % that deep; docs/repair.md §7)
    from chrepair.planes import plane_errors

    V, F, ref, kept, folder = _fragment_set_folder(mesh_path, reference_planes, tmp_path, "rocker-arm.obj", 0)
    report = repair([folder], tmp_path / "out")
    plane, th = report.planes[0], Thresholds()
    assert plane_errors(plane["normal"], plane["offset"], ref["normal"], ref["offset"], V)[0] < 2.0   # measured 0.9
    assert th.min_score_unburied < plane["score"] < th.min_score
    assert plane["buried_share"] > 0.01 and plane["deep_buried_share"] <= th.max_deep_buried
    assert report.verdict["verdict"] == "repaired" and report.verdict["reasons"] == [] and report.verdict["printable"]
    assert any("runs deeper than 3 % of the diagonal into the solid for only" in w for w in report.warnings)


def test_a_body_of_revolution_broken_on_one_side_is_mirrored_across_the_plane_the_breaks_explain(mesh_path, reference_planes, tmp_path):
    # the teapot without its spout side: planes through its axis 76 deg apart score 0.802 and 0.787, the
    # wrong one first.  The right plane's unmatched mirror image lands beyond the break (99 % of the rest
    # matches); the wrong one's runs past the body (77 %): the breaks decide, and the report says so
    from chrepair.planes import plane_errors

    V, ref, report = _repaired_broken_half(mesh_path, reference_planes, tmp_path, "teapot.obj")
    assert report.verdict["verdict"] == "repaired" and report.verdict["reasons"] == [] and report.verdict["printable"]
    plane = report.planes[0]
    assert plane_errors(plane["normal"], plane["offset"], ref["normal"], ref["offset"], V)[0] < 1.0
    rival = report.rival
    assert rival["set_aside_by_breaks"] and rival["angle"] > 20 and rival["score"] > plane["score"]
    assert plane["break_agreement"] > 0.95 and rival["break_agreement"] < plane["break_agreement"] - Thresholds().min_break_agreement_gap
    assert any("set aside because the breaks explain" in w for w in report.warnings)
    # without the breaks' verdict on the rival, the same planes are ambiguous
    assert [r.rule for r in rival_reasons(plane["score"], {k: rival[k] for k in ("score", "angle")}, Thresholds())] == ["ambiguous-plane"]


def test_what_is_left_of_a_cut_non_symmetric_object_is_refused_though_it_maps_onto_itself(mesh_path, tmp_path):
    # the fandisk with 25 % cut away across x: its best plane scores 0.615, which the old limit of
    # 0.6 accepted (24 % of the replica mirrored in); non-symmetric cuts score up to 0.667
    V, F = load_mesh(mesh_path("fandisk.obj"))
    ref = {"normal": [1.0, 0.0, 0.0], "offset": float(-V[:, 0].mean())}
    cases = dict((kind, (Vc, Fc)) for kind, Vc, Fc in damage.damage_cases(V, F, ref, 25))
    src = tmp_path / "fandisk-cut.ply"
    trimesh.Trimesh(*cases["oblique-90"], process=False).export(src)
    report = _refused([src], tmp_path / "out")
    (reason,) = report["verdict"]["reasons"]
    assert reason["rule"] == "weak-mirror-agreement" and 0.6 < reason["value"] < Thresholds().min_score
    # nor is its score in the band where an unburied mirror image would pass: 6.8 % of it runs more than 3 % of the diagonal into the solid
    assert report["planes"][0]["deep_buried_share"] > 10 * Thresholds().max_deep_buried and "buried deeper than 3 % of the diagonal" in reason["message"]


def test_a_mesh_without_symmetry_is_refused_for_weak_mirror_agreement(mesh_path, tmp_path):
    # the bunny's best plane maps about half of it onto itself, loosely
    report = _refused([mesh_path("stanford-bunny.obj")], tmp_path / "out")
    (reason,) = report["verdict"]["reasons"]
    assert reason["rule"] == "weak-mirror-agreement" and reason["value"] < Thresholds().min_score
    assert report["planes"][0]["score"] == reason["value"] and report["alignments"] == []


def test_a_loose_pieces_mirror_twin_is_added_and_the_replica_repaired(mesh_path, reference_planes, tmp_path):
    # cheburashka broken into pieces (the refusal benchmark's fourth set): the dropped pieces held the
    # top of the head, so one ear is a loose piece of the input and the other ear is gone; the mirror
    # image brings the other ear back, detached as the first one is (docs/repair.md section 7)
    from chrepair.backends import closest_on_surface

    V, F, ref, kept, folder = _fragment_set_folder(mesh_path, reference_planes, tmp_path, "cheburashka.obj", 3)
    report = repair([folder], tmp_path / "out")
    assert report.verdict["verdict"] == "repaired" and report.verdict["reasons"] == []
    assert report.union["mirror_twins"] == 1 and any("mirror twins of loose pieces" in w for w in report.warnings)
    replica = trimesh.load(tmp_path / "out" / "replica.ply", process=False)
    parts = sorted(replica.split(only_watertight=False), key=lambda p: -p.area)
    assert len(parts) == 3  # the body, the loose ear, its twin
    diag = M.bbox_diagonal(V)
    pieces = M.concatenate(kept)
    off_input = [np.median(closest_on_surface(*pieces, p.vertices, signed=False)[2]) / diag for p in parts]
    (body, ear, twin), off_input = zip(*sorted(zip(parts, off_input), key=lambda pair: (pair[1] > 0.05, -pair[0].area)))
    # the body and the ear are the input's, the twin is new and lies where the lost ear was: 0.85 %
    # of the diagonal (median) with the plain reflection, 1.5 % with the ICP correction that turned
    # the plane 0.65 deg and lowered its mirror score (rejected, docs/repair.md section 4)
    assert off_input[0] < 1e-6 and off_input[1] < 1e-6 and off_input[2] > 0.05
    assert report.alignments[0]["accepted"] is False
    assert np.median(closest_on_surface(V, F, twin.vertices, signed=False)[2]) < 0.012 * diag
    assert 0.7 < twin.area / ear.area < 1.3


def test_a_jar_with_a_sherd_knocked_out_is_restored_through_its_wall_across_the_plane_facing_the_hole(tmp_path):
    # a pot's break runs through its thin wall: a band as wide as the wall, found as a break
    # (breaks.wall_regions). Before, no break was found to one side of the axis (refused as ambiguous,
    # with no plane to give), and with the facing plane given nothing was mirrored in
    V, F = damage.vessel()
    Vb, Fb, (Vs, Fs) = damage.knock_out_sherd(V, F, [1.0, 0.0, 1.0], 0.3, roughness=0.0, seed=2)
    path = tmp_path / "jar.ply"
    trimesh.Trimesh(Vb, Fb).export(path)
    report = repair([path], None)
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    assert report.revolution["mirrored_across"] == "suggested_plane" and report.planes[0]["source"] == "revolution-facing"
    assert report.planes[0]["normal"][0] > 0.95 and abs(report.planes[0]["normal"][2]) < 0.01  # through the axis, facing +x
    assert any("body of revolution" in w for w in report.warnings)
    lost = M.signed_volume(Vs, Fs)
    # the whole thickness of the wall restored, not only a lens under its outer face
    assert abs(report.volumes["replica"] - M.signed_volume(V, F)) < 0.02 * lost
    proc = subprocess.run([sys.executable, "-m", "chrepair", "detect", str(path)], capture_output=True, text=True)
    assert proc.returncode == 0 and "facing the break" in proc.stdout and "trusted" in proc.stdout, proc.stderr


def test_a_body_of_revolution_is_mirrored_across_the_plane_facing_its_chip_and_a_whole_one_is_refused(tmp_path):
    # a turned baluster with a ball-shaped chip out of its side: every plane through the axis is a
    # symmetry and the best maps the chip onto itself; the plane facing the chip restores it
    z = np.linspace(0.0, 2.0, 60)
    profile = np.vstack([[0.0, 0.0], np.stack([0.4 + 0.2 * np.sin(3.0 * z), z], axis=1), [0.0, 2.0]])
    baluster = trimesh.creation.revolve(profile, sections=180)
    V, F, _ = damage.cut_spheres(baluster.vertices, baluster.faces, [np.array([0.5, 0.0, 1.2])], [0.03])
    path = tmp_path / "baluster-chip.ply"
    trimesh.Trimesh(V, F).export(path)
    report = repair([path], None)
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    axis, plane = np.array(report.revolution["axis_direction"]), np.array(report.revolution["suggested_plane"])
    assert abs(axis[2]) > 0.999 and abs(plane[0]) > 0.99  # through the axis, facing the chip (+x)
    assert np.allclose(report.planes[0]["normal"], plane[:3] / np.linalg.norm(plane[:3]))
    lost = baluster.volume - trimesh.Trimesh(V, F).volume
    assert abs(report.volumes["replica"] - baluster.volume) < 0.05 * lost  # the chip restored
    # whole, no plane faces a break: refused as ambiguous, any plane through the axis named as leaving it as it is
    whole = tmp_path / "baluster.ply"
    baluster.export(whole)
    refused = _refused([whole], tmp_path / "out")
    (reason,) = [r for r in refused["verdict"]["reasons"] if r["rule"] == "ambiguous-plane"]
    assert "no break was found to one side" in reason["message"] and "--plane" in reason["message"]
    assert refused["revolution"]["suggested_plane"] is None
