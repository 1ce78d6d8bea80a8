"""Headless software rendering of meshes to PNG (ray cast, no GL, no display).

Small and deterministic: flat-shaded triangles with per-face colours,
orthographic view, one ray per pixel (open3d's ``RaycastingScene`` on the
CPU, a BVH: the cost grows with the pixels, barely with the faces), written
as PNG with zlib.
"""
import struct
import zlib

import numpy as np

from . import backends as _backends
from . import mesh as _mesh


def look_at_rotation(view_dir, up=(0.0, 1.0, 0.0)):
    """Rotation whose rows are the camera's right, up and backward axes."""
    f = np.asarray(view_dir, float)
    f = f / np.linalg.norm(f)
    u = np.asarray(up, float)
    if abs(f @ u) > 0.99:
        u = np.array([0.0, 0.0, 1.0]) if abs(f[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    r = np.cross(f, u)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    return np.stack([r, u, -f])


def pixels_per_unit(size, radius):
    """Scale of :func:`render`'s orthographic view: pixels per unit of length when ``radius`` is framed."""
    return 0.5 * min(size) / (radius * 1.05)


def render(V, F, face_colors, view_dir, size=(640, 640), bounds=None, background=(255, 255, 255)):
    """Render a mesh to an RGB image.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    face_colors : (m, 3) float
        RGB in [0, 1].
    view_dir : (3,) float
        Direction the camera looks along.
    size : (width, height)
    bounds : ((3,) float, float), optional
        Centre and radius framed by the view; share them to render several
        meshes from the same viewpoint.
    background : tuple

    Returns
    -------
    (height, width, 3) uint8
    """
    width, height = size
    R = look_at_rotation(view_dir)
    if bounds is None:
        lo, hi = V.min(axis=0), V.max(axis=0)
        bounds = (0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo)))
    center, radius = bounds
    s = pixels_per_unit(size, radius)
    img = np.empty((height, width, 3))
    img[:] = np.asarray(background, float) / 255.0
    if len(F):
        # one orthographic ray per pixel centre, from in front of the bounds
        cols, rows = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
        camera = np.stack([(cols - width / 2) / s, -(rows - height / 2) / s, np.full(cols.shape, 2.0 * radius)], axis=-1)
        origins = np.asarray(center, float) + camera.reshape(-1, 3) @ R
        directions = np.broadcast_to(-R[2], origins.shape)
        _, face = _backends.first_hits(V, F, origins, directions)
        Nf, _ = _mesh.face_normals_and_areas(V, F)
        light = R.T @ np.array([0.3, 0.4, 1.0])
        light /= np.linalg.norm(light)
        shade = 0.25 + 0.75 * np.abs(Nf @ light)
        col = np.clip(np.asarray(face_colors, float) * shade[:, None], 0, 1)
        hit = face >= 0
        img.reshape(-1, 3)[hit] = col[face[hit]]
    return (img * 255).round().astype(np.uint8)


def write_png(path, image):
    """Write an ``(h, w, 3) uint8`` image as PNG."""
    image = np.ascontiguousarray(image, np.uint8)
    h, w, _ = image.shape
    raw = b"".join(b"\x00" + image[row].tobytes() for row in range(h))

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")
    with open(path, "wb") as fh:
        fh.write(png)
