"""The software renderer on scenes whose pixels are known."""
import struct
import zlib

import numpy as np
import pytest

from chrepair.render import look_at_rotation, render, write_png

SQUARE_V = np.array([[-1.0, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]])
SQUARE_F = np.array([[0, 1, 2], [0, 2, 3]])
LOOK = (0.0, 0.0, -1.0)  # looking down -z at the z = 0 plane: image x is world x, image up is world y


def _shade(normal, view_dir=LOOK):
    light = look_at_rotation(view_dir).T @ np.array([0.3, 0.4, 1.0])
    light /= np.linalg.norm(light)
    return 0.25 + 0.75 * abs(np.dot(normal, light))


def test_a_square_facing_the_camera_covers_its_pixels_in_its_shaded_colour():
    size = (101, 101)
    img = render(SQUARE_V, SQUARE_F, np.array([[1.0, 0, 0]] * 2), LOOK, size, bounds=(np.zeros(3), 2.0))
    expected = np.round(np.array([1.0, 0, 0]) * _shade([0, 0, 1.0]) * 255)
    red = np.all(img == expected.astype(np.uint8), axis=2)
    assert img[50, 50].tolist() == expected.tolist()
    assert img[0, 0].tolist() == [255, 255, 255] and img[100, 100].tolist() == [255, 255, 255]
    # the square spans 2 units at 0.5 * 101 / (2 * 1.05) pixels per unit
    side = 2.0 * 0.5 * 101 / (2.0 * 1.05)
    assert red.sum() == pytest.approx(side**2, rel=0.05)
    rows, cols = np.nonzero(red)
    assert abs(rows.mean() - 50) < 1 and abs(cols.mean() - 50) < 1


def test_the_nearer_face_hides_the_farther_whatever_the_drawing_order():
    near = SQUARE_V * [0.5, 0.5, 1] + [0.5, 0.5, 0.5]  # x and y in [0, 1], nearer the camera (+z)
    V = np.concatenate([SQUARE_V, near])
    F = np.concatenate([SQUARE_F, SQUARE_F + 4])
    colors = np.array([[1.0, 0, 0]] * 2 + [[0, 1.0, 0]] * 2)
    a = render(V, F, colors, LOOK, (101, 101), bounds=(np.zeros(3), 2.0))
    b = render(V, F[::-1], colors[::-1], LOOK, (101, 101), bounds=(np.zeros(3), 2.0))
    assert np.array_equal(a, b)
    # about 24 pixels per unit around pixel (50, 50); image rows grow downwards, world y upwards
    green = lambda p: p[1] > 0 and p[0] == 0  # noqa: E731
    red = lambda p: p[0] > 0 and p[1] == 0  # noqa: E731
    assert green(a[38, 62])  # x = y = 0.5: the near square hides the far one
    assert red(a[62, 62])  # x = 0.5, y = -0.5: the far square only
    assert red(a[38, 38])  # x = -0.5, y = 0.5: the far square only


def _decode_png(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        tag, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        (crc,) = struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])
        assert crc == zlib.crc32(tag + body) & 0xFFFFFFFF
        if tag == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif tag == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, color_type = header[:4]
    assert (depth, color_type) == (8, 2)
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + 3 * w)
    assert np.all(raw[:, 0] == 0)  # filter type 0 on every row
    return raw[:, 1:].reshape(h, w, 3)


def test_png_round_trip(tmp_path):
    image = np.random.default_rng(0).integers(0, 256, (7, 5, 3), dtype=np.uint8)
    write_png(tmp_path / "a.png", image)
    assert np.array_equal(_decode_png((tmp_path / "a.png").read_bytes()), image)
