import os
import struct

import numpy as np
import pytest
import trimesh
from scipy.spatial import cKDTree

from chrepair.errors import MeshError
from chrepair.io import atomic_path, load_mesh


@pytest.fixture(scope="module")
def spot(mesh_path):
    return load_mesh(mesh_path("spot.obj"))


def test_obj_and_binary_ply_load_as_float64_and_int(mesh_path):
    V, F = load_mesh(mesh_path("spot.obj"))
    assert V.dtype == np.float64 and F.dtype == np.int64
    assert V.shape == (2930, 3) and F.shape == (5856, 3)
    V, F = load_mesh(mesh_path("horse.ply"))  # binary little-endian PLY
    assert V.shape == (48485, 3) and F.shape == (96966, 3)


@pytest.mark.parametrize("ext", ["stl", "off", "glb", "ply"])
def test_round_trip_formats_keep_the_geometry(spot, tmp_path, ext):
    V, F = spot
    path = tmp_path / f"spot.{ext}"
    trimesh.Trimesh(V, F, process=False).export(path)
    V2, F2 = load_mesh(path)
    # the same vertices (each within float32 rounding of one of the other set)
    # and the same triangles with the same winding
    assert len(V2) == len(V) and len(F2) == len(F)
    assert cKDTree(V2).query(V)[0].max() < 1e-5
    gap, index = cKDTree(V).query(V2)
    assert gap.max() < 1e-5
    assert _canonical(index[F2]) == _canonical(F)


def _canonical(F):
    """Faces as a sorted list of index triples, each rotated to start at its smallest index (winding kept)."""
    F = np.asarray(F)
    shift = np.argmin(F, axis=1)
    rolled = np.take_along_axis(F, (shift[:, None] + np.arange(3)) % 3, axis=1)
    return sorted(map(tuple, rolled.tolist()))


def test_ascii_ply(spot, tmp_path):
    V, F = spot
    path = tmp_path / "ascii.ply"
    path.write_bytes(trimesh.exchange.ply.export_ply(trimesh.Trimesh(V, F, process=False), encoding="ascii"))
    assert b"format ascii" in path.read_bytes()[:100]
    V2, F2 = load_mesh(path)
    assert len(F2) == len(F)


def _strip_header(fmt, nv, nidx):
    return (
        f"ply\nformat {fmt} 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element tristrips 1\nproperty list int int vertex_indices\nend_header\n"
    )


GRID = np.array([[x, y, 0.0] for y in range(2) for x in range(3)], np.float32)  # 2 x 3 grid
# two strips separated by a restart (-1): 0 3 1 4 | 1 4 2 5
STRIP = [0, 3, 1, 4, -1, 1, 4, 2, 5]


@pytest.mark.parametrize("fmt", ["ascii", "binary_little_endian"])
def test_ply_tristrips_are_decoded(tmp_path, fmt):
    path = tmp_path / f"strip_{fmt}.ply"
    header = _strip_header(fmt, len(GRID), len(STRIP)).encode()
    if fmt == "ascii":
        body = "".join(" ".join(map(str, v)) + "\n" for v in GRID.tolist())
        body += f"{len(STRIP)} " + " ".join(map(str, STRIP)) + "\n"
        path.write_bytes(header + body.encode())
    else:
        body = GRID.astype("<f4").tobytes() + struct.pack("<i", len(STRIP)) + np.array(STRIP, "<i4").tobytes()
        path.write_bytes(header + body)
    V, F = load_mesh(path)
    assert V.shape == (6, 3)
    # the two strips 0 3 1 4 and 1 4 2 5 are four triangles of the 2 x 1 grid
    index = {tuple(p): k for k, p in enumerate(GRID.tolist())}
    corners = {tuple(sorted(index[tuple(p)] for p in V[f].tolist())) for f in F}
    assert corners == {(0, 1, 3), (1, 3, 4), (1, 2, 4), (2, 4, 5)}
    # a strip alternates its winding: decoded, every triangle faces the same way
    N = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    assert np.all(N[:, 2] * N[0, 2] > 0) and np.isclose(np.abs(N[:, 2]).sum() / 2, 2.0)


