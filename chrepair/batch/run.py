"""Running a batch: which objects to do, workers, interrupts, finished folders, the manifest."""
import concurrent.futures
import contextlib
import dataclasses
import fcntl
import os
import shutil
import signal
import threading
import time
import uuid
from pathlib import Path

from .._threads import usable_cores
from .isolate import run_isolated
from .manifest import Manifest
from .objects import input_hash, object_names, options_hash

WORK = ".work"
LOCK = ".batch.lock"


class BatchError(RuntimeError):
    """The batch cannot run (another batch holds the folder, a bad manifest)."""


@dataclasses.dataclass
class BatchOptions:
    """How a batch runs.

    Attributes
    ----------
    workers : int
        Objects repaired at once on this machine (one process each).
    time_limit : float or None
        Seconds one object may take before its process is killed.
    memory_limit : float or None
        Bytes of resident memory one object's process may use; ``None``: on
        this machine, 90 % of the memory available when the batch starts,
        shared by the workers (no limit on a Dask cluster, whose machines
        this process cannot see).
    retry_failed : bool
        Redo objects that failed before (default: they are kept as failed).
    scheduler : str or None
        Address of a Dask scheduler (``tcp://host:port``) to run on instead
        of local processes; the output folder must be on a file system the
        workers share.
    """

    workers: int = 2
    time_limit: object = 3600.0
    memory_limit: object = None
    retry_failed: bool = False
    scheduler: object = None

    def __post_init__(self):
        if int(self.workers) < 1:
            raise ValueError(f"BatchOptions: workers must be >= 1, got {self.workers!r}")
        for name in ("time_limit", "memory_limit"):
            value = getattr(self, name)
            if value is not None and not float(value) > 0:
                raise ValueError(f"BatchOptions: {name} must be positive or None, got {value!r}")


@dataclasses.dataclass
class BatchResult:
    """The statuses of a batch's objects in input order; ``interrupted`` when an interrupt stopped it."""

    records: list
    interrupted: bool = False
    skipped: int = 0

    def counts(self):
        out = {"repaired": 0, "refused": 0, "failed": 0, "pending": 0}
        for r in self.records:
            out[r["state"] if r["state"] in out else "pending"] += 1
        return out


@contextlib.contextmanager
def _exclusive(outroot):
    """Hold the output folder's lock: two batches never write into one folder."""
    fh = open(outroot / LOCK, "w")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        fh.close()
        raise BatchError(f"{outroot}: another chrepair batch is writing into this folder") from None
    try:
        yield
    finally:
        fh.close()


@contextlib.contextmanager
def _interrupts(cancel):
    """SIGINT and SIGTERM set ``cancel`` instead of raising, while the batch runs in the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {sig: signal.getsignal(sig) for sig in (signal.SIGINT, signal.SIGTERM)}
    for sig in previous:
        signal.signal(sig, lambda *_: cancel.set())
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _install(outroot, name, workdir):
    """Put the worker's output folder ``workdir/out`` in place of ``outroot/name`` (``workdir`` None: remove it).

    Whole folders are renamed, so ``outroot/name`` is always either the old
    result or the new one, never a mixture.
    """
    final = outroot / name
    trash = outroot / WORK / f"{name}.old-{uuid.uuid4().hex[:8]}"
    if final.exists():
        os.replace(final, trash)
    if workdir is not None and (workdir / "out").is_dir():
        os.replace(workdir / "out", final)
    shutil.rmtree(trash, ignore_errors=True)


def _input_size(obj):
    """Bytes of an object's input files (0 when unreadable): the estimate of its run time."""
    obj = Path(obj)
    try:
        files = [f for f in obj.iterdir() if f.is_file()] if obj.is_dir() else [obj]
        return sum(f.stat().st_size for f in files)
    except OSError:
        return 0


def _fix_permissions(folder):
    """Folders made by mkdtemp are 0700: give them what mkdir gives under the user's umask."""
    from ..io import current_umask

    os.chmod(folder, 0o777 & ~current_umask())


