"""The repair pipeline: load -> merge -> detect -> reflect/align -> union -> export.

``repair(inputs, outdir)`` runs it for one object and returns a
:class:`RepairReport`; ``chrepair repair INPUT... -o OUTDIR`` is the same
from the command line.  Everything is computed before anything is written,
and every file is written atomically, so a failed or interrupted run never
leaves a replica that looks finished.
"""
import dataclasses
import json
import platform
import time
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from . import __version__
from . import backends as _backends
from . import export as _export
from . import mesh as _mesh
from ._json import jsonable
from .align import align_reflection, apply_transform, reflect_mesh
from .check import check_mesh, is_solid
from .io import load_inputs, write_text_atomic
from .merge import merge
from .planes import reflection_matrix
from .symmetry import DetectorParams, SymmetryPlane, detect_symmetry
from .union import UnionError, compose_replica

UNITS_TO_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
OUTPUT_FILES = ("replica.stl", "replica.3mf", "replica.ply", "overlay.ply", "overlay.glb", "deviation.ply", "before_after.png", "report.json")


class RepairError(RuntimeError):
    """The repair cannot produce a replica (the message says why); nothing was written."""


@dataclasses.dataclass
class RepairOptions:
    """Options of :func:`repair`.

    Attributes
    ----------
    planes : str or int
        ``"best"``, ``"all"`` or the number of heaviest planes to use.
    plane : tuple of 4 floats, optional
        Use this plane ``(nx, ny, nz, d)`` instead of detecting one.
    depth : int
        Poisson octree depth.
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
        Minimum height of a completion region above the data, in diagonals.
    min_area : float
        Minimum area of a completion region, as a share of the surface.
    added_distance : float
        Replica faces farther than this (diagonals) from the input are "added".
    """

    planes: object = "best"
    plane: object = None
    depth: int = 7
    force_merge: bool = False
    drop_fracture: bool = True
    units: str = "mm"
    scale: object = None
    tau: float = 0.01
    min_height: float = 0.03
    min_area: float = 0.002
    added_distance: float = 0.005

    def scale_to_mm(self):
        if self.scale is not None:
            return float(self.scale)
        if self.units not in UNITS_TO_MM:
            raise ValueError(f"unknown units {self.units!r} (known: {', '.join(UNITS_TO_MM)})")
        return UNITS_TO_MM[self.units]


@dataclasses.dataclass
class RepairReport:
    """What the repair did; ``to_dict()`` is ``report.json``."""

    inputs: list
    outdir: str
    planes: list
    alignments: list
    regions: list
    merge: dict
    union: dict
    warnings: list
    volumes: dict
    areas: dict
    check: dict
    timings: dict
    parameters: dict
    versions: dict
    scale_to_output: float
    files: list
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


def _choose_planes(V, F, options, timings):
    """The planes to mirror across: the one given by hand, or the detector's."""
    if options.plane is not None:
        n = np.asarray(options.plane[:3], float)
        if n.shape != (3,) or not np.all(np.isfinite(options.plane)) or np.linalg.norm(n) == 0:
            raise RepairError(f"--plane needs four finite numbers nx,ny,nz,d with a non-zero normal, got {options.plane}")
        length = float(np.linalg.norm(n))
        p = SymmetryPlane((n / length).tolist(), float(options.plane[3]) / length, float("nan"), float("nan"), [], (n / length).tolist(), float(options.plane[3]) / length)
        return [p]
    rule = "all" if options.planes in ("all",) or isinstance(options.planes, int) else "best"
    t0 = time.perf_counter()
    result = detect_symmetry(V, F, rule=rule, params=DetectorParams())
    timings["detect"] = time.perf_counter() - t0
    if not result.planes:
        raise RepairError(f"no symmetry found: {result.reason}")
    planes = result.planes
    if isinstance(options.planes, int):
        planes = planes[: max(1, options.planes)]
    return planes


