"""Batch repair of many objects, one process per object.

Each object is a mesh file or a folder of fragments.  Objects run in separate
worker processes (pymeshlab is not thread-safe and library objects do not
pickle: only paths and JSON cross the process boundary); a failing object is
recorded with its error and never stops the others.  With ``scheduler`` the
same function runs on a Dask cluster (``dask.distributed``, optional).
"""
import concurrent.futures
import json
import multiprocessing
import time
import traceback
from pathlib import Path

from ._threads import configure_process
from .io import MESH_FORMATS, write_text_atomic


def discover_objects(root):
    """Objects under ``root``: each mesh file and each folder of mesh files directly inside it."""
    root = Path(root)
    objects = []
    for p in sorted(root.iterdir()):
        if p.is_file() and p.suffix.lower() in MESH_FORMATS:
            objects.append(p)
        elif p.is_dir() and any(f.suffix.lower() in MESH_FORMATS for f in p.iterdir()):
            objects.append(p)
    return objects


def repair_one(obj, outdir, options_dict):
    """Repair one object; returns a JSON-ready status (never raises).

    ``status`` is ``"ok"`` (repaired and printable), ``"refused"`` (the
    evidence does not support a replica; ``error`` gives the reasons) or
    ``"failed"`` (bad input, a failed stage, or a replica that is not printable).
    """
    configure_process()  # a Dask worker runs this in its own process
    from .repair import RepairOptions, RepairRefused, repair

    t0 = time.perf_counter()
    try:
        report = repair([obj], outdir, RepairOptions(**options_dict))
    except RepairRefused as exc:
        return {"object": str(obj), "status": "refused", "error": str(exc), "reasons": exc.report.verdict["reasons"], "seconds": time.perf_counter() - t0}
    except Exception as exc:  # recorded, not raised: one bad object never stops the batch
        return {"object": str(obj), "status": "failed", "error": f"{type(exc).__name__}: {exc}", "seconds": time.perf_counter() - t0,
                "traceback": traceback.format_exc(limit=3)}
    verdict = report.verdict
    return {"object": str(obj), "status": "ok" if verdict["printable"] else "failed", "verdict": verdict["verdict"], "printable": verdict["printable"],
            "error": "" if verdict["printable"] else "; ".join(r["message"] for r in verdict["reasons"]), "outdir": str(outdir),
            "seconds": time.perf_counter() - t0, "volume": report.volumes["replica"], "added_area": report.areas["added"], "warnings": report.warnings}


def run_batch(objects, outroot, options_dict=None, workers=2, scheduler=None):
    """Repair every object into ``outroot/<object name>``; write ``outroot/batch.json``.

    Parameters
    ----------
    objects : list of Path
    outroot : str or Path
    options_dict : dict
        Fields of :class:`chrepair.repair.RepairOptions`.
    workers : int
        Worker processes on this machine.
    scheduler : str, optional
        Address of a Dask scheduler; the objects are mapped over the cluster.

    Returns
    -------
    list of dict
        One status per object, in input order.
    """
    outroot = Path(outroot)
    outroot.mkdir(parents=True, exist_ok=True)
    options_dict = options_dict or {}
    jobs = [(str(o), str(outroot / Path(o).stem), options_dict) for o in objects]
    if scheduler:
        from dask.distributed import Client

        with Client(scheduler) as client:
            futures = client.map(repair_one, *zip(*jobs), pure=False)
            results = client.gather(futures)
    else:
        ctx = multiprocessing.get_context("spawn")  # fresh interpreters: no inherited library state
        with concurrent.futures.ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=configure_process) as pool:
            results = list(pool.map(repair_one, *zip(*jobs)))
    write_text_atomic(outroot / "batch.json", json.dumps(results, indent=1) + "\n")
    return results
