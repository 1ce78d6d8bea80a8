"""The process that repairs one object of a batch: ``python -m chrepair.batch.worker JOB.json``.

It reads the job (object, options, its work folder), repairs the object
into ``<work folder>/out`` and writes ``<work folder>/status.json``; it dies
with the process that started it.  Only paths and JSON cross: the status is
the only result.
"""
import json
import resource
import signal
import sys
import time
from pathlib import Path

from .._process import die_with_parent


def blank_status(name, obj):
    """The fields of an object's status that only a finished repair fills in, empty."""
    return {"name": name, "object": str(obj), "verdict": None, "printable": False, "forced": False, "reasons": [], "plane": None,
            "fitness": None, "added_share": None, "volume_mm3": None, "size_mm": None, "parts": None, "warnings": [], "files": []}


def status_of_report(report, name, obj):
    """The JSON status of a finished repair (``report`` a :class:`chrepair.repair.RepairReport`)."""
    verdict = report.verdict
    printable = bool(verdict.get("printable"))
    plane = report.planes[0] if report.planes else None
    alignment = report.alignments[0] if report.alignments else None
    areas, check = report.areas, report.check
    return {
        "name": name, "object": str(obj),
        "state": "repaired" if printable else "failed",
        "kind": "" if printable else "not-printable",
        "verdict": verdict["verdict"], "printable": printable, "forced": verdict["forced"],
        "reasons": [{"rule": r["rule"], "message": r["message"]} for r in verdict["reasons"]],
        "error": "" if printable else "; ".join(r["message"] for r in verdict["reasons"]) or "the replica is not printable",
        "plane": None if plane is None else {k: plane[k] for k in ("normal", "offset", "score", "inlier_fraction", "mirror_error")},
        "fitness": None if alignment is None else alignment.get("fitness"),
        "added_share": areas["added"] / areas["replica"] if areas.get("replica") else None,
        "volume_mm3": report.volumes.get("replica"), "size_mm": check.get("size"), "parts": check.get("parts"),
        "warnings": list(report.warnings), "files": list(report.files),
    }


def _input_picture(obj, outdir, scale, name):
    """``input.png`` of a refused object, so that the review page shows what was refused; the files written."""
    from .. import export
    from .. import mesh as _mesh
    from ..io import load_inputs

    meshes = [(f.V * scale, f.F) for f in load_inputs([obj]) if f.is_mesh]
    if not meshes:  # point clouds: nothing to render
        return []
    V, F = _mesh.concatenate(meshes)
    export.write_input_picture(Path(outdir) / "input.png", V, F, title=f"{name}: refused, no replica")
    return ["input.png"]


def repair_object(name, obj, outdir, options_dict):
    """Repair one object into ``outdir``; the JSON status (never raises)."""
    from ..errors import MeshError
    from ..repair import RepairOptions, RepairRefused, repair

    base = blank_status(name, obj)
    try:
        report = repair([obj], outdir, RepairOptions(**options_dict))
    except MeshError as exc:
        return base | {"state": "failed", "kind": "bad-input", "error": str(exc)}
    except RepairRefused as exc:
        status = status_of_report(exc.report, name, obj)
        files = ["report.json"]
        try:
            files += _input_picture(obj, outdir, exc.report.scale_to_output, name)
        except Exception as picture_error:  # the verdict stands without its picture; the record says why it is missing
            status["warnings"].append(f"input.png not written: {type(picture_error).__name__}: {picture_error}")
        return status | {"state": "refused", "kind": "refused", "printable": False, "files": files,
                         "error": "; ".join(r["message"] for r in exc.report.verdict["reasons"])}
    except Exception as exc:  # recorded, not raised: one bad object never stops the batch
        return base | {"state": "failed", "kind": "error", "error": f"{type(exc).__name__}: {exc}"}
    return status_of_report(report, name, obj)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    job_path = Path(argv[0])
    job = json.loads(job_path.read_text())
    die_with_parent(job["parent_pid"])
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the batch decides what an interrupt does to its workers

    from .._threads import configure_process
    from ..io import write_text_atomic

    configure_process()
    t0 = time.perf_counter()
    status = repair_object(job["name"], job["object"], Path(job["workdir"]) / "out", job["options"])
    status["seconds"] = time.perf_counter() - t0
    status["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    write_text_atomic(Path(job["workdir"]) / "status.json", json.dumps(status, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
