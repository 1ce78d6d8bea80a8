"""chrepair: symmetry-based digital restoration of cultural-heritage objects.

The stages pass plain ``(V, F)`` numpy arrays: load (:mod:`chrepair.io`) ->
detect (:mod:`chrepair.symmetry`) -> ...
"""
from . import _threads  # noqa: F401  (thread policy first)
from .errors import MeshError
from .io import load_mesh
from .symmetry import DetectorParams, SymmetryPlane, SymmetryResult, detect_symmetry

__version__ = "0.1.0"

__all__ = ["MeshError", "load_mesh", "DetectorParams", "SymmetryPlane", "SymmetryResult", "detect_symmetry", "__version__"]
