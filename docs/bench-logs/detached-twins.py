"""The cases whose forced repairs reported ``detached-addition`` before the mirror-twin rule, rerun.

    PYTHONPATH=. python docs/bench-logs/detached-twins.py OUT.json [--gaps]

``--gaps`` also prints, for each part of the replica off the input, the share
of the input's surface of the piece it mirrors and the gaps of that piece
and of the part to the rest of the input (diagonals): the gap test measured
and not used (docs/repair.md section 7).
"""
import json
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

import chrepair.repair as R
from benchmarks import refusal
from chrepair import backends as B
from chrepair import mesh as M

meshes = Path("/work/shared/data/meshes")
refs = json.loads((meshes / "planes.json").read_text())["planes"]
WANT = {("fragments", "cow.obj", "fragments-4"), ("fragments", "cheburashka.obj", "fragments-3"),
        ("symmetric", "horse.ply", "25%-sphere-a"), ("symmetric", "horse.ply", "40%-sphere-a"), ("symmetric", "armadillo.obj", "40%-sphere-a"),
        ("not-symmetric", "stanford-bunny.obj", "40%-sphere-a"), ("not-symmetric", "stanford-bunny.obj", "40%-oblique-60"),
        ("fragments-not-symmetric", "fandisk.obj", "fragments-x-2"), ("fragments-not-symmetric", "fandisk.obj", "fragments-x-4"),
        ("fragments-not-symmetric", "stanford-bunny.obj", "fragments-x-4"),
        ("two-objects", "spot.obj", "side-by-side"), ("two-objects", "max-planck.obj", "side-by-side")}


def gaps(O_V, O_F, V, F, mirrored, distance, max_share=0.2, _rule=R.added_parts):
    diag = M.bbox_diagonal(O_V)
    O_labels, labels = M.component_labels(O_F, len(O_V)), M.component_labels(F, len(V))
    _, A = M.face_normals_and_areas(O_V, O_F)
    for part in np.unique(labels[F[:, 0]]):
        points = V[np.unique(F[labels[F[:, 0]] == part])]
        d = B.closest_on_surface(O_V, O_F, points, signed=False)[2]
        if (d <= distance).mean() >= 0.5:
            continue
        source = np.bincount(O_labels[cKDTree(mirrored[0]).query(points)[1]]).argmax()
        faces = O_labels[O_F[:, 0]] == source
        gap = B.closest_on_surface(O_V, O_F[~faces], O_V[np.unique(O_F[faces])], signed=False)[2].min()
        print(f"    part off the input: {len(points)} vertices, its source {A[faces].sum() / A.sum():.4f} of the surface, "
              f"gap of the source {gap / diag:.4f}, of the part {d.min() / diag:.4f}", flush=True)
    return _rule(O_V, O_F, V, F, mirrored, distance, max_share)


def main(out, show_gaps):
    if show_gaps:
        R.added_parts = gaps
    generators = [refusal.fragment_cases(meshes, refs, ["cow.obj", "cheburashka.obj"], "fragments", (3, 4)),
                  refusal.symmetric_cases(meshes, refs, ["horse.ply", "armadillo.obj"], [40, 25]),
                  refusal.other_cases(meshes, ["stanford-bunny.obj"], ["spot.obj", "max-planck.obj"]),
                  refusal.fragment_cases(meshes, {}, ["fandisk.obj", "stanford-bunny.obj"], "fragments-not-symmetric", (2, 4))]
    rows = []
    for generator in generators:
        for case in generator:
            if tuple(case[:3]) not in WANT:
                continue
            print(*case[:3], flush=True)
            row = refusal.run_case(*case, Path("bench-out/detached-twins"))
            rows.append(row)
            print("   forced reasons", row.get("forced_reasons"), "score", round(row.get("score", float("nan")), 3), "angle", row.get("angle"), flush=True)
    Path(out).write_text(json.dumps(rows, indent=1, default=float))


if __name__ == "__main__":
    main(sys.argv[1], "--gaps" in sys.argv)
