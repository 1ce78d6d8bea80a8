"""Thread policy for the numerical libraries, set explicitly by the programs that run chrepair.

On small machines OpenMP/OpenBLAS worker threads busy-wait between calls and
made ARPACK and Poisson 5-10x slower (measured on 2 cores).  Importing
chrepair changes nothing: the command line (:func:`chrepair.cli.main`), the
batch worker processes, the test suite and the benchmarks call
:func:`configure_process` first.  A program that uses chrepair as a library
keeps its own policy; :func:`single_blas_thread` still limits BLAS where the
spectrum needs it.  A detection uses two processes
on a machine with two cores or more unless ``CHREPAIR_DETECT_PROCESSES``
says otherwise.
"""
import contextlib
import os

#: Environment the OpenMP and BLAS runtimes read when they are loaded.
POLICY_ENVIRONMENT = {
    "OMP_WAIT_POLICY": "PASSIVE",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}


def configure_process():
    """Set this process's thread policy: passive OpenMP waits and one BLAS thread.

    Values the user has set in the environment are kept.  The environment
    variables take effect for runtimes loaded afterwards (and for child
    processes); BLAS libraries already loaded are limited with threadpoolctl.
    Call it at the start of a program or worker process.

    Example
    -------
    >>> configure_process()
    >>> os.environ["OMP_WAIT_POLICY"] in ("PASSIVE", "ACTIVE", "passive", "active")
    True
    """
    for key, value in POLICY_ENVIRONMENT.items():
        os.environ.setdefault(key, value)
    from threadpoolctl import threadpool_limits

    blas = os.environ["OPENBLAS_NUM_THREADS"]
    threadpool_limits(limits=int(blas) if blas.isdigit() else 1, user_api="blas")


@contextlib.contextmanager
def single_blas_thread():
    """Run a block with one BLAS/OpenMP thread (ARPACK is faster that way here)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        yield


def detect_processes():
    """Processes a symmetry detection uses: ``CHREPAIR_DETECT_PROCESSES`` (1 or 2), default 2 with two cores or more.

    A batch that runs as many repairs at once as there are cores sets it to
    1 in its workers: the cores are busy already.
    """
    value = os.environ.get("CHREPAIR_DETECT_PROCESSES")
    if value is None:
        return 2 if usable_cores() >= 2 else 1
    if value not in ("1", "2"):
        raise ValueError(f"CHREPAIR_DETECT_PROCESSES must be 1 or 2, got {value!r}")
    return int(value)


def usable_cores():
    """Cores this process may run on (its CPU affinity where the system has one)."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1
