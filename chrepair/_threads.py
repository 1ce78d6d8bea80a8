"""Thread policy for the numerical libraries.

On small machines OpenMP/OpenBLAS worker threads busy-wait between calls and
made ARPACK and Poisson 5-10x slower (measured on 2 cores).  Importing this
module before numpy sets a passive wait policy and one BLAS thread unless the
user has already chosen otherwise; :func:`single_blas_thread` limits BLAS for a
block of code even when numpy was imported first.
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
