"""The process in which :func:`chrepair.backends.remesh_faces` runs MeshLab's remeshing.

``python -m chrepair._remesh_process``: the mesh and the parameters as
``.npz`` bytes on standard input, the remeshed mesh as ``.npz`` bytes on
standard output.  It imports only numpy and pymeshlab, so that it starts in
about a third of a second.
"""
import io
import sys

import numpy as np


def remesh(V, F, mask, rings, target_length, max_distance, iterations):
    import pymeshlab

    # the selection goes in as face quality: pymeshlab has no setter for it
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=np.asarray(V, np.float64), face_matrix=np.asarray(F, np.int32), f_scalar_array=np.asarray(mask, np.float64)))
    ms.compute_selection_by_scalar_per_face(minq=0.5, maxq=1.5)
    for _ in range(rings):
        ms.apply_selection_dilatation()
    ms.meshing_isotropic_explicit_remeshing(iterations=iterations, selectedonly=True, targetlen=pymeshlab.PureValue(float(target_length)),
                                           featuredeg=60.0, maxsurfdist=pymeshlab.PureValue(float(max_distance)))
    m = ms.current_mesh()
    return np.asarray(m.vertex_matrix(), np.float64), np.asarray(m.face_matrix(), np.int64)


def main():
    data = np.load(io.BytesIO(sys.stdin.buffer.read()))
    rings, target_length, max_distance, iterations = data["params"]
    V, F = remesh(data["V"], data["F"], data["mask"], int(rings), float(target_length), float(max_distance), int(iterations))
    buf = io.BytesIO()
    np.savez(buf, V=V, F=F)
    sys.stdout.buffer.write(buf.getvalue())
    sys.stdout.buffer.flush()


if __name__ == "__main__":
    main()
