"""Experiment (issue 10): is a right plane a sharper optimum of the mirror score than a non-symmetric object's best plane?

Reads the cases saved by ``rim-fit.py --dump`` (each case's merged mesh, the
mask of invented faces and the chosen plane), builds the detector's scorer as
``chrepair.symmetry.plane_evidence`` does, and scores the chosen plane turned
by ``theta`` about 8 axes in the plane (through its point nearest the centre),
moved along its normal by ``delta`` diagonals, and 64 random planes through
the centre.

    PYTHONPATH=. python docs/bench-logs/plane-sharpness.py DUMP_DIR ROWS.json [ROWS.json ...] --out OUT.json
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np

from chrepair.planes import to_normalized_frame
from chrepair.symmetry import DetectorParams
from chrepair.symmetry import features
from chrepair.symmetry.detector import _bounded, _normalized
from chrepair.symmetry.selection import build_scorer

THETAS = (2.0, 4.0, 8.0, 15.0)
DELTAS = (0.01, 0.02, 0.04)


def plane_basis(n):
    """Two orthonormal directions in the plane of unit normal ``n``."""
    a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(n, a)
    u /= np.linalg.norm(u)
    return u, np.cross(n, u)


def in_plane_axes(n, count=8):
    u, v = plane_basis(n)
    return [np.cos(t) * u + np.sin(t) * v for t in np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)]


def dump_scorer(path):
    """A saved case's detector scorer (as ``plane_evidence`` builds it), its chosen plane in the
    normalised frame, the frame ``(center, scale)`` and the merged mesh ``(V, F)``."""
    z = np.load(path)
    V, F = z["O_V"], z["O_F"]
    invented = z["invented"] if bool(z["detector_invented"]) else None
    Vb, Fb, invented = _bounded(V, F, invented)
    center, scale, Vn, Fn = _normalized(Vb, Fb)
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), DetectorParams(), {}, (center, scale), invented)
    plane = z["planes"][0]
    n, d = to_normalized_frame(plane[:3], plane[3], center, scale)
    return scorer, n, d, (center, scale), (V, F)


def measure(path):
    scorer, n, d, _, _ = dump_scorer(path)
    best = float(scorer(n, d))
    c = scorer.registration.P.mean(axis=0)
    p0 = c - (n @ c + d) * n
    out = {"best": best}
    for theta in THETAS:
        t = np.radians(theta)
        s = []
        for u in in_plane_axes(n):
            m = np.cos(t) * n + np.sin(t) * u
            s.append(float(scorer(m, -float(m @ p0))))
        out[f"rot{theta:g}_max"], out[f"rot{theta:g}_mean"] = max(s), float(np.mean(s))
    for delta in DELTAS:
        out[f"shift{delta:g}_max"] = max(float(scorer(n, d + delta)), float(scorer(n, d - delta)))
    rng = np.random.default_rng(0)
    R = rng.normal(size=(64, 3))
    R /= np.linalg.norm(R, axis=1)[:, None]
    rs = np.array([float(scorer(m, -float(m @ c))) for m in R])
    out["random_p90"], out["random_max"], out["random_mean"] = float(np.quantile(rs, 0.9)), float(rs.max()), float(rs.mean())
    return out


def dumped_rows(argv=None):
    """``(out, [(row, dump path), ...])`` from the command line ``DUMP_DIR ROWS.json [...] --out OUT.json``: the rows with a saved case."""
    ap = argparse.ArgumentParser()
    ap.add_argument("dump")
    ap.add_argument("rows", nargs="+")
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    rows = [r for p in args.rows for r in json.loads(Path(p).read_text())]
    paths = [(r, Path(args.dump) / f"{r['group']}-{Path(r['mesh']).stem}-{r['kind']}.npz") for r in rows]
    return Path(args.out), [(r, path) for r, path in paths if path.is_file()]


def main():
    out, cases = dumped_rows()
    results = []
    for r, path in cases:
        m = measure(path)
        m.update({k: r.get(k) for k in ("group", "mesh", "kind", "score", "angle", "forced_reasons", "mirrored_share")})
        results.append(m)
        out.write_text(json.dumps(results, indent=1))
        print(f"{r['group']:13s} {r['mesh']:18s} {r['kind']:22s} best {m['best']:.3f} (row {r.get('score', 0):.3f}) angle {r.get('angle') or -1:6.1f} "
              + " ".join(f"r{t:g} {m[f'rot{t:g}_max'] / m['best']:.2f}" for t in THETAS)
              + " " + " ".join(f"s{dl:g} {m[f'shift{dl:g}_max'] / m['best']:.2f}" for dl in DELTAS)
              + f" rand90 {m['random_p90'] / m['best']:.2f} randmax {m['random_max'] / m['best']:.2f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
