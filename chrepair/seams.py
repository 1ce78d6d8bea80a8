"""Cleaning the seams the booleans leave, so the written replica passes MeshLab's self-intersection test.

Where the union cuts through the object and its mirror image, which lie on
each other near the data, manifold3d returns a valid solid whose seams hold
needle and sliver triangles.  Rounded to float32 (as STL stores them) and
welded by position (as slicers weld them), some of these cross their
neighbours.  The faces MeshLab flags, and a few rings of faces around them,
are remeshed isotropically (MeshLab's explicit remeshing, held within a
small distance of the surface), and the mesh is tested again; up to three
rounds, each wider, and a round that would leave the mesh not closed and
2-manifold, or crossing itself no less, is not kept.
"""
import dataclasses

import numpy as np

from . import backends as _backends
from . import mesh as _mesh

#: per round: rings of faces around the flagged ones remeshed with them, and the largest
#: distance (bbox diagonals) the remeshed surface may move from the original
ROUNDS = ((3, 1e-4), (5, 3e-4), (7, 3e-4))


@dataclasses.dataclass
class SeamReport:
    """What :func:`clean_seams` found and did."""

    crossing_before: int
    crossing_after: int
    rounds: int

    def to_dict(self):
        return dataclasses.asdict(self)


def clean_seams(V, F, diag):
    """Remesh the self-intersecting faces of a closed mesh (and rings around them) until none is left.

    Each round (:data:`ROUNDS`) remeshes a wider neighbourhood, a little more
    freely; a round is kept only when it leaves the mesh closed and 2-manifold
    and crossing itself less.

    Parameters
    ----------
    V : (n, 3) float
        Float32-representable coordinates (the written replica).
    F : (m, 3) int
    diag : float
        The object's bounding-box diagonal, in the units of ``V``.

    Returns
    -------
    V, F : arrays
        Welded by position; coordinates rounded to float32.
    report : SeamReport

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> V, F, report = clean_seams(box.vertices, box.faces, 1.7)
    >>> report.crossing_before, report.crossing_after, report.rounds
    (0, 0, 0)
    """
    V, F = _mesh.weld(V, F)
    crossing = _backends.self_intersecting_mask(V, F)
    before = int(crossing.sum())
    rounds = 0
    for rings, max_distance in ROUNDS:
        if not crossing.any():
            break
        edges = _mesh.edges_unique(F)
        target = float(np.median(np.linalg.norm(V[edges[:, 0]] - V[edges[:, 1]], axis=1)))
        V2, F2 = _backends.remesh_faces(V, F, crossing, rings, 0.5 * target, max_distance * diag)
        V2, F2 = _mesh.weld(V2.astype(np.float32).astype(np.float64), F2)
        rounds += 1
        if _mesh.EdgeTable(F2).counts() != (0, 0, 0):
            continue  # the remeshing broke the surface: this round is not kept
        crossing2 = _backends.self_intersecting_mask(V2, F2)
        if crossing2.sum() < crossing.sum():
            V, F, crossing = V2, F2, crossing2
    return V, F, SeamReport(before, int(crossing.sum()), rounds)
