"""The repair pipeline: load -> merge -> detect -> reflect/align -> union -> export.

``repair(inputs, outdir)`` runs it for one object and returns a
:class:`RepairReport`; ``chrepair repair INPUT... -o OUTDIR`` is the same
from the command line.  Everything is computed before anything is written,
and every file is written atomically, so a failed or interrupted run never
leaves a replica that looks finished.
"""
import dataclasses
import functools
import json
import platform
import time
from pathlib import Path

import numpy as np

from . import __version__
from . import backends as _backends
from . import export as _export
from . import mesh as _mesh
from ._json import jsonable
from .align import align_reflection, apply_transform, fitness_beyond_breaks, reflect_mesh
from .check import check_mesh, is_solid
from .resurface import TOLERANCE as RESURFACE_TOLERANCE
from .resurface import resurfaced
from .seams import REMESH_MAX_FACES, clean_seams
from .io import load_inputs, local_origin, shifted, write_text_atomic
from .merge import SMOOTHED_DISTANCE, merge
from .planes import axial_plane_facing, reflection_matrix
from .symmetry import DetectorParams, SymmetryPlane, detect_symmetry, plane_evidence, planes_evidence, start_helper, stop_helper
from .union import UnionError, compose_replica, replaceable_faces
from .verdict import (REFUSED, REPAIRED, TRUSTED, Reason, Thresholds, Verdict, added_parts, alignment_reasons, passes_as_broken, plane_reasons, print_reasons, rival_reasons,
                      separate_objects)

UNITS_TO_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
#: edges shorter than this (bbox diagonals) are collapsed in the written replica: seam slivers
SHORT_EDGE = 2e-5
#: the files a repair can write besides ``report.json`` (``RepairOptions.outputs`` chooses among them)
REPLICA_OUTPUTS = ("replica.stl", "replica.3mf", "replica.ply", "overlay.ply", "overlay.glb", "deviation.ply", "before_after.png")
OUTPUT_FILES = REPLICA_OUTPUTS + ("report.json",)
#: the stages a repair reports to its ``progress`` callback, in order
REPAIR_STAGES = ("load", "merge", "detect", "align", "union", "check", "export")


class RepairError(RuntimeError):
    """The repair cannot produce a replica (the message says why); nothing was written."""


class RepairRefused(RepairError):
    """The repair was refused: the evidence does not support a replica (``report.verdict`` has the reasons).

    No replica was written; with an output folder, ``report.json`` was, with
    ``verdict: "refused"`` and the reasons.
    """

    def __init__(self, report):
        self.report = report
        super().__init__("; ".join(r["message"] for r in report.verdict["reasons"]))


@dataclasses.dataclass
class RepairOptions:
    """Options of :func:`repair`.

    Attributes
    ----------
    planes : str or int
        ``"best"``, ``"all"`` or the number of heaviest planes to use (of
        several, those the plane rules refuse are left out with a warning).
    plane : tuple of 4 floats, optional
        Use this plane ``(nx, ny, nz, d)`` instead of detecting one.
    depth : int, optional
        Poisson octree depth; None: 7, or 8 for an input finer than that
        depth's cells (:func:`chrepair.merge.poisson_depth`).
    force_merge : bool
        Reconstruct even a single watertight input.
    drop_fracture : bool
        Drop fracture faces of fragments before Poisson.
    units : str
        Units of the input (``mm``, ``cm``, ``m``, ``in``); the outputs are in mm.
    scale : float, optional
        Factor from input units to mm (overrides ``units``).
    tau : float
        "Far from data" distance, in bbox diagonals.
    min_height : float
        Minimum height of a completion region above the data, in diagonals
        (not asked of a region lying over a break for the most part: a lost
        chip, ``chrepair.union.CHIP_SEATED``).
    min_area : float
        Minimum area of a completion region, as a share of the surface (a
        tenth of it for such a region).
    added_distance : float
        Replica faces farther than this (diagonals) from the input are "added".
    force : bool
        Make the replica even when the refusal rules say the evidence does
        not support it (the report records it).
    thresholds : chrepair.verdict.Thresholds
        Limits of the refusal rules.
    outputs : tuple of str
        Which of :data:`REPLICA_OUTPUTS` to write (``report.json`` always is).
    min_wall : float, optional
        Thinnest wall the printer can make, in mm (e.g. the nozzle width): a
        replica whose estimated minimum wall thickness is below it is not
        printable.
    """

    planes: object = "best"
    plane: object = None
    depth: object = None
    force_merge: bool = False
    drop_fracture: bool = True
    units: str = "mm"
    scale: object = None
    tau: float = 0.01
    min_height: float = 0.03
    min_area: float = 0.002
    added_distance: float = 0.005
    force: bool = False
    thresholds: Thresholds = dataclasses.field(default_factory=Thresholds)
    outputs: tuple = REPLICA_OUTPUTS
    min_wall: object = None

    def __post_init__(self):
        self.outputs = tuple(self.outputs)
        unknown = [name for name in self.outputs if name not in REPLICA_OUTPUTS]
        if unknown:
            raise ValueError(f"RepairOptions: unknown outputs {', '.join(map(repr, unknown))} (known: {', '.join(REPLICA_OUTPUTS)})")
        if self.min_wall is not None and not (float(self.min_wall) > 0):
            raise ValueError(f"RepairOptions: min_wall must be a positive number of mm, got {self.min_wall!r}")

    def scale_to_mm(self):
        if self.scale is not None:
            return float(self.scale)
        if self.units not in UNITS_TO_MM:
            raise ValueError(f"unknown units {self.units!r} (known: {', '.join(UNITS_TO_MM)})")
        return UNITS_TO_MM[self.units]


@dataclasses.dataclass
class RepairReport:
    """What the repair did; ``to_dict()`` is ``report.json``.

    ``verdict`` is :class:`chrepair.verdict.Verdict` as a dict: ``verdict``
    (``"repaired"`` or ``"refused"``), ``reasons``, ``forced``, ``printable``.
    A refused report holds what was computed up to the refusal.
    """

    inputs: list
    outdir: str
    verdict: dict = dataclasses.field(default_factory=dict)
    planes: list = dataclasses.field(default_factory=list)
    #: ``score`` and ``angle`` (degrees) of the best refined plane more than 20 deg from the chosen one (None: none, or a plane given by hand)
    rival: dict = None
    alignments: list = dataclasses.field(default_factory=list)
    regions: list = dataclasses.field(default_factory=list)
    merge: dict = dataclasses.field(default_factory=dict)
    union: dict = dataclasses.field(default_factory=dict)
    warnings: list = dataclasses.field(default_factory=list)
    volumes: dict = dataclasses.field(default_factory=dict)
    areas: dict = dataclasses.field(default_factory=dict)
    check: dict = dataclasses.field(default_factory=dict)
    timings: dict = dataclasses.field(default_factory=dict)
    parameters: dict = dataclasses.field(default_factory=dict)
    versions: dict = dataclasses.field(default_factory=dict)
    scale_to_output: float = 1.0
    #: the unit of every length, area and volume in the report (the inputs' own units are scaled by ``scale_to_output``)
    units: str = "mm"
    files: list = dataclasses.field(default_factory=list)
    #: for an input far from the origin (:data:`chrepair.io.FAR_FROM_ORIGIN`), the point of its frame (input units) that every
    #: output and every coordinate here is relative to; None: the input's own frame
    input_origin: list = None
    #: for a plane found ambiguous on a body of revolution: its axis (input frame) and, when the missing part
    #: lies on one side of it, the plane through the axis facing that side (``suggested_plane``); ``mirrored_across``
    #: ``"suggested_plane"`` when the repair took it, ``facing_refused`` the rules it failed when not
    revolution: dict = None
    #: the replica ``(V, F)`` in output units (not serialised)
    replica: object = dataclasses.field(default=None, repr=False)

    def to_dict(self):
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if f.name != "replica"}
        return jsonable(out)


