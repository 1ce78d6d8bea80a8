"""Approximate reflective symmetry planes of partial meshes (Sipiran et al. 2014).

One module per step; :func:`detect_symmetry` (:mod:`.detector`) runs them in
order.  Every choice made where the paper is ambiguous, and every step beyond
it, is written down in ``docs/algorithm.md``.

- :mod:`.params` -- :class:`DetectorParams` (what a user tunes) and
  :class:`Ablation` (the variants the benchmarks compare);
- :mod:`.features` -- proxy mesh, heat feature ``H``, voting samples;
- :mod:`.candidates` -- keypoints and candidate planes;
- :mod:`.voting` -- plane support and votes (Eq. 8-9);
- :mod:`.registration` -- the mirror score and the refinement;
- :mod:`.caps`, :mod:`.revolution` -- samples set aside (cut caps, the
  rotational part of a body of revolution);
- :mod:`.selection` -- which planes are refined and kept;
- :mod:`.result` -- :class:`SymmetryPlane`, :class:`SymmetryResult`;
- :mod:`.helper` -- the detection's second process (:func:`start_helper`
  starts it ahead of a detection).
"""
from .detector import detect_symmetry, plane_evidence, planes_evidence
from .helper import start_helper, stop_helper
from .params import Ablation, DetectorParams
from .result import SymmetryPlane, SymmetryResult

__all__ = ["detect_symmetry", "plane_evidence", "planes_evidence", "start_helper", "stop_helper", "Ablation", "DetectorParams", "SymmetryPlane", "SymmetryResult"]
