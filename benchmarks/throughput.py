"""Batch throughput: ``python -m benchmarks.throughput [--objects 20] [--work DIR]``.

A collection of ``--objects`` objects made from the symmetric shared meshes
(each cut by a half-space 15 deg from its reference plane, 15 % and 25 % of
the surface removed, binary PLY) is repaired by ``chrepair batch`` three
times into fresh folders: with 1 local worker, with 2 local workers, and on
a Dask ``LocalCluster`` of 2 worker processes (one thread each), and once
more with 1 worker whose detections run in one process
(``CHREPAIR_DETECT_PROCESSES=1``, as each of two workers' do): by default a
lone worker's detection shares its work with a helper process and keeps
more than one core busy, so the two-worker speed-up over this run is the
batch's own scaling for the same work per object.  The table
gives wall time, objects per minute, the speed-up over 1 worker and, for
the local runs, the CPU time of the batch and of every process it waited for
(its workers and their helpers) with the cores it kept busy on average
(CPU / wall), and checks that the three runs wrote byte-identical replicas.
"""
import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from chrepair import damage
from chrepair.io import load_mesh

from . import common

MESHES = ("spot.obj", "cow.obj", "homer.obj", "cheburashka.obj", "teapot.obj", "suzanne.obj", "rocker-arm.obj", "max-planck.obj", "horse.ply", "ogre.obj",
          "armadillo.obj")
SHARES = (0.15, 0.25)


def make_collection(meshes_dir, folder, count):
    """``count`` cut meshes as ``folder/<mesh>-cut<share>.ply``; returns the folder."""
    import trimesh

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    ref = common.reference_planes(meshes_dir)
    made = 0
    for share in SHARES:
        for name in MESHES:
            if made == count:
                return folder
            path = folder / f"{Path(name).stem}-cut{int(share * 100)}.ply"
            made += 1
            if path.exists():
                continue
            V, F = load_mesh(Path(meshes_dir) / name)
            direction = damage.tilted(ref[name]["normal"], 15.0, seed=made)
            Vc, Fc, _ = damage.cut_halfspace(V, F, direction, share)
            trimesh.Trimesh(Vc, Fc, process=False).export(path)
    return folder


def _children_cpu():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run(collection, out, args, env=None):
    """Wall seconds, the summary, and the CPU seconds of the batch and every process it waited for."""
    shutil.rmtree(out, ignore_errors=True)
    cpu0, t0 = _children_cpu(), time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "chrepair", "batch", str(collection), "-o", str(out), "-q", *args], capture_output=True, text=True,
                          env=None if env is None else {**os.environ, **env})
    seconds = time.perf_counter() - t0
    cpu = _children_cpu() - cpu0
    if proc.returncode not in (0, 3, 4):
        raise SystemExit(f"chrepair batch {' '.join(args)} failed ({proc.returncode}): {proc.stderr[-2000:]}")
    summary = json.loads((out / "summary.json").read_text())
    return seconds, summary, cpu


def replicas(out):
    return {p.relative_to(out): p.read_bytes() for p in sorted(out.glob("*/replica.stl"))}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--meshes", type=Path, default=common.default_meshes())
    parser.add_argument("--objects", type=int, default=20)
    parser.add_argument("--work", type=Path, default=Path("/tmp/chrepair-throughput"))
    parser.add_argument("--no-dask", action="store_true", help="skip the Dask LocalCluster run")
    args = parser.parse_args(argv)
    common.start()
    collection = make_collection(args.meshes, args.work / "collection", args.objects)
    n = len(list(collection.glob("*.ply")))
    rows, outs = [], {}
    serial = "1 local worker, detection in one process"
    for label, extra, env in (("1 local worker", ["--workers", "1"], None), ("2 local workers", ["--workers", "2"], None),
                              (serial, ["--workers", "1"], {"CHREPAIR_DETECT_PROCESSES": "1"})):
        out = args.work / label.replace(" ", "-").replace(",", "")
        seconds, summary, cpu = run(collection, out, extra, env)
        rows.append((label, seconds, summary["counts"], cpu))
        outs[label] = out
        print(f"{label}: {seconds:.1f} s", flush=True)
    if not args.no_dask:
        from dask.distributed import LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            out = args.work / "dask-2-workers"
            seconds, summary, _ = run(collection, out, ["--scheduler", cluster.scheduler_address])
        # the cluster's workers are this process's children, not the batch's: their CPU is not counted
        rows.append(("Dask LocalCluster, 2 workers", seconds, summary["counts"], None))
        outs["dask"] = out
        print(f"dask: {seconds:.1f} s", flush=True)
    base = rows[0][1]
    print(f"\n{n} objects ({', '.join(MESHES)} cut {', '.join(f'{s:.0%}' for s in SHARES)}), this machine")
    print("| run | wall time (s) | objects / min | speed-up | CPU (s) | cores busy | repaired / refused / failed |")
    print("|---|---|---|---|---|---|---|")
    for label, seconds, counts, cpu in rows:
        busy = f"{cpu:.1f} | {cpu / seconds:.2f}" if cpu is not None else "- | -"
        print(f"| {label} | {seconds:.1f} | {60 * n / seconds:.2f} | {base / seconds:.2f}x | {busy} | {counts['repaired']} / {counts['refused']} / {counts['failed']} |")
    times = {label: seconds for label, seconds, _, _ in rows}
    print(f"\n2 local workers over 1 with its detection in one process (the same work per object): {times[serial] / times['2 local workers']:.2f}x")
    reference = replicas(outs["1 local worker"])
    differing = sorted({str(name) for out in outs.values() for name, data in replicas(out).items() if reference.get(name) != data}
                       | {str(name) for out in outs.values() for name in set(reference) - set(replicas(out))})
    print(f"\nreplica.stl byte-identical across the runs: {not differing} ({len(reference)} replicas"
          f"{'; differing: ' + ', '.join(differing) if differing else ''})")
    return 0 if not differing else 1


if __name__ == "__main__":
    sys.exit(main())