def run_batch(objects, outroot, options_dict=None, batch=None, progress=None):
    """Repair every object into ``outroot/<name>``, resuming from ``outroot/manifest.json``.

    Parameters
    ----------
    objects : list of Path
        Mesh files and fragment folders (see :func:`discover_objects`).
    outroot : str or Path
    options_dict : dict, optional
        Fields of :class:`chrepair.repair.RepairOptions`.
    batch : BatchOptions, optional
    progress : callable, optional
        ``progress(event, record)`` with event ``"skip"`` (already done),
        ``"start"`` (queued) or ``"done"``.

    Returns
    -------
    BatchResult
        Every object's status (``state`` ``repaired``, ``refused``,
        ``failed`` or ``pending`` when an interrupt stopped it first).

    Raises
    ------
    BatchError
        Another batch holds the folder.
    """
    batch = batch or BatchOptions()
    options_dict = dict(options_dict or {})
    outroot = Path(outroot)
    outroot.mkdir(parents=True, exist_ok=True)
    progress = progress or (lambda event, record: None)
    cancel = threading.Event()
    with _exclusive(outroot), _interrupts(cancel):
        shutil.rmtree(outroot / WORK, ignore_errors=True)  # what a killed run left unfinished
        (outroot / WORK).mkdir()
        manifest = Manifest.load(outroot)
        memory_limit = batch.memory_limit
        if memory_limit is None and not batch.scheduler:
            from ..repair import available_memory

            available = available_memory()
            memory_limit = None if available is None else 0.9 * available / batch.workers
        # a repair's detection uses a second process only where cores are left over
        detect_processes = 1 if batch.scheduler else max(1, min(2, usable_cores() // batch.workers))
        names = object_names(objects)
        ohash = options_hash(options_dict)
        records, jobs, skipped = {}, [], 0
        for name, obj in zip(names, objects):
            try:
                ihash = input_hash(obj)
            except (OSError, ValueError) as exc:
                ihash = f"unreadable: {exc}"
            if manifest.is_done(name, ihash, ohash, batch.retry_failed):
                records[name] = manifest.objects[name]
                skipped += 1
                progress("skip", records[name])
                continue
            workdir = outroot / WORK / name
            jobs.append({"name": name, "object": str(obj), "workdir": str(workdir), "options": options_dict,
                         "time_limit": batch.time_limit, "memory_limit": memory_limit, "input_hash": ihash,
                         "detect_processes": detect_processes})
            records[name] = {"name": name, "object": str(obj), "state": "pending", "input_hash": ihash, "options_hash": ohash}
            manifest.objects[name] = records[name]
        manifest.save()

        def finish(job, status):
            status = status | {"input_hash": job["input_hash"], "options_hash": ohash}
            if status["state"] == "cancelled":
                status["state"] = "pending"
            else:
                # a folder of files only from a worker that finished; a stale one never outlives a new result
                _install(outroot, job["name"], Path(job["workdir"]) if status.get("files") else None)
                if status.get("files"):
                    _fix_permissions(outroot / job["name"])
            shutil.rmtree(job["workdir"], ignore_errors=True)
            records[job["name"]] = status
            manifest.record(job["name"], status)
            progress("done", status)

        if jobs:
            # largest inputs first: the long repairs do not end up alone at the tail of the batch
            jobs.sort(key=lambda job: -_input_size(job["object"]))
            for job in jobs:
                progress("start", records[job["name"]])
            if batch.scheduler:
                _run_on_dask(jobs, batch.scheduler, cancel, finish)
            else:
                _run_locally(jobs, batch.workers, cancel, finish)
        shutil.rmtree(outroot / WORK, ignore_errors=True)
        result = BatchResult([records[n] for n in names], interrupted=cancel.is_set(), skipped=skipped)
        from .summary import write_summary

        write_summary(outroot, result.records)
    return result  # the lock file stays: removing it could let two later batches lock two different files


def _wait_all(futures, cancel, finish, on_cancel):
    """Finish each future's job as it completes; on ``cancel``, call ``on_cancel`` once and collect the rest."""
    cancelled = False
    while futures:
        done = [f for f in futures if f.done()]
        for fut in done:
            job = futures.pop(fut)
            try:
                status = fut.result()
            except (concurrent.futures.CancelledError, Exception) as exc:  # a job that never ran, or a lost worker
                cancelled_job = cancel.is_set()
                status = {"name": job["name"], "object": job["object"], "state": "cancelled" if cancelled_job else "failed",
                          "kind": "cancelled" if cancelled_job else "error", "error": f"{type(exc).__name__}: {exc}", "files": []}
            finish(job, status)
        if cancel.is_set() and not cancelled:
            cancelled = True
            on_cancel(list(futures))
        if futures and not done:
            time.sleep(0.1)


def _run_locally(jobs, workers, cancel, finish):
    # threads only wait for the worker processes; each object runs in a process of its own
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers, thread_name_prefix="chrepair-batch") as pool:
        futures = {pool.submit(run_isolated, job, cancel): job for job in jobs}

        def on_cancel(pending):
            for fut in pending:
                fut.cancel()  # queued ones never start; running ones see ``cancel`` and kill their worker

        _wait_all(futures, cancel, finish, on_cancel)


def _run_on_dask(jobs, scheduler, cancel, finish):
    from dask.distributed import Client

    with Client(scheduler, set_as_default=False) as client:
        futures = {client.submit(run_isolated, job, key=f"chrepair-{job['name']}-{uuid.uuid4().hex[:8]}", pure=False): job for job in jobs}

        def on_cancel(pending):
            client.cancel(pending)  # a worker that has started an object lets it finish; its result is ignored

        _wait_all(futures, cancel, finish, on_cancel)
