import dataclasses
import json
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from chrepair import backends, damage
from chrepair import mesh as M
from chrepair.align import align_reflection, reflect_mesh
from chrepair.check import check_mesh
from chrepair.errors import MeshError
from chrepair.io import load_mesh, ply_header
from chrepair.io import Fragment
from chrepair.merge import MergeError, merge
from chrepair.repair import OUTPUT_FILES, RepairError, RepairOptions, repair
from chrepair.verdict import Thresholds

REPO = Path(__file__).resolve().parents[1]
SAMPLE = REPO / "samples" / "spot-fragments"


def _surface_share_within(V_from, F_from, V_to, F_to, tol, count=30000):
    """Share of the surface (V_from, F_from) within tol of the surface (V_to, F_to), exact distances."""
    P, _, _ = M.sample_surface(V_from, F_from, count, seed=11)
    _, _, d = backends.closest_on_surface(V_to, F_to, P, signed=False)
    return float((d <= tol).mean()), float(d.mean())


def test_sample_replica_is_watertight_manifold_and_one_part(sample_run):
    out, report = sample_run
    V, F = load_mesh(out / "replica.stl", clean=False)
    c = check_mesh(V, F)
    assert c.watertight and c.open_edges == 0 and c.non_manifold_edges == 0 and c.reversed_facets == 0
    assert c.parts == 1 and c.manifold3d_status == "NoError" and c.solid
    # known defect (docs/repair.md): sliver triangles along the seam; in the
    # float32 coordinates written MeshLab's test flags none on this sample,
    # in float64 about 0.1 % of the faces.  Keep them rare at the least.
    assert c.self_intersecting_faces <= 0.002 * c.faces
    backends.to_manifold(V, F)  # manifold3d accepts it after welding
    assert report.volumes["replica"] >= report.volumes["input"]
    # the fragments' union leaves no solid part out: no speck is reported
    assert report.merge["small_parts_removed"]["count"] == 0 and report.union["small_parts_removed"]["count"] == 0
    assert not any("small separate solid part" in w for w in report.warnings)


def test_sample_replica_restores_the_missing_piece(sample_run, mesh_path):
    out, report = sample_run
    Vc, Fc = load_mesh(mesh_path("spot.obj"))
    diag = M.bbox_diagonal(Vc)
    Vr, Fr = load_mesh(out / "replica.ply")
    fragments = [load_mesh(p) for p in sorted(SAMPLE.glob("*.ply"))]
    Vi, Fi = M.concatenate(fragments)
    replica_share, replica_mean = _surface_share_within(Vc, Fc, Vr, Fr, 0.01 * diag)
    input_share, input_mean = _surface_share_within(Vc, Fc, Vi, Fi, 0.01 * diag)
    assert replica_share > 0.97 and input_share < 0.93
    assert replica_mean < 0.3 * input_mean
    assert abs(report.volumes["replica"] - trimesh.Trimesh(Vc, Fc).volume) < 0.02 * trimesh.Trimesh(Vc, Fc).volume
    # no crevice is left between the restored surface and the break walls of the pieces around the
    # lost one: no part of the replica lies deep inside the complete object (with the walls left out
    # of the hulls, 3.8 % of its surface lay more than 1 % of the diagonal inside, up to 7 %)
    P, _, _ = M.sample_surface(Vr, Fr, 30000, seed=1)
    _, _, depth = backends.closest_on_surface(Vc, Fc, P, signed=True)
    assert (depth < -0.01 * diag).mean() < 0.002 and depth.min() > -0.03 * diag


def test_a_fragment_sets_break_faces_are_no_evidence_for_or_against_a_plane(sample_run, reference_planes, mesh_path):
    # the pieces leave break faces uncovered where a piece is missing; they are not the object's
    # surface, so a plane is judged on the rest (docs/repair.md section 3)
    from chrepair.symmetry import plane_evidence
    from chrepair.union import replaceable_faces

    out, report = sample_run
    # the sample's pieces are united exactly (no Poisson bridge): what is left out are break faces
    assert report.merge["exact"] and 0.01 < report.merge["left_out_of_detection"] < 0.5
    # cheburashka broken into 9 pieces, two across its plane dropped (the detection benchmark's first
    # set): the break faces around the gap held its true plane's score down (0.66 in the refusal
    # experiment, below min_score; 0.77 without them, docs/benchmarks.md)
    V, F = load_mesh(mesh_path("cheburashka.obj"))
    ref = reference_planes["cheburashka.obj"]
    kept, _ = damage.fragment_set(V, F, ref["normal"], ref["offset"], seed=0)
    merged = merge([Fragment(f"piece-{k}", *m) for k, m in enumerate(kept)])
    invented, replaceable = replaceable_faces(merged.V, merged.F, merged.real_points, merged.on_break, 0.01 * M.bbox_diagonal(merged.V))
    without_breaks = plane_evidence(merged.V, merged.F, ref["normal"], ref["offset"], invented=replaceable)["score"]
    with_breaks = plane_evidence(merged.V, merged.F, ref["normal"], ref["offset"], invented=invented)["score"]
    assert with_breaks < Thresholds().min_score < without_breaks


def test_sample_outputs_exist_and_reload(sample_run):
    out, report = sample_run
    for name in OUTPUT_FILES:
        assert (out / name).stat().st_size > 0, name
    assert not list(out.glob(".*tmp*"))  # no temporary files left
    Vs, Fs = load_mesh(out / "replica.stl")
    Vp, Fp = load_mesh(out / "replica.ply")
    assert len(Fs) == len(Fp)
    with zipfile.ZipFile(out / "replica.3mf") as z:
        model = z.read("3D/3dmodel.model").decode()
    assert 'unit="millimeter"' in model and model.count("<triangle ") == len(Fp)
    overlay = trimesh.load(out / "overlay.ply", process=False)
    colors = np.unique(overlay.visual.vertex_colors[:, :3], axis=0)
    assert len(colors) == 2  # grey input, orange added
    Vg, Fg = load_mesh(out / "overlay.glb")
    assert len(Fg) == len(overlay.faces)
    header = ply_header(out / "deviation.ply")
    assert "property float scalar_Deviation" in header and "property uchar red" in header
    png = (out / "before_after.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((out / "report.json").read_text())
    assert data["planes"] and data["alignments"][0]["fitness"] > 0.3 and data["alignments"][0]["inlier_rmse"] > 0
    assert data["areas"]["added"] > 0 and data["scale_to_output"] == 1.0
    assert set(data["timings"]) >= {"merge", "detect", "align", "union", "export", "total"}
    assert data["versions"]["manifold3d"] and data["merge"]["fracture_faces_dropped"] > 0


def test_applied_mirror_map_is_an_improper_isometry_with_the_reported_plane(sample_run):
    # correction (a rotation) after the reflection across the detected plane:
    # an isometry with det -1 whose mirror plane is the one reported
    from chrepair.planes import reflection_matrix

    _, report = sample_run
    for plane, al in zip(report.planes, report.alignments):
        T = np.asarray(al["correction"])
        R = T[:3, :3]
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-9) and np.linalg.det(R) == pytest.approx(1.0, abs=1e-9)
        A = (T @ reflection_matrix(plane["normal"], plane["offset"]))[:3, :3] if al["accepted"] else reflection_matrix(plane["normal"], plane["offset"])[:3, :3]
        assert np.allclose(A.T @ A, np.eye(3), atol=1e-9)
        assert al["reflection_det"] == pytest.approx(np.linalg.det(A), abs=1e-9) and al["reflection_det"] == pytest.approx(-1.0, abs=1e-9)
        # the map's axis (sent to its opposite) is the mirror plane applied: the
        # aligned plane reported when the correction was accepted, else the detected one
        n = np.asarray(al["plane_normal"] if al["accepted"] else plane["normal"])
        assert np.allclose(A @ n, -n, atol=1e-9)


