import sys, time
from chrepair._threads import configure_process
configure_process()
import chrepair
from chrepair.io import load_mesh
from chrepair.symmetry import detect_symmetry
names = ["spot.obj", "cow.obj", "teapot.obj", "armadillo.obj", "ogre.obj", "max-planck.obj", "homer.obj", "suzanne.obj"]
Ms = [load_mesh(f"/work/shared/data/meshes/{n}") for n in names]
t0 = time.perf_counter(); rows = []
for n, (V, F) in zip(names, Ms):
    t = time.perf_counter(); r = detect_symmetry(V, F); rows.append((n, round(time.perf_counter() - t, 2), r.planes[0].to_dict() if r.planes else r.reason))
print(sys.argv[1], "total", round(time.perf_counter() - t0, 2), [(a, b) for a, b, _ in rows])
import json; json.dump([c for _, _, c in rows], open(f"/tmp/loop-{sys.argv[1]}.json", "w"))
