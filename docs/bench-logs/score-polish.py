"""Experiment (issue 10): does a local search on the mirror score itself move the chosen plane, and where?

The detector refines planes by Tukey-weighted point-to-plane Gauss-Newton and
selects them by the mirror score; the two objectives differ.  On the cases
saved by ``rim-fit.py --dump``: from the chosen plane, a pattern search on
the score (turns about two in-plane axes and a shift along the normal, steps
halved from 4 deg and 0.01 diagonal to 0.25 deg and 0.0006), and the plane's
error before and after.

    PYTHONPATH=. python docs/bench-logs/score-polish.py DUMP_DIR ROWS.json [...] --out OUT.json
"""
import importlib.util
import json
import sys
from pathlib import Path

import numpy as np

from benchmarks import common
from chrepair.planes import plane_errors, to_input_frame

spec = importlib.util.spec_from_file_location("sharp", Path(__file__).with_name("plane-sharpness.py"))
sharp = importlib.util.module_from_spec(spec)
spec.loader.exec_module(sharp)


def polish(scorer, n, d, step_angle=4.0, step_shift=0.01, min_angle=0.25):
    best = float(scorer(n, d))
    evals = 1
    while step_angle >= min_angle:
        u, v = sharp.plane_basis(n)
        c = scorer.registration.P.mean(axis=0)
        p0 = c - (n @ c + d) * n
        moved = False
        t = np.radians(step_angle)
        trials = [(np.cos(t) * n + s * np.sin(t) * w, None) for w in (u, v) for s in (1, -1)] + [(n, d + s * step_shift) for s in (1, -1)]
        for m, dm in trials:
            m = m / np.linalg.norm(m)
            dm = -float(m @ p0) if dm is None else dm
            s = float(scorer(m, dm))
            evals += 1
            if s > best + 1e-9:
                best, n, d, moved = s, m, dm, True
                break
        if not moved:
            step_angle, step_shift = step_angle / 2, step_shift / 2
    return n, d, best, evals


def main():
    out_path, cases = sharp.dumped_rows()
    refs = common.reference_planes(common.default_meshes())
    out = []
    for r, path in cases:
        scorer, n, d, (c, s), (V, F) = sharp.dump_scorer(path)
        n2, d2, best, evals = polish(scorer, n, d)
        row = {k: r.get(k) for k in ("group", "mesh", "kind", "score", "angle", "offset")}
        row.update(polished=best, turned=float(np.degrees(np.arccos(min(1.0, abs(float(n2 @ n)))))), evals=evals)
        if r["mesh"] in refs:
            N2, D2 = to_input_frame(n2, d2, c, s)
            ref = refs[r["mesh"]]
            row["angle_after"], row["offset_after"] = plane_errors(N2, D2, ref["normal"], ref["offset"], V)
        out.append(row)
        out_path.write_text(json.dumps(out, indent=1))
        print(f"{r['group']:13s} {r['mesh']:18s} {r['kind']:22s} score {r['score']:.3f} -> {best:.3f} turned {row['turned']:5.2f} "
              f"angle {r.get('angle') if r.get('angle') is not None else float('nan'):6.2f} -> {row.get('angle_after', float('nan')):6.2f} ({evals} scores)", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