def test_reflected_mesh_is_the_mirror_image_and_stays_outward(mesh_path):
    V, F = load_mesh(mesh_path("cow.obj"))
    Vr, Fr = reflect_mesh(V, F, np.array([0.0, 0.0, 1.0]), 0.1)
    # z -> -z - 0.2, x and y unchanged, and each face re-wound
    assert np.allclose(Vr[:, :2], V[:, :2]) and np.allclose(Vr[:, 2], -V[:, 2] - 0.2)
    assert np.array_equal(Fr, F[:, ::-1])
    assert np.isclose(M.signed_volume(Vr, Fr), M.signed_volume(V, F)) and M.signed_volume(V, F) > 0


def test_alignment_recovers_a_perturbed_plane_and_rejects_drift(mesh_path):
    V, F = load_mesh(mesh_path("spot.obj"))
    n = np.array([1.0, 0.03, 0.02])
    n /= np.linalg.norm(n)
    al = align_reflection(V, F, n, 0.01)
    assert al.accepted and al.rotation_det == pytest.approx(1.0)
    assert np.degrees(np.arccos(min(1.0, abs(al.plane_normal[0])))) < 0.1  # back onto x = 0
    strict = align_reflection(V, F, n, 0.01, max_plane_angle=0.5)
    assert not strict.accepted and "drifted" in strict.reason
    # the repair keeps this correction: it raises the plane's mirror score
    from types import SimpleNamespace

    from chrepair.repair import _aligned_reflections

    [entry] = _aligned_reflections(V, F, [SimpleNamespace(n=n, d=0.01)])[1]
    assert entry["accepted"] and entry["corrected_score"] > 0.95 > 0.7 > entry["plane_score"]


def test_the_alignment_iterating_on_a_third_of_its_samples_lands_where_all_of_them_do(mesh_path):
    # spot's plane 2 deg off: ICP on the first 10k of the 30k source samples (the default) and on
    # all of them turn it back onto x = 0 alike; the fitness is measured on all 30k either way
    V, F = load_mesh(mesh_path("spot.obj"))
    n = np.array([1.0, 0.03, 0.02])
    n /= np.linalg.norm(n)
    fast = align_reflection(V, F, n, 0.01)
    full = align_reflection(V, F, n, 0.01, iteration_samples=30000)
    assert fast.accepted and full.accepted
    assert np.degrees(np.arccos(min(1.0, abs(np.dot(fast.plane_normal, full.plane_normal))))) < 0.02
    assert abs(fast.plane_offset - full.plane_offset) < 1e-4 * M.bbox_diagonal(V)
    assert fast.fitness == pytest.approx(full.fitness, abs=0.002) and fast.plain_fitness == full.plain_fitness
    with pytest.raises(ValueError, match="iteration_samples"):
        align_reflection(V, F, n, 0.01, iteration_samples=0)


def test_alignment_that_maps_less_than_the_plain_reflection_is_refused(mesh_path, reference_planes):
    # cheburashka with 10 % cut away, the cut 20 deg from the symmetry plane:
    # started at the true plane, ICP slides the reflection ~2.7 deg away (inside
    # the drift bounds) and maps less of it onto the surface
    V, F = load_mesh(mesh_path("cheburashka.obj"))
    ref = reference_planes["cheburashka.obj"]
    n, d = np.asarray(ref["normal"]), ref["offset"]
    Vc, Fc, _ = damage.cut_halfspace(V, F, damage.tilted(n, 20.0), 0.10)
    al = align_reflection(Vc, Fc, n, d)
    assert al.plane_angle_deg < 3.0 and al.fitness < al.plain_fitness
    assert not al.accepted and "maps less" in al.reason
    whole = align_reflection(V, F, n, d)
    assert whole.accepted and whole.fitness >= whole.plain_fitness


def test_a_correction_that_lowers_the_mirror_score_is_not_applied(mesh_path, reference_planes):
    # the armadillo is posed: ICP fits its mirror image to the body by turning the mirror plane
    # 2.7 deg from the symmetry (inside the drift bounds, and mapping more of the reflection onto the
    # surface), which lowers the plane's mirror score; the plain reflection is applied instead
    # (on the completion benchmark's armadillo fragments: recovery 34 -> 73 %, docs/benchmarks.md)
    from types import SimpleNamespace

    from chrepair.planes import reflect_points
    from chrepair.repair import _aligned_reflections

    V, F = load_mesh(mesh_path("armadillo.obj"))
    ref = reference_planes["armadillo.obj"]
    plane = SimpleNamespace(n=np.asarray(ref["normal"]), d=ref["offset"])
    [(Rv, _)], [al] = _aligned_reflections(V, F, [plane])
    assert al["plane_angle_deg"] > 1.0 and al["fitness"] > al["plain_fitness"]  # what the ICP alone would accept
    assert al["corrected_score"] < al["plane_score"] and not al["accepted"] and "lowers the plane's mirror score" in al["reason"]
    assert np.allclose(Rv, reflect_points(V, plane.n, plane.d)) and al["reflection_det"] == pytest.approx(-1.0)


