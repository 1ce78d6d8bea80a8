"""Reflection of a mesh across a plane and its robust alignment to the original.

The paper (Section 6.1) reflects the object across each detected plane and
aligns the reflection to the object with an iteratively reweighted local
registration.  Here: open3d point-to-plane ICP with a Tukey kernel, coarse to
fine, with normals on the target.  The ICP's correction is a proper rotation
(det = +1); composed with the reflection it gives an improper isometry whose
mirror plane is compared with the detected plane, and an alignment that
drifts too far from it is rejected.
"""
import dataclasses
import math

import numpy as np

from . import backends as _backends
from . import mesh as _mesh
from .planes import mirror_plane_of, plane_angle_deg, plane_offset_error, reflection_matrix


def reflect_mesh(V, F, n, d):
    """Mirror image of a mesh across ``n . x + d = 0``, winding flipped so it stays outward.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    n : (3,) float
        Unit normal.
    d : float

    Returns
    -------
    V_reflected : (n, 3) float
    F_reflected : (m, 3) int

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box()
    >>> Vr, Fr = reflect_mesh(box.vertices, box.faces, np.array([1.0, 0, 0]), -2.0)
    >>> round(float(trimesh.Trimesh(Vr, Fr).volume), 6)   # positive: still outward
    1.0
    """
    T = reflection_matrix(n, d)
    Vr = np.asarray(V, float) @ T[:3, :3].T + T[:3, 3]
    return Vr, _mesh.flip_winding(np.asarray(F))


@dataclasses.dataclass
class AlignmentResult:
    """Outcome of aligning a reflection to the original.

    Attributes
    ----------
    correction : (4, 4) list
        Rigid transform applied to the reflected mesh (det of its rotation = +1).
    fitness : float
        open3d's fitness at the finest scale: inliers / source points
        (capped by the overlap on partial data).
    plain_fitness : float
        The same for the plain reflection (no correction).
    inlier_rmse : float
        RMSE of the inlier correspondences, in input units.
    rotation_det : float
    rotation_deg : float
        Rotation angle of the correction.
    translation : float
        Length of the correction's translation, in input units.
    plane_normal, plane_offset
        Mirror plane of the aligned reflection (correction o reflection).
    plane_angle_deg : float
        Angle between that plane and the detected plane.
    plane_offset_diag : float
        Their offset at the object's centre, over the bbox diagonal.
    accepted : bool
        False when the alignment drifted beyond the bounds, or when it maps
        less of the reflection onto the surface than the plain reflection
        does (``fitness < plain_fitness``); then the plain reflection is used.
    reason : str or None
    """

    correction: list
    fitness: float
    inlier_rmse: float
    rotation_det: float
    rotation_deg: float
    translation: float
    plane_normal: list
    plane_offset: float
    plane_angle_deg: float
    plane_offset_diag: float
    accepted: bool
    reason: object = None
    plain_fitness: float = float("nan")

    def to_dict(self):
        return dataclasses.asdict(self)


def align_reflection(V, F, n, d, samples=30000, scales=(0.02, 0.01, 0.004), max_plane_angle=3.0, max_plane_offset=0.01, seed=0, iteration_samples=10000):
    """Align the reflection of ``(V, F)`` across ``(n, d)`` to ``(V, F)``.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        The (merged) object.
    n : (3,) float
    d : float
        The detected symmetry plane.
    samples : int
        Surface samples of source and target; the fitness and RMSE are
        measured on all of them.
    iteration_samples : int
        The ICP's iterations move the first this many source samples (a
        random subset: the samples are drawn independently).  An iteration's
        cost grows faster than its sample count (52 ms for 30000 samples,
        10 ms for 10000 on max-planck), and on partial data the ICP runs all
        its iterations, sliding along the overlap.
    scales : tuple of float
        Coarse-to-fine correspondence distances, in bbox diagonals; the Tukey
        kernel's scale is half of each.
    max_plane_angle : float
        Degrees: an alignment whose mirror plane turns more than this from
        the detected plane is rejected.
    max_plane_offset : float
        Same for the offset, in diagonals.

    Returns
    -------
    AlignmentResult
    """
    import open3d as o3d

    if not int(iteration_samples) >= 1:
        raise ValueError(f"align_reflection: iteration_samples must be at least 1, got {iteration_samples!r}")
    reg = o3d.pipelines.registration
    V = np.asarray(V, float)
    diag = _mesh.bbox_diagonal(V)
    center = 0.5 * (V.min(axis=0) + V.max(axis=0))
    n = np.asarray(n, float) / np.linalg.norm(n)
    Vr, Fr = reflect_mesh(V, F, n, d)
    P, N, _ = _mesh.sample_surface(V, F, samples, seed=seed)
    Pr, Nr, _ = _mesh.sample_surface(Vr, Fr, samples, seed=seed + 1)
    # open3d point-to-plane ICP needs target normals: without them it
    # silently returns the identity with fitness 0.
    target = _backends.to_open3d_points(P, N)
    source = _backends.to_open3d_points(Pr, Nr)
    moved = _backends.to_open3d_points(Pr[: int(iteration_samples)], Nr[: int(iteration_samples)])
    T = np.eye(4)
    # one thread: the ICP's parallel sums change in their last bits from run to
    # run, and so would every output after it (0.8-1.0 s instead of 0.65-0.75 s on the cow)
    with _backends.open3d_single_thread():
        for scale in scales:
            dist = scale * diag
            estimation = reg.TransformationEstimationPointToPlane(reg.TukeyLoss(k=0.5 * dist))
            T = np.asarray(reg.registration_icp(moved, target, dist, T, estimation, reg.ICPConvergenceCriteria(max_iteration=40)).transformation)
        result = reg.evaluate_registration(source, target, scales[-1] * diag, T)
    # the plane comes refined by the detector's own mirror registration: a
    # correction must map at least as much of the reflection onto the surface
    plain = reg.evaluate_registration(source, target, scales[-1] * diag, np.eye(4))
    R, t = T[:3, :3], T[:3, 3]
    det = float(np.linalg.det(R))
    angle = rotation_deg(R)
    S = reflection_matrix(n, d)
    M = T @ S
    pn, pd = mirror_plane_of(M[:3, :3], M[:3, 3])
    if pn @ n < 0:
        pn, pd = -pn, -pd
    p_angle = plane_angle_deg(pn, n)
    p_off = plane_offset_error(pn, pd, n, d, center) / diag
    accepted, reason = True, None
    if abs(det - 1.0) > 1e-6:
        accepted, reason = False, f"ICP correction is not a proper rotation (det = {det:.6f})"
    elif p_angle > max_plane_angle or p_off > max_plane_offset:
        accepted, reason = False, (
            f"alignment drifted from the detected plane by {p_angle:.2f} deg and {p_off:.4f} diagonal "
            f"(bounds {max_plane_angle} deg, {max_plane_offset})"
        )
    elif result.fitness < plain.fitness:
        accepted, reason = False, f"ICP correction maps less of the reflection onto the surface (fitness {result.fitness:.4f} < {plain.fitness:.4f} uncorrected)"
    return AlignmentResult(
        correction=T.tolist(),
        fitness=float(result.fitness),
        inlier_rmse=float(result.inlier_rmse),
        rotation_det=det,
        rotation_deg=angle,
        translation=float(np.linalg.norm(t)),
        plane_normal=pn.tolist(),
        plane_offset=pd,
        plane_angle_deg=p_angle,
        plane_offset_diag=p_off,
        accepted=accepted,
        reason=reason,
        plain_fitness=float(plain.fitness),
    )


