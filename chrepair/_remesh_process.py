"""The process in which :func:`chrepair.backends.remesh_faces` runs MeshLab's remeshing
and :func:`chrepair.backends.refill_faces` its hole filling.

``python -m chrepair._remesh_process``: the mesh and the parameters as
``.npz`` bytes on standard input (``params`` for the remeshing, ``refill``
for the filling), the new mesh as ``.npz`` bytes on standard output.  It
imports only numpy and pymeshlab, so that it starts in about a third of a
second.
"""
import io
import sys

import numpy as np


def _selected(V, F, mask, rings):
    import pymeshlab

    # the selection goes in as face quality: pymeshlab has no setter for it
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=np.asarray(V, np.float64), face_matrix=np.asarray(F, np.int32), f_scalar_array=np.asarray(mask, np.float64)))
    ms.compute_selection_by_scalar_per_face(minq=0.5, maxq=1.5)
    for _ in range(rings):
        ms.apply_selection_dilatation()
    return ms


def _arrays(ms):
    m = ms.current_mesh()
    return np.asarray(m.vertex_matrix(), np.float64), np.asarray(m.face_matrix(), np.int64)


def refill(V, F, mask, rings):
    """The faces ``mask`` and ``rings`` rings around them removed, the holes closed (refined to the mesh's edge length)."""
    ms = _selected(V, F, mask, rings)
    ms.meshing_remove_selected_faces()
    ms.meshing_remove_unreferenced_vertices()
    ms.meshing_close_holes(maxholesize=100000, selfintersection=False, refinehole=True)
    return _arrays(ms)


def remesh(V, F, mask, rings, target_length, max_distance, iterations):
    import pymeshlab

    ms = _selected(V, F, mask, rings)
    ms.meshing_isotropic_explicit_remeshing(iterations=iterations, selectedonly=True, targetlen=pymeshlab.PureValue(float(target_length)),
                                           featuredeg=60.0, maxsurfdist=pymeshlab.PureValue(float(max_distance)))
    return _arrays(ms)


def main():
    data = np.load(io.BytesIO(sys.stdin.buffer.read()))
    if "refill" in data:
        V, F = refill(data["V"], data["F"], data["mask"], int(data["refill"][0]))
    else:
        rings, target_length, max_distance, iterations = data["params"]
        V, F = remesh(data["V"], data["F"], data["mask"], int(rings), float(target_length), float(max_distance), int(iterations))
    buf = io.BytesIO()
    np.savez(buf, V=V, F=F)
    sys.stdout.buffer.write(buf.getvalue())
    sys.stdout.buffer.flush()


if __name__ == "__main__":
    main()
