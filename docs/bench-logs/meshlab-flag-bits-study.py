"""Which of chrepair's MeshLab filters leave MeshLab's self-intersection test changed in the process (2026-12-24).

For each filter, a fresh process runs it up to 8 times on a small sphere with a hole, and after each
run tests, with MeshLab's crossing test in that process (``backends._meshlab_crossing_mask``), the 17
faces of the ogre's capped scan in ``backends.CANARY_V``, ``CANARY_F`` (two faces side by side in one
plane; a fresh process finds no crossing).  The last two rows: the repairs towards a
2-manifold as they ran before (their five filters in this process) and as they run now
(``backends.meshlab_repair_manifold``, in MeshLab's own process).

    PYTHONPATH=. .venv/bin/python docs/bench-logs/meshlab-flag-bits-study.py
"""
import subprocess
import sys

CHILD = r'''
import sys, numpy as np, trimesh, pymeshlab
from chrepair import backends
s = trimesh.creation.icosphere(subdivisions=2)
what, counts = sys.argv[1], []
for _ in range(8):
    ms = backends.to_pymeshlab(s.vertices, s.faces[5:])
    if what == "close holes": ms.meshing_close_holes(maxholesize=1000)
    elif what == "orient coherently": ms.meshing_re_orient_faces_coherently()
    elif what == "remove duplicate faces": ms.meshing_remove_duplicate_faces()
    elif what == "repair non-manifold": ms.meshing_repair_non_manifold_edges(method="Remove Faces"); ms.meshing_repair_non_manifold_vertices(vertdispratio=0)
    elif what == "selection dilatation": ms.compute_selection_by_self_intersections_per_face(); ms.apply_selection_dilatation()
    elif what == "screened Poisson":
        P = s.vertices; ms = pymeshlab.MeshSet(); ms.add_mesh(pymeshlab.Mesh(vertex_matrix=P, v_normals_matrix=P))
        ms.generate_surface_reconstruction_screened_poisson(depth=5, preclean=True, threads=1)
    elif what == "quadric decimation": backends.decimate_preserving(s.vertices, s.faces, 200)
    elif what == "repair towards a 2-manifold (before)":
        ms.meshing_remove_duplicate_faces(); ms.meshing_repair_non_manifold_edges(method="Remove Faces")
        ms.meshing_repair_non_manifold_vertices(vertdispratio=0); ms.meshing_close_holes(maxholesize=100000, selfintersection=False)
        ms.meshing_re_orient_faces_coherently()
    elif what == "repair towards a 2-manifold (now)": backends.meshlab_repair_manifold(s.vertices, s.faces[5:])
    counts.append(int(backends._meshlab_crossing_mask(backends.CANARY_V, backends.CANARY_F).sum()))
print(" ".join(map(str, counts)))
'''
print("| filter run in this process | faces the crossing test flags after run 1, 2, ... 8 (fresh: 0) |")
print("|---|---|")
for what in ("close holes", "orient coherently", "remove duplicate faces", "repair non-manifold", "selection dilatation",
             "screened Poisson", "quadric decimation", "repair towards a 2-manifold (before)", "repair towards a 2-manifold (now)"):
    out = subprocess.run([sys.executable, "-c", CHILD, what], capture_output=True, text=True, check=True).stdout.strip()
    print(f"| {what} | {out} |", flush=True)
