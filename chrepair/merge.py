"""Merging aligned fragments (or one partial scan) into one watertight mesh.

Screened Poisson reconstruction (pymeshlab) of an oriented point set sampled
from the inputs.  Choices, all checked:

- normals come from the meshes' outward faces; point clouds without normals
  get estimated, consistently oriented normals; the result's volume sign is
  checked and the surface flipped when the normals were inward;
- fracture faces (faces of a fragment that touch a neighbouring fragment with
  opposite normals: the flat break surfaces) are dropped by default, so
  Poisson closes the gap smoothly instead of reproducing flat break planes;
- Poisson's density is not trimmed (trimming opens holes); instead connected
  components that lie far from every input point (spurious blobs) are removed.
  The largest-component rule is never used: with a middle piece missing, real
  parts of the object are disconnected;
- the result is checked to be closed and 2-manifold (manifold3d accepts it);
  otherwise the run fails with the reason.
"""
import dataclasses
import numpy as np
from scipy.spatial import cKDTree

from . import backends as _backends
from . import mesh as _mesh
from .errors import MeshError


class MergeError(RuntimeError):
    """The inputs could not be merged into a valid watertight mesh."""


def is_watertight_manifold(V, F):
    """True when manifold3d accepts the mesh (closed, 2-manifold, consistent winding)."""
    try:
        _backends.to_manifold(V, F)
        return True
    except MeshError:
        return False


def fracture_faces(fragments, tolerance):
    """Per mesh fragment, a boolean mask of faces lying on a neighbour with opposite normals.

    A face is a fracture face when its centroid is within ``tolerance`` of
    another fragment's surface (exact closest point) and the neighbour's face
    there points the other way (cos < -0.5): the two sides of a break touch.
    Point-cloud neighbours are tested against their points and normals.
    """
    normals = [(_mesh.face_normals_and_areas(f.V, f.F)[0] if f.is_mesh else None) for f in fragments]
    trees = [(None if f.is_mesh else cKDTree(f.V)) for f in fragments]
    masks = []
    for i, frag in enumerate(fragments):
        if not frag.is_mesh:
            masks.append(None)
            continue
        C = frag.V[frag.F].mean(axis=1)
        mask = np.zeros(len(frag.F), bool)
        for j, other in enumerate(fragments):
            if j == i:
                continue
            if other.is_mesh:
                _, face, dist = _backends.closest_on_surface(other.V, other.F, C, signed=False)
                other_normal = normals[j][face]
            else:
                dist, idx = trees[j].query(C)
                other_normal = other.N[idx] if other.N is not None else np.zeros_like(C)
            opposed = np.einsum("ij,ij->i", normals[i], other_normal) < -0.5
            mask |= (dist <= tolerance) & opposed
        masks.append(mask)
    return masks


@dataclasses.dataclass
class MergeResult:
    """The merged mesh and what was done to get it.

    Attributes
    ----------
    V, F : arrays
        The watertight merged mesh.
    real_points : (k, 3) float
        Samples of the real input surface (fracture faces excluded): where
        data exists.  Later stages use it to tell real from invented surface.
    real_surface : (V, F) or None
        The real input surface itself, the mesh fragments without their
        fracture faces (None when every input is a point cloud): exact
        distances to it tell what a replica added.
    skipped : bool
        The input was one watertight mesh and was used as is.
    info : dict
        Depth, point count, dropped fracture faces, removed blobs, checks.
    """

    V: np.ndarray
    F: np.ndarray
    real_points: np.ndarray
    skipped: bool
    info: dict
    real_surface: object = None


def _oriented_points(fragments, drop_fracture, tolerance, budget):
    """Oriented samples of the real input surface, that surface as meshes, and the fracture faces dropped."""
    masks = fracture_faces(fragments, tolerance) if drop_fracture and len(fragments) > 1 else [None] * len(fragments)
    total_area = sum(_mesh.surface_area(f.V, f.F) for f in fragments if f.is_mesh) or 1.0
    Ps, Ns, surfaces, dropped = [], [], [], 0
    for frag, mask in zip(fragments, masks):
        if frag.is_mesh:
            F = frag.F
            if _mesh.signed_volume(frag.V, F) < 0:
                F = _mesh.flip_winding(F)
            if mask is not None:
                dropped += int(mask.sum())
                F = F[~mask]
                if len(F) == 0:
                    continue
            count = max(500, int(budget * _mesh.surface_area(frag.V, F) / total_area))
            P, N, _ = _mesh.sample_surface(frag.V, F, count, seed=5)
            surfaces.append((frag.V, F))
        else:
            P, N = frag.V, frag.N
        Ps.append(P)
        Ns.append(N)
    return np.concatenate(Ps), np.concatenate(Ns), surfaces, dropped


