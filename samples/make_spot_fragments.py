"""How samples/spot-fragments was made (run from the repository root).

spot (Keenan Crane, CC0) is split by two planes, x = 0.12 and z = -0.1, into
four pieces with boolean cuts (manifold3d), so each piece is closed and its
break faces are flat.  The piece x > 0.12, z < -0.1 (part of the right
flank and a hind leg) is dropped, as if lost; the other three are written as
PLY files in one frame, as a reassembly step would output them.
"""
import sys
from pathlib import Path

import numpy as np
import trimesh

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from chrepair import backends  # noqa: E402
from chrepair.io import load_mesh  # noqa: E402

V, F = load_mesh(Path(__file__).with_name("spot.obj"))
whole = backends.to_manifold(V, F)
right, left = whole.split_by_plane((1.0, 0.0, 0.0), 0.12)
pieces = {}
for side_name, side in (("right", right), ("left", left)):
    front, back = side.split_by_plane((0.0, 0.0, 1.0), -0.1)
    pieces[f"{side_name}-front"] = front
    pieces[f"{side_name}-back"] = back
out = Path(__file__).with_name("spot-fragments")
out.mkdir(exist_ok=True)
for name, piece in pieces.items():
    if name == "right-back":
        continue  # the missing piece
    Vp, Fp = backends.from_manifold(piece)
    trimesh.Trimesh(Vp, Fp, process=False).export(out / f"spot-{name}.ply")
    print(name, len(Fp), "faces, volume", round(float(piece.volume()), 4))