def _broken(mesh_path, reference_planes, tmp_path, name, cut, filename):
    """``name`` with a quarter of its surface removed by ``cut`` (a ``chrepair.damage`` cut) on a side
    20 deg from its symmetry plane, written to ``tmp_path / filename``: the mesh, the broken one, the region, the file."""
    V, F = load_mesh(mesh_path(name))
    ref = np.asarray(reference_planes[name]["normal"])
    direction = ref * np.cos(np.radians(20)) + np.array([1.0, 0, 0]) * np.sin(np.radians(20))
    Vc, Fc, region = cut(V, F, direction, 0.25)
    src = tmp_path / filename
    trimesh.Trimesh(Vc, Fc).export(src)
    return (V, F), (Vc, Fc), region, src


def test_cut_mesh_replica_is_much_closer_to_the_complete_mesh(mesh_path, tmp_path, reference_planes):
    (V, F), (Vc, Fc), region, src = _broken(mesh_path, reference_planes, tmp_path, "cow.obj", damage.cut_halfspace, "cow-cut.ply")
    report = repair([src], tmp_path / "out", RepairOptions(units="cm"))
    assert report.merge["skipped"]  # a watertight input keeps its exact surface
    assert report.scale_to_output == 10.0
    Vr, Fr = load_mesh(tmp_path / "out" / "replica.ply")
    # one unit in the report, mm, whatever the input's; glTF in metres
    data = json.loads((tmp_path / "out" / "report.json").read_text())
    assert data["units"] == "mm" and data["volumes"]["replica"] == pytest.approx(M.signed_volume(Vr, Fr), rel=1e-6)
    assert data["areas"]["replica"] == pytest.approx(M.surface_area(Vr, Fr), rel=1e-6)
    Vg, _ = load_mesh(tmp_path / "out" / "overlay.glb")
    assert np.ptp(Vg, axis=0) == pytest.approx(np.ptp(Vr, axis=0) / 1000.0, rel=1e-5)
    Vr = Vr / 10.0  # written in mm
    diag = M.bbox_diagonal(V)
    rep_share, rep_mean = _surface_share_within(V, F, Vr, Fr, 0.01 * diag)
    in_share, in_mean = _surface_share_within(V, F, Vc, Fc, 0.01 * diag)
    assert rep_mean < 0.3 * in_mean and rep_share > in_share + 0.15
    # the kept real surface is left untouched
    P, _, _ = M.sample_surface(V, F, 30000, seed=3)
    kept = P @ np.asarray(region["normal"]) <= region["offset"] - 0.01 * diag
    _, _, d = backends.closest_on_surface(Vr, Fr, P[kept], signed=False)
    assert (d <= 0.0025 * diag).mean() > 0.97


def test_specks_beside_a_scan_are_left_out_of_the_replica_and_the_report_says_so(mesh_path, tmp_path, reference_planes):
    # a scanner's debris: three small balls beside a cut spot, under SLIVER_SHARE of its volume in all,
    # are left out as the booleans' slivers are, and counted apart as shells of the input itself
    (V, F), (Vc, Fc), _, _ = _broken(mesh_path, reference_planes, tmp_path, "spot.obj", damage.cut_halfspace, "spot-cut.ply")
    diag = M.bbox_diagonal(V)
    specks = [trimesh.creation.icosphere(2, radius=0.002 * diag) for _ in range(3)]
    for k, speck in enumerate(specks):
        speck.apply_translation(V.min(axis=0) - 0.05 * diag + [0.1 * k * diag, 0.0, 0.0])
    src = tmp_path / "spot-cut-specks.ply"
    trimesh.Trimesh(*M.concatenate([(Vc, Fc)] + [(s.vertices, s.faces) for s in specks]), process=False).export(src)
    assert sum(s.volume for s in specks) < backends.SLIVER_SHARE * M.signed_volume(Vc, Fc)
    report = repair([src], tmp_path / "out", RepairOptions())
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    small = report.union["small_parts_removed"]
    assert small["count"] == 3 and small["volume"] == pytest.approx(sum(s.volume for s in specks), rel=1e-6)
    assert small["largest"] == pytest.approx(np.linalg.norm(np.ptp(specks[0].vertices, axis=0)), rel=1e-6)
    assert any("3 small separate solid part(s) of the input" in w for w in report.warnings)
    Vr, Fr = load_mesh(tmp_path / "out" / "replica.stl", clean=False)
    assert check_mesh(Vr, Fr).parts == 1 and np.all(Vr.min(axis=0) > V.min(axis=0) - 0.01 * diag)


def test_a_chip_among_the_fragments_too_small_to_keep_is_left_out_and_the_report_says_so(tmp_path):
    # the bundled sample's fragments and a chip beside them, a closed fragment of its own under
    # SLIVER_SHARE of the volume: the fragments' exact union leaves it out, and says so
    pieces = [load_mesh(f) for f in sorted(SAMPLE.glob("*.ply"))]
    diag = M.bbox_diagonal(np.vstack([V for V, _ in pieces]))
    chip = trimesh.creation.box(extents=(0.004 * diag, 0.003 * diag, 0.002 * diag))
    chip.apply_translation(np.vstack([V for V, _ in pieces]).max(axis=0) + 0.05 * diag)
    folder = tmp_path / "fragments"
    folder.mkdir()
    for f in SAMPLE.glob("*.ply"):
        (folder / f.name).write_bytes(f.read_bytes())
    chip.export(folder / "chip.ply")
    report = repair([folder], tmp_path / "out", RepairOptions())
    assert report.merge["exact"] and report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    small = report.merge["small_parts_removed"]
    assert small["count"] == 1 and small["volume"] == pytest.approx(chip.volume, rel=1e-4)  # written in float32
    assert any("1 small separate solid part(s) of the input" in w and "merging the fragments" in w for w in report.warnings)


def test_a_rough_fracture_is_a_break_and_is_restored_as_a_flat_cut_is(mesh_path, tmp_path, reference_planes):
    # a rough fracture face near one plane, bounded by a crease (chrepair.breaks.fracture_regions):
    # the detector sets it aside as it does a flat cap, and the mirror image replaces it
    (V, F), (Vc, Fc), region, src = _broken(mesh_path, reference_planes, tmp_path, "spot.obj", damage.cut_rough, "spot-broken.ply")
    report = repair([src], tmp_path / "out", RepairOptions())
    assert report.verdict["verdict"] == "repaired" and not report.verdict.get("forced")
    assert report.union["not_seated"] == [[]] and any(report.regions)
    assert not [w for w in report.warnings if "stands out of the input" in w]
    # what the break took is back: the complete spot's lost surface lies on the replica
    diag = M.bbox_diagonal(V)
    P, _, _ = M.sample_surface(V, F, 30000, seed=3)
    lost = P[P @ np.asarray(region["normal"]) >= region["offset"] + 0.02 * diag]
    Vr, Fr = load_mesh(tmp_path / "out" / "replica.ply")
    _, _, d = backends.closest_on_surface(Vr, Fr, lost, signed=False)
    assert len(lost) > 3000 and (d <= 0.01 * diag).mean() > 0.9


