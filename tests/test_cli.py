import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import trimesh

from chrepair.cli import EXIT_BAD_INPUT, EXIT_NO_SYMMETRY, EXIT_OK, main
from chrepair.repair import OUTPUT_FILES


def _run(*args):
    return subprocess.run([sys.executable, "-m", "chrepair", *map(str, args)], capture_output=True, text=True)


def test_detect_prints_and_writes_json(mesh_path, reference_planes, tmp_path):
    out = tmp_path / "planes.json"
    proc = _run("detect", mesh_path("spot.obj"), "--json", out)
    assert proc.returncode == EXIT_OK, proc.stderr
    assert "plane 0: normal" in proc.stdout
    data = json.loads(out.read_text())
    p = data["planes"][0]
    n_ref = np.array(reference_planes["spot.obj"]["normal"])
    assert abs(abs(np.dot(p["normal"], n_ref)) - 1) < 1e-4
    assert isinstance(p["offset"], float) and p["weight"] > 0
    # spot is closed and symmetric: its mirror image runs through none of it, and the line says so with the score
    assert p["buried_share"] == p["deep_buried_share"] == 0.0 and f"score {p['score']:.3f}" in proc.stdout and "buried 0.0% (deeper than 3 %: 0.00%)" in proc.stdout
    assert data["verdict"] == "trusted" and data["reasons"] == [] and "trusted: the repair would mirror about this plane" in proc.stdout


def test_detect_finds_the_plane_the_repair_would_use_on_a_cut_scan(mesh_path, reference_planes, tmp_path):
    # cheburashka with 40 % cut away across its plane: its flat cap makes a plane 87 deg off score best on the surface
    # as given (0.576 against 0.538); the cap read as a break, the right plane is the one the repair mirrors about
    from chrepair import damage
    from chrepair.io import load_mesh
    from chrepair.planes import plane_errors

    V, F = load_mesh(mesh_path("cheburashka.obj"))
    ref = reference_planes["cheburashka.obj"]
    Vc, Fc, _ = damage.cut_halfspace(V, F, damage.tilted(ref["normal"], 20.0), 0.40)
    path, out = tmp_path / "cheburashka-cut-40.ply", tmp_path / "planes.json"
    trimesh.Trimesh(Vc, Fc, process=False).export(path)
    proc = _run("detect", path, "--json", out)
    assert proc.returncode == EXIT_OK, proc.stdout + proc.stderr
    data = json.loads(out.read_text())
    p = data["planes"][0]
    angle, offset = plane_errors(np.array(p["normal"]), p["offset"], np.array(ref["normal"]), ref["offset"], V)
    assert angle < 2.0 and offset < 0.005
    assert data["verdict"] == "trusted" and data["rival"]["set_aside_by_breaks"] and data["rival"]["angle"] > 80
    assert "set aside because the breaks explain" in proc.stderr
    # every plane asked for, as `repair --planes all` asks: the breaks set the 87 deg plane aside there too, and a
    # third plane the data does not support (0.462) is left out, with a warning, instead of refusing the right one
    proc = _run("detect", path, "--all", "--json", out)
    assert proc.returncode == EXIT_OK, proc.stdout + proc.stderr
    data = json.loads(out.read_text())
    assert [round(q["score"], 3) for q in data["planes"]] == [round(p["score"], 3)] and data["rival"]["set_aside_by_breaks"]
    (left_out,) = [w for w in data["warnings"] if "it is left out" in w]
    assert left_out.startswith("plane 1's mirror agreement is too weak to trust: mirror score 0.4")


def test_detect_refuses_what_the_repair_would_refuse_and_measures_a_hand_plane(mesh_path, tmp_path):
    out = tmp_path / "fandisk.json"
    proc = _run("detect", mesh_path("fandisk.obj"), "--json", out)  # not symmetric
    assert proc.returncode == EXIT_NO_SYMMETRY
    data = json.loads(out.read_text())
    assert data["verdict"] == "refused" and [r["rule"] for r in data["reasons"]] == ["weak-mirror-agreement"]
    assert data["planes"] and "refused: the repair would make no replica" in proc.stdout and "weak-mirror-agreement" in proc.stdout
    # spot's plane x = 0 turned 30 deg about z, given by hand: the data contradicts it
    proc = _run("detect", mesh_path("spot.obj"), "--plane", f"{np.cos(np.pi / 6)},{np.sin(np.pi / 6)},0,0", "--json", out)
    assert proc.returncode == EXIT_NO_SYMMETRY
    data = json.loads(out.read_text())
    assert data["planes"][0]["source"] == "given" and "plane-contradicted" in [r["rule"] for r in data["reasons"]]


def test_detect_all_sorted_by_weight(mesh_path, tmp_path, capsys):
    out = tmp_path / "all.json"
    assert main(["detect", str(mesh_path("cow.obj")), "--all", "--json", str(out)]) == EXIT_OK
    weights = [p["weight"] for p in json.loads(out.read_text())["planes"]]
    assert weights and weights == sorted(weights, reverse=True)


