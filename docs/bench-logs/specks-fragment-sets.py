"""Which fragment sets' exact union leaves out a shell of the input (backends.drop_sliver_shells(inputs=...)):
``python docs/bench-logs/specks-fragment-sets.py WORK...``."""
import glob, sys
import numpy as np
from pathlib import Path
from chrepair.io import load_mesh
from chrepair import backends as B, mesh as M
for root in sys.argv[1:]:  # folders of fragment sets (--work of benchmarks.refusal / benchmarks.complete)
    for d in sorted(glob.glob(root + "/*")):
        if not Path(d).is_dir(): continue
        parts = []
        try:
            for f in sorted(Path(d).glob("*.ply")):
                V, F = load_mesh(f); parts.append(B.to_manifold(V, M.wound_outwards(V, F), str(f)))
        except Exception as e:
            continue
        u = B.manifold_union(parts)
        _, removed, small = B.drop_sliver_shells(u, inputs=parts)
        own_small = sum(1 for p in parts for q in p.decompose() if 0 < q.volume() <= 1e-5 * sum(abs(x.volume()) for x in u.decompose()))
        print(f"{Path(d).name:40s} shells removed {removed:4d}  input specks {small['count']}  (input's own small shells {own_small})  volume {small['volume']:.3g}  largest {small['largest']:.3g}")
