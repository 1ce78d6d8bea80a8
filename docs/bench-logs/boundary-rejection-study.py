"""Study: does rejecting matches to the break surface keep the mirror registration in the true plane's basin?

For each 40 % broken half: the registration's samples as the detector builds them, and the
samples it leaves out (caps, fracture faces, bridges: the break surface).  From the reference
plane (tilted 0-15 deg, through the centroid of what is left), the coarse registration as the
multi-start runs it, once as now and once where a reflected sample whose nearest sample lies on
the break surface gets no weight (Turk & Levoy's rule for partial scans: no match on a boundary).
"""
import sys
from pathlib import Path
import numpy as np
sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
from benchmarks import common
from benchmarks.refusal import symmetric_cases, _write_case
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair import mesh as _mesh, damage
from chrepair.symmetry import DetectorParams
from chrepair.symmetry.detector import _normalized
from chrepair.symmetry import features
from chrepair.symmetry.caps import cap_masks
from chrepair.symmetry.selection import build_scorer, MULTISTART_SAMPLE_STRIDE
from chrepair.symmetry.registration import MirrorRegistration
from chrepair.symmetry.nearest import NearestSamples
from chrepair.planes import plane_angle_deg, to_normalized_frame


class BoundaryRejecting(MirrorRegistration):
    """The refinement's matches against the samples and the boundary samples; a boundary match weighs nothing."""

    def __init__(self, P, N, B, BN):
        super().__init__(P, N)
        self.k = len(P)
        self.allP, self.allN = np.vstack([P, B]), np.vstack([N, BN])
        self._all = NearestSamples(self.allP)

    def residuals(self, n, d, rows=None, bound=np.inf):
        from chrepair.planes import reflect_points
        P, N = (self.P, self.N) if rows is None else (self.P[rows], self.N[rows])
        Pr, Nr = reflect_points(P, n, d), reflect_points(N, n, 0.0)
        dist, idx = self._all.query(Pr, bound)
        on_boundary = (idx >= self.k) & (idx < len(self.allP))
        idx = np.where(idx < self.k, idx, 0)
        dist = np.where(on_boundary, np.inf, dist)
        return Pr, Nr, dist, idx


WANT = set(sys.argv[1].split(","))
meshes = common.default_meshes(); refs = common.reference_planes(meshes)
work = Path("/tmp/bstudy/work-boundary"); work.mkdir(parents=True, exist_ok=True)
params = DetectorParams(); ab = params.ablation
names = sorted({w.split(":")[0] for w in WANT})
rng = np.random.default_rng(0)
for group, name, kind, mm, ref, hp in symmetric_cases(meshes, refs, names, (25, 40)):
    if f"{name}:{kind}" not in WANT: continue
    src = _write_case(group, name, kind, mm, work)
    merged = merge(load_inputs([src]))
    OV, OF = merged.V, merged.F
    diag = _mesh.bbox_diagonal(OV)
    invented, replaceable = replaceable_faces(OV, OF, merged.real_points, merged.on_break, 0.01 * diag, merged.filled)
    center, scale, Vn, Fn = _normalized(OV, OF)
    stats = {}
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, stats, (center, scale), invented)
    reg = scorer.registration
    # the samples build_scorer left out: the same draw, complemented
    geometry = _mesh.face_normals_and_areas(Vn, Fn)
    P, Np, sf = _mesh.sample_surface(Vn, Fn, params.refine_samples, seed=0, face_geometry=geometry)
    registered, _ = cap_masks(Vn, Fn, sf, ab, {}, face_geometry=geometry)
    registered &= ~invented[sf]
    assert np.array_equal(P[registered], reg.P)
    for label, boundary in (("caps+bridges", ~registered), ("+replaceable", ~registered | replaceable[sf])):
        keep = ~boundary
        s = MULTISTART_SAMPLE_STRIDE
        plain = MirrorRegistration(P[keep][::s], Np[keep][::s])
        rejecting = BoundaryRejecting(P[keep][::s], Np[keep][::s], P[boundary][::s], Np[boundary][::s])
        nref, dref = to_normalized_frame(np.asarray(ref["normal"]), ref["offset"], center, scale)
        c = P[keep].mean(axis=0)
        print(name, kind, label, "boundary share", round(float(boundary.mean()), 3), "ref score", round(scorer(nref, dref), 3))
        for tilt in (0, 5, 10, 15):
            out = {}
            for rlabel, r in (("now", plain), ("rejecting", rejecting)):
                res = []
                for k in range(3 if tilt else 1):
                    n0 = damage.tilted(nref, tilt, 1000 * tilt + k) if tilt else nref
                    n1, d1 = r.refine(n0, -float(n0 @ c), ab.multistart_iterations, scale_start=ab.refine_scale_start)
                    res.append(round(plane_angle_deg(n1, nref), 1))
                out[rlabel] = res
            print(f"   tilt {tilt:2d}: now {out['now']}  rejecting {out['rejecting']}")
    sys.stdout.flush()
