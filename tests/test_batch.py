"""Batch repair: resume, isolation and limits, interrupts, kills, the review page, recipes, Dask.

Every batch here runs the real command line (``python -m chrepair batch``) on
real meshes; faults are real (a truncated file, a NaN vertex, a featureless
sphere, a worker killed with SIGSEGV, an object over its time limit, the
batch itself killed with SIGINT and SIGKILL).
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import trimesh

from chrepair import damage
from chrepair.batch.isolate import worker_environment
from chrepair.batch.manifest import VOLATILE
from chrepair.io import load_mesh

REPO = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium")
REPLICA_FILES = ("replica.stl", "replica.3mf", "replica.ply", "overlay.ply", "overlay.glb", "deviation.ply", "before_after.png")


def chrepair(*args, **kw):
    return subprocess.run([sys.executable, "-m", "chrepair", *map(str, args)], capture_output=True, text=True, cwd=REPO, **kw)


def start(*args):
    return subprocess.Popen([sys.executable, "-m", "chrepair", *map(str, args)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO)


def spot_cut(mesh_path, path, normal, share):
    V, F = load_mesh(mesh_path("spot.obj"))
    Vc, Fc, _ = damage.cut_halfspace(V, F, normal, share)
    trimesh.Trimesh(Vc, Fc).export(path)


@pytest.fixture(scope="module")
def collection(tmp_path_factory, mesh_path):
    """Three repairable objects: two cut copies of spot (PLY and STL of one name) and a fragment folder."""
    root = tmp_path_factory.mktemp("collection")
    spot_cut(mesh_path, root / "vase.ply", [0.9, 0.0, -0.43], 0.2)
    spot_cut(mesh_path, root / "vase.stl", [0.8, 0.3, -0.5], 0.15)
    shutil.copytree(REPO / "samples" / "spot-fragments", root / "frags")
    return root


@pytest.fixture(scope="module")
def uninterrupted(collection, tmp_path_factory):
    """The reference: the collection repaired in one run by 2 local workers."""
    out = tmp_path_factory.mktemp("uninterrupted") / "out"
    proc = chrepair("batch", collection, "-o", out, "--workers", 2)
    assert proc.returncode == 0, proc.stderr
    return out


def stable_manifest(out):
    objects = json.loads((out / "manifest.json").read_text())["objects"]
    return {name: {k: v for k, v in rec.items() if k not in VOLATILE} for name, rec in objects.items()}


def output_bytes(out):
    return {(name, f): (out / name / f).read_bytes() for name in ("vase-ply", "vase-stl", "frags") for f in REPLICA_FILES}


def test_uninterrupted_batch_repairs_every_object_under_a_unique_name(uninterrupted):
    manifest = stable_manifest(uninterrupted)
    assert sorted(manifest) == ["frags", "vase-ply", "vase-stl"]  # vase.ply and vase.stl do not collide
    assert all(rec["state"] == "repaired" and rec["printable"] for rec in manifest.values())
    summary = json.loads((uninterrupted / "summary.json").read_text())
    assert summary["counts"]["repaired"] == 3 and summary["units"] == "mm"
    assert (uninterrupted / "summary.csv").read_text().count("\n") == 4
    assert not (uninterrupted / ".work").exists()
    # files and folders follow the umask (022 here), not mkstemp's 0600
    assert (uninterrupted / "vase-ply" / "replica.stl").stat().st_mode & 0o777 == 0o666 & ~current_umask()
    assert (uninterrupted / "vase-ply").stat().st_mode & 0o777 == 0o777 & ~current_umask()


def current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_interrupted_and_killed_batches_resume_to_the_uninterrupted_result(collection, uninterrupted, tmp_path):
    out = tmp_path / "out"
    # Ctrl-C: stops scheduling, cancels the running objects, writes the manifest, one line, exit 130
    proc = start("batch", collection, "-o", out, "--workers", 1)
    time.sleep(4)
    proc.send_signal(signal.SIGINT)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and stderr.strip().splitlines()[-1].startswith("chrepair: interrupted:")
    states = {rec["state"] for rec in json.loads((out / "manifest.json").read_text())["objects"].values()}
    assert "pending" in states and "failed" not in states
    assert (out / "index.html").exists()

    # SIGKILL once an object is finished: no orphan worker is left, the next run resumes
    proc = start("batch", collection, "-o", out, "--workers", 1)
    deadline = time.time() + 120
    while time.time() < deadline:
        objects = json.loads((out / "manifest.json").read_text())["objects"]
        if sum(rec["state"] == "repaired" for rec in objects.values()) >= 1 and any(rec["state"] == "pending" for rec in objects.values()):
            break
        time.sleep(0.3)
    proc.kill()
    proc.wait()
    time.sleep(1)
    assert not _workers_writing_into(out), "a worker outlived the killed batch"

    proc = chrepair("batch", collection, "-o", out, "--workers", 2)
    assert proc.returncode == 0, proc.stderr
    assert "finished before" in proc.stderr
    assert stable_manifest(out) == stable_manifest(uninterrupted)
    assert output_bytes(out) == output_bytes(uninterrupted)


def _workers_writing_into(out):
    found = []
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            text = cmdline.read_bytes().decode(errors="replace")
        except OSError:
            continue
        if "chrepair.batch.worker" in text and str(out) in text:
            found.append(text)
    return found


def test_faults_are_recorded_per_object_and_a_rerun_completes_only_what_is_missing(tmp_path, mesh_path):
    scans = tmp_path / "scans"
    scans.mkdir()
    spot_cut(mesh_path, scans / "a-good.ply", [0.9, 0.0, -0.43], 0.2)
    spot_cut(mesh_path, scans / "victim.ply", [0.8, 0.3, -0.5], 0.15)
    full = (scans / "a-good.ply").read_bytes()
    (scans / "truncated.ply").write_bytes(full[: len(full) // 3])
    (scans / "nan.obj").write_text("v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n")
    trimesh.creation.icosphere(subdivisions=4).export(scans / "sphere.stl")
    out = tmp_path / "out"

    proc = start("batch", scans, "-o", out, "--workers", 2)
    killed = _kill_worker_of(out, "victim-ply", signal.SIGSEGV, timeout=60)  # a native crash
    stdout, stderr = proc.communicate(timeout=300)
    assert killed
    assert proc.returncode == 4, stderr
    records = {r["name"]: r for r in json.loads((out / "summary.json").read_text())["objects"]}
    assert records["a-good-ply"]["state"] == "repaired" and (out / "a-good-ply" / "replica.stl").exists()
    assert records["sphere-stl"]["state"] == "refused" and records["sphere-stl"]["reasons"]
    assert sorted(records["sphere-stl"]["files"]) == ["input.png", "report.json"]  # what was refused, to look at
    assert 'src="sphere-stl/input.png"' in (out / "index.html").read_text()
    assert (records["truncated-ply"]["kind"], records["nan-obj"]["kind"]) == ("bad-input", "bad-input")
    assert "truncated.ply" in records["truncated-ply"]["error"] and "non-finite" in records["nan-obj"]["error"]
    assert records["victim-ply"]["kind"] == "crash" and "SIGSEGV" in records["victim-ply"]["error"]
    assert not (out / "victim-ply").exists()  # nothing half-written
    good_mtime = (out / "a-good-ply" / "report.json").stat().st_mtime_ns
    # the review order puts failures first
    assert [r["state"] for r in json.loads((out / "summary.json").read_text())["objects"]][:3] == ["failed"] * 3

    # a plain rerun keeps everything; --retry-failed redoes only the failures (the crashed one now completes)
    proc = chrepair("batch", scans, "-o", out, "--workers", 2)
    assert proc.stderr.count("(finished before, inputs") == 5, proc.stderr
    proc = chrepair("batch", scans, "-o", out, "--workers", 2, "--retry-failed")
    records = {r["name"]: r for r in json.loads((out / "summary.json").read_text())["objects"]}
    assert records["victim-ply"]["state"] == "repaired"
    assert proc.stderr.count("(finished before, inputs") == 2  # the repaired and the refused object
    assert (out / "a-good-ply" / "report.json").stat().st_mtime_ns == good_mtime


def test_an_object_over_its_time_limit_is_stopped_and_recorded(collection, tmp_path):
    # a repair of spot takes 12 s or more here
    proc = chrepair("run", "pipelines/batch-repair.toml", collection / "vase.ply", "-o", tmp_path / "out", "--time-limit", 3)
    assert proc.returncode == 4, proc.stderr
    record = json.loads((tmp_path / "out" / "summary.json").read_text())["objects"][0]
    assert record["kind"] == "timeout" and "over the time limit of 3 s" in record["error"] and 3 <= record["seconds"] < 5
    assert not (tmp_path / "out" / "vase-ply").exists()  # nothing half-written


def _kill_worker_of(out, name, sig, timeout):
    """Send ``sig`` to the worker repairing ``name`` once it has run a second; whether one was found."""
    marker = f"{out}/.work/{name}/job.json"
    deadline = time.time() + timeout
    while time.time() < deadline:
        for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
            try:
                text = cmdline.read_bytes().decode(errors="replace")
            except OSError:
                continue
            if "chrepair.batch.worker" in text and marker in text:
                time.sleep(1.0)
                os.kill(int(cmdline.parent.name), sig)
                return True
        time.sleep(0.1)
    return False


def test_a_dask_cluster_gives_the_outputs_of_the_local_pool(collection, uninterrupted, tmp_path):
    distributed = pytest.importorskip("dask.distributed", reason="the test set-up installs dask[distributed]")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        proc = chrepair("batch", collection, "-o", tmp_path / "out", "--scheduler", cluster.scheduler_address)
        with distributed.Client(cluster) as client:
            worker_env = client.submit(lambda: dict(os.environ), pure=False).result()
            repair_env = client.submit(worker_environment, {"detect_processes": 1}, pure=False).result()
    # the nanny's settings for its task threads slow a repair 9-20 %: not passed on to the repair's process
    assert worker_env.get("MALLOC_TRIM_THRESHOLD_") == "65536" and worker_env.get("OMP_NUM_THREADS") == "1"
    assert "MALLOC_TRIM_THRESHOLD_" not in repair_env and (repair_env.get("OMP_NUM_THREADS") != "1" or os.environ.get("OMP_NUM_THREADS") == "1")
    assert repair_env["OPENBLAS_NUM_THREADS"] == "1" and repair_env["CHREPAIR_DETECT_PROCESSES"] == "1"
    assert proc.returncode == 0, proc.stderr
    assert stable_manifest(tmp_path / "out") == stable_manifest(uninterrupted)
    assert output_bytes(tmp_path / "out") == output_bytes(uninterrupted)


@pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is installed by scripts/setup.sh test")
def test_review_page_lists_every_object_and_its_viewer_draws_in_a_real_browser(uninterrupted, tmp_path):
    from playwright.sync_api import sync_playwright

    args = ["--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync"]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=args)
        page = browser.new_page(viewport={"width": 1100, "height": 800})
        errors, requests = [], []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.on("request", lambda r: requests.append(r.url))
        page.goto((uninterrupted / "index.html").as_uri())  # opened from disk, as a curator would
        names = page.locator("#objects tbody tr td.name").all_inner_texts()
        assert sorted(n.splitlines()[0] for n in names) == ["frags", "vase-ply", "vase-stl"]
        assert page.locator("#objects tbody tr td.thumb img").count() == 3
        page.locator('button.view[data-name="vase-ply"]').click()
        page.wait_for_function("['drawn', 'error'].includes(document.body.dataset.viewer)", timeout=30000)
        assert page.evaluate("document.body.dataset.viewer") == "drawn", page.locator("#viewer-status").text_content()
        page.wait_for_timeout(300)
        shot = tmp_path / "viewer.png"
        page.locator("#viewer-canvas").screenshot(path=shot)
        browser.close()
    assert errors == []
    assert all(url.startswith(("file://", "data:")) for url in requests), requests  # nothing from the network
    from PIL import Image

    pixels = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    drawn = np.abs(pixels - 255).sum(axis=2) > 30
    h, w = drawn.shape
    assert drawn[h // 4: 3 * h // 4, w // 4: 3 * w // 4].mean() > 0.05  # the model, in the middle of the view
    orange = (pixels[..., 0] > 150) & (pixels[..., 2] < 90) & (pixels[..., 0] - pixels[..., 2] > 80)
    assert orange.sum() > 50  # the added surface is drawn in orange


def test_recipes_choose_the_outputs_and_a_bad_key_is_refused_by_name(collection, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[repair]\ndepht = 7\n")
    proc = chrepair("run", bad, collection / "vase.ply", "-o", tmp_path / "x")
    assert proc.returncode == 2 and "bad.toml" in proc.stderr and "depht" in proc.stderr
    bad.write_text("[print]\nnozzle = -0.4\n")
    proc = chrepair("run", bad, collection / "vase.ply", "-o", tmp_path / "x")
    assert proc.returncode == 2 and "nozzle" in proc.stderr
    assert not (tmp_path / "x").exists()

    # the two recipes run at once, as two batches in two folders may
    overlays = start("run", "pipelines/overlay-export.toml", collection / "vase.ply", "-o", tmp_path / "overlays")
    # a printer that cannot make walls thinner than 5 mm: spot (1.7 mm across) is not printable on it
    recipe = tmp_path / "coarse-printer.toml"
    recipe.write_text((REPO / "pipelines" / "print-prep.toml").read_text().replace("min_wall = 0.8", "min_wall = 5.0"))
    printing = start("run", recipe, collection / "vase.ply", "-o", tmp_path / "print")
    stderr = overlays.communicate(timeout=600)[1]
    assert overlays.returncode == 0, stderr
    written = sorted(p.name for p in (tmp_path / "overlays" / "vase-ply").iterdir())
    assert written == ["before_after.png", "deviation.ply", "overlay.glb", "overlay.ply", "report.json"]

    stderr = printing.communicate(timeout=600)[1]
    assert printing.returncode == 4, stderr
    record = json.loads((tmp_path / "print" / "summary.json").read_text())["objects"][0]
    assert record["kind"] == "not-printable" and [r["rule"] for r in record["reasons"]] == ["thin-wall"]
    assert sorted(p.name for p in (tmp_path / "print" / "vase-ply").iterdir()) == ["before_after.png", "replica.3mf", "replica.stl", "report.json"]


def test_two_batches_never_write_into_one_folder(collection, tmp_path):
    out = tmp_path / "out"
    first = start("batch", collection, "-o", out, "--workers", 1)
    deadline = time.time() + 30
    while not (out / "manifest.json").exists() and time.time() < deadline:
        time.sleep(0.1)
    second = chrepair("batch", collection, "-o", out)
    first.send_signal(signal.SIGINT)
    first.communicate(timeout=60)
    assert second.returncode == 2 and "another chrepair batch" in second.stderr


def test_an_object_over_its_memory_limit_is_stopped_and_recorded(collection, tmp_path):
    # a repair of spot needs ~400 MB resident; 0.15 GB is far below
    proc = chrepair("run", "pipelines/batch-repair.toml", collection / "vase.ply", "-o", tmp_path / "out", "--memory-limit", 0.15)
    assert proc.returncode == 4, proc.stderr
    record = json.loads((tmp_path / "out" / "summary.json").read_text())["objects"][0]
    assert record["kind"] == "memory" and "over the limit of 0.15 GB" in record["error"]
    assert not (tmp_path / "out" / "vase-ply").exists()