def test_mirror_image_standing_out_of_original_surface_is_left_out_and_reported(tmp_path):
    # an ellipsoid with a knob on one side, mirrored across the plane between the sides: the knob's
    # mirror image stands out of original surface, which is never replaced; the user is told how much
    import manifold3d

    body = manifold3d.Manifold.sphere(1.0, 96).scale([1.0, 0.7, 0.5])
    knob = manifold3d.Manifold.sphere(0.3, 48).translate([0.95, 0.0, 0.0])
    V, F = backends.from_manifold(body + knob)
    src = tmp_path / "knob.ply"
    trimesh.Trimesh(V, F).export(src)
    report = repair([src], None, RepairOptions(plane=(1.0, 0.0, 0.0, 0.0), force=True))
    left_out = [r for rs in report.union["not_seated"] for r in rs]
    share = sum(r["area"] for r in left_out) / M.surface_area(V, F)
    assert not any(report.regions) and left_out and max(r["seated"] for r in left_out) < 0.25
    knob_outside = M.surface_area(*backends.from_manifold(knob - body)) / M.surface_area(V, F)
    assert 0.5 * knob_outside < share < 1.5 * knob_outside
    (warning,) = [w for w in report.warnings if "stands out of the input" in w]
    assert f"{share:.1%}" in warning


def test_no_symmetry_found_writes_no_replica(tmp_path):
    src = tmp_path / "sphere.stl"
    trimesh.creation.icosphere(subdivisions=4).export(src)
    out = tmp_path / "out"
    with pytest.raises(RepairError, match="no symmetry found"):
        repair([src], out)
    assert [p.name for p in out.iterdir()] == ["report.json"]  # the refusal and its reason, no replica
    assert json.loads((out / "report.json").read_text())["verdict"]["verdict"] == "refused"
    proc = subprocess.run([sys.executable, "-m", "chrepair", "repair", str(src), "-o", str(out)], capture_output=True, text=True)
    assert proc.returncode == 3 and "no symmetry found" in proc.stderr and "Traceback" not in proc.stderr
    assert not (out / "replica.stl").exists()


def test_unreadable_fragment_names_the_file_and_writes_nothing(tmp_path):
    folder = tmp_path / "frags"
    folder.mkdir()
    for p in sorted(SAMPLE.glob("*.ply"))[:2]:
        (folder / p.name).write_bytes(p.read_bytes())
    (folder / "spot-broken.ply").write_bytes(b"")
    out = tmp_path / "out"
    with pytest.raises(MeshError, match="spot-broken.ply: file is empty"):
        repair([folder], out)
    proc = subprocess.run([sys.executable, "-m", "chrepair", "repair", str(folder), "-o", str(out)], capture_output=True, text=True)
    assert proc.returncode == 2 and "spot-broken.ply" in proc.stderr
    assert not (out / "replica.stl").exists()


def test_poisson_failure_is_a_clear_error(tmp_path):
    # three points cannot make a surface
    P = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    N = np.array([[0.0, 0, 1]] * 3)
    with pytest.raises(MergeError):
        merge([Fragment("three-points", P, None, N)])


def test_point_cloud_with_normals_is_merged_watertight(tmp_path, mesh_path):
    V, F = load_mesh(mesh_path("spot.obj"))
    P, N, _ = M.sample_surface(V, F, 30000, seed=4)
    src = tmp_path / "spot-points.ply"
    pc = trimesh.PointCloud(P)
    src.write_bytes(trimesh.exchange.ply.export_ply(pc))
    from chrepair.io import load_inputs

    frags = load_inputs([src])
    assert not frags[0].is_mesh and frags[0].N is None
    result = merge([dataclasses.replace(frags[0], N=N)], depth=7)
    assert not result.skipped
    backends.to_manifold(result.V, result.F)
    assert abs(M.signed_volume(result.V, result.F) - trimesh.Trimesh(V, F).volume) < 0.03 * trimesh.Trimesh(V, F).volume


def test_fragments_scanned_as_clouds_are_restored_across_the_lost_pieces_break_and_say_what_was_added(mesh_path, tmp_path, sample_run):
    # the sample's three pieces delivered as 8k points with normals each: the points on each other's
    # breaks are dropped, as a mesh's fracture faces are (kept, Poisson made walls inside: 13 % of the
    # volume lost); the lost piece's break is found on the points themselves, so the mirror image may
    # replace it; the points lie 0.3 % of the diagonal apart, and the surface between them is data
    folder = tmp_path / "clouds"
    folder.mkdir()
    for piece in sorted(SAMPLE.iterdir()):
        Vp, Fp = load_mesh(piece)
        P, N, _ = M.sample_surface(Vp, Fp, 8000, seed=3)
        (folder / piece.name).write_bytes(
            b"ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
            b"property float nx\nproperty float ny\nproperty float nz\nend_header\n" % len(P) + np.hstack([P, N]).astype("<f4").tobytes())
    report = repair([folder], None, RepairOptions())
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    V, F = load_mesh(mesh_path("spot.obj"))
    diag = M.bbox_diagonal(V)
    assert report.merge["fracture_points_dropped"] > 0 and report.merge["cloud_spacing"] > 0.002
    Vr, Fr = report.replica[0] / report.scale_to_output, report.replica[1]
    assert abs(M.signed_volume(Vr, Fr) / M.signed_volume(V, F) - 1.0) < 0.02
    T, _, _ = M.sample_surface(V, F, 30000, seed=9)
    assert (backends.closest_on_surface(Vr, Fr, T, signed=False)[2] < 0.01 * diag).mean() > 0.99  # the lost piece restored
    Q, _, _ = M.sample_surface(Vr, Fr, 30000, seed=9)
    assert (backends.closest_on_surface(V, F, Q, signed=True)[2] > 0.01 * diag).mean() < 0.005  # nothing outside the object
    # as much added as from the pieces as meshes (0.110 of the replica; counted wherever the points are 0.5 % of the diagonal apart: 0.365)
    _, meshes_report = sample_run
    assert abs(report.areas["added"] / report.areas["replica"] - meshes_report.areas["added"] / meshes_report.areas["replica"]) < 0.03