def _expect(path, fragment):
    with pytest.raises(MeshError) as info:
        load_mesh(path)
    message = str(info.value)
    assert str(path) in message and fragment in message
    return info.value


def test_missing_file(tmp_path):
    _expect(tmp_path / "nope.obj", "does not exist")


def test_directory_is_not_a_mesh(tmp_path):
    d = tmp_path / "dir.obj"
    d.mkdir()
    _expect(d, "not a regular file")


def test_empty_file(tmp_path):
    p = tmp_path / "empty.ply"
    p.write_bytes(b"")
    _expect(p, "file is empty")


def test_unknown_format(tmp_path):
    p = tmp_path / "mesh.xyz"
    p.write_text("0 0 0\n")
    _expect(p, "unknown mesh format")


@pytest.mark.parametrize("ext", ["ply", "stl", "off", "glb"])
def test_a_file_named_as_another_format_is_refused_naming_its_content(spot, tmp_path, ext):
    V, F = spot
    real = tmp_path / f"spot.{ext}"
    trimesh.Trimesh(V, F, process=False).export(real)
    wrong = tmp_path / ("spot.obj" if ext != "obj" else "spot.ply")
    wrong.write_bytes(real.read_bytes())
    _expect(wrong, f"named .obj but its content is {ext.upper()}: name it .{ext}")
    bare = tmp_path / "spot"
    bare.write_bytes(real.read_bytes())
    _expect(bare, f"its content is {ext.upper()}, name it .{ext}")
    assert load_mesh(real)[1].shape == F.shape  # named right, it loads


def test_faceless_obj_and_ply(tmp_path):
    p = tmp_path / "points.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\n")
    _expect(p, "no faces")
    q = tmp_path / "points.ply"
    trimesh.PointCloud(GRID).export(q)
    _expect(q, "no faces")


def test_non_finite_vertices(tmp_path):
    p = tmp_path / "nan.obj"
    p.write_text("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")
    _expect(p, "non-finite")


def test_garbage_ply(tmp_path):
    p = tmp_path / "garbage.ply"
    p.write_bytes(b"this is not a ply file at all")
    _expect(p, "not a PLY file")


def test_unreadable_file(tmp_path, monkeypatch):
    # root reads any file, so the permission check is given a file it may not read
    p = tmp_path / "locked.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda path, mode: False if os.fspath(path) == os.fspath(p) and mode == os.R_OK else real_access(path, mode))
    _expect(p, "not readable")


def test_mesh_error_is_a_value_error(tmp_path):
    err = _expect(tmp_path / "x.stl", "does not exist")
    assert isinstance(err, ValueError) and err.source.endswith("x.stl")


def test_atomic_write_leaves_nothing_on_failure(tmp_path):
    target = tmp_path / "out.txt"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            with open(tmp, "w") as fh:
                fh.write("half")
            raise RuntimeError("interrupted")
    assert not target.exists()
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kind", ["float", "int", "scan"])
def test_unique_rows_equals_numpy_unique_along_rows(kind, spot):
    # the fast path (one stable sort of the columns) against np.unique(axis=0)
    from chrepair.mesh import unique_rows

    rng = np.random.default_rng(7)
    if kind == "float":
        A = rng.integers(0, 6, size=(5000, 3)).astype(float) * 0.25 - 0.5  # many exact duplicates, negatives
        A[rng.random(len(A)) < 0.2] += rng.normal(size=3)
    elif kind == "int":
        A = rng.integers(-3, 4, size=(4000, 3))
    else:  # a real mesh's vertices, every one listed as often as it has faces
        V, F = spot
        A = V[F.reshape(-1)]
    expected = np.unique(A, axis=0, return_index=True, return_inverse=True, return_counts=True)
    got = unique_rows(A, return_index=True, return_inverse=True, return_counts=True)
    for e, g, what in zip(expected, got, ("unique", "index", "inverse", "counts")):
        assert np.array_equal(np.asarray(e).reshape(g.shape), g), what
    assert got[0].dtype == A.dtype and len(got[0]) < len(A)
    assert np.array_equal(unique_rows(A), expected[0])
    assert unique_rows(np.zeros((0, 3)), return_inverse=True)[1].shape == (0,)
    with pytest.raises(ValueError, match="expected a"):
        unique_rows(np.zeros(4))
