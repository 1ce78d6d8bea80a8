"""The alignment with its ICP iterations on all 30k source samples and on the first 10k: time, acceptance, fitness, and how far apart the two aligned planes are."""
import sys, time, glob, numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from pathlib import Path
from chrepair.io import load_mesh
from chrepair.symmetry import detect_symmetry
from chrepair.align import align_reflection
from chrepair.planes import plane_angle_deg
# argv[1]: the completion benchmark's --work folder (its cut inputs); further arguments: more mesh files
work = sys.argv[1]
files = sorted(glob.glob(f"{work}/*-cut-*.ply")) + sorted(glob.glob(f"{work}/*-rough-25.ply")) + sys.argv[2:]
for f in files:
    V, F = load_mesh(f)
    p = detect_symmetry(V, F).planes[0]
    out = []
    for k in (30000, 10000):
        t = time.perf_counter(); a = align_reflection(V, F, p.normal, p.offset, iteration_samples=k); dt = time.perf_counter() - t
        out.append((a, dt))
    (a, ta), (b, tb) = out
    dang = plane_angle_deg(np.asarray(a.plane_normal), np.asarray(b.plane_normal))
    print(f"{Path(f).name:26s} 30k {ta:5.2f}s acc {a.accepted!s:5s} fit {a.fitness:.4f} plain {a.plain_fitness:.4f} rot {a.rotation_deg:.2f} | 10k {tb:5.2f}s acc {b.accepted!s:5s} fit {b.fitness:.4f} rot {b.rotation_deg:.2f} | planes apart {dang:.3f} deg", flush=True)