def repair(inputs, outdir, options=None):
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

    Returns
    -------
    RepairReport

    Raises
    ------
    chrepair.errors.MeshError
        An unreadable or invalid input (named in the message).
    RepairError, chrepair.merge.MergeError, chrepair.union.UnionError
        No plane found, Poisson failure, invalid union.  Nothing is written.
    """
    options = options or RepairOptions()
    scale = options.scale_to_mm()
    timings = {}
    t_all = time.perf_counter()
    t0 = time.perf_counter()
    fragments = load_inputs(inputs)
    timings["load"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    merged = merge(fragments, depth=options.depth, force=options.force_merge, drop_fracture=options.drop_fracture)
    O_V, O_F = merged.V, merged.F
    timings["merge"] = time.perf_counter() - t0
    diag = _mesh.bbox_diagonal(O_V)

    planes = _choose_planes(O_V, O_F, options, timings)

    t0 = time.perf_counter()
    reflections, alignments = _aligned_reflections(O_V, O_F, planes)
    timings["align"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    V, F, regions, union_info = compose_replica(
        O_V, O_F, reflections, merged.real_points, options.tau * diag, options.min_height * diag, options.min_area * _mesh.surface_area(O_V, O_F)
    )
    timings["union"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    d_real = cKDTree(merged.real_points).query(V[F].mean(axis=1))[0]
    added = d_real > options.added_distance * diag
    _, _, deviation = _backends.closest_on_surface(O_V, O_F, V, signed=True)
    Vmm, F, check, warnings = _checked_replica(V, F, scale, diag, union_info)
    timings["check"] = time.perf_counter() - t0

    report = RepairReport(
        inputs=[f.name for f in fragments],
        outdir=None if outdir is None else str(Path(outdir)),
        planes=[p.to_dict() for p in planes],
        alignments=alignments,
        regions=[[r.to_dict() for r in rs] for rs in regions],
        merge={k: v for k, v in merged.info.items()} | {"skipped": merged.skipped},
        union=union_info,
        warnings=warnings,
        volumes={
            # signed volumes of the mesh inputs (meaningful for closed fragments)
            "input": float(sum(_mesh.signed_volume(f.V, f.F) for f in fragments if f.is_mesh)),
            "merged": _mesh.signed_volume(O_V, O_F),
            "replica": _mesh.signed_volume(V, F),
        },
        areas={"merged": _mesh.surface_area(O_V, O_F), "replica": _mesh.surface_area(V, F), "added": _export.surface_area_of(V, F, added)},
        check=check.to_dict(),
        timings=timings,
        parameters=jsonable(dataclasses.asdict(options)),
        versions=_versions(),
        scale_to_output=scale,
        files=list(OUTPUT_FILES),
    )
    json.dumps(report.to_dict())  # fails here, before any file is written, if not serialisable
    report.replica = (Vmm, F)
    if outdir is None:
        report.files = []
        timings["total"] = time.perf_counter() - t_all
        return report

    t0 = time.perf_counter()
    before = [(f.V * scale, f.F) for f in fragments if f.is_mesh] or [(O_V * scale, O_F)]
    _write_outputs(Path(outdir), _mesh.concatenate(before), (Vmm, F), added, deviation * scale)
    timings["export"] = time.perf_counter() - t0
    timings["total"] = time.perf_counter() - t_all
    report.timings = timings
    write_text_atomic(Path(outdir) / "report.json", json.dumps(report.to_dict(), indent=1) + "\n")
    return report


def _aligned_reflections(O_V, O_F, planes):
    """The merged mesh reflected across each plane and aligned to itself, with each alignment's record.

    ``reflection_det`` in the record is the determinant of the linear part of
    the map actually applied (the accepted ICP correction after the
    reflection): -1 for a proper mirror image.
    """
    reflections, alignments = [], []
    for p in planes:
        Rv, Rf = reflect_mesh(O_V, O_F, p.n, p.d)
        al = align_reflection(O_V, O_F, p.n, p.d)
        applied = np.asarray(al.correction) if al.accepted else np.eye(4)
        if al.accepted:
            Rv = apply_transform(Rv, al.correction)
        entry = al.to_dict()
        entry["reflection_det"] = float(np.linalg.det((applied @ reflection_matrix(p.n, p.d))[:3, :3]))
        alignments.append(entry)
        reflections.append((Rv, Rf))
    return reflections, alignments


def _checked_replica(V, F, scale, diag, union_info):
    """The replica in output units as written (float32), its check and the warnings of that check.

    The replica must be a valid closed solid as computed (float64), or
    :class:`UnionError`.  STL stores float32 coordinates, and rounding can
    make distinct vertices coincide (they are moved apart by 1e-6 of the
    diagonal first) or flip a sliver triangle: the written geometry is
    checked and reported, and its defects are warnings.
    """
    solid, fields = is_solid(V * scale, F)
    if not solid:
        raise UnionError(f"the replica is not a valid closed solid: {fields}")
    Vmm = (V * scale).astype(np.float32).astype(np.float64)
    Vmm, F, rounded_apart = _mesh.separate_coincident_vertices(Vmm, F, 1e-6 * diag * scale)
    Vmm = Vmm.astype(np.float32).astype(np.float64)
    union_info["coincident_after_rounding_separated"] = int(rounded_apart)
    check = check_mesh(Vmm, F)
    warnings = []
    if not check.solid:
        warnings.append(
            "after rounding to float32 (as STL stores it) the replica has "
            f"{check.open_edges} open, {check.non_manifold_edges} non-manifold and {check.reversed_facets} "
            "inconsistently wound edges/facets (sliver triangles); the float64 replica is a valid solid"
        )
    if check.self_intersecting_faces:
        warnings.append(
            f"{check.self_intersecting_faces} of {check.faces} faces ({check.self_intersecting_faces / check.faces:.2%}) "
            "are flagged as self-intersecting (sliver triangles along the seams between the object and its mirror image)"
        )
    return Vmm, F, check, warnings


def _write_outputs(out, before, replica, added, deviation_mm):
    """Every output but ``report.json``, each atomically, the picture first."""
    Vmm, F = replica
    out.mkdir(parents=True, exist_ok=True)
    _export.write_before_after(out / "before_after.png", before, (Vmm, F), added)
    _export.write_stl(out / "replica.stl", Vmm, F)
    _export.write_3mf(out / "replica.3mf", Vmm, F)
    _export.write_ply(out / "replica.ply", Vmm, F)
    Vo, Fo, colors = _export.overlay_mesh(Vmm, F, added)
    _export.write_ply(out / "overlay.ply", Vo, Fo, vertex_colors=colors)
    _export.write_glb(out / "overlay.glb", Vo, Fo, colors)
    limit = max(float(np.percentile(np.abs(deviation_mm), 99)), 1e-9)
    _export.write_ply(out / "deviation.ply", Vmm, F, vertex_colors=_export.deviation_colors(deviation_mm, limit), scalars={"Deviation": deviation_mm})
