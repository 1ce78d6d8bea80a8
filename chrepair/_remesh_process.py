"""The process in which :func:`chrepair.backends.remesh_faces` runs MeshLab's remeshing,
:func:`chrepair.backends.refill_faces` its hole filling,
:func:`chrepair.backends.meshlab_repair_manifold` its repairs towards a 2-manifold and
:func:`chrepair.backends.self_intersecting_mask` its crossing test when the calling process's
MeshLab has run out of face flag bits.

``python -m chrepair._remesh_process``: the mesh and the parameters as
``.npz`` bytes on standard input (``params`` for the remeshing, ``refill``
for the filling, ``repair`` for the repairs, ``crossing`` for the crossing
test, ``cpu_seconds`` for a limit on its processor time), the new mesh (or
the test's ``mask``) as ``.npz`` bytes on standard output.  It
imports only numpy and pymeshlab, so that it starts in about a third of a
second.
"""
import io
import signal
import sys

import numpy as np


def _with_selection(V, F, scalar):
    """A MeshSet of ``(V, F)`` with a per-face scalar, the faces whose scalar is 1 selected."""
    import pymeshlab

    # the selection goes in as face quality: pymeshlab has no setter for it
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=np.asarray(V, np.float64), face_matrix=np.asarray(F, np.int32), f_scalar_array=np.asarray(scalar, np.float64)))
    ms.compute_selection_by_scalar_per_face(minq=0.5, maxq=1.5)
    return ms


def _selected(V, F, mask, rings):
    ms = _with_selection(V, F, mask)
    for _ in range(rings):
        ms.apply_selection_dilatation()
    return ms


def _patch(V, F, near, scalar):
    """The faces ``near`` cut out as a MeshSet of their own (:func:`_with_selection` of ``scalar[near]``);
    its vertices are those the faces use, in their order in ``V``."""
    used = np.unique(F[near])
    local = np.full(len(V), -1, np.int64)
    local[used] = np.arange(len(used))
    return _with_selection(V[used], local[F[near]], scalar[near])


def _arrays(ms):
    m = ms.current_mesh()
    return np.asarray(m.vertex_matrix(), np.float64), np.asarray(m.face_matrix(), np.int64)


#: rings of faces around the cut-out faces that the hole filling sees: its refinement passes over
#: every face of the mesh it is given (10 s for a hole of three faces in a 104k-face replica), so it
#: is given the cut-out region's neighbourhood; the holes' rims lie this many rings inside it
REFILL_PATCH_RINGS = 4


def refill(V, F, mask, rings, prevented=False):
    """The faces ``mask`` and ``rings`` rings around them removed, the holes closed (MeshLab's hole filling, refined).

    With ``prevented``, the holes are filled first with MeshLab's
    "prevent self-intersections" (an ear that would cross the surface is
    not cut, which may leave part of a hole open), then what is left open
    is filled as without it.

    The filling runs on the faces within :data:`REFILL_PATCH_RINGS` rings of
    the removed ones, cut out of the mesh with the rims of its holes selected,
    so that only those holes are closed; the rest of the mesh is put back
    around the result unchanged.  The result is the mesh's remaining faces
    in their order, then the new faces, with the vertices likewise: the
    arrays MeshLab's filling gives on the whole mesh, at a cost that does
    not grow with it (``docs/repair.md``, "Crossings cut out and filled").
    Should MeshLab reorder the patch, the process fails with that reason
    rather than put back a wrong mesh.
    """
    V, F = np.asarray(V, np.float64), np.asarray(F, np.int64)
    ms = _selected(V, F, mask, rings)
    cut = np.asarray(ms.current_mesh().face_selection_array(), bool)
    kept_faces = F[~cut]
    referenced = np.unique(kept_faces)
    if not len(referenced):
        return np.zeros((0, 3)), np.zeros((0, 3), np.int64)
    for _ in range(REFILL_PATCH_RINGS):
        ms.apply_selection_dilatation()
    near = np.asarray(ms.current_mesh().face_selection_array(), bool)
    rim_side = near & ~cut  # the patch's faces that stay
    # the faces beside the removed ones (sharing a vertex) are selected: the holes closed are those
    # whose rim has a selected face, which leaves the patch's outer rim open
    touches = np.zeros(len(V), bool)
    touches[F[cut].ravel()] = True
    kind = np.where(cut, 1.0, np.where(touches[F].any(axis=1), 2.0, 0.0))
    import pymeshlab

    patch = _patch(V, F, near, kind)
    patch.meshing_remove_selected_faces()
    patch.compute_selection_by_scalar_per_face(minq=1.5, maxq=2.5)
    # the refinement's edge length is MeshLab's default, 3 % of the diagonal of the whole mesh left
    diagonal = float(np.linalg.norm(V[referenced].max(axis=0) - V[referenced].min(axis=0)))

    def fill(patch, selfintersection):
        patch.meshing_close_holes(maxholesize=100000, selected=True, selfintersection=selfintersection, refinehole=True,
                                  refineholeedgelen=pymeshlab.PureValue(0.03 * diagonal))

    fill(patch, prevented)
    old_count = int(np.count_nonzero(rim_side))
    if prevented and not patch.get_topological_measures()["non_two_manifold_edges"]:
        # what the first filling left open is filled plainly: the holes whose rims touch the faces
        # beside the cut or the new faces (MeshLab fills only a 2-manifold; a result that is not one
        # goes back as it is, and the caller widens the cut)
        Vp, Fp = _arrays(patch)
        beside = np.concatenate([kind[rim_side] == 2.0, np.ones(len(Fp) - old_count, bool)])
        patch = _with_selection(Vp, Fp, beside.astype(np.float64))
        fill(patch, False)
    Vp, Fp = _arrays(patch)
    # the patch keeps its vertices in order: those of the faces not removed come first, then the new ones
    patch_old = np.unique(F[rim_side])  # in the patch's order (:func:`_patch` keeps the order in V)
    if (len(Vp) < len(patch_old) or len(Fp) < old_count or (old_count and Fp[:old_count].max() >= len(patch_old))
            or not np.array_equal(Vp[: len(patch_old)], V[patch_old]) or not np.array_equal(patch_old[Fp[:old_count]], F[rim_side])):
        raise RuntimeError("MeshLab's hole filling reordered the patch's vertices or faces")
    index = np.full(len(V), -1, np.int64)
    index[referenced] = np.arange(len(referenced))
    to_full = np.concatenate([index[patch_old], len(referenced) + np.arange(len(Vp) - len(patch_old))])
    return np.vstack([V[referenced], Vp[len(patch_old):]]), np.vstack([index[kept_faces], to_full[Fp[old_count:]]])


