"""Experiment (issue 10): does the mirror image fit the surface around what it would add?

A right plane's mirror image continues the object's real surface across the
rim of a missing part: in a ring around each piece it would add, the mirror
image lies on the object's surface with matching normals.  A wrong plane, or
an object that was never symmetric, crosses the surface there at an angle.

Each case runs the repair with ``force`` (as ``benchmarks.refusal`` does, its
row recorded the same way), with ``chrepair.union.completion_regions`` wrapped
so that, for the pieces it accepts, the ring of mirror-image faces within
``w`` (diagonals) of each piece is measured: the share of the ring's area
within ``t`` of the object's non-invented surface (``fit``), and also with the
normals within 20 deg (``fitn``).

    PYTHONPATH=. python docs/bench-logs/rim-fit.py --groups symmetric --out A.json
    PYTHONPATH=. python docs/bench-logs/rim-fit.py --groups not-symmetric fragments --out B.json
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

import chrepair.repair as R
import chrepair.union as U
from chrepair import backends
from chrepair import mesh as _mesh

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks import common, refusal  # noqa: E402

WIDTHS = (0.01, 0.02, 0.04)
FITS = (0.002, 0.004)
COS_NORMAL = np.cos(np.radians(20.0))
RIM = []
#: where each case's merged mesh, masks, real points and planes are saved (``--dump``)
DUMP = {}
_original = U.completion_regions


def rim_metrics(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, invented_O, replaceable_O):
    """Per accepted piece (the union's own criteria): its area share and the ring's fit."""
    diag = _mesh.bbox_diagonal(O_V)
    Rc = R_V[R_F].mean(axis=1)
    d_real = cKDTree(real_points).query(Rc)[0]
    _, nf, sd = backends.closest_on_surface(O_V, O_F, Rc, signed=True)
    evidence = (d_real > tau) & ((sd > 0) | invented_O[nf]) & ~invented_O
    idx, labels = _mesh.face_components(R_F, evidence)
    RN, RA = _mesh.face_normals_and_areas(R_V, R_F)
    ON, _ = _mesh.face_normals_and_areas(O_V, O_F)
    cosn = np.einsum("ij,ij->i", RN, ON[nf])
    total = RA.sum()
    pieces = []
    for lab in np.unique(labels):
        faces = idx[labels == lab]
        area = float(RA[faces].sum())
        height = float(d_real[faces].max())
        seated = float(RA[faces][replaceable_O[nf[faces]]].sum()) / max(area, 1e-300)
        if height < min_height or area < min_area or seated < U.SEATED_SHARE:
            continue
        in_piece = np.zeros(len(R_F), bool)
        in_piece[faces] = True
        tree = cKDTree(Rc[faces])
        piece = {"share": area / total, "seated": seated, "height": height / diag}
        for w in WIDTHS:
            near = tree.query(Rc, distance_upper_bound=w * diag)[0] <= w * diag
            # the mirror image of original surface, nearest original surface: a cap or a break
            # face (and its mirror image) says nothing about how the mirror image fits
            ring = near & ~in_piece & ~replaceable_O & ~replaceable_O[nf]
            A = float(RA[ring].sum())
            piece[f"ring_w{w}"] = A / total
            for t in FITS:
                close = ring & (np.abs(sd) < t * diag)
                piece[f"fit_w{w}_t{t}"] = float(RA[close].sum()) / A if A > 0 else None
                piece[f"fitn_w{w}_t{t}"] = float(RA[close & (cosn > COS_NORMAL)].sum()) / A if A > 0 else None
        pieces.append(piece)
    return pieces


def wrapped(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, overlap=None, invented_O=None, replaceable_O=None, patch_size=None):
    out = _original(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, overlap, invented_O, replaceable_O, patch_size)
    inv = invented_O if invented_O is not None else U.invented_faces(O_V, O_F, real_points, tau)
    rep = replaceable_O if replaceable_O is not None else inv
    RIM.append(rim_metrics(O_V, O_F, R_V, R_F, real_points, tau, min_height, min_area, inv, rep))
    if "path" in DUMP:
        np.savez_compressed(DUMP["path"], O_V=O_V, O_F=O_F, R_V=R_V, invented=inv, replaceable=rep, real_points=real_points,
                            tau=tau, min_height=min_height, min_area=min_area, planes=np.array(DUMP.get("planes", []), float), detector_invented=bool(DUMP.get("detector_invented")))
    return out


_choose = R.__dict__["_choose_planes"]


def choose_recorded(V, F, options, timings, invented=None):
    planes, reasons, rival = _choose(V, F, options, timings, invented)
    DUMP["planes"] = [[*p.normal, p.offset] for p in planes]
    DUMP["detector_invented"] = invented is not None
    return planes, reasons, rival


R._choose_planes = choose_recorded


U.completion_regions = wrapped


def main():
    common.start()
    ap = argparse.ArgumentParser()
    ap.add_argument("--groups", nargs="+", default=["symmetric", "not-symmetric", "fragments"])
    ap.add_argument("--out", required=True)
    ap.add_argument("--work", default="bench-out/rim-fit")
    ap.add_argument("--dump", help="folder for one .npz per case (merged mesh, masks, planes)")
    args = ap.parse_args()
    meshes_dir = common.default_meshes()
    planes_json = json.loads((meshes_dir / "planes.json").read_text())
    refs = planes_json["planes"]
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    rows = []
    for group in args.groups:
        if group == "symmetric":
            cases = refusal.symmetric_cases(meshes_dir, refs, sorted(refs), [0, 25, 40])
        elif group == "not-symmetric":
            cases = refusal.other_cases(meshes_dir, sorted(planes_json.get("no_symmetry", {})), [])
        elif group == "fragments-not-symmetric":
            cases = refusal.fragment_cases(meshes_dir, {}, sorted(planes_json.get("no_symmetry", {})), group)
        else:
            cases = refusal.fragment_cases(meshes_dir, refs, sorted(refs), "fragments")
        for case in cases:
            RIM.clear()
            DUMP.clear()
            if args.dump:
                Path(args.dump).mkdir(parents=True, exist_ok=True)
                DUMP["path"] = str(Path(args.dump) / f"{case[0]}-{Path(case[1]).stem}-{case[2]}.npz")
            row = refusal.run_case(*case, work)
            row["pieces"] = [p for call in RIM for p in call]
            rows.append(row)
            Path(args.out).write_text(json.dumps(rows, indent=1, default=float))
            fits = [p.get("fitn_w0.02_t0.004") for p in row["pieces"]]
            print(f"{row['group']:13s} {row['mesh']:18s} {row['kind']:22s} score {row.get('score', float('nan')):.3f} angle {row.get('angle', float('nan')):6.1f} "
                  f"reasons {','.join(row.get('forced_reasons', [])) or row.get('error', '-'):30s} pieces {len(fits)} fitn {['%.2f' % f for f in fits if f is not None]} {row.get('time', 0):.1f}s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
