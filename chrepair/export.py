"""Writing the replica and the overlays: STL, 3MF (mm), PLY, GLB and PNG, atomically.

Every writer goes through :func:`chrepair.io.atomic_path`: a temporary file in
the target folder, renamed over the target only when complete.
"""
import io as _stdio
import zipfile

import numpy as np

from . import mesh as _mesh
from .io import atomic_path

GREY = np.array([0.72, 0.72, 0.72])
ZIP_DATE = (1980, 1, 1, 0, 0, 0)  # the earliest a ZIP entry can carry
ADDED = np.array([0.93, 0.42, 0.05])  # orange: the surface the repair added


def write_stl(path, V, F):
    """Binary STL."""
    import trimesh

    with atomic_path(path) as tmp:
        trimesh.Trimesh(V, F, process=False).export(tmp, file_type="stl")


def write_3mf(path, V, F, unit="millimeter", name="replica"):
    """3MF with one object, in ``unit`` (3MF's default and the slicers' unit: millimetre)."""
    V = np.asarray(V, float)
    F = np.asarray(F, np.int64)
    out = _stdio.StringIO()
    out.write('<?xml version="1.0" encoding="UTF-8"?>\n')
    out.write(f'<model unit="{unit}" xml:lang="en-US" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">\n')
    out.write(f' <metadata name="Title">{name}</metadata>\n <resources>\n  <object id="1" type="model">\n   <mesh>\n    <vertices>\n')
    out.write("".join(f'     <vertex x="{x:.9g}" y="{y:.9g}" z="{z:.9g}"/>\n' for x, y, z in V))
    out.write("    </vertices>\n    <triangles>\n")
    out.write("".join(f'     <triangle v1="{a}" v2="{b}" v3="{c}"/>\n' for a, b, c in F))
    out.write('    </triangles>\n   </mesh>\n  </object>\n </resources>\n <build>\n  <item objectid="1"/>\n </build>\n</model>\n')
    content_types = (
        '<?xml version="1.0" encoding="UTF-8"?>\n<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>'
        '<Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/></Types>\n'
    )
    rels = (
        '<?xml version="1.0" encoding="UTF-8"?>\n<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Target="/3D/3dmodel.model" Id="rel0" '
        'Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>\n'
    )
    with atomic_path(path) as tmp:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            for name, text in (("[Content_Types].xml", content_types), ("_rels/.rels", rels), ("3D/3dmodel.model", out.getvalue())):
                # a fixed time stamp: the same replica gives the same bytes
                z.writestr(zipfile.ZipInfo(name, date_time=ZIP_DATE), text, compress_type=zipfile.ZIP_DEFLATED)


def write_ply(path, V, F, vertex_colors=None, scalars=None):
    """Binary little-endian PLY with optional ``uchar`` colours and float scalar fields.

    Parameters
    ----------
    vertex_colors : (n, 3) float in [0, 1], optional
    scalars : dict of name -> (n,) float, optional
        Written as vertex properties ``scalar_<name>``, which CloudCompare
        opens as scalar fields.
    """
    V = np.asarray(V, np.float32)
    F = np.asarray(F, np.int32)
    fields = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    if vertex_colors is not None:
        fields += [("red", "u1"), ("green", "u1"), ("blue", "u1")]
    scalars = scalars or {}
    fields += [(f"scalar_{k}", "<f4") for k in scalars]
    vert = np.empty(len(V), dtype=fields)
    vert["x"], vert["y"], vert["z"] = V[:, 0], V[:, 1], V[:, 2]
    if vertex_colors is not None:
        c = np.clip(np.round(np.asarray(vertex_colors) * 255), 0, 255).astype(np.uint8)
        vert["red"], vert["green"], vert["blue"] = c[:, 0], c[:, 1], c[:, 2]
    for k, v in scalars.items():
        vert[f"scalar_{k}"] = np.asarray(v, np.float32)
    face = np.empty(len(F), dtype=[("n", "u1"), ("i", "<i4", (3,))])
    face["n"], face["i"] = 3, F
    type_names = {"<f4": "float", "u1": "uchar"}
    header = ["ply", "format binary_little_endian 1.0", "comment chrepair", f"element vertex {len(V)}"]
    header += [f"property {type_names[t]} {n}" for n, t in fields]
    header += [f"element face {len(F)}", "property list uchar int vertex_indices", "end_header"]
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            fh.write(("\n".join(header) + "\n").encode("ascii"))
            fh.write(vert.tobytes())
            fh.write(face.tobytes())


def split_by_face_mask(V, F, mask):
    """Two submeshes: faces where ``mask`` is False and True (vertices duplicated on the seam)."""
    out = []
    for sel in (~mask, mask):
        Fs = F[sel]
        used, inverse = np.unique(Fs.reshape(-1), return_inverse=True)
        out.append((V[used], inverse.reshape(-1, 3)))
    return out


def overlay_mesh(V, F, added):
    """The replica with crisp per-vertex colours: grey where it is the input, orange where added.

    Returns
    -------
    V, F, colors : arrays
    """
    (Vk, Fk), (Va, Fa) = split_by_face_mask(V, F, np.asarray(added, bool))
    Vo, Fo = _mesh.concatenate([(Vk, Fk), (Va, Fa)])
    colors = np.concatenate([np.tile(GREY, (len(Vk), 1)), np.tile(ADDED, (len(Va), 1))])
    return Vo, Fo, colors


