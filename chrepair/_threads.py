"""Thread policy for the numerical libraries.

On small machines OpenMP/OpenBLAS worker threads busy-wait between calls and
made ARPACK and Poisson 5-10x slower (measured on 2 cores).  Importing this
module before numpy sets a passive wait policy and one BLAS thread unless the
user has already chosen otherwise; :func:`single_blas_thread` limits BLAS for a
block of code even when numpy was imported first.  k-d tree queries use one
thread unless ``CHREPAIR_QUERY_WORKERS`` says otherwise (batch worker
processes set it to 1 explicitly).
"""
import contextlib
import os

_DEFAULTS = {
    "OMP_WAIT_POLICY": "PASSIVE",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}

for _key, _value in _DEFAULTS.items():
    os.environ.setdefault(_key, _value)


@contextlib.contextmanager
def single_blas_thread():
    """Run a block with one BLAS/OpenMP thread (ARPACK is faster that way here)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        yield


def query_workers():
    """Threads for a k-d tree query: ``CHREPAIR_QUERY_WORKERS``, default 1.

    The detector's queries are small (1000-8000 points): measured here,
    starting the threads cost more than the second core gave back (2000
    reflected samples: 0.76 ms with one worker, 1.12 ms with two; 8000:
    3.9 ms against 5.9 ms).
    """
    value = os.environ.get("CHREPAIR_QUERY_WORKERS")
    if value is None:
        return 1
    try:
        workers = int(value)
    except ValueError:
        raise ValueError(f"CHREPAIR_QUERY_WORKERS must be an integer, got {value!r}") from None
    if workers < 1:
        raise ValueError(f"CHREPAIR_QUERY_WORKERS must be at least 1, got {workers}")
    return workers


def one_query_worker():
    """Process-pool initializer: one k-d tree query thread per worker process."""
    os.environ["CHREPAIR_QUERY_WORKERS"] = "1"