def _versions():
    import importlib.metadata as md

    out = {"chrepair": __version__, "python": platform.python_version()}
    for pkg in ("numpy", "scipy", "trimesh", "open3d", "pymeshlab", "manifold3d", "robust-laplacian", "fast-simplification"):
        try:
            out[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            out[pkg] = None
    return out


def _origin_warnings(fragments, origin):
    """What a user must know of an input far from the origin, before it is shifted to ``origin``: that the outputs
    are relative to it, and, when every coordinate is a float32 (an STL, a PLY of ``float``), how coarsely the
    file itself stored the shape there (the spacing of float32 numbers at its largest coordinate)."""
    V = np.concatenate([f.V for f in fragments])
    warnings = [f"the input lies far from the origin: every output and every coordinate in the report is relative to "
                f"input_origin ({', '.join(f'{c:g}' for c in origin)} in the input's units); add it back to place them in the input's frame"]
    if np.array_equal(V, V.astype(np.float32)):
        step = float(np.spacing(np.float32(np.abs(V).max())))
        size = _mesh.bbox_diagonal(V)
        warnings.append(f"the input's coordinates are stored in float32 this far from the origin: the file itself rounds them to "
                        f"{step:.3g} input units ({step / size:.2%} of the object's size); export the scan in double precision or "
                        "relative to a point near it (CloudCompare's global shift) to keep its detail")
    return warnings


#: surface samples turned about an axis of revolution, and how far from the surface a turned one may land
REVOLUTION_SAMPLES = 8000
REVOLUTION_DISTANCE = 0.005
#: share of those samples, not turned onto the surface and on no break, from which a body of revolution has
#: parts of its own that are not turned (a handle, a spout): its plane must pass through them (measured: a
#: chipped baluster 0.000, a jug with a handle 0.032, the teapot's 40 % broken half 0.098)
REVOLUTION_FEATURE_SHARE = 0.01


def _revolution_hint(V, F, replaceable, axis, origin, reasons, best):
    """The axis of a body of revolution and the plane through it facing the missing part (input frame), and the
    reasons with the ambiguous plane's message saying so: every plane through the axis is a symmetry of the
    turned part, the detector's best often the one through the missing part (mirroring nothing over it).

    The missing part is where the surface is a break (``replaceable`` faces: a cap, a fracture, a bridge) and
    is not turned onto itself: surface samples of which fewer than two of the turns by +-30 and +-60 deg about
    the axis land within :data:`REVOLUTION_DISTANCE` of the surface (a chip's cap turns into the solid).  A
    handle is not turned onto itself either, but it is no break; a break-like face that turns onto itself is
    the object's own (a flat base).  With no missing part on one side, any plane through the axis serves:
    ``best``, ``(n, d)``."""
    point = np.asarray(axis["point"], float)
    direction = np.asarray(axis["direction"], float) / np.linalg.norm(axis["direction"])
    P, _, face = _mesh.sample_surface(V, F, REVOLUTION_SAMPLES, seed=3)
    K = np.array([[0.0, -direction[2], direction[1]], [direction[2], 0.0, -direction[0]], [-direction[1], direction[0], 0.0]])
    turns = [np.eye(3) + np.sin(a) * K + (1.0 - np.cos(a)) * K @ K for a in np.radians([30.0, 60.0, -30.0, -60.0])]  # Rodrigues
    _, _, gap = _backends.closest_on_surface(V, F, np.concatenate([(P - point) @ turn.T + point for turn in turns]), signed=False)
    hits = (gap.reshape(len(turns), len(P)) < REVOLUTION_DISTANCE * _mesh.bbox_diagonal(V)).sum(axis=0)
    turned = hits >= 2
    features = float((~turned & ~replaceable[face]).mean())
    facing = axial_plane_facing(P, np.ones(len(P)), ~turned & replaceable[face], point, direction)
    at = np.asarray(origin, float)
    info = {"axis_point": (point + at).tolist(), "axis_direction": direction.tolist(), "not_turned": features, "suggested_plane": None}
    hint = (f"; the object is a body of revolution about the axis through ({', '.join(f'{c:.6g}' for c in point + at)}) "
            f"along ({', '.join(f'{c:.4f}' for c in direction)}), and every plane through that axis is a symmetry of its turned part")
    if features >= REVOLUTION_FEATURE_SHARE:
        hint += (f", but {features:.0%} of its surface is neither turned nor a break (a handle, a spout): its symmetry is the plane through "
                 "the axis and through them; give it with --plane")
    elif facing is None:
        n, d = np.asarray(best[0], float), float(best[1])
        hint += (": no break was found to one side of it. If the object is complete, any such plane leaves it as it is, the best one "
                 f"too (--plane {','.join(f'{c:.6g}' for c in [*n.tolist(), d - float(n @ at)])}); if a part is missing, give --plane "
                 "the plane through the axis whose normal points to it")
    else:
        n, d = facing
        info["suggested_plane"] = [*n.tolist(), d - float(n @ at)]
        hint += (": the missing part lies to one side of it, and the plane through the axis facing that side mirrors the intact side over it: "
                 f"--plane {','.join(f'{c:.6g}' for c in info['suggested_plane'])}")
    return info, [dataclasses.replace(r, message=r.message + hint) if r.rule == "ambiguous-plane" else r for r in reasons]


def _facing_plane(V, F, options, run, not_data, origin, replaceable, reasons):
    """The plane through a body of revolution's axis facing its missing part, as the plane to mirror across, or None.

    Taken when the detector's choice was refused only as ambiguous, the object is a body of revolution
    with no part of its own that is not turned (:func:`_revolution_hint` suggests the plane), and that
    plane passes the rules a plane given by hand must: every plane through the axis is a symmetry of the
    turned part, and of them this one's mirror image lies over the missing part (the detector's best
    often passes through it and mirrors nothing over it)."""
    suggested = (run.report.revolution or {}).get("suggested_plane")
    if suggested is None or not reasons or any(r.rule != "ambiguous-plane" for r in reasons):
        return None
    timings = {}
    planes, facing_reasons, _, _, _ = _choose_planes(V, F, dataclasses.replace(options, plane=tuple(suggested)), timings, not_data, origin, replaceable)
    run.timings["detect"] = run.timings.get("detect", 0.0) + timings.get("detect", 0.0)
    if facing_reasons:
        run.report.revolution["facing_refused"] = [r.message for r in facing_reasons]
        return None
    run.report.revolution["mirrored_across"] = "suggested_plane"
    n = ", ".join(f"{c:.4f}" for c in suggested[:3])
    run.input_warnings.append(
        f"the object is a body of revolution, and every plane through its axis is a symmetry of its turned part: the detector's best plane "
        f"and a plane {run.report.rival['angle']:.0f}° from it score alike. The repair mirrors across the plane through the axis "
        f"facing the breaks (normal ({n}), offset {suggested[3]:.6g}: report.json revolution.suggested_plane), whose mirror image lies over "
        "the missing part; a part of the object that is not turned (a handle, a lug) it would mirror too: give --plane if there is one")
    return [dataclasses.replace(planes[0], source="revolution-facing")]


#: share of a mesh input's surface that Poisson's merge may move by more than
#: ``merge.SMOOTHED_DISTANCE`` before the report warns that the scan's detail is smoothed
SMOOTHED_SHARE = 0.01


def _smoothing_warnings(merged, diag_mm):
    """A warning when the merge remade mesh inputs by screened Poisson and moved more than :data:`SMOOTHED_SHARE` of their surface.

    ``diag_mm``: the inputs' bounding-box diagonal in mm, the unit of ``merged.info["input_surface_moved"]``.
    """
    moved = merged.info.get("input_surface_moved")
    if merged.real_surface is None or not moved or moved["share"] <= SMOOTHED_SHARE:
        return []  # point clouds are always remade: their scatter is no detail
    why = merged.info.get("exact_reason")
    return [f"the input's surface was remade by screened Poisson (depth {merged.info['depth']}{'; not kept as it is: ' + why if why else ''}): "
            f"{moved['share']:.1%} of it lies farther than {SMOOTHED_DISTANCE * diag_mm:.3g} mm (0.25 % of the diagonal) from the surface the replica keeps, "
            f"up to {moved['max'] * diag_mm:.3g} mm: the scan's detail there is smoothed"]


def _choose_planes(V, F, options, timings, invented=None, origin=(0.0, 0.0, 0.0), breaks=None, params=None):
    """The planes to mirror across, the refusal reasons their evidence gives, the best plane's rival, the
    axis of revolution the detector found (``{"direction", "point"}``, or None), and a warning for each
    plane left out.

    Of several planes asked for (``options.planes`` ``"all"`` or a number), each is judged by the plane
    rules on its own; those that fail are left out (the warnings say why) and the others are mirrored
    across. When none passes, their reasons refuse the repair.

    A plane given by hand is measured like a detected one (its mirror score
    and overlap on the data), so the same rules decide whether the data
    supports it.  ``invented`` marks the merged mesh's faces that are not
    the object's surface (Poisson's bridges over missing parts, the pieces'
    uncovered break faces): they neither confirm nor refute a plane.
    ``breaks`` marks the faces the mirror image may replace (caps, fracture
    faces, bridges): a mirror image landing just beyond them is explained
    by the missing part (the planes' ``break_agreement`` and ``checked_agreement``).  ``V`` lies
    relative to ``origin`` in the input's frame, in which a plane given by
    hand is.
    """
    if options.plane is not None:
        n = np.asarray(options.plane[:3], float)
        if n.shape != (3,) or not np.all(np.isfinite(options.plane)) or np.linalg.norm(n) == 0:
            raise RepairError(f"--plane needs four finite numbers nx,ny,nz,d with a non-zero normal, got {options.plane}")
        length = float(np.linalg.norm(n))
        d = float(options.plane[3]) + float(n @ np.asarray(origin, float))  # n.x + d = 0 with x = x_local + origin
        t0 = time.perf_counter()
        evidence = plane_evidence(V, F, n, d, invented=invented, breaks=breaks)
        timings["detect"] = time.perf_counter() - t0
        p = SymmetryPlane((n / length).tolist(), d / length, float("nan"), float("nan"), [], (n / length).tolist(),
                          d / length, mirror_error=evidence["mirror_error"], inlier_fraction=evidence["inlier_fraction"],
                          buried_share=evidence["buried_share"], deep_buried_share=evidence["deep_buried_share"],
                          break_agreement=evidence["break_agreement"],
                          checked_agreement=evidence["checked_agreement"], score=evidence["score"], source="given")
        return [p], plane_reasons(evidence, options.thresholds, hand_given=True), None, None, []
    rule = "all" if options.planes in ("all",) or isinstance(options.planes, int) else "best"
    t0 = time.perf_counter()
    result = detect_symmetry(V, F, rule=rule, params=params or DetectorParams(), invented=invented, breaks=breaks)
    timings["detect"] = time.perf_counter() - t0
    if not result.planes:
        return [], [Reason("no-symmetry", f"no symmetry found: {result.reason}")], None, None, []
    planes = result.planes
    if isinstance(options.planes, int):
        planes = planes[: max(1, options.planes)]
    judged = [(p, plane_reasons(_evidence(p), options.thresholds, name=f"plane {k}" if k else "the best plane")) for k, p in enumerate(planes)]
    left_out = []
    if len(planes) > 1 and any(not r for _, r in judged):
        # of several planes asked for, the ones the data does not support are not mirrored across; the others are
        left_out = [f"{r[0].message}; it is left out and the repair mirrors across the other planes "
                    f"(its normal ({', '.join(f'{c:.4f}' for c in p.normal)}), offset {p.offset:.6g})" for p, r in judged if r]
        judged = [(p, r) for p, r in judged if not r]
        planes = [p for p, _ in judged]
    reasons = [reason for _, r in judged for reason in r]
    rival = result.stats.get("rival")
    if rule == "best":  # with several planes asked for, a second symmetry is no rival
        reasons += rival_reasons(planes[0].score, rival, options.thresholds, planes[0].break_agreement)
    return planes, reasons, rival, result.stats.get("revolution_axis"), left_out


def _evidence(plane):
    """What :func:`chrepair.verdict.plane_reasons` weighs, of a :class:`SymmetryPlane`."""
    return {"score": plane.score, "inlier_fraction": plane.inlier_fraction, "buried_share": plane.buried_share,
            "deep_buried_share": plane.deep_buried_share, "break_agreement": plane.break_agreement, "checked_agreement": plane.checked_agreement}


@dataclasses.dataclass
class _Detected:
    """The detection half of a repair: the inputs as merged, the faces left out of the detection, the planes and the reasons against them."""

    fragments: list
    merged: object
    invented: np.ndarray
    replaceable: np.ndarray
    not_data: object
    planes: list
    reasons: list


def _detection(run, inputs, options, params=None):
    """Load, merge and detect as a repair does, recording into ``run.report``; the plane rules' and the separate-objects rule's reasons are returned, not judged."""
    scale = options.scale_to_mm()
    t0 = time.perf_counter()
    fragments = load_inputs(inputs)
    _check_memory(fragments)
    origin = local_origin(fragments)
    if origin.any():  # float32 far from the origin would round the shape away: work (and write) relative to a point near it
        run.input_warnings += _origin_warnings(fragments, origin)
        fragments = shifted(fragments, origin)
        run.report.input_origin = origin.tolist()
    if options.plane is None:
        start_helper()  # the detection's second process starts up while the inputs are merged
    run.done("load", t0)
    run.report.inputs = [f.name for f in fragments]

    t0 = time.perf_counter()
    merged = merge(fragments, depth=options.depth, force=options.force_merge, drop_fracture=options.drop_fracture)
    O_V, O_F = merged.V, merged.F
    run.done("merge", t0)
    run.report.merge = {k: v for k, v in merged.info.items()} | {"skipped": merged.skipped}
    diag = _mesh.bbox_diagonal(O_V)
    run.input_warnings += [f"{count} faces of {Path(name).name} were wound against their neighbours and were turned "
                           "(as MeshLab's \"Re-Orient all faces coherently\") before the repair"
                           for name, count in merged.info.get("faces_reoriented", {}).items()]
    run.smoothing_warnings = _smoothing_warnings(merged, _mesh.bbox_diagonal(np.concatenate([f.V for f in fragments])) * scale)
    run.input_warnings += run.smoothing_warnings
    run.input_warnings += [f"the normals of {Path(name).name} point opposite ways between neighbouring points ({share:.0%} of the pairs): "
                           "their signs were made consistent (as MeshLab's or CloudCompare's normal orientation) before the repair"
                           for name, share in merged.info.get("normals_reoriented", {}).items()]

    # Poisson's bridges and the caps over an open mesh's holes are not data, and the uncovered break faces of a set of
    # fragments are not the object's surface: the detector leaves them out.  (One mesh's cut caps
    # it finds and sets aside itself; the merge's break test would also take a low-poly mesh's own
    # flat faces: suzanne's are 57 % of its surface.)
    invented, replaceable = replaceable_faces(O_V, O_F, merged.real_points, merged.on_break, _data_reach(options.tau * diag, merged), merged.filled)
    not_data = None if merged.skipped else replaceable if len(fragments) > 1 else invented
    _, face_areas = _mesh.face_normals_and_areas(O_V, O_F)
    run.report.merge["left_out_of_detection"] = 0.0 if not_data is None else float(face_areas[not_data].sum() / face_areas.sum())
    planes, reasons, run.report.rival, axis, left_out = _choose_planes(O_V, O_F, options, run.timings, not_data, origin, replaceable, params)
    run.input_warnings += left_out
    if axis is not None and any(r.rule == "ambiguous-plane" for r in reasons):
        run.report.revolution, reasons = _revolution_hint(O_V, O_F, replaceable, axis, origin, reasons, (planes[0].normal, planes[0].offset))
        facing = _facing_plane(O_V, O_F, options, run, not_data, origin, replaceable, reasons)
        if facing is not None:
            planes, reasons = facing, []
    stop_helper()  # a repair detects once: the idle helper's memory goes back before the union and the check
    run.notify("detect")
    run.report.planes = [p.to_dict() for p in planes]
    # several objects in one input are refused unless each is mirrored onto itself by the planes
    separate = separate_objects(O_V, O_F, options.thresholds, [(p.normal, p.offset) for p in planes], options.tau * diag)
    if separate and len(fragments) > 1:  # pieces of one object given unaligned look the same
        separate = [dataclasses.replace(r, message=r.message + "; if they are fragments of one object, align them in one frame first "
                                        "(e.g. CloudCompare's or MeshLab's point-pair alignment)") for r in separate]
    return _Detected(fragments, merged, invented, replaceable, not_data, planes, separate + reasons)


def _plane_warnings(planes, reasons, rival, th):
    """Warnings about a plane that passed: a rival set aside by the breaks, a score under ``min_score`` that passed by another rule."""
    warnings = []
    if rival and rival.get("set_aside_by_breaks"):
        warnings.append(
            f"a plane {rival['angle']:.0f}° from the chosen one scores as well or better (mirror score {rival['score']:.3f} against {planes[0].score:.3f}); "
            f"it was set aside because the breaks explain what its mirror image misses far less: of its mirror image that does not land beyond a break, "
            f"{rival['break_agreement']:.0%} lies on the surface, against {planes[0].break_agreement:.0%} for the chosen plane")
    passed_below = planes and planes[0].score < th.min_score and not any(r.rule in ("weak-mirror-agreement", "plane-contradicted") for r in reasons)
    if passed_below:  # the score alone would have refused it: say what the replica then is
        why = (f"its mirror image runs deeper than 3 % of the diagonal into the solid for only {planes[0].deep_buried_share:.1%} of the surface "
               f"(at most {th.max_deep_buried:.1%})"
               if planes[0].score >= th.min_score_unburied else
               f"of its mirror image that lands neither beyond a break nor out in the air, {planes[0].checked_agreement:.0%} lies on the surface "
               f"(at least {th.min_checked_agreement:.0%}) and only {planes[0].buried_share:.1%} runs through the solid")
        warnings.append(
            f"the plane's mirror score {planes[0].score:.3f} is under {th.min_score}; it passed because {why}: "
            "the object is only approximately symmetric, or much of it is missing. "
            "The restored surface is the mirror image of the other side; an asymmetry the object had there (a pose, a worn side) is not in it"
        )
    return warnings


def repair(inputs, outdir, options=None, progress=None):
    """Repair one object and write the replica, overlays and report into ``outdir``.

    Parameters
    ----------
    inputs : list of str or Path
        One mesh, several fragment meshes, folders of fragments, or PLY point
        clouds with normals, all in one frame.
    outdir : str or Path or None
        Where to write; ``None`` computes everything and writes nothing
        (the replica is in ``report.replica``).
    options : RepairOptions, optional
    progress : callable, optional
        Called as ``progress(stage, seconds)`` when a stage (``load``,
        ``merge``, ``detect``, ``align``, ``union``, ``check``, ``export``)
        has finished.

    Returns
    -------
    RepairReport
        ``verdict["verdict"] == "repaired"``; ``verdict["printable"]`` says
        whether the written replica passes the print check.

    Raises
    ------
    chrepair.errors.MeshError
        An unreadable or invalid input (named in the message).
    RepairRefused
        The evidence does not support a replica (``chrepair.verdict``): no
        replica is written, only ``report.json`` with the reasons.
    RepairError, chrepair.merge.MergeError, chrepair.union.UnionError
        Poisson failure, invalid union.  Nothing is written.
    """
    options = options or RepairOptions()
    scale = options.scale_to_mm()
    run = _Run(options, outdir, progress)
    found = _detection(run, inputs, options)
    run.judge(found.reasons, final=not found.planes)
    run.input_warnings += _plane_warnings(found.planes, found.reasons, run.report.rival, options.thresholds)
    fragments, merged, invented, replaceable, not_data, planes = (found.fragments, found.merged, found.invented, found.replaceable,
                                                                   found.not_data, found.planes)
    O_V, O_F = merged.V, merged.F
    diag = _mesh.bbox_diagonal(O_V)
    th = options.thresholds

    t0 = time.perf_counter()
    reflections, alignments = _aligned_reflections(O_V, O_F, planes, not_data)
    if replaceable.any() and len(_mesh.open_half_edges(O_F)) == 0:  # the mirror image beyond a break needs an inside
        for (Rv, Rf), entry in zip(reflections, alignments):
            entry["break_fitness"] = fitness_beyond_breaks(O_V, O_F, replaceable, Rv, Rf)
    run.done("align", t0)
    run.report.alignments = alignments
    explained = [passes_as_broken(_evidence(p), th) for p in planes]
    run.judge([r for al, ex in zip(alignments, explained) for r in alignment_reasons(al, th, explained=ex)])

    t0 = time.perf_counter()
    V, F, regions, union_info = compose_replica(
        O_V, O_F, reflections, merged.real_points, _data_reach(options.tau * diag, merged), options.min_height * diag, options.min_area * _mesh.surface_area(O_V, O_F),
        invented_O=invented, replaceable_O=replaceable,
    )
    run.report.regions = [[r.to_dict() for r in rs] for rs in regions]
    run.report.union = union_info
    additions = added_parts(O_V, O_F, V, F, [Rv for Rv, _ in reflections], options.tau * diag, options.thresholds.min_part_share)
    run.report.union["mirror_twins"] = additions.twins
    refusals = additions.reasons()
    put_back = surface_put_back = None
    if merged.pieces is not None:
        surface_put_back = functools.partial(resurfaced, V, F, merged.pieces, "the replica")
        if options.force or not refusals:
            put_back, run.report.union["pieces_surface"] = surface_put_back()
    run.done("union", t0)
    run.judge(refusals)

    t0 = time.perf_counter()
    checked, put_back = _checked_choice(put_back, (V, F), scale, diag, union_info, (O_V, O_F), surface_put_back)
    if merged.pieces is not None:
        still_true = [w for w in run.input_warnings if w not in run.smoothing_warnings] if put_back is not None else run.input_warnings
        run.input_warnings = still_true + _pieces_surface_warnings(run.report.union["pieces_surface"], merged, put_back is not None)
    Vmm, F, check, seam_warnings = checked
    run.report.warnings = run.input_warnings + seam_warnings
    V = Vmm / scale  # the replica as written, in input units
    added = _distance_to_real(merged, V[F].mean(axis=1)) > _data_reach(options.added_distance * diag, merged)
    _, _, deviation = _backends.closest_on_surface(O_V, O_F, V, signed=True)
    run.done("check", t0)
    _record_replica(run, fragments, (O_V, O_F), (V, F), added, check, regions, scale, options.min_wall)
    run.report.files = [name for name in OUTPUT_FILES if name in options.outputs or name == "report.json"]
    report = run.report
    json.dumps(report.to_dict())  # fails here, before any file is written, if not serialisable
    report.replica = (Vmm, F)
    if outdir is None:
        report.files = []
        run.timings["total"] = time.perf_counter() - run.t_start
        return report

    t0 = time.perf_counter()
    before = [(f.V * scale, f.F) for f in fragments if f.is_mesh] or [(O_V * scale, O_F)]
    title = ", ".join(Path(p).name for p in inputs)
    _write_outputs(Path(outdir), _mesh.concatenate(before), (Vmm, F), added, deviation * scale, options.outputs, title)
    run.done("export", t0)
    run.timings["total"] = time.perf_counter() - run.t_start
    write_text_atomic(Path(outdir) / "report.json", json.dumps(report.to_dict(), indent=1) + "\n")
    return report


@dataclasses.dataclass
class DetectionReport:
    """What :func:`detect_planes` found; ``to_dict()`` is ``chrepair detect --json``.

    ``verdict`` is ``"trusted"`` when the planes pass the repair's plane
    rules and the separate-objects rule, else ``"refused"`` with
    ``reasons`` (dicts: ``rule``, ``message``, ``value``, ``limit``).  The
    alignment's and the union's rules are judged only by a repair.
    """

    inputs: list
    verdict: str
    reasons: list
    planes: list
    rival: dict = None
    revolution: dict = None
    merge: dict = dataclasses.field(default_factory=dict)
    warnings: list = dataclasses.field(default_factory=list)
    timings: dict = dataclasses.field(default_factory=dict)
    input_origin: list = None

    def to_dict(self):
        return jsonable(dataclasses.asdict(self))



def detect_planes(inputs, options=None, params=None):
    """The planes a repair of ``inputs`` would mirror about, and whether its plane rules trust them.

    The inputs are loaded and merged as :func:`repair` merges them, the
    faces that are not data (caps, Poisson's bridges, uncovered breaks) are
    left out of the detection and the breaks are read as the repair reads
    them, so the planes are the ones the repair would use.  Nothing is
    written and nothing is refused by raising: the verdict is in the report.

    Parameters
    ----------
    inputs : list of str or Path
        As for :func:`repair`.
    options : RepairOptions, optional
        ``planes``, ``plane`` (a plane given by hand is measured on the
        data), ``depth``, ``force_merge``, ``drop_fracture``, ``thresholds``
        and ``tau`` are used.
    params : chrepair.symmetry.DetectorParams, optional

    Returns
    -------
    DetectionReport

    Example
    -------
    A tetrahedron with one mirror plane, x = 1:

    >>> import tempfile, pathlib, trimesh
    >>> tet = trimesh.Trimesh([[0, 0, 0], [2, 0, 0], [1, 1.2, 0], [1, 0.3, 1.5]], [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]])
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "tet.stl"
    >>> _ = tet.subdivide().subdivide().subdivide().export(path)
    >>> found = detect_planes([path])
    >>> found.verdict, [round(abs(c), 3) for c in found.planes[0]["normal"]], round(abs(found.planes[0]["offset"]), 3)
    ('trusted', [1.0, 0.0, 0.0], 1.0)
    """
    options = options or RepairOptions()
    run = _Run(options, None)
    found = _detection(run, inputs, options, params)
    report = run.report
    warnings = list(run.input_warnings)
    if not found.reasons:
        warnings += _plane_warnings(found.planes, found.reasons, report.rival, options.thresholds)
    run.timings["total"] = time.perf_counter() - run.t_start
    return DetectionReport(inputs=report.inputs, verdict=REFUSED if found.reasons else TRUSTED, reasons=[r.to_dict() for r in found.reasons],
                           planes=report.planes, rival=report.rival, revolution=report.revolution, merge=report.merge, warnings=warnings,
                           timings=run.timings, input_origin=report.input_origin)


#: Peak memory of a repair per input face or point, with a margin: measured
#: 0.55-0.6 kB per face at 0.8M-3.2M faces (``docs/benchmarks.md``, speed).
BYTES_PER_ELEMENT = 1500


def available_memory():
    """Bytes the system can give this process without swapping (``MemAvailable``), or ``None`` when unknown."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        return None
    return None


def _check_memory(fragments):
    """Refuse, before any work, an input whose repair would not fit in memory (a swap storm otherwise)."""
    elements = sum(len(f.F) if f.F is not None else len(f.V) for f in fragments)
    need, have = elements * BYTES_PER_ELEMENT, available_memory()
    if have is not None and need > have:
        raise RepairError(
            f"{', '.join(f.name for f in fragments)}: {elements} faces/points need about {need / 2**30:.1f} GB to repair, "
            f"{have / 2**30:.1f} GB are available: decimate the scan (e.g. MeshLab's quadric edge collapse) or use a larger machine"
        )


class _Run:
    """The report of one repair as it is built, and the refusal rule's decision after each stage."""

    def __init__(self, options, outdir, progress=None):
        self.options, self.outdir, self.progress = options, outdir, progress
        self.t_start = time.perf_counter()
        self.timings = {}
        self.overridden = []
        #: warnings about the input itself, given whether the repair is refused or not
        self.input_warnings = []
        #: of those, the one saying that screened Poisson's surface stands for the input's
        self.smoothing_warnings = []
        self.report = RepairReport(inputs=[], outdir=None if outdir is None else str(Path(outdir)), timings=self.timings,
                                   parameters=jsonable(dataclasses.asdict(options)), versions=_versions(), scale_to_output=options.scale_to_mm())

    def done(self, stage, t0):
        """Record that ``stage``, begun at ``t0`` (``perf_counter``), has finished."""
        self.timings[stage] = time.perf_counter() - t0
        self.notify(stage)

    def notify(self, stage):
        if self.progress is not None:
            self.progress(stage, self.timings.get(stage, 0.0))

    def judge(self, reasons, final=False):
        """Refuse (write report.json, raise :class:`RepairRefused`) when ``reasons`` is not empty, unless forced.

        ``final``: nothing can be made whatever ``force`` says (no plane).
        """
        if not reasons:
            return
        if self.options.force and not final:
            self.overridden += [r.to_dict() for r in reasons]
            return
        self.report.verdict = Verdict(REFUSED, self.overridden + [r.to_dict() for r in reasons]).to_dict()
        self.report.warnings = list(self.input_warnings)
        self.timings["total"] = time.perf_counter() - self.t_start
        if self.outdir is not None:
            _remove_outputs(Path(self.outdir))  # a replica left by an earlier run would contradict this report
            write_text_atomic(Path(self.outdir) / "report.json", json.dumps(self.report.to_dict(), indent=1) + "\n")
            self.report.files = ["report.json"]
        raise RepairRefused(self.report)


#: a replica smaller than this across (mm) is reported: usually the input's units were not millimetres
SMALL_PRINT_MM = 5.0


def _record_replica(run, fragments, merged, replica, added, check, regions, scale, min_wall=None):
    """Volumes and areas (mm³, mm²), the check, warnings and the verdict of a made replica, into ``run.report``."""
    (O_V, O_F), (V, F) = merged, replica
    run.report.units = "mm"
    run.report.volumes = {
        # signed volumes of the mesh inputs (meaningful for closed fragments)
        "input": float(sum(_mesh.signed_volume(f.V, f.F) for f in fragments if f.is_mesh)) * scale**3,
        "merged": _mesh.signed_volume(O_V, O_F) * scale**3,
        "replica": _mesh.signed_volume(V, F) * scale**3,
    }
    run.report.areas = {"merged": _mesh.surface_area(O_V, O_F) * scale**2, "replica": _mesh.surface_area(V, F) * scale**2,
                        "added": _export.surface_area_of(V, F, added) * scale**2}
    run.report.check = check.to_dict()
    closing = "the caps" if run.report.merge.get("holes_filled") else "Poisson's surface"
    if not any(regions) and run.report.areas["added"] > 0:
        run.report.warnings.append(
            f"the mirror image adds nothing the input lacks; {run.report.areas['added'] / run.report.areas['replica']:.1%} of the replica's surface "
            f"is {closing} closing the input's holes, not restored by symmetry"
        )
    elif not any(regions):
        run.report.warnings.append(
            "nothing was mirrored in: the replica is the input as given. The mirror image finds no missing surface it could restore: the "
            "object is complete, or what is missing lies across the plane (both sides lost it), where the mirror has nothing to copy"
        )
    left_out = [r for rs in run.report.union.get("not_seated", []) for r in rs]
    if left_out:
        share = sum(r["area"] for r in left_out) * scale**2 / run.report.areas["merged"]
        run.report.warnings.append(
            f"the mirror image stands out of the input over {share:.1%} of its surface (up to {max(r['height'] for r in left_out) * scale:.3g} mm) "
            "where the input's surface is not a break face: left as the input — the object's own asymmetry, or a fracture "
            "face not recognised as a break (chrepair finds flat and spherical ones, and rough ones near a plane with a sharp rim)"
        )
    if run.report.merge.get("shells_united"):
        before, after = run.report.merge["shell_crossings"]
        run.report.warnings.append(
            f"the input's {run.report.merge['shells_united']} closed shells pass through each other ({before} faces cross): "
            f"united into {run.report.merge['parts_after']} solid part(s) ({after} cross), what lay inside another shell removed, "
            "the surface outside them kept"
        )
    folds = run.report.merge.get("folds_patched")
    if folds:
        run.report.warnings.append(
            f"the scan crosses itself in {folds['folds']} place(s) ({folds['crossing_faces']} faces: folds of its surface through itself): "
            f"a ball around each, holding {folds['share']:.1%} of its surface, was replaced by screened Poisson's surface of the scan's points there "
            f"(depth {folds['depth']}); everywhere else the scan's surface is kept as it is"
        )
    for stage, small in (("merging the fragments", run.report.merge.get("small_parts_removed")), ("the union", run.report.union.get("small_parts_removed"))):
        if small and small["count"]:
            run.report.warnings.append(
                f"{small['count']} small separate solid part(s) of the input (up to {small['largest'] * scale:.3g} mm across, "
                f"{small['volume'] * scale**3:.3g} mm³ in all, each under {_backends.SLIVER_SHARE:.0e} of the volume) were left out of the replica in "
                f"{stage}, as specks of a scanner's debris are: if one is a real piece of the object, it is in the input, not in the replica"
            )
    twins = run.report.union.get("mirror_twins", 0)
    if twins:
        run.report.warnings.append(
            f"{twins} added part(s) are mirror twins of loose pieces of the input (whose attachment is missing): "
            "they are separate parts of the replica, to be printed and placed as the input's own loose pieces are"
        )
    size = float(np.max(check.size))
    if size < SMALL_PRINT_MM:
        run.report.warnings.append(f"the printed replica is only {size:.3g} mm across: if the scan is not in millimetres, give --units or --scale")
    input_crossing = None
    if check.self_intersecting_faces:  # is it the input's own defect? (the seam cleaning counted the input's own whenever the replica is left crossing)
        input_crossing = run.report.union["seams"]["original_crossing"]
        run.report.check["input_self_intersecting_faces"] = input_crossing
    reasons = print_reasons(check, input_crossing, min_wall)
    printable = check.printable and not reasons
    run.report.verdict = Verdict(REPAIRED, run.overridden + [r.to_dict() for r in reasons], bool(run.overridden), printable).to_dict()


def _checked_choice(put_back, judged, scale, diag, union_info, original, again=None):
    """:func:`_checked_replica` of the replica with the fragments' surface put back (``put_back``, or None), or of the
    ``judged`` one when only that prints; and the put-back replica if it is the one kept (else None).

    When the put-back replica's seams cross themselves once written,
    ``again((V, F))`` (:func:`chrepair.resurface.resurfaced` with ``also``
    those faces, in input units) puts the surface back once more, keeping
    the replica's solid around them too; the result is kept if it prints.
    ``union_info["pieces_surface"]["reason"]`` says why when the judged one is kept.
    """
    checked = _checked_replica(*(put_back or judged), scale, diag, union_info, original)
    if put_back is None or checked[2].printable:
        return checked, put_back
    faults = checked[2]
    second_try = ""
    if again is not None and faults.self_intersecting_faces and not (faults.open_edges or faults.non_manifold_edges):
        Vw, Fw = _mesh.weld(checked[0], checked[1])
        crossing = _backends.self_intersecting_mask(Vw, Fw)
        retried, info = again((Vw / scale, Fw[crossing]))
        if retried is not None:
            retry_info = {}
            second = _checked_replica(*retried, scale, diag, retry_info, original)
            if second[2].printable:
                first = union_info["pieces_surface"]
                union_info.update(retry_info)
                union_info["pieces_surface"] = {**info, "seconds": first.get("seconds", 0.0) + info["seconds"],
                                                "first_round_crossing": int(faults.self_intersecting_faces)}
                return second, retried
            why = f"{_faults(second[2])} once written"
        else:
            why = info["reason"]
        second_try = f"; kept Poisson's solid around the {int(crossing.sum())} crossing faces too: {why}"
    # the seams between the pieces' surface and the judged one did not come out printable: the judged replica, if it does
    judged_info = {}
    plain = _checked_replica(*judged, scale, diag, judged_info, original)
    if not plain[2].printable:
        return checked, put_back
    union_info.update(judged_info)
    union_info["pieces_surface"]["reason"] = (
        f"with it the replica is not printable ({_faults(faults)} once written{second_try}), without it the replica is")
    return plain, None


def _faults(check):
    """What keeps a checked replica (:class:`chrepair.check.CheckReport`) from printing, in words."""
    return f"{check.self_intersecting_faces} self-intersecting faces, {check.open_edges} open and {check.non_manifold_edges} non-manifold edges"


def _pieces_surface_warnings(info, merged, kept):
    """What became of the fragments' own surface on a replica built on Poisson's (``info``: :func:`chrepair.resurface.resurfaced`'s);
    ``kept``: it is on the replica, and replaces the warning that Poisson smoothed the input."""
    if not kept:
        return [f"the fragments' own surface was not put back on the replica ({info['reason']}): where the input has surface, "
                "the replica's is screened Poisson's"]
    return [f"the fragments were merged by screened Poisson ({merged.info.get('exact_reason', 'their union is not a clean solid')}), and the "
            f"replica built on that surface; then the fragments' own surface was put back wherever it lies within {RESURFACE_TOLERANCE:.2%} "
            f"of the diagonal of the replica's: {info['kept_exactly']:.1%} of the replica's surface is the fragments' own, the rest is the "
            f"restored surface, the joins and what Poisson moved farther (the replica moved by up to {info['deviation']['max']:.2%} of the diagonal)"]


def _data_reach(distance, merged):
    """``distance`` (input units), widened to ``merged.cover`` for point clouds sparser than it allows:
    surface that near a cloud's points is data, not missing."""
    return max(float(distance), float(merged.cover))


def _distance_to_real(merged, Q):
    """Distance of each point to the real input surface: exact to the input meshes, else to the input points."""
    if merged.real_surface is not None:
        return _backends.closest_on_surface(*merged.real_surface, Q, signed=False)[2]
    return _mesh.point_tree(merged.real_points).query(Q)[0]


#: a correction that moves the mirror plane by less than this (degrees, and diagonals for the offset)
#: is kept without comparing scores: it moves the mirror image by less than the score can resolve
SMALL_CORRECTION = (0.1, 0.001)


def _aligned_reflections(O_V, O_F, planes, invented=None):
    """The merged mesh reflected across each plane and aligned to itself, with each alignment's record.

    ``reflection_det`` in the record is the determinant of the linear part of
    the map actually applied (the accepted ICP correction after the
    reflection): -1 for a proper mirror image.  A correction that moves the
    plane (by :data:`SMALL_CORRECTION` or more) is kept only if the corrected
    plane's mirror score (measured as the detector measures, without the
    ``invented`` faces) is at least the plane's own: on an approximately
    symmetric object ICP fits the mirror image to the body and turns the
    mirror plane away from the symmetry (``plane_score``, ``corrected_score``
    in the record).
    """
    reflections, alignments = [], []
    for p in planes:
        Rv, Rf = reflect_mesh(O_V, O_F, p.n, p.d)
        al = align_reflection(O_V, O_F, p.n, p.d)
        scores = {}
        if al.accepted and (al.plane_angle_deg >= SMALL_CORRECTION[0] or al.plane_offset_diag >= SMALL_CORRECTION[1]):
            before, after = planes_evidence(O_V, O_F, [(p.n, p.d), (al.plane_normal, al.plane_offset)], invented=invented)
            scores = {"plane_score": before["score"], "corrected_score": after["score"]}
            if after["score"] < before["score"]:
                al = dataclasses.replace(al, accepted=False, reason=(
                    f"the ICP correction lowers the plane's mirror score ({after['score']:.4f} < {before['score']:.4f}): "
                    f"it turns the plane by {al.plane_angle_deg:.2f} deg to fit the body, not the symmetry"))
        applied = np.asarray(al.correction) if al.accepted else np.eye(4)
        if al.accepted:
            Rv = apply_transform(Rv, al.correction)
        entry = al.to_dict() | scores
        entry["reflection_det"] = float(np.linalg.det((applied @ reflection_matrix(p.n, p.d))[:3, :3]))
        alignments.append(entry)
        reflections.append((Rv, Rf))
    return reflections, alignments


def _checked_replica(V, F, scale, diag, union_info, original):
    """The replica in output units as written (float32), its check and the warnings of that check.

    The replica must be a valid closed solid as computed (float64), or
    :class:`UnionError`.  It is then made ready for STL, which stores float32
    coordinates and is welded by position when read: edges shorter than
    ``SHORT_EDGE`` (seam slivers, or both ends rounded to one position) are
    collapsed, distinct vertices that share a position are moved apart by
    1e-6 of the diagonal, and faces that cross their neighbours are remeshed
    locally (:mod:`chrepair.seams`), but not those the input ``original =
    (V, F)`` crosses itself with; what still crosses is cut out and the holes
    filled.  The written geometry is checked and
    reported; its defects are warnings and make the replica not printable.
    """
    solid, fields = is_solid(V * scale, F)
    if not solid:
        raise UnionError(f"the replica is not a valid closed solid: {fields}")
    Vmm = (V * scale).astype(np.float32).astype(np.float64)
    Vmm, F, collapsed = _mesh.collapse_short_edges(Vmm, F, SHORT_EDGE * diag * scale)
    Vmm, F, rounded_apart = _mesh.separate_coincident_vertices(Vmm, F, 1e-6 * diag * scale)
    Vmm = Vmm.astype(np.float32).astype(np.float64)
    Vmm, F, seams = clean_seams(Vmm, F, diag * scale, original=(original[0] * scale, original[1]))
    union_info["seams"] = seams.to_dict()
    union_info["short_edges_collapsed"] = int(collapsed)
    union_info["coincident_after_rounding_separated"] = int(rounded_apart)
    # the seam cleaning counted the crossing faces of this very mesh, welded as the check welds it
    check = check_mesh(Vmm, F, self_intersecting=seams.crossing_after)
    warnings = []
    if not check.solid:
        warnings.append(
            "after rounding to float32 (as STL stores it) the replica has "
            f"{check.open_edges} open, {check.non_manifold_edges} non-manifold and {check.reversed_facets} "
            "inconsistently wound edges/facets (sliver triangles); the float64 replica is a valid solid"
        )
    if check.self_intersecting_faces > seams.inherited:
        warnings.append(
            f"{check.self_intersecting_faces - seams.inherited} of {check.faces} faces "
            f"({(check.self_intersecting_faces - seams.inherited) / check.faces:.2%}) "
            "are flagged as self-intersecting (sliver triangles along the seams between the object and its mirror image)"
        )
    if seams.refilled_crossing:
        own = f", {seams.refilled_inherited} of them where the input itself did" if seams.refilled_inherited else ""
        widened = [f"{seams.refill_island_faces} faces of pieces the cut left apart"] if seams.refill_island_faces else []
        widened += [f"{seams.refill_pinch_faces} faces around vertices where its holes met"] if seams.refill_pinch_faces else []
        also_cut = "".join(f", {w}" for w in widened)
        prevented = (f"; in {seams.refill_prevented_steps} of its {seams.refill_steps} steps first with its \"prevent self-intersections\""
                     if seams.refill_prevented_steps else "")
        warnings.append(
            f"{seams.refilled_crossing} faces that crossed each other{own} were cut out (with up to {seams.refill_rings} ring(s) of faces around them{also_cut}) "
            f"and the holes filled (MeshLab's hole filling{prevented}): the surface there moved by up to {seams.refill_moved * diag * scale:.3g} mm"
        )
    if seams.refill_timed_out:
        warnings.append("cutting out the crossing faces was stopped: MeshLab's hole filling did not finish in its time (chrepair.seams.REFILL_TIMEOUT)")
    if seams.rounds_too_wide:
        warnings.append(
            f"{seams.rounds_too_wide} of the seams' remeshing rounds were not tried: each would have remeshed more than "
            f"{REMESH_MAX_FACES:,} faces around the crossing seams (chrepair.seams.REMESH_MAX_FACES)"
        )
    if seams.meshlab_failed:
        warnings.append(f"MeshLab failed on {seams.meshlab_failed} of the steps meant to undo crossing faces (not kept): {seams.meshlab_reason}")
    if seams.inherited:
        warnings.append(f"{seams.inherited} faces of the replica cross each other where the input already did")
    return Vmm, F, check, warnings


def _remove_outputs(out):
    """Remove what an earlier repair wrote into ``out``: ``report.json`` first, so the folder never looks finished meanwhile."""
    for name in ("report.json",) + REPLICA_OUTPUTS:
        (out / name).unlink(missing_ok=True)


def _write_outputs(out, before, replica, added, deviation_mm, outputs=REPLICA_OUTPUTS, title=None):
    """The files named in ``outputs`` (all but ``report.json``), each atomically, the picture first.

    Whatever an earlier repair left in ``out`` is removed first
    (:func:`_remove_outputs`), so that the folder never mixes old and new
    outputs nor looks finished before this report is written.
    """
    Vmm, F = replica
    out.mkdir(parents=True, exist_ok=True)
    _remove_outputs(out)
    if "before_after.png" in outputs:
        _export.write_before_after(out / "before_after.png", before, (Vmm, F), added, title=title)
    if "replica.stl" in outputs:
        _export.write_stl(out / "replica.stl", Vmm, F)
    if "replica.3mf" in outputs:
        _export.write_3mf(out / "replica.3mf", Vmm, F)
    if "replica.ply" in outputs:
        _export.write_ply(out / "replica.ply", Vmm, F)
    Vo, Fo, colors = _export.overlay_mesh(Vmm, F, added)
    if "overlay.ply" in outputs:
        _export.write_ply(out / "overlay.ply", Vo, Fo, vertex_colors=colors)
    if "overlay.glb" in outputs:
        _export.write_glb(out / "overlay.glb", Vo / 1000.0, Fo, colors)  # glTF's unit is the metre
    if "deviation.ply" in outputs:
        limit = max(float(np.percentile(np.abs(deviation_mm), 99)), 1e-9)
        _export.write_ply(out / "deviation.ply", Vmm, F, vertex_colors=_export.deviation_colors(deviation_mm, limit), scalars={"Deviation": deviation_mm})
