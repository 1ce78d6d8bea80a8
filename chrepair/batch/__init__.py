"""Batch repair of a collection, one process per object, resumable.

Each object (a mesh file or a folder of fragments) is repaired by
``python -m chrepair.batch.worker`` in a process of its own, under a time
and a memory limit (:mod:`chrepair.batch.isolate`), on this machine or on a
Dask cluster; only paths and JSON cross the process boundary.  Its outputs
are built in ``<out>/.work/<name>/`` and renamed into ``<out>/<name>/`` as
a whole; ``<out>/manifest.json`` records every object's state and the hashes
of its inputs and options, so a rerun skips what is finished
(:mod:`chrepair.batch.manifest`).  ``summary.json``, ``summary.csv`` and
``index.html`` (:mod:`chrepair.batch.summary`) report the batch.
"""
from .objects import discover_objects, input_hash, object_names, options_hash
from .run import BatchError, BatchOptions, BatchResult, run_batch

__all__ = ["discover_objects", "object_names", "input_hash", "options_hash", "run_batch", "BatchOptions", "BatchResult", "BatchError"]
