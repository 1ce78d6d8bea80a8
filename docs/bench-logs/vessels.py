"""Thin-walled vessels with sherds knocked out, repaired by a checkout: restored, invented, verdict.

    python docs/bench-logs/vessels.py make WORK
    python docs/bench-logs/vessels.py CHECKOUT WORK > vessels-CHECKOUT.txt

`make` writes the cases (`damage.vessel`, `damage.knock_out_sherd`): the jar at 128 and 256
segments with a rough sherd out of its side, one with a smooth-edged sherd (roughness 0), the rough
one remeshed isotropically as a scan is (MeshLab, edges 0.012 and 0.025), a sherd out of the lip,
the jar broken into a body and three sherds with one lost (the folder of the other pieces), and
the complete jar. Each is repaired as it is (the detector's plane) and with the plane through
the axis facing the lost sherd given by hand. restored: share of the lost surface (samples of the
complete jar farther than 0.5 % of the diagonal from the input) within 0.25 % of the diagonal of
the replica; invented: share of the replica's samples more than 1 % of the diagonal outside the
complete jar; volume over the complete jar's.
"""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np


def make(work):
    sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
    import pymeshlab
    import trimesh

    from chrepair import damage

    work.mkdir(parents=True, exist_ok=True)
    planes = {}

    def save(name, V, F):
        trimesh.Trimesh(V, F, process=False).export(work / f"{name}.ply")

    for segments in (128, 256):
        V, F = damage.vessel(segments=segments)
        save(f"complete-{segments}", V, F)
        Vb, Fb, _ = damage.knock_out_sherd(V, F, [1.0, 0.0, 1.0], 0.3, seed=1)
        save(f"rough-{segments}", Vb, Fb)
        planes[f"rough-{segments}"] = ([1.0, 0.0, 0.0, 0.0], f"complete-{segments}")
    V, F = damage.vessel(segments=256)
    Vb, Fb, _ = damage.knock_out_sherd(V, F, [1.0, 0.0, 1.0], 0.3, roughness=0.0, seed=2)
    save("smooth-edged-256", Vb, Fb)
    planes["smooth-edged-256"] = ([1.0, 0.0, 0.0, 0.0], "complete-256")
    for length in (0.012, 0.025):
        ms = pymeshlab.MeshSet()
        ms.load_new_mesh(str(work / "rough-256.ply"))
        ms.meshing_isotropic_explicit_remeshing(targetlen=pymeshlab.PureValue(length), iterations=4)
        name = f"rough-256-remeshed-{length}"
        ms.save_current_mesh(str(work / f"{name}.ply"), binary=True)
        planes[name] = ([1.0, 0.0, 0.0, 0.0], "complete-256")
    a = np.radians(60.0)
    Vb, Fb, _ = damage.knock_out_sherd(V, F, [0.9 * np.cos(a), 0.9 * np.sin(a), 1.95], 0.3, seed=3)
    save("lip-256", Vb, Fb)
    planes["lip-256"] = ([float(np.cos(a)), float(np.sin(a)), 0.0, 0.0], "complete-256")
    body, sherds = (V, F), []
    for k, (angle, z) in enumerate(((0.0, 1.0), (120.0, 0.9), (240.0, 1.1))):
        b = np.radians(angle)
        Vb, Fb, sherd = damage.knock_out_sherd(*body, [np.cos(b), np.sin(b), z], 0.3, seed=10 + k)
        body = (Vb, Fb)
        sherds.append(sherd)
    frags = work / "fragments-256"
    frags.mkdir(exist_ok=True)
    trimesh.Trimesh(*body, process=False).export(frags / "body.ply")
    for k, sherd in enumerate(sherds[1:], 1):
        trimesh.Trimesh(*sherd, process=False).export(frags / f"sherd-{k}.ply")
    planes["fragments-256"] = ([1.0, 0.0, 0.0, 0.0], "complete-256")
    planes["complete-256"] = ([1.0, 0.0, 0.0, 0.0], "complete-256")
    (work / "planes.json").write_text(json.dumps(planes))


def measure(work, out, complete, given):
    import open3d as o3d
    import trimesh

    def scene(m):
        s = o3d.t.geometry.RaycastingScene()
        s.add_triangles(o3d.core.Tensor(np.asarray(m.vertices, np.float32)), o3d.core.Tensor(np.asarray(m.faces, np.uint32)))
        return s

    comp = trimesh.load(work / f"{complete}.ply", process=False)
    diag = float(np.linalg.norm(comp.bounds[1] - comp.bounds[0]))
    inputs = [given] if given.is_file() else sorted(given.iterdir())
    data = trimesh.util.concatenate([trimesh.load(p, process=False) for p in inputs])
    P, _ = trimesh.sample.sample_surface(comp, 200000, seed=0)
    lost = scene(data).compute_distance(o3d.core.Tensor(P.astype(np.float32))).numpy() > 0.005 * diag
    if not (out / "replica.ply").exists():
        return "-", "-", "-", float(lost.mean())
    rep = trimesh.load(out / "replica.ply", process=False)
    restored = (scene(rep).compute_distance(o3d.core.Tensor(P[lost].astype(np.float32))).numpy() < 0.0025 * diag).mean() if lost.any() else float("nan")
    Q, _ = trimesh.sample.sample_surface(rep, 200000, seed=0)
    outside = scene(comp).compute_signed_distance(o3d.core.Tensor(Q.astype(np.float32))).numpy() > 0.01 * diag
    return f"{restored:.3f}", f"{outside.mean():.4f}", f"{rep.volume / comp.volume:.5f}", float(lost.mean())


def run(checkout, work):
    planes = json.loads((work / "planes.json").read_text())
    print(f"checkout {checkout}")
    print("| case | plane | lost share | verdict | restored | invented | volume / complete | added area | time (s) | message |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, (plane, complete) in planes.items():
        given = work / name if (work / name).is_dir() else work / f"{name}.ply"
        for label, extra in (("detected", []), ("facing, by hand", ["--plane", ",".join(str(c) for c in plane)])):
            out = work / "out" / Path(checkout).name / f"{name}-{label.split(',')[0]}"
            t = time.perf_counter()
            proc = subprocess.run([sys.executable, "-m", "chrepair", "repair", str(given), "-o", str(out), *extra], cwd=checkout, capture_output=True, text=True)
            elapsed = time.perf_counter() - t
            report = json.loads((out / "report.json").read_text()) if (out / "report.json").exists() else {}
            verdict = report.get("verdict", {}).get("verdict", f"exit {proc.returncode}")
            restored, invented, volume, lost = measure(work, out, complete, given)
            added = f"{report['areas']['added']:.4f}" if report.get("areas") else "-"
            lines = [l for l in proc.stderr.splitlines() if l.startswith(("warning: nothing", "  ambiguous", "  weak", "warning: the mirror image stands"))]
            note = "; ".join(l.strip()[:90] for l in lines)
            print(f"| {name} | {label} | {lost:.4f} | {verdict} | {restored} | {invented} | {volume} | {added} | {elapsed:.1f} | {note} |", flush=True)


if __name__ == "__main__":
    if sys.argv[1] == "make":
        make(Path(sys.argv[2]))
    else:
        run(str(Path(sys.argv[1]).resolve()), Path(sys.argv[2]).resolve())
