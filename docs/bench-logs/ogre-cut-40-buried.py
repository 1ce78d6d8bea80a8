import sys, numpy as np
sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parents[2]))
from chrepair.io import load_inputs
from chrepair.merge import merge
from chrepair.union import replaceable_faces
from chrepair import mesh as _mesh
from chrepair.backends import SurfaceQueries
from chrepair.symmetry import detect_symmetry, DetectorParams
from chrepair.symmetry.detector import _normalized
from chrepair.symmetry import features
from chrepair.symmetry.selection import build_scorer
from chrepair.planes import to_normalized_frame
frags = load_inputs([sys.argv[1] if len(sys.argv) > 1 else "bench-out/ogre-cut-40.ply"])
m = merge(frags)
V, F = m.V, m.F
diag = _mesh.bbox_diagonal(V)
inv, rep = replaceable_faces(V, F, m.real_points, m.on_break, 0.01 * diag, m.filled)
print("merge", m.info.get("exact_reason"), "skipped", m.skipped, "invented share", inv.mean(), "replaceable", rep.mean())
res = detect_symmetry(V, F, invented=inv, breaks=rep)
p = res.planes[0]
print("score", p.score, "buried", p.buried_share, "agreement", p.break_agreement)
c, s, Vn, Fn = _normalized(V, F)
sc = build_scorer(Vn, Fn, features.hull_points(Vn), DetectorParams(), {}, (c, s), inv)
n, d = to_normalized_frame(np.asarray(p.normal), p.offset, c, s)
reg = sc.registration
rows = np.arange(len(reg.P)) if sc.rows is None else sc.rows
Pr, _, _, inl = reg._inliers(n, d, 0.01, rows, bound=0.01)
surf = SurfaceQueries(Vn, Fn)
loose = np.flatnonzero(~inl)
_, face, sd = surf.closest(Pr[loose], signed=True)
b = sd < -0.02
print("buried", b.sum() / len(Pr), "of them nearest a replaceable face", rep[face[b]].mean(), "nearest an invented face", inv[face[b]].mean())