#: rings of faces kept around the selection when the remeshing is given only the selection's
#: neighbourhood: the remeshing changes selected faces only, and reads the surface within its
#: ``max_distance`` of them (far less than a ring of faces), so a patch with this margin remeshes
#: as the whole mesh does, at a cost that does not grow with the mesh
REMESH_PATCH_RINGS = 3


def remesh(V, F, mask, rings, target_length, max_distance, iterations):
    """The faces ``mask`` and ``rings`` rings around them remeshed (MeshLab's isotropic explicit remeshing).

    The remeshing runs on the selection and :data:`REMESH_PATCH_RINGS` rings
    of faces around it, cut out of the mesh; the rest of the mesh is put back
    around the result unchanged: its faces first, in their order, then the
    patch's.  The patch's outer rim is not remeshed, so its vertices keep
    their positions and the caller's weld by position joins the two.
    """
    import pymeshlab

    V, F = np.asarray(V, np.float64), np.asarray(F, np.int64)
    ms = _selected(V, F, mask, rings)
    selected = np.asarray(ms.current_mesh().face_selection_array(), bool)
    for _ in range(REMESH_PATCH_RINGS):
        ms.apply_selection_dilatation()
    near = np.asarray(ms.current_mesh().face_selection_array(), bool)
    patch = _patch(V, F, near, selected)
    patch.meshing_isotropic_explicit_remeshing(iterations=iterations, selectedonly=True, targetlen=pymeshlab.PureValue(float(target_length)),
                                               featuredeg=60.0, maxsurfdist=pymeshlab.PureValue(float(max_distance)))
    Vp, Fp = _arrays(patch)
    rest = F[~near]
    kept = np.unique(rest)
    index = np.full(len(V), -1, np.int64)
    index[kept] = np.arange(len(kept))
    return np.vstack([V[kept], Vp]), np.vstack([index[rest], len(kept) + Fp])


def pymeshlab_mesh(V, F):
    """A MeshSet of ``(V, F)``."""
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=np.asarray(V, np.float64), face_matrix=np.asarray(F, np.int32)))
    return ms


def crossing_mask(V, F):
    """MeshLab's per-face self-intersection test (:func:`chrepair.backends.self_intersecting_mask`), ``(m,) bool``."""
    ms = pymeshlab_mesh(V, F)
    ms.compute_selection_by_self_intersections_per_face()
    return np.asarray(ms.current_mesh().face_selection_array(), bool)


def repaired(V, F):
    """MeshLab's repairs towards a closed 2-manifold (:func:`chrepair.backends.meshlab_repair_manifold`)."""
    ms = pymeshlab_mesh(V, F)
    ms.meshing_remove_duplicate_faces()
    ms.meshing_repair_non_manifold_edges(method="Remove Faces")
    ms.meshing_repair_non_manifold_vertices(vertdispratio=0)
    ms.meshing_close_holes(maxholesize=100000, selfintersection=False)
    ms.meshing_re_orient_faces_coherently()
    return _arrays(ms)


def main():
    import os

    # the result goes out on the standard output this process was given; whatever MeshLab itself
    # prints goes to the standard error instead, so that it cannot corrupt the result
    result_fd = os.dup(1)
    os.dup2(2, 1)
    data = np.load(io.BytesIO(sys.stdin.buffer.read()))
    if "cpu_seconds" in data:
        # the kernel stops the process with SIGPROF once it has used this much processor time
        # (all threads): a limit that does not depend on what else the machine runs
        signal.setitimer(signal.ITIMER_PROF, max(float(data["cpu_seconds"][0]), 1e-6))
    if "crossing" in data:
        result = {"mask": crossing_mask(data["V"], data["F"])}
    elif "repair" in data:
        result = dict(zip("VF", repaired(data["V"], data["F"])))
    elif "refill" in data:
        rings, prevented = data["refill"]
        result = dict(zip("VF", refill(data["V"], data["F"], data["mask"], int(rings), bool(prevented))))
    else:
        rings, target_length, max_distance, iterations = data["params"]
        result = dict(zip("VF", remesh(data["V"], data["F"], data["mask"], int(rings), float(target_length), float(max_distance), int(iterations))))
    buf = io.BytesIO()
    np.savez(buf, **result)
    with os.fdopen(result_fd, "wb") as out:
        out.write(buf.getvalue())


if __name__ == "__main__":
    main()