def write_glb(path, V, F, vertex_colors):
    """GLB (binary glTF) with vertex colours."""
    import trimesh

    m = trimesh.Trimesh(V, F, vertex_colors=np.round(np.asarray(vertex_colors) * 255).astype(np.uint8), process=False)
    with atomic_path(path) as tmp:
        m.export(tmp, file_type="glb")


def deviation_colors(values, limit):
    """Blue (inside, -limit) - white (0) - red (outside, +limit) colours, ``(n, 3) float``."""
    t = np.clip(np.asarray(values, float) / max(limit, 1e-300), -1, 1)[:, None]
    white = np.ones(3)
    return np.where(t >= 0, white + t * (np.array([0.85, 0.1, 0.1]) - white), white - t * (np.array([0.1, 0.25, 0.85]) - white))


def _nice_length(target):
    """The round length (1, 2 or 5 times a power of ten) closest below ``target``."""
    power = 10.0 ** np.floor(np.log10(target))
    return max(m * power for m in (1.0, 2.0, 5.0) if m * power <= target)


LEGEND = ((GREY, "input surface"), (ADDED, "added by the repair"))
#: the pictures' two oblique viewpoints (directions the camera looks along)
VIEW_DIRS = ((-1.0, -0.4, -1.0), (1.0, -0.4, 1.0))


def _label(image, title, mm_per_pixel, column_width, headings=("before", "after"), legend=LEGEND):
    """The picture with a title band (object name, column headings) and a legend band (colours, a scale bar in mm)."""
    from PIL import Image, ImageDraw, ImageFont

    h, w, _ = image.shape
    band = 34
    canvas = Image.new("RGB", (w, h + 2 * band), (255, 255, 255))
    canvas.paste(Image.fromarray(image), (0, band))
    draw = ImageDraw.Draw(canvas)
    font = ImageFont.load_default(size=18)
    small = ImageFont.load_default(size=15)
    ink = (40, 40, 40)
    if title:
        draw.text((8, 8), title, font=font, fill=ink)
    for k, text in enumerate(headings):
        x = k * (column_width + 8) + column_width // 2
        draw.text((x, 8), text, font=font, fill=ink, anchor="ma")
    y = h + band + 9
    x = 8
    for color, text in legend:
        draw.rectangle([x, y, x + 16, y + 16], fill=tuple(int(round(c * 255)) for c in color), outline=ink)
        draw.text((x + 22, y), text, font=small, fill=ink)
        x += 30 + int(draw.textlength(text, font=small))
    length_mm = _nice_length(0.25 * column_width * mm_per_pixel)
    bar = int(round(length_mm / mm_per_pixel))
    x1 = w - 12
    x0 = x1 - bar
    draw.rectangle([x0, y + 10, x1, y + 14], fill=ink)
    draw.text((x0 - 8, y), f"{length_mm:g} mm", font=small, fill=ink, anchor="ra")
    return np.asarray(canvas)


def write_before_after(path, before, after, after_added, size=(640, 640), view_dirs=None, title=None):
    """PNG: the input and the replica from the same viewpoints, the added surface coloured, labelled.

    Coordinates are millimetres: the scale bar says how long its length is.

    Parameters
    ----------
    before : (V, F)
    after : (V, F)
    after_added : (m,) bool
        Faces of ``after`` that the repair added.
    view_dirs : list of (3,) float
        One row of the picture per direction (default: two oblique views).
    title : str, optional
        The object's name, written at the top.
    """
    from .render import pixels_per_unit, render, write_png

    Vb, Fb = before
    Va, Fa = after
    allV = np.concatenate([Vb, Va])
    lo, hi = allV.min(axis=0), allV.max(axis=0)
    bounds = (0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo)))
    if view_dirs is None:
        view_dirs = VIEW_DIRS
    rows = []
    for vd in view_dirs:
        left = render(Vb, Fb, np.tile(GREY, (len(Fb), 1)), vd, size, bounds)
        colors = np.where(np.asarray(after_added, bool)[:, None], ADDED, GREY)
        right = render(Va, Fa, colors, vd, size, bounds)
        gap = np.full((size[1], 8, 3), 255, np.uint8)
        rows.append(np.concatenate([left, gap, right], axis=1))
    image = _label(np.concatenate(rows, axis=0), title, 1.0 / pixels_per_unit(size, bounds[1]), size[0])
    with atomic_path(path) as tmp:
        write_png(tmp, image)


def write_input_picture(path, V, F, title=None, size=(640, 640)):
    """PNG: the input alone from the two viewpoints of :func:`write_before_after`, labelled (for a refused repair).

    Parameters
    ----------
    V : (n, 3) float
        In millimetres (the scale bar says so).
    F : (m, 3) int
    title : str, optional
    """
    from .render import pixels_per_unit, render, write_png

    lo, hi = V.min(axis=0), V.max(axis=0)
    bounds = (0.5 * (lo + hi), 0.5 * float(np.linalg.norm(hi - lo)))
    views = [render(V, F, np.tile(GREY, (len(F), 1)), vd, size, bounds) for vd in VIEW_DIRS]
    gap = np.full((size[1], 8, 3), 255, np.uint8)
    image = _label(np.concatenate([views[0], gap, views[1]], axis=1), title, 1.0 / pixels_per_unit(size, bounds[1]), size[0],
                   headings=("input", "input, other side"), legend=LEGEND[:1])
    with atomic_path(path) as tmp:
        write_png(tmp, image)


def surface_area_of(V, F, mask=None):
    """Area of all faces or of the masked ones."""
    _, A = _mesh.face_normals_and_areas(V, F)
    return float(A.sum() if mask is None else A[np.asarray(mask, bool)].sum())