def estimate_normals(P, k=16):
    """Consistently oriented normals for a point cloud (open3d), pointing away from the centroid on average."""
    pc = _backends.to_open3d_points(P)
    import open3d as o3d

    pc.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(knn=k))
    pc.orient_normals_consistent_tangent_plane(k)
    N = np.asarray(pc.normals)
    if np.mean(np.einsum("ij,ij->i", P - P.mean(axis=0), N)) < 0:
        N = -N
    return N


def merge(fragments, depth=8, force=False, drop_fracture=True, blob_distance=0.03, points=200000):
    """Merge fragments into one watertight, 2-manifold mesh.

    Parameters
    ----------
    fragments : list of Fragment
    depth : int
        Poisson octree depth (the paper used 6 and 10; see docs/benchmarks.md).
    force : bool
        Reconstruct even a single watertight mesh (otherwise it is kept exact).
    drop_fracture : bool
        Drop fracture faces before reconstruction.
    blob_distance : float
        Components whose vertices are all farther than this (bbox diagonals)
        from the input points are removed.
    points : int
        Number of oriented points sampled from mesh fragments.

    Returns
    -------
    MergeResult

    Raises
    ------
    MergeError
        Poisson produced nothing, or a mesh that is not closed and 2-manifold.
    """
    all_V = np.concatenate([f.V for f in fragments])
    diag = _mesh.bbox_diagonal(all_V)
    if len(fragments) == 1 and fragments[0].is_mesh and not force:
        frag = fragments[0]
        if is_watertight_manifold(frag.V, frag.F):
            F = frag.F if _mesh.signed_volume(frag.V, frag.F) > 0 else _mesh.flip_winding(frag.F)
            P, _, _ = _mesh.sample_surface(frag.V, F, 100000, seed=5)
            return MergeResult(frag.V, F, P, True, {"skipped": "single watertight mesh used as is"}, (frag.V, F))
    # point clouds without normals get estimated ones, on copies: the caller's fragments stay as given
    fragments = [dataclasses.replace(f, N=estimate_normals(f.V)) if not f.is_mesh and f.N is None else f for f in fragments]
    P, N, surfaces, dropped = _oriented_points(fragments, drop_fracture, 0.005 * diag, points)
    ms = _backends.to_pymeshlab(P, None, N)
    # one thread: with two, the reconstruction differs in its last bits from run
    # to run (and was not faster on two cores)
    ms.generate_surface_reconstruction_screened_poisson(depth=int(depth), preclean=True, threads=1)
    V, F = _backends.from_pymeshlab(ms)
    if len(F) == 0:
        raise MergeError("Poisson reconstruction produced an empty surface")
    V, F = _mesh.clean(V, F, "<poisson>")
    flipped = False
    if _mesh.signed_volume(V, F) < 0:
        F = _mesh.flip_winding(F)  # the normals were inward
        flipped = True
    # spurious blobs: components far from every input point
    labels = _mesh.component_labels(F, len(V))
    tree = cKDTree(P)
    dist, _ = tree.query(V)
    keep_comp = [c for c in np.unique(labels) if dist[labels == c].min() <= blob_distance * diag]
    removed = int(len(np.unique(labels)) - len(keep_comp))
    if removed:
        keep_v = np.isin(labels, keep_comp)
        F = F[keep_v[F[:, 0]]]
        V, F = _mesh.clean(V, F, "<poisson>")
    repaired = False
    if not is_watertight_manifold(V, F):
        V, F = _backends.meshlab_repair_manifold(V, F)
        repaired = True
        if not is_watertight_manifold(V, F):
            raise MergeError("Poisson reconstruction is not closed and 2-manifold, and MeshLab's repair did not fix it (manifold3d rejected it)")
    info = {
        "depth": int(depth),
        "points": int(len(P)),
        "fracture_faces_dropped": int(dropped),
        "blobs_removed": removed,
        "flipped_orientation": flipped,
        "components": int(len(keep_comp)),
        "repaired_to_manifold": repaired,
    }
    every_mesh = all(f.is_mesh for f in fragments)
    return MergeResult(V, F, P, False, info, _mesh.concatenate(surfaces) if surfaces and every_mesh else None)

