"""Headless software rendering of meshes to PNG (numpy z-buffer, no GL, no display).

Small and deterministic: flat-shaded triangles with per-face colours,
orthographic view, written as PNG with zlib.  Large meshes are rendered
face by face in vectorised blocks of pixels, which is fast enough for
previews of a few hundred thousand triangles.
"""
import struct
import zlib

import numpy as np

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
    P = (np.asarray(V, float) - center) @ R.T
    s = 0.5 * min(width, height) / (radius * 1.05)
    x = P[:, 0] * s + width / 2
    y = -P[:, 1] * s + height / 2
    z = P[:, 2]  # larger is closer to the camera
    Nf, _ = _mesh.face_normals_and_areas(V, F)
    light = R.T @ np.array([0.3, 0.4, 1.0])
    light /= np.linalg.norm(light)
    shade = 0.25 + 0.75 * np.abs(Nf @ light)
    col = np.clip(np.asarray(face_colors, float) * shade[:, None], 0, 1)
    zbuf = np.full((height, width), -np.inf)
    img = np.empty((height, width, 3))
    img[:] = np.asarray(background, float) / 255.0
    tx, ty, tz = x[F], y[F], z[F]
    x0 = np.clip(np.floor(tx.min(axis=1)).astype(int), 0, width - 1)
    x1 = np.clip(np.ceil(tx.max(axis=1)).astype(int), 0, width - 1)
    y0 = np.clip(np.floor(ty.min(axis=1)).astype(int), 0, height - 1)
    y1 = np.clip(np.ceil(ty.max(axis=1)).astype(int), 0, height - 1)
    for i in np.flatnonzero((x1 >= x0) & (y1 >= y0)):
        xs = np.arange(x0[i], x1[i] + 1) + 0.5
        ys = np.arange(y0[i], y1[i] + 1) + 0.5
        gx, gy = np.meshgrid(xs, ys)
        (ax, bx, cx), (ay, by, cy) = tx[i], ty[i]
        det = (by - cy) * (ax - cx) + (cx - bx) * (ay - cy)
        if abs(det) < 1e-12:
            continue
        l1 = ((by - cy) * (gx - cx) + (cx - bx) * (gy - cy)) / det
        l2 = ((cy - ay) * (gx - cx) + (ax - cx) * (gy - cy)) / det
        l3 = 1 - l1 - l2
        inside = (l1 >= 0) & (l2 >= 0) & (l3 >= 0)
        if not inside.any():
            continue
        depth = l1 * tz[i, 0] + l2 * tz[i, 1] + l3 * tz[i, 2]
        rows, cols = np.nonzero(inside)
        rows_img, cols_img = rows + y0[i], cols + x0[i]
        d = depth[rows, cols]
        closer = d > zbuf[rows_img, cols_img]
        zbuf[rows_img[closer], cols_img[closer]] = d[closer]
        img[rows_img[closer], cols_img[closer]] = col[i]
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
