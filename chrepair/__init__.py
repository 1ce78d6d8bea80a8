"""chrepair: symmetry-based digital restoration of cultural-heritage objects.

The stages pass plain ``(V, F)`` numpy arrays: load (:mod:`chrepair.io`) ->
merge (:mod:`chrepair.merge`) -> detect (:mod:`chrepair.symmetry`) ->
reflect/align (:mod:`chrepair.align`) -> union (:mod:`chrepair.union`) ->
check and export (:mod:`chrepair.check`, :mod:`chrepair.export`);
:func:`chrepair.repair.repair` runs them all.  ``docs/architecture.md`` says
which module owns what.

The names below are imported on first use, so that ``python -m chrepair``
can set the thread policy (:mod:`chrepair._threads`) before numpy loads.
"""
import importlib

__version__ = "0.1.0"

_EXPORTS = {
    "MeshError": "errors",
    "load_mesh": "io",
    "load_inputs": "io",
    "Ablation": "symmetry",
    "DetectorParams": "symmetry",
    "SymmetryPlane": "symmetry",
    "SymmetryResult": "symmetry",
    "detect_symmetry": "symmetry",
}

__all__ = [*_EXPORTS, "__version__"]


def __getattr__(name):
    if name in _EXPORTS:
        return getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
    raise AttributeError(f"module 'chrepair' has no attribute {name!r}")
