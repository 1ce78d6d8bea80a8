"""Run one object's repair in a process of its own, under a time and a memory limit.

:func:`run_isolated` is what a batch runs per object, on this machine (from
a thread that only waits) or on a Dask worker: it starts
``python -m chrepair.batch.worker``, watches its run time and resident
memory, kills it past a limit or on cancellation, and turns whatever
happened (a status, a crash, a kill) into one JSON-ready status.
"""
import glob
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from .._threads import POLICY_ENVIRONMENT
from ..io import write_text_atomic
from .worker import blank_status

#: how often the worker's memory and run time are looked at (seconds)
POLL_SECONDS = 0.2
LOG_TAIL_LINES = 12


def _memory_kb(pid):
    """Resident memory of the session ``pid`` leads (the worker and the processes it started) and the worker's own peak, in kB.

    From ``/proc``; (0, 0) once the worker is gone.  The worker starts its
    own helpers (the detector's second process, MeshLab's remeshing), and
    they count against the object's memory limit too.
    """
    rss = hwm = 0
    for stat in glob.glob("/proc/[0-9]*/stat"):
        try:
            with open(stat) as fh:
                # after the parenthesised command name: state is field 3, the session 6, rss (pages) 24
                fields = fh.read().rsplit(")", 1)[1].split()
            if int(fields[3]) == pid:
                rss += int(fields[21]) * _PAGE_KB
        except (OSError, ValueError, IndexError):
            continue
    try:
        with open(f"/proc/{pid}/status") as fh:
            hwm = next((int(line.split()[1]) for line in fh if line.startswith("VmHWM:")), 0)
    except (OSError, ValueError):
        pass
    return rss, hwm


_PAGE_KB = os.sysconf("SC_PAGE_SIZE") // 1024


def _log_tail(path):
    try:
        lines = Path(path).read_text(errors="replace").strip().splitlines()
    except OSError:
        return ""
    return "\n".join(lines[-LOG_TAIL_LINES:])


def _failure(job, kind, error, seconds, peak_kb, log=""):
    return blank_status(job["name"], job["object"]) | {
        "state": "cancelled" if kind == "cancelled" else "failed", "kind": kind, "error": error,
        "seconds": seconds, "peak_rss_mb": peak_kb / 1024, "log": log,
    }


#: what Dask's nanny sets in its workers by default (``distributed.nanny.pre-spawn-environ``)
DASK_NANNY_DEFAULTS = {"MALLOC_TRIM_THRESHOLD_": "65536", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def _in_dask_worker():
    if "distributed" not in sys.modules:  # a Dask worker has imported it; a local batch never does
        return False
    from distributed import get_worker

    try:
        get_worker()
    except ValueError:
        return False
    return True


def worker_environment(job):
    """The environment of an object's worker process.

    The batch's thread policy (:data:`chrepair._threads.POLICY_ENVIRONMENT`)
    where the user has not set a variable, and the job's detection
    processes.  On a Dask worker the nanny's settings for its own task
    threads (``MALLOC_TRIM_THRESHOLD_=65536``, one OpenMP thread) are not
    passed on: the repair runs in a process of its own, and with them it ran
    9-20 % slower (``docs/benchmarks.md``, batch throughput).  A value other
    than Dask's default was set by the user (in the cluster's configuration
    or environment) and is kept.

    Parameters
    ----------
    job : dict
        ``detect_processes`` (optional).

    Returns
    -------
    dict of str to str
    """
    env = dict(os.environ)
    if _in_dask_worker():
        for key, value in DASK_NANNY_DEFAULTS.items():
            if env.get(key) == value:
                del env[key]
    for key, value in POLICY_ENVIRONMENT.items():
        env.setdefault(key, value)
    if job.get("detect_processes"):
        env.setdefault("CHREPAIR_DETECT_PROCESSES", str(job["detect_processes"]))
    return env


def run_isolated(job, cancel=None):
    """Repair ``job["object"]`` in a new process; the status of the object (never raises).

    Parameters
    ----------
    job : dict
        ``name``, ``object`` (path), ``workdir`` (an empty folder of its own:
        the worker writes ``out/``, ``status.json`` and ``worker.log`` there),
        ``options`` (fields of :class:`chrepair.repair.RepairOptions`),
        ``time_limit`` (seconds or None), ``memory_limit`` (bytes or None),
        ``detect_processes`` (optional: ``CHREPAIR_DETECT_PROCESSES`` of
        the worker unless the environment sets it).
    cancel : threading.Event, optional
        Set: the worker is killed and the status is ``cancelled``.

    Returns
    -------
    dict
        ``state`` is ``repaired``, ``refused``, ``failed`` or ``cancelled``;
        ``kind`` says why it failed (``bad-input``, ``not-printable``,
        ``error``, ``crash``, ``timeout``, ``memory``), ``error`` how.
    """
    workdir = Path(job["workdir"])
    workdir.mkdir(parents=True, exist_ok=True)
    job_file = workdir / "job.json"
    write_text_atomic(job_file, json.dumps(job | {"parent_pid": os.getpid()}) + "\n")
    env = worker_environment(job)
    log_path = workdir / "worker.log"
    t0 = time.monotonic()
    peak_kb, stopped = 0, None
    with open(log_path, "wb") as log:
        # a session of its own: a Ctrl-C at the terminal reaches the batch, which decides
        proc = subprocess.Popen([sys.executable, "-m", "chrepair.batch.worker", str(job_file)], stdin=subprocess.DEVNULL,
                                stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
        while True:
            try:
                proc.wait(timeout=POLL_SECONDS)
                break
            except subprocess.TimeoutExpired:
                pass
            rss_kb, hwm_kb = _memory_kb(proc.pid)
            peak_kb = max(peak_kb, hwm_kb, rss_kb)
            elapsed = time.monotonic() - t0
            if job.get("memory_limit") and rss_kb * 1024 > job["memory_limit"]:
                stopped = ("memory", f"stopped at {rss_kb / 2**20:.2f} GB resident memory: over the limit of {job['memory_limit'] / 2**30:.2f} GB")
            elif job.get("time_limit") and elapsed > job["time_limit"]:
                stopped = ("timeout", f"stopped after {elapsed:.0f} s: over the time limit of {job['time_limit']:g} s")
            elif cancel is not None and cancel.is_set():
                stopped = ("cancelled", "cancelled by an interrupt before it finished")
            if stopped:
                proc.kill()
                proc.wait()
                break
    seconds = time.monotonic() - t0
    if stopped:
        return _failure(job, stopped[0], stopped[1], seconds, peak_kb)
    status_path = workdir / "status.json"
    if proc.returncode == 0 and status_path.exists():
        status = json.loads(status_path.read_text())
        status["seconds"] = seconds
        status["peak_rss_mb"] = max(status.get("peak_rss_mb") or 0, peak_kb / 1024)
        return status
    if proc.returncode < 0:
        sig = signal.Signals(-proc.returncode).name
        hint = " (the kernel's out-of-memory killer, or an operator)" if sig == "SIGKILL" else ""
        error = f"the worker process was killed by {sig}{hint}"
    else:
        error = f"the worker process exited with code {proc.returncode} without a result"
    return _failure(job, "crash", error, seconds, peak_kb, _log_tail(log_path))