def test_bad_input_gives_a_clear_message_and_nonzero_exit(tmp_path):
    bad = tmp_path / "broken.ply"
    bad.write_bytes(b"")
    out = tmp_path / "never.json"
    proc = _run("detect", bad, "--json", out)
    assert proc.returncode == EXIT_BAD_INPUT
    assert "broken.ply" in proc.stderr and "empty" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not out.exists()


def test_featureless_sphere_says_no_symmetry_found(tmp_path):
    path = tmp_path / "sphere.stl"
    trimesh.creation.icosphere(subdivisions=4).export(path)
    out = tmp_path / "sphere.json"
    proc = _run("detect", path, "--json", out)
    assert proc.returncode == EXIT_NO_SYMMETRY
    assert "no symmetry found" in proc.stdout and "Traceback" not in proc.stderr
    data = json.loads(out.read_text())
    assert data["planes"] == [] and data["verdict"] == "refused" and "featureless" in data["reasons"][0]["message"]


def test_flat_sheet_says_no_symmetry_found(mesh_path):
    proc = _run("detect", mesh_path("woody.obj"))
    assert proc.returncode == EXIT_NO_SYMMETRY
    assert "flat" in proc.stdout


def test_importing_chrepair_leaves_the_thread_policy_to_the_program():
    import os

    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}
    code = (
        "import os, chrepair, chrepair.symmetry, chrepair.repair\n"
        "print(os.environ.get('OMP_WAIT_POLICY'))\n"
        "from chrepair import _threads\n"
        "from threadpoolctl import threadpool_info\n"
        "_threads.configure_process()\n"
        "print(os.environ.get('OMP_WAIT_POLICY'), sorted({i['num_threads'] for i in threadpool_info() if i['user_api'] == 'blas'}))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split("\n")[:2] == ["None", "PASSIVE [1]"]


def test_repair_reports_its_stages_as_json_lines_and_warns_of_a_tiny_print(tmp_path):
    # the sample is 1.7 units across: read as mm, it would print 1.7 mm tall
    out = tmp_path / "out"
    (out).mkdir()
    (out / "replica.stl").write_text("left by an earlier run")
    proc = subprocess.run([sys.executable, "-m", "chrepair", "repair", "samples/spot-fragments", "-o", str(out), "--jsonl", "--log-file", str(tmp_path / "log.txt")],
                          capture_output=True, text=True, cwd=Path(__file__).resolve().parents[1])
    assert proc.returncode == 0, proc.stderr
    events = [json.loads(line) for line in proc.stdout.splitlines()]
    assert [e["stage"] for e in events if e["event"] == "stage"] == ["load", "merge", "detect", "align", "union", "check", "export"]
    result = events[-1]
    assert result["event"] == "result" and result["verdict"] == "repaired" and result["exit_code"] == 0
    assert any("only 1.7" in w and "--units" in w for w in result["warnings"])
    assert "only 1.7" in proc.stderr and "detect:" in (tmp_path / "log.txt").read_text()
    assert (out / "replica.stl").read_bytes()[:5] != b"left "


def test_version():
    proc = subprocess.run([sys.executable, "-m", "chrepair", "--version"], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.startswith("chrepair 0.")


def test_a_terminal_gets_a_progress_bar(tmp_path):
    import os
    import pty

    repo = Path(__file__).resolve().parents[1]
    import fcntl
    import struct
    import termios

    controller, terminal = pty.openpty()
    fcntl.ioctl(terminal, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))  # a terminal of 100 columns
    proc = subprocess.Popen([sys.executable, "-m", "chrepair", "repair", "samples/spot-fragments", "-o", str(tmp_path / "a")],
                            stdout=subprocess.PIPE, stderr=terminal, cwd=repo)
    os.close(terminal)
    chunks = []
    while True:
        try:
            data = os.read(controller, 4096)
        except OSError:  # the terminal closed: the program ended
            break
        if not data:
            break
        chunks.append(data)
    proc.wait()
    os.close(controller)
    shown = b"".join(chunks).decode(errors="replace")
    assert proc.returncode == 0
    assert "repair: 100%" in shown and "7/7" in shown and "\r" in shown  # one bar redrawn in place, not 7 lines
    assert "merge:" not in shown


def test_quiet_prints_nothing_and_a_rerun_gives_byte_identical_outputs(sample_run, tmp_path):
    # Poisson, the ICP and the ray-casting scene run on one thread; the 3MF's zip has fixed time stamps
    out, _ = sample_run
    repo = Path(__file__).resolve().parents[1]
    quiet = subprocess.run([sys.executable, "-m", "chrepair", "repair", "samples/spot-fragments", "-o", str(tmp_path / "b"), "-q"],
                           capture_output=True, text=True, cwd=repo)
    assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == ""
    for name in OUTPUT_FILES:
        if name != "report.json":  # it holds the timings
            assert (tmp_path / "b" / name).read_bytes() == (out / name).read_bytes(), name
