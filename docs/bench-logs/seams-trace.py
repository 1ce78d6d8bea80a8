"""Repair one file in-process, logging every seam-cleaning MeshLab call and crossing test (time, sizes, outcome)."""
import sys, time, json
from pathlib import Path
from chrepair import seams, backends, repair
from chrepair import mesh as _mesh

log = []
def wrap(mod, name):
    f = getattr(mod, name)
    def g(*a, **k):
        t = time.perf_counter(); tp = time.process_time()
        r = f(*a, **k)
        e = {"call": name, "s": round(time.perf_counter() - t, 2)}
        if name in ("remesh_faces", "refill_faces"):
            e["faces"] = len(a[1]); e["selected"] = int(a[2].sum()); e["rings"] = a[3]
            import numpy as np
            m = a[2].copy(); Fa = np.asarray(a[1])
            for i in range(a[3] + (3 if name == "remesh_faces" else 4)):
                touched = np.zeros(len(a[0]), bool); touched[Fa[m].ravel()] = True; m = touched[Fa].any(axis=1)
                if i == a[3] - 1: e["dilated"] = int(m.sum())
            e["patch"] = int(m.sum())
            if r is not None:
                e["out_faces"] = len(r[1]); e["counts"] = _mesh.EdgeTable(_mesh.weld(r[0].astype("f4").astype("f8"), r[1])[1]).counts()
        elif name == "crossing_after_change":
            e["before"] = int(a[2].sum()); e["after"] = int(r.sum())
        elif name == "self_intersecting_mask":
            e["faces"] = len(a[1]); e["after"] = int(r.sum())
        log.append(e); print(e, flush=True)
        return r
    setattr(mod, name, g)
wrap(seams._backends, "remesh_faces"); wrap(seams._backends, "refill_faces"); wrap(seams._backends, "self_intersecting_mask")
wrap(seams, "crossing_after_change")
import os, numpy as np
_clean = repair.clean_seams
def dumped(V, F, diag, original=None):
    if os.environ.get("DUMP"):
        np.savez(os.environ["DUMP"], V=V, F=F, diag=diag, V0=original[0], F0=original[1])
        print("dumped", flush=True)
    t = time.perf_counter(); r = _clean(V, F, diag, original=original); print("clean_seams", round(time.perf_counter() - t, 1), flush=True)
    return r
repair.clean_seams = dumped
t = time.perf_counter()
inp, out = sys.argv[1], sys.argv[2]
from chrepair import cli
try:
    print("rc", cli.main(["repair", inp, "-o", out, "-q"]))
except SystemExit as exc:
    print("exit", exc.code)
except Exception as exc:
    print("EXC", type(exc).__name__, exc)
print("total", round(time.perf_counter() - t, 1))
rep = json.load(open(Path(out) / "report.json"))
print(json.dumps(rep.get("union", {}).get("seams", rep.get("seams")), indent=None))
print(rep.get("verdict"))
