"""Print-preparation checks, as PrusaSlicer's ``--info`` reports them, and more.

Vertices are first welded by exact position, as STL readers do (STL stores
unconnected triangles), so the checks see what a slicer sees.
"""
import dataclasses

import numpy as np

from . import backends as _backends
from . import mesh as _mesh
from .errors import MeshError


@dataclasses.dataclass
class CheckReport:
    """Printability of a mesh.

    Attributes
    ----------
    open_edges : int
        Edges with one adjacent face (holes).
    non_manifold_edges : int
        Edges with more than two adjacent faces.
    reversed_facets : int
        Faces touching an edge that both its faces traverse in the same
        direction (winding disagrees with a neighbour's).
    parts : int
        Connected components (shells).
    volume : float
    area : float
    size : list of float
        Bounding-box extents x, y, z.
    self_intersecting_faces : int
        Faces that intersect another face (MeshLab's test).
    min_wall_thickness : float
        Estimate: 1st percentile of the inward ray distance from 4000 surface
        samples to the opposite surface.
    coincident_vertices : int
        Vertices sharing a position with another vertex before welding.
    watertight : bool
        No open, non-manifold or reversed edges.
    manifold3d_status : str
    faces : int
    """

    open_edges: int
    non_manifold_edges: int
    reversed_facets: int
    parts: int
    volume: float
    area: float
    size: list
    self_intersecting_faces: int
    min_wall_thickness: float
    coincident_vertices: int
    watertight: bool
    manifold3d_status: str

    def to_dict(self):
        return dataclasses.asdict(self) | {"solid": self.solid, "printable": self.printable}

    faces: int = 0

    @property
    def solid(self):
        """Watertight, accepted by manifold3d, one or more closed shells of positive volume."""
        return is_solid_fields(self.watertight, self.volume, self.manifold3d_status)

    @property
    def printable(self):
        """:attr:`solid` and free of self-intersections."""
        return self.solid and self.self_intersecting_faces == 0


def self_intersecting_faces(V, F):
    """Number of faces that intersect another face (pymeshlab)."""
    return int(_backends.self_intersecting_mask(V, F).sum())


def min_wall_thickness(V, F, samples=4000, seed=0):
    """1st percentile of the distance from the surface inward to the opposite surface."""
    P, N, _ = _mesh.sample_surface(V, F, samples, seed)
    eps = 1e-6 * _mesh.bbox_diagonal(V)
    hit = _backends.ray_hits(V, F, P - eps * N, -N)
    hit = hit[np.isfinite(hit)]
    return float(np.percentile(hit, 1)) if len(hit) else float("nan")


def check_mesh(V, F, self_intersecting=None):
    """Check a mesh for 3D printing.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    self_intersecting : int, optional
        The self-intersecting faces of this mesh welded by position, when the
        caller has just counted them (:func:`chrepair.seams.clean_seams`
        does); by default they are counted here.

    Returns
    -------
    CheckReport

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(10, 20, 30))
    >>> r = check_mesh(box.vertices, box.faces)
    >>> r.watertight, r.parts, round(r.volume), r.size
    (True, 1, 6000, [10.0, 20.0, 30.0])
    """
    V = np.asarray(V, float)
    F = np.asarray(F, np.int64)
    Vw, Fw, solid = _solid_fields(V, F)
    return CheckReport(
        **solid,
        area=_mesh.surface_area(Vw, Fw),
        size=(Vw.max(axis=0) - Vw.min(axis=0)).tolist(),
        self_intersecting_faces=self_intersecting_faces(Vw, Fw) if self_intersecting is None else int(self_intersecting),
        min_wall_thickness=min_wall_thickness(Vw, Fw),
        faces=int(len(Fw)),
    )


def _solid_fields(V, F):
    """Welded mesh and the fields :attr:`CheckReport.solid` depends on (the cheap part of the check)."""
    Vw, Fw = _mesh.weld(V, F)
    open_edges, non_manifold, reversed_facets = _mesh.EdgeTable(Fw).counts()
    try:
        _, status = _backends.manifold_with_status(V, F)
    except MeshError as exc:  # nothing left to build a manifold from
        status = f"not built: {exc.problem}"
    return Vw, Fw, {
        "open_edges": open_edges,
        "non_manifold_edges": non_manifold,
        "reversed_facets": reversed_facets,
        "parts": _mesh.part_count(Fw, len(Vw)),
        "volume": _mesh.signed_volume(Vw, Fw),
        "coincident_vertices": int(len(V) - len(Vw)),
        "watertight": open_edges == 0 and non_manifold == 0 and reversed_facets == 0,
        "manifold3d_status": status,
    }


def is_solid(V, F):
    """The :attr:`CheckReport.solid` verdict without the costly tests; also returns its fields.

    Returns
    -------
    solid : bool
    fields : dict
    """
    _, _, fields = _solid_fields(np.asarray(V, float), np.asarray(F, np.int64))
    return is_solid_fields(fields["watertight"], fields["volume"], fields["manifold3d_status"]), fields


def is_solid_fields(watertight, volume, manifold3d_status):
    """The one definition of a valid closed solid."""
    return bool(watertight and volume > 0 and manifold3d_status == "NoError")

