"""The written files, read back byte by byte and compared with what was written."""
import struct
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
import trimesh

from chrepair import export
from chrepair.io import ply_header

V = np.array([[0.0, 0, 0], [10.5, 0, 0], [0, 20.25, 0], [0, 0, 30.125], [1.0 / 3.0, 2.0 / 3.0, 1e-7]])
F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3], [4, 1, 2]])


def test_binary_stl_layout(tmp_path):
    path = tmp_path / "a.stl"
    export.write_stl(path, V, F)
    raw = path.read_bytes()
    (count,) = struct.unpack("<I", raw[80:84])
    assert count == len(F) and len(raw) == 84 + 50 * len(F)
    rec = np.frombuffer(raw[84:], dtype=[("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attr", "<u2")])
    assert np.array_equal(rec["corners"], V[F].astype(np.float32))
    N = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    N /= np.linalg.norm(N, axis=1)[:, None]
    assert np.allclose(rec["normal"], N, atol=1e-6)


def test_3mf_is_in_millimetres_with_every_vertex_and_triangle_and_reproducible(tmp_path):
    a, b = tmp_path / "a.3mf", tmp_path / "b.3mf"
    export.write_3mf(a, V, F)
    export.write_3mf(b, V, F)
    assert a.read_bytes() == b.read_bytes()
    with zipfile.ZipFile(a) as z:
        assert sorted(z.namelist()) == ["3D/3dmodel.model", "[Content_Types].xml", "_rels/.rels"]
        assert {i.date_time for i in z.infolist()} == {export.ZIP_DATE}
        root = ET.fromstring(z.read("3D/3dmodel.model"))
    ns = {"m": "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"}
    assert root.get("unit") == "millimeter"
    verts = np.array([[float(v.get(k)) for k in "xyz"] for v in root.iterfind(".//m:vertex", ns)])
    tris = np.array([[int(t.get(k)) for k in ("v1", "v2", "v3")] for t in root.iterfind(".//m:triangle", ns)])
    assert np.allclose(verts, V, rtol=1e-8, atol=0) and np.array_equal(tris, F)


def test_ply_header_colours_scalars_and_faces(tmp_path):
    path = tmp_path / "a.ply"
    colors = np.array([[0.0, 0.5, 1.0]] * len(V))
    dev = np.linspace(-1.0, 1.0, len(V))
    export.write_ply(path, V, F, vertex_colors=colors, scalars={"Deviation": dev})
    header = ply_header(path)
    assert header == [
        "ply", "format binary_little_endian 1.0", "comment chrepair", f"element vertex {len(V)}",
        "property float x", "property float y", "property float z",
        "property uchar red", "property uchar green", "property uchar blue",
        "property float scalar_Deviation",
        f"element face {len(F)}", "property list uchar int vertex_indices", "end_header",
    ]
    raw = path.read_bytes()
    body = raw[raw.index(b"end_header\n") + len(b"end_header\n"):]
    vdt = np.dtype([("xyz", "<f4", (3,)), ("rgb", "u1", (3,)), ("dev", "<f4")])
    vert = np.frombuffer(body[: vdt.itemsize * len(V)], vdt)
    face = np.frombuffer(body[vdt.itemsize * len(V):], np.dtype([("n", "u1"), ("i", "<i4", (3,))]))
    assert np.array_equal(vert["xyz"], V.astype(np.float32))
    assert vert["rgb"].tolist() == [[0, 128, 255]] * len(V)
    assert np.array_equal(vert["dev"], dev.astype(np.float32))
    assert np.all(face["n"] == 3) and np.array_equal(face["i"], F) and len(face) == len(F)


def test_overlay_keeps_the_faces_and_colours_each_by_its_origin(tmp_path):
    added = np.array([False, True, False, False, True])
    Vo, Fo, colors = export.overlay_mesh(V, F, added)
    assert len(Fo) == len(F)
    face_colors = colors[Fo]
    assert np.all(face_colors == face_colors[:, :1])  # one colour per face: the seam is split
    grey = np.all(face_colors[:, 0] == export.GREY, axis=1)
    orange = np.all(face_colors[:, 0] == export.ADDED, axis=1)
    assert grey.sum() == 3 and orange.sum() == 2
    # the same triangles, by position
    assert sorted(map(tuple, np.round(Vo[Fo].reshape(len(F), 9), 9).tolist())) == sorted(map(tuple, np.round(V[np.r_[F[~added], F[added]]].reshape(len(F), 9), 9).tolist()))
    path = tmp_path / "o.glb"
    export.write_glb(path, Vo, Fo, colors)
    glb = trimesh.load(path, force="mesh", process=False)
    assert len(glb.faces) == len(F)
    assert {tuple(c) for c in np.asarray(glb.visual.vertex_colors)[:, :3].tolist()} == {tuple(np.round(export.GREY * 255).astype(int)), tuple(np.round(export.ADDED * 255).astype(int))}


def test_deviation_colours_run_blue_white_red():
    c = export.deviation_colors([-2.0, -1.0, 0.0, 1.0, 2.0], limit=1.0)
    assert np.allclose(c[2], 1.0)
    assert np.allclose(c[3], [0.85, 0.1, 0.1]) and np.allclose(c[4], c[3])  # clipped at the limit
    assert np.allclose(c[1], [0.1, 0.25, 0.85]) and np.allclose(c[0], c[1])


def test_surface_area_of_masked_faces():
    square = np.array([[0.0, 0, 0], [2, 0, 0], [2, 3, 0], [0, 3, 0]])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    assert export.surface_area_of(square, faces) == pytest.approx(6.0)
    assert export.surface_area_of(square, faces, [True, False]) == pytest.approx(3.0)