def test_a_clouds_normals_of_random_sign_are_made_consistent(mesh_path):
    # normals computed without orientation (each one's sign a coin toss), as some scan software exports them
    V, F = load_mesh(mesh_path("spot.obj"))
    P, N, _ = M.sample_surface(V, F, 30000, seed=4)
    sign = np.where(np.random.default_rng(0).random(len(N)) < 0.5, -1.0, 1.0)[:, None]
    cloud = Fragment("spot-points.ply", P, None, N * sign)
    result = merge([cloud], depth=7)
    assert result.info["normals_reoriented"]["spot-points.ply"] > 0.3
    volume = trimesh.Trimesh(V, F).volume
    assert abs(M.signed_volume(result.V, result.F) - volume) < 0.03 * volume
    assert "normals_reoriented" not in merge([Fragment("spot-points.ply", P, None, N)], depth=7).info  # oriented: left alone


def test_check_command_on_an_open_mesh(mesh_path, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "chrepair", "check", str(mesh_path("teapot.obj"))], capture_output=True, text=True)
    assert proc.returncode == 4 and "open_edges" in proc.stdout and "printable = False" in proc.stdout


def test_an_input_too_large_for_the_memory_is_refused_before_any_work(tmp_path, monkeypatch, capsys):
    import chrepair.repair as repair_module
    from chrepair.cli import EXIT_FAILED, main

    # 4 GB needed per the measured bytes per face, 1 GB available
    monkeypatch.setattr(repair_module, "available_memory", lambda: 2**30)
    monkeypatch.setattr(repair_module, "BYTES_PER_ELEMENT", 4 * 2**30 // 5856)
    out = tmp_path / "out"
    with pytest.raises(RepairError, match=r"spot.obj: 5856 faces/points need about 4.0 GB to repair, 1.0 GB are available"):
        repair([REPO / "samples" / "spot.obj"], out)
    assert main(["repair", str(REPO / "samples" / "spot.obj"), "-o", str(out)]) == EXIT_FAILED
    assert "decimate the scan" in capsys.readouterr().err
    assert not out.exists()
    assert repair_module.available_memory() is None or repair_module.available_memory() > 0


def test_a_scan_that_crosses_itself_is_made_printable_and_the_report_says_how(mesh_path, tmp_path):
    # the shared cow crosses itself along its middle (82 faces): its replica was repaired but not
    # printable; the fold is cut out and filled, and the report says so and how far it moved
    V, F = load_mesh(mesh_path("cow.obj"))
    report = repair([mesh_path("cow.obj")], tmp_path / "out")
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"] and report.verdict["reasons"] == []
    seams = report.union["seams"]
    # the input's own crossings are counted wholly only when the replica is left crossing
    assert seams["original_crossing"] is None and seams["refilled_inherited"] == 82 and seams["crossing_after"] == 0
    assert 0 < seams["refill_moved"] <= 0.02
    assert any("were cut out" in w and "82 of them where the input itself did" in w for w in report.warnings)
    Vs, Fs = M.weld(*load_mesh(tmp_path / "out" / "replica.stl"))
    assert M.EdgeTable(Fs).counts() == (0, 0, 0) and not backends.self_intersecting_mask(Vs, Fs).any()
    assert M.signed_volume(Vs, Fs) == pytest.approx(M.signed_volume(V, F), rel=2e-3)


def test_a_refill_that_would_split_the_replica_is_not_kept(mesh_path, reference_planes, tmp_path, monkeypatch):
    # the cow's 25 % broken half with its two shells left crossing each other (as the merge took it
    # before it united them: test_a_broken_half_whose_shells_cross_is_printable) crosses itself
    # along the seam between the body and its mirror image (439 faces after the remeshing); cut
    # out, the band's two rims were filled each on its own and the replica came out in two pieces,
    # reported printable. The part count refuses that: the replica stays in one piece and the
    # verdict says it is not printable
    from chrepair import merge as merge_module

    monkeypatch.setattr(merge_module, "united_shells", lambda V, F, source="<array>": (V, F, {}))
    V, F = load_mesh(mesh_path("cow.obj"))
    cases = dict((kind, (Vc, Fc)) for kind, Vc, Fc in damage.damage_cases(V, F, reference_planes["cow.obj"], 25))
    src = tmp_path / "cow-broken.ply"
    trimesh.Trimesh(*cases["broken-half-15"], process=False).export(src)
    report = repair([src], tmp_path / "out")
    assert report.verdict["verdict"] == "repaired" and not report.verdict["printable"]
    assert [r["rule"] for r in report.verdict["reasons"]] == ["self-intersecting"]
    Vs, Fs = M.weld(*load_mesh(tmp_path / "out" / "replica.stl"))
    assert M.part_count(Fs, len(Vs)) == 1


def test_a_ball_cut_from_a_coarse_scan_is_restored(mesh_path, tmp_path, reference_planes):
    # cheburashka's 25 % ball: its cap, most of it within two rings of its rim on this coarse mesh,
    # is found whole (chrepair.breaks.spherical_regions), so the mirror image may cover it
    V, F = load_mesh(mesh_path("cheburashka.obj"))
    P, _, _ = M.sample_surface(V, F, 2000, seed=7)
    center = P[np.random.default_rng(25).integers(len(P))]
    Vc, Fc, (region,) = damage.cut_spheres(V, F, [center], [0.25])
    src = tmp_path / "cheburashka-ball.ply"
    trimesh.Trimesh(Vc, Fc).export(src)
    report = repair([src], tmp_path / "out", RepairOptions())
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    # the lost surface whose mirror image was kept lies on the replica
    n, d0 = np.asarray(reference_planes["cheburashka.obj"]["normal"]), reference_planes["cheburashka.obj"]["offset"]
    diag = M.bbox_diagonal(V)
    Q, _, _ = M.sample_surface(V, F, 30000, seed=3)
    mirrored = Q - 2.0 * (Q @ n + d0)[:, None] * n
    c, r = np.asarray(region["center"]), region["radius"]
    lost = Q[(np.linalg.norm(Q - c, axis=1) < r - 0.01 * diag) & (np.linalg.norm(mirrored - c, axis=1) > r + 0.02 * diag)]
    Vr, Fr = load_mesh(tmp_path / "out" / "replica.ply")
    _, _, d = backends.closest_on_surface(Vr, Fr, lost, signed=False)
    # 0 % before the cap was grown (nothing added), 72 % now (cheburashka is only nearly symmetric)
    assert len(lost) > 500 and (d <= 0.01 * diag).mean() > 0.6


def test_an_open_scan_keeps_its_own_surface_and_is_restored_over_its_hole(mesh_path, tmp_path, reference_planes):
    # a scan with a hole, not capped: the hole is filled and the scan's faces kept, not its whole
    # surface made again by Poisson (on this coarse mesh 8e-5 of the diagonal off at the median)
    V, F = load_mesh(mesh_path("spot.obj"))
    n, d0 = np.asarray(reference_planes["spot.obj"]["normal"]), reference_planes["spot.obj"]["offset"]
    P, _, _ = M.sample_surface(V, F, 2000, seed=7)
    center = P[np.argmax(P @ n + d0)]
    radius = damage.sphere_region(V, F, center, 0.1)
    Vo, Fo = M.clean(V, F[np.linalg.norm(V[F].mean(axis=1) - center, axis=1) > radius])
    src = tmp_path / "spot-hole.ply"
    trimesh.Trimesh(Vo, Fo, process=False).export(src)
    report = repair([src], tmp_path / "out", RepairOptions())
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    assert report.merge["exact"] and report.merge["holes_filled"]["open_edges"] > 0 and "depth" not in report.merge
    Vr, Fr = load_mesh(tmp_path / "out" / "replica.ply")
    diag = M.bbox_diagonal(V)
    Q, _, _ = M.sample_surface(Vo, Fo, 20000, seed=3)
    away = Q[np.linalg.norm(Q - center, axis=1) > radius + 0.02 * diag]
    _, _, d = backends.closest_on_surface(Vr, Fr, away, signed=False)
    assert (d < 1e-5 * diag).mean() > 0.99
    # and the lost surface whose mirror image was kept lies on the replica
    S, _, _ = M.sample_surface(V, F, 30000, seed=3)
    mirrored = S - 2.0 * (S @ n + d0)[:, None] * n
    lost = S[(np.linalg.norm(S - center, axis=1) < radius - 0.01 * diag) & (np.linalg.norm(mirrored - center, axis=1) > radius + 0.02 * diag)]
    _, _, d = backends.closest_on_surface(Vr, Fr, lost, signed=False)
    assert len(lost) > 500 and (d <= 0.01 * diag).mean() > 0.9


def test_fragments_with_scanner_holes_keep_their_surface_and_give_the_samples_replica(sample_run, tmp_path):
    # the sample's pieces each with three holes where a scanner saw nothing (off the breaks): they are
    # capped and united exactly, not made again by Poisson, and the replica is the closed pieces' one
    out, base = sample_run
    folder = tmp_path / "holed"
    folder.mkdir()
    pieces = [load_mesh(path) for path in sorted(SAMPLE.glob("*.ply"))]
    Vall, Fall = M.concatenate(pieces)
    for k, (path, (V, F)) in enumerate(zip(sorted(SAMPLE.glob("*.ply")), pieces)):
        others = M.concatenate([p for j, p in enumerate(pieces) if j != k])
        _, _, d = backends.closest_on_surface(*others, V[F].mean(axis=1), signed=False)
        on_break = d < 1e-3 * M.bbox_diagonal(Vall)  # the faces another piece covers
        trimesh.Trimesh(V, damage.scan_holes(V, F, count=3, radius=0.02, keep=on_break, seed=k), process=False).export(folder / path.name)
    report = repair([folder], tmp_path / "out", RepairOptions())
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    assert report.merge["exact"] is True
    assert len(report.merge["holes_filled"]) == 3 and "input_surface_moved" not in report.merge
    assert report.volumes["merged"] == pytest.approx(base.volumes["merged"], rel=2e-3)  # the caps' flats lose a little
    assert report.volumes["replica"] == pytest.approx(base.volumes["replica"], rel=2e-3)
    # as much of the pieces' own surface lies on the replica (within 1e-5 of the diagonal) as of the
    # closed pieces' on theirs (the rest: the breaks the union removes, the seams); Poisson's: 4 %
    tol = 1e-5 * M.bbox_diagonal(Vall)
    Vh, Fh = M.concatenate([load_mesh(path) for path in sorted(folder.glob("*.ply"))])
    share, _ = _surface_share_within(Vh, Fh, *load_mesh(tmp_path / "out" / "replica.ply"), tol)
    closed_share, _ = _surface_share_within(Vall, Fall, *load_mesh(out / "replica.ply"), tol)
    assert closed_share > 0.6 and share > closed_share - 0.01


def _pieces_folder(pieces, folder):
    """The pieces ``[(V, F), ...]`` written as ``piece-k.ply`` into a new ``folder``, as the benchmarks give them."""
    folder.mkdir()
    for k, (V, F) in enumerate(pieces):
        trimesh.Trimesh(V, F, process=False).export(folder / f"piece-{k}.ply")
    return folder


def test_pieces_cut_by_software_are_merged_by_poisson_and_given_their_own_surface_back(mesh_path, reference_planes, tmp_path):
    # the completion benchmark's fragment case: pieces that share their break planes exactly pinch when
    # united, so Poisson's surface stands for them in the detection and the union; then the replica gets
    # the pieces' scanned surface back wherever Poisson's lies within 0.25 % of the diagonal of it
    V, F = load_mesh(mesh_path("cheburashka.obj"))
    ref = reference_planes["cheburashka.obj"]
    kept, (Vd, Fd) = damage.fragment_case(V, F, ref["normal"], ref["offset"])
    report = repair([_pieces_folder(kept, tmp_path / "pieces")], tmp_path / "out", RepairOptions())
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    assert not report.merge["exact"] and "non-manifold edges" in report.merge["exact_reason"]
    assert report.union["pieces_surface"]["kept_exactly"] > 0.85
    assert any("put back wherever it lies within 0.25%" in w for w in report.warnings)
    assert not any("remade by screened Poisson" in w for w in report.warnings)
    # the pieces' outer surface, away from the dropped piece, lies on the written replica (Poisson's: 5 %)
    diag = M.bbox_diagonal(V)
    P, _, _ = M.sample_surface(*M.concatenate(kept), 30000, seed=3)
    outer = backends.closest_on_surface(V, F, P, signed=False)[2] < 1e-6 * diag  # not on a break
    apart = backends.closest_on_surface(Vd, Fd, P, signed=False)[2] > 0.02 * diag
    Vr, Fr = load_mesh(tmp_path / "out" / "replica.stl")
    d = backends.closest_on_surface(Vr, Fr, P[outer & apart], signed=False)[2]
    assert (d < 1e-5 * diag).mean() > 0.9
    assert report.volumes["replica"] == pytest.approx(trimesh.Trimesh(V, F).volume * report.scale_to_output**3, rel=0.01)


def test_a_put_back_surface_that_does_not_print_gives_way_to_the_judged_replica():
    from chrepair.repair import _checked_choice

    box = trimesh.creation.box()
    other = trimesh.creation.box().apply_translation([0.5, 0.3, 0.2])
    crossing = M.concatenate([(box.vertices, box.faces), (other.vertices, other.faces)])  # two shells through each other
    union_info = {"pieces_surface": {"kept_exactly": 0.9}}
    (Vmm, F, check, _), kept = _checked_choice(crossing, (box.vertices, box.faces), 1.0, M.bbox_diagonal(box.vertices), union_info,
                                               (box.vertices, box.faces))
    assert kept is None and check.printable and len(F) == 12
    assert union_info["pieces_surface"]["reason"].startswith("with it the replica is not printable (")
    assert union_info["seams"]["crossing_before"] == 0  # the judged replica's own check
    # a put-back replica that prints is kept
    union_info = {"pieces_surface": {"kept_exactly": 0.9}}
    (_, F, check, _), kept = _checked_choice((box.vertices, box.faces), (other.vertices, other.faces), 1.0, 1.7, union_info,
                                             (box.vertices, box.faces))
    assert kept is not None and check.printable and "reason" not in union_info["pieces_surface"]


def test_a_put_back_surface_whose_seams_cross_is_put_back_again_around_the_crossing_faces():
    from chrepair.repair import _checked_choice

    box = trimesh.creation.box()
    other = trimesh.creation.box().apply_translation([0.5, 0.3, 0.2])
    crossing = M.concatenate([(box.vertices, box.faces), (other.vertices, other.faces)])
    asked = []

    def again(faces):  # as resurfaced(..., also=faces) would answer: a second result, which prints
        asked.append(faces)
        return (other.vertices, other.faces), {"cells": 7, "kept_exactly": 0.8, "seconds": 1.0}

    union_info = {"pieces_surface": {"kept_exactly": 0.9, "seconds": 2.0}}
    (_, F, check, _), kept = _checked_choice(crossing, (box.vertices, box.faces), 1.0, 1.7, union_info, (box.vertices, box.faces), again)
    assert kept is not None and check.printable and len(F) == 12
    (Va, Fa), = asked
    # given in input units (the written mesh's float32 positions): the faces of the first result that cross
    ps = union_info["pieces_surface"]
    assert 0 < len(Fa) == ps["first_round_crossing"] < len(crossing[1])
    assert cKDTree(crossing[0]).query(Va[np.unique(Fa)])[0].max() < 1e-6
    assert ps["cells"] == 7 and ps["seconds"] == 3.0 and "reason" not in ps
    # a second result that crosses too: the judged replica, and the reason says both
    union_info = {"pieces_surface": {"kept_exactly": 0.9}}
    (_, F, check, _), kept = _checked_choice(crossing, (box.vertices, box.faces), 1.0, 1.7, union_info, (box.vertices, box.faces),
                                             lambda faces: (crossing, {"cells": 7, "seconds": 1.0}))
    assert kept is None and check.printable and len(F) == 12
    assert "kept Poisson's solid around the" in union_info["pieces_surface"]["reason"]


def _repaired_fragment_set(path, ref, seed, tmp_path):
    """The repair's report on the refusal benchmark's fragment set ``seed`` of the mesh at ``path`` (plane ``ref``)."""
    V, F = load_mesh(path)
    kept, _ = damage.fragment_set(V, F, ref["normal"], ref["offset"], seed=seed)
    return repair([_pieces_folder(kept, tmp_path / "pieces")], tmp_path / "out", RepairOptions())


def test_homers_fragment_set_keeps_its_surface_and_prints(mesh_path, reference_planes, tmp_path):
    # the refusal benchmark's first fragment set of homer: with the pieces' surface put back, the seams
    # between theirs and Poisson's cross at 9 faces once written, and MeshLab's remeshing of them gives one of two
    # results depending on the directory pymeshlab is installed in (docs/algorithm.md): none left, or 7; then
    # the surface is put back again with Poisson's solid kept around those 7 faces, and that prints
    report = _repaired_fragment_set(mesh_path("homer.obj"), reference_planes["homer.obj"], 0, tmp_path)
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    ps = report.union["pieces_surface"]
    assert report.check["self_intersecting_faces"] == 0 and "reason" not in ps and ps["kept_exactly"] > 0.65
    assert ps.get("first_round_crossing") in (None, 7)
    assert any("put back wherever it lies within" in w for w in report.warnings)
    assert not any("remade by screened Poisson" in w for w in report.warnings)


def test_a_put_back_surface_that_strays_is_made_again_with_the_cells_where_the_solids_part_deeply(mesh_path, reference_planes, tmp_path):
    # the refusal benchmark's first fragment set of cheburashka: one piece holds a detached fleck, which Poisson
    # thins. The first put-back surface, with cells only where the two surfaces part, kept a core of the pieces'
    # solid there: 1 part against the judged replica's 2, 1.0 % of the diagonal from it. Made again with the cells
    # where the two solids part deeply, it has 2 parts, lies within the tolerance of the judged replica and prints
    from chrepair.resurface import MAX_DEVIATION, TOLERANCE

    report = _repaired_fragment_set(mesh_path("cheburashka.obj"), reference_planes["cheburashka.obj"], 0, tmp_path)
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    ps = report.union["pieces_surface"]
    assert "reason" not in ps and ps["deep_cells"] > 0 and ps["kept_exactly"] > 0.65
    assert ps["deviation"]["max"] <= MAX_DEVIATION * TOLERANCE
    Vr, Fr = M.weld(*report.replica)
    assert M.part_count(Fr, len(Vr)) == 2


def test_a_broken_half_whose_shells_cross_is_printable(mesh_path, tmp_path, reference_planes):
    # the cow's 25 % broken half: two closed shells passing through each other (the severed tip of
    # the tail reaches into the body); the seams of the mirror image over them crossed at 439 faces
    # (a band the refill could not cut out without splitting the replica); united first, it prints
    V, F = load_mesh(mesh_path("cow.obj"))
    (_, Vc, Fc), = [c for c in damage.damage_cases(V, F, reference_planes["cow.obj"], 25) if c[0] == "broken-half-15"]
    src = tmp_path / "cow-broken.ply"
    trimesh.Trimesh(Vc, Fc, process=False).export(src)
    report = repair([src], tmp_path / "out", RepairOptions())
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    assert report.merge["shells_united"] == 2 and report.check["self_intersecting_faces"] == 0
    assert any("closed shells pass through each other" in w for w in report.warnings)


def test_a_scan_that_folds_through_itself_is_repaired_from_its_own_surface_and_says_where_it_was_patched(folded_slab, tmp_path):
    V, F = folded_slab
    src = tmp_path / "slab.ply"
    trimesh.Trimesh(V, F, process=False).export(src)
    # a square slab has planes at 45° as good as each other: the plane is given (the hole at x = 0.7 has its mirror at x = -0.7)
    report = repair([src], tmp_path / "out", RepairOptions(plane=(1.0, 0.0, 0.0, 0.0)))
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"] and report.check["self_intersecting_faces"] == 0
    folds = report.merge["folds_patched"]
    assert report.merge["exact"] and folds["folds"] >= 1
    warning, = [w for w in report.warnings if "crosses itself in" in w]
    assert f"{folds['share']:.1%} of its surface" in warning and "Poisson" in warning
    assert not any("remade by screened Poisson" in w for w in report.warnings)  # the rest of the scan is its own


def test_an_input_far_from_the_origin_is_repaired_relative_to_a_point_near_it(sample_run, tmp_path):
    # a scan in survey coordinates: the sample 4.5e5 units from the origin, written exactly (float64 text);
    # in float32, or in volumes summed from the origin, its shape would be rounded away
    _, base = sample_run
    origin = np.array([4e5, -2e5, 1e5])
    folder = tmp_path / "far"
    folder.mkdir()
    for path in sorted(SAMPLE.glob("*.ply")):
        V, F = load_mesh(path)
        lines = [f"v {x!r} {y!r} {z!r}" for x, y, z in (V + origin).tolist()] + [f"f {a} {b} {c}" for a, b, c in (F + 1).tolist()]
        (folder / f"{path.stem}.obj").write_text("\n".join(lines) + "\n")
    report = repair([folder], None)
    assert report.input_origin == origin.tolist()
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    assert "input_origin" in report.warnings[0] and not any("float32" in w for w in report.warnings)  # the file kept every digit
    # the same replica, relative to input_origin (its faces in another order: the OBJ reader orders them its way)
    (V, F), (Vb, Fb) = report.replica, base.replica
    assert len(F) == len(Fb)
    corners, corners_b = np.sort(V[F].reshape(len(F), 9), axis=1), np.sort(Vb[Fb].reshape(len(Fb), 9), axis=1)
    assert cKDTree(corners_b).query(corners)[0].max() < 1e-9 * M.bbox_diagonal(Vb)
    assert report.volumes["replica"] == pytest.approx(base.volumes["replica"], rel=1e-9)
    # a plane given by hand is in the input's frame
    n, d = np.array(base.planes[0]["normal"]), base.planes[0]["offset"]
    given = repair([folder], None, RepairOptions(plane=(*n.tolist(), d - float(n @ origin))))
    assert given.verdict["verdict"] == "repaired"
    assert given.planes[0]["offset"] == pytest.approx(d, abs=1e-6)


def test_fragments_with_faces_wound_at_random_give_the_samples_replica(sample_run, tmp_path):
    # a scan exported with faces wound at random: repaired as the coherent one, and the report says so
    _, base = sample_run
    rng = np.random.default_rng(2)
    folder = tmp_path / "wound"
    folder.mkdir()
    for path in sorted(SAMPLE.glob("*.ply")):
        V, F = load_mesh(path)
        flip = rng.random(len(F)) < 0.4
        F[flip] = F[flip][:, ::-1]
        trimesh.Trimesh(V, F, process=False).export(folder / path.name)
    report = repair([folder], None)
    assert report.verdict["verdict"] == "repaired" and report.verdict["printable"]
    assert sorted(report.merge["faces_reoriented"]) == sorted(str(folder / p.name) for p in SAMPLE.glob("*.ply"))
    assert any("wound against their neighbours" in w for w in report.warnings)
    (V, F), (Vb, Fb) = report.replica, base.replica
    assert len(F) == len(Fb) and np.array_equal(np.sort(V, axis=0), np.sort(Vb, axis=0))
    assert report.volumes["replica"] == pytest.approx(base.volumes["replica"], rel=1e-12)


def test_an_stl_far_from_the_origin_is_reported_rounded_by_its_own_file_even_when_refused(tmp_path):
    # STL stores float32: 3e5 units away a 3.7-unit box is stored to 1/32 of a unit, whatever the repair does
    path = tmp_path / "far-box.stl"
    trimesh.creation.box(extents=(1.0, 2.0, 3.0)).apply_translation((3e5, 0.0, 0.0)).export(path)
    proc = subprocess.run([sys.executable, "-m", "chrepair", "repair", str(path), "-o", str(tmp_path / "out")], capture_output=True, text=True)
    assert proc.returncode == 3 and "Traceback" not in proc.stderr  # a box: no plane stands out
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["input_origin"] == [3e5, 0.0, 0.0]
    assert "relative to input_origin" in report["warnings"][0]
    assert "rounds them to 0.0312 input units" in report["warnings"][1]
    assert "stored in float32" in proc.stderr


def test_poissons_smoothing_of_a_mesh_input_is_warned_about_and_a_kept_surface_is_not():
    from chrepair.repair import _smoothing_warnings

    sphere = trimesh.creation.icosphere(4)
    V, F = sphere.vertices, sphere.faces[sphere.triangles_center[:, 2] < 0.6]
    dented = V.copy()
    dented[dented[:, 0] > 0.5, 0] -= 1.4  # a third pushed through the rest: the mesh cannot be kept as it is
    remade = merge([Fragment("dented", dented, F)], depth=6, points=20000)
    (warning,) = _smoothing_warnings(remade, 2000.0)
    share = remade.info["input_surface_moved"]["share"]
    assert f"{share:.1%} of it lies farther than 5 mm" in warning and "more than folds to patch" in warning
    assert _smoothing_warnings(merge([Fragment("open", V, F)], depth=6, points=20000), 2000.0) == []  # its holes filled, kept
    P = trimesh.sample.sample_surface_even(sphere, 5000, seed=1)[0]
    cloud = merge([Fragment("cloud", P, None, P)], depth=6, points=20000)  # outward normals
    assert _smoothing_warnings(cloud, 2000.0) == []  # a point cloud is always remade
