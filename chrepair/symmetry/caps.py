"""Caps (beyond the paper): large flat and spherical regions and rough fracture faces, which neither confirm nor refute a plane.

A cut leaves a cap: a planar face (a saw cut, a half-space cut) or a
spherical one; a break leaves a rough fracture face near one plane
(:func:`chrepair.breaks.fracture_regions`).  Every plane perpendicular to a
flat region maps it onto itself, every plane through a sphere's centre maps
the sphere, a rough face's relief maps onto nothing, and none of them is
original surface, so the detector sets such samples aside
(``Ablation.ignore_caps``, ``docs/algorithm.md`` §5).
"""
import numpy as np

from ..breaks import flat_regions, fracture_regions, spherical_regions
from ..mesh import EdgeTable


def cap_masks(Vn, Fn, sample_face, ablation, stats, face_geometry=None):
    """Which surface samples the registration uses and which the score reflects.

    Parameters
    ----------
    Vn, Fn : arrays
        The normalised mesh.
    sample_face : (k,) int
        Face of each sample.
    ablation : Ablation
        ``ignore_caps`` and ``cap_max_share`` decide.
    stats : dict
        Receives ``cap_share``.
    face_geometry : ((m, 3) float, (m,) float), optional
        :func:`chrepair.mesh.face_normals_and_areas` of the mesh, when already computed.

    Returns
    -------
    registered : (k,) bool
        Samples the registration uses (flat caps and rough fracture faces are
        left out with ``"mixed"``).
    scored : (k,) bool
        Samples the score reflects (spherical caps and rough fracture faces
        are not, with ``"mixed"``).
    """
    registered = np.ones(len(sample_face), bool)
    scored = np.ones(len(sample_face), bool)
    if ablation.ignore_caps == "off":
        return registered, scored
    table = EdgeTable(Fn)
    pairs = table.face_pairs()
    flat_faces = flat_regions(Vn, Fn, pairs=pairs, face_geometry=face_geometry)
    dome_faces = spherical_regions(Vn, Fn, pairs=pairs, face_geometry=face_geometry)
    rough = fracture_regions(Vn, Fn, known=flat_faces | dome_faces, table=table, face_geometry=face_geometry)[sample_face]
    flat, dome = flat_faces[sample_face], dome_faces[sample_face]
    cap = flat | dome | rough
    stats["cap_share"] = float(cap.mean())
    if 0 < cap.mean() <= ablation.cap_max_share:
        if ablation.ignore_caps == "all":
            registered = ~cap
        elif ablation.ignore_caps == "mixed":
            registered, scored = ~(flat | rough), ~(dome | rough)
        else:
            scored = ~cap
    return registered, scored