#: A mirror sample that misses the surface is explained by a break when it lies outside the solid (or
#: less than this deep inside, in diagonals) and a break is within EXPLAINED_SLACK of as near as any surface:
#: the detector's limits (``chrepair.symmetry.registration``).
EXPLAINED_DEPTH = 0.02
EXPLAINED_SLACK = 0.01


def fitness_beyond_breaks(V, F, breaks, Rv, Rf, distance=0.004, samples=30000, seed=2):
    """Share of the applied mirror image lying on the surface, of the part that does not land beyond a break.

    On an object with a large part missing, the mirror image of the intact
    side lands where the lost part was, just beyond the break, and open3d's
    fitness is capped by what is left.  Leaving those samples out measures
    how well the rest of the mirror image fits.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
        The object: closed (its inside is known).
    breaks : (m,) bool
        Its faces on a break (caps, fracture faces, bridges over holes).
    Rv : (k, 3) float
    Rf : (l, 3) int
        The mirror image as applied (reflected and aligned).
    distance : float
        On the surface within this, in diagonals of ``V`` (the alignment's
        finest correspondence distance).
    samples, seed : int
        Samples of the mirror image.

    Returns
    -------
    float
        ``on_surface / (samples - explained)``; nan without break faces.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(0.7, 0.6, 0.4)).subdivide().subdivide().subdivide()
    >>> _ = box.apply_translation([-0.15, 0, 0])    # a box from x = -0.5 to 0.5 with its end beyond 0.2 cut off
    >>> cap = np.isclose(box.triangles_center[:, 0], 0.2)
    >>> Rv, Rf = reflect_mesh(box.vertices, box.faces, np.array([1.0, 0, 0]), 0.0)
    >>> round(fitness_beyond_breaks(box.vertices, box.faces, cap, Rv, Rf), 2)   # all but the mirrored cap, buried in the solid
    0.78
    >>> Rv, Rf = reflect_mesh(box.vertices, box.faces, np.array([0.8, 0.6, 0]), 0.0)
    >>> round(fitness_beyond_breaks(box.vertices, box.faces, cap, Rv, Rf), 2)   # a plane 37° off
    0.4
    """
    breaks = np.asarray(breaks, bool)
    if breaks.shape != (len(F),):
        raise ValueError(f"fitness_beyond_breaks: breaks must be one flag per face ({len(F)}), got shape {breaks.shape}")
    if not breaks.any():
        return float("nan")
    diag = _mesh.bbox_diagonal(V)
    Q, _, _ = _mesh.sample_surface(Rv, Rf, samples, seed=seed)
    _, _, signed = _backends.SurfaceQueries(V, F).closest(Q, signed=True)
    on = np.abs(signed) <= distance * diag
    _, _, to_break = _backends.SurfaceQueries(V, F[breaks]).closest(Q[~on], signed=False)
    off = signed[~on]
    explained = (off >= -EXPLAINED_DEPTH * diag) & (to_break <= np.abs(off) + EXPLAINED_SLACK * diag)
    counted = len(Q) - int(np.count_nonzero(explained))
    return float(np.count_nonzero(on) / counted) if counted else 1.0


def rotation_deg(R):
    """Angle of the rotation matrix ``R`` (3 x 3), in degrees."""
    return math.degrees(math.acos(max(-1.0, min(1.0, (float(np.trace(R)) - 1) / 2))))


def apply_transform(V, T):
    """Apply a 4x4 transform to ``(n, 3)`` points."""
    T = np.asarray(T, float)
    return np.asarray(V, float) @ T[:3, :3].T + T[:3, 3]
