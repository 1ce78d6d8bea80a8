"""Reading inputs from files and writing outputs atomically.

One loader, :func:`load_mesh`, reads PLY (ASCII and binary, with ``face`` or
``tristrips`` elements), OBJ, STL, OFF and GLB/glTF and returns plain
``(V, F)`` arrays; :func:`load_points` reads PLY point clouds;
:func:`load_inputs` turns files and folders into :class:`Fragment` s, the
input of the pipeline.  Every failure raises
:class:`chrepair.errors.MeshError` whose message names the file and the
problem.
"""
import contextlib
import dataclasses
import os
import tempfile
from pathlib import Path

import numpy as np

from . import mesh as _mesh
from .errors import MeshError

MESH_FORMATS = {".ply": "ply", ".obj": "obj", ".stl": "stl", ".off": "off", ".glb": "glb", ".gltf": "gltf"}


def _check_file(path):
    path = Path(path)
    if not path.exists():
        raise MeshError(path, "file does not exist")
    if not path.is_file():
        raise MeshError(path, "not a regular file")
    if not os.access(path, os.R_OK):
        raise MeshError(path, "file is not readable (permission denied)")
    if path.stat().st_size == 0:
        raise MeshError(path, "file is empty")
    fmt = MESH_FORMATS.get(path.suffix.lower())
    content = content_format(path)
    if fmt is None:
        hint = f": its content is {content.upper()}, name it .{content}" if content else ""
        raise MeshError(path, f"unknown mesh format {path.suffix!r} (known: {', '.join(sorted(MESH_FORMATS))}){hint}")
    if content is not None and content != fmt and {content, fmt} != {"glb", "gltf"}:
        raise MeshError(path, f"named .{fmt} but its content is {content.upper()}: name it .{content}")
    return path, fmt


def content_format(path):
    """The mesh format a file's first bytes show beyond doubt (``"ply"``, ``"glb"``, ``"off"``, ``"stl"``), else None.

    Only signatures no other format starts with count: PLY's ``ply`` line,
    GLB's ``glTF`` magic, OFF's ``OFF`` keyword, an ASCII STL's ``solid`` line
    followed by a ``facet``, and a binary STL whose size is exactly 84 bytes
    plus 50 per triangle of its count.  OBJ and glTF have none.
    """
    with open(path, "rb") as fh:
        head = fh.read(512)
    first = head.split(b"\n", 1)[0].strip()
    if first == b"ply":
        return "ply"
    if head[:4] == b"glTF":
        return "glb"
    if first.split(b" ")[0] in (b"OFF", b"COFF", b"NOFF", b"CNOFF"):
        return "off"
    if first.startswith(b"solid") and b"facet" in head:
        return "stl"
    size = path.stat().st_size
    if size >= 84 and size == 84 + 50 * int.from_bytes(head[80:84], "little"):
        return "stl"
    return None


def ply_header(path):
    """The PLY header as a list of lines (up to ``end_header``).

    Raises
    ------
    MeshError
        When the file does not start with a PLY header.
    """
    lines = []
    with open(path, "rb") as fh:
        if fh.read(3) != b"ply":
            raise MeshError(path, "not a PLY file (missing 'ply' magic)")
        fh.seek(0)
        for raw in fh:
            line = raw.decode("ascii", errors="replace").strip()
            lines.append(line)
            if line == "end_header":
                return lines
            if len(lines) > 10000:
                break
    raise MeshError(path, "PLY header has no end_header line")


def ply_elements(header):
    """Element counts of a PLY header, ``{name: count}``."""
    return {parts[1]: int(parts[2]) for parts in (l.split() for l in header) if len(parts) == 3 and parts[0] == "element"}


def _load_with_pymeshlab(path):
    # trimesh's PLY reader ignores 'tristrips' elements; MeshLab's (vcglib)
    # reader decodes them, including the -1 strip restarts.
    import pymeshlab

    ms = pymeshlab.MeshSet()
    try:
        ms.load_new_mesh(str(path))
    except pymeshlab.PyMeshLabException as exc:
        raise MeshError(path, f"cannot parse PLY: {exc}") from None
    m = ms.current_mesh()
    return m.vertex_matrix(), m.face_matrix()


def _load_with_trimesh(path, fmt):
    import trimesh

    try:
        loaded = trimesh.load(str(path), file_type=fmt, process=False, force=None)
    except Exception as exc:  # the parsers raise many unrelated types
        raise MeshError(path, f"cannot parse as {fmt.upper()}: {type(exc).__name__}: {exc}") from None
    if isinstance(loaded, trimesh.Scene):
        meshes = [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)] if loaded.geometry else []
        if not meshes:
            raise MeshError(path, "mesh has no faces (the scene holds no triangle geometry)")
        loaded = trimesh.util.concatenate(meshes)
    if not isinstance(loaded, trimesh.Trimesh):
        raise MeshError(path, f"mesh has no faces (read a {type(loaded).__name__})")
    return np.asarray(loaded.vertices), np.asarray(loaded.faces)


def load_mesh(path, clean=True):
    """Load a triangle mesh from a file.

    Parameters
    ----------
    path : str or Path
        A ``.ply``, ``.obj``, ``.stl``, ``.off``, ``.glb`` or ``.gltf`` file.
    clean : bool
        Weld coincident vertices and drop degenerate/duplicate faces
        (:func:`chrepair.mesh.clean`).  Formats split vertices along seams,
        which would disconnect the surface for the spectral step.

    Returns
    -------
    V : (n, 3) float64
    F : (m, 3) int64

    Raises
    ------
    MeshError
        Missing, unreadable or empty file, unknown format, a file that does not
        parse, no faces, or non-finite coordinates.

    Example
    -------
    >>> V, F = load_mesh("samples/spot.obj")   # from the repository root
    >>> V.shape, F.shape, V.dtype, F.dtype
    ((2930, 3), (5856, 3), dtype('float64'), dtype('int64'))
    """
    path, fmt = _check_file(path)
    if fmt == "ply":
        header = ply_header(path)
        elements = ply_elements(header)
        if elements.get("vertex", 0) == 0:
            raise MeshError(path, "PLY has no vertices")
        if elements.get("tristrips", 0) > 0:
            V, F = _load_with_pymeshlab(path)
        elif elements.get("face", 0) == 0:
            raise MeshError(path, "mesh has no faces (a point cloud?)")
        else:
            V, F = _load_with_trimesh(path, fmt)
    else:
        V, F = _load_with_trimesh(path, fmt)
    if clean:
        return _mesh.clean(V, F, source=str(path))
    return _mesh.validate(V, F, source=str(path))


def load_points(path):
    """Load a PLY point cloud, with its normals when it has them.

    Returns
    -------
    P : (k, 3) float64
    N : (k, 3) float64 or None
        Unit normals (``None`` when the file has none).

    Raises
    ------
    MeshError
        Unreadable file, no points, non-finite values.
    """
    path, fmt = _check_file(path)
    if fmt != "ply":
        raise MeshError(path, "point clouds are read from PLY files only")
    header = ply_header(path)
    if ply_elements(header).get("vertex", 0) == 0:
        raise MeshError(path, "PLY has no vertices")
    import open3d as o3d

    pc = o3d.io.read_point_cloud(str(path), format="ply")
    P = np.asarray(pc.points, dtype=np.float64)
    if len(P) == 0:
        raise MeshError(path, "cannot parse PLY point cloud (no points read)")
    if not np.all(np.isfinite(P)):
        raise MeshError(path, "points have non-finite coordinates")
    N = None
    if pc.has_normals():
        N = np.asarray(pc.normals, dtype=np.float64)
        length = np.linalg.norm(N, axis=1)
        if not np.all(np.isfinite(N)) or np.any(length < 1e-12):
            N = None  # unusable normals: estimated later
        else:
            N = N / length[:, None]
    return P, N


@dataclasses.dataclass(frozen=True)
class Fragment:
    """One input piece: a mesh (``F`` set) or a point cloud (``F`` None, normals ``N`` or None).

    Attributes
    ----------
    name : str
        The file it came from.
    V : (n, 3) float
    F : (m, 3) int or None
    N : (n, 3) float or None
        Unit normals of a point cloud.
    """

    name: str
    V: np.ndarray
    F: object = None
    N: object = None

    @property
    def is_mesh(self):
        return self.F is not None


def _is_point_cloud_ply(path):
    elements = ply_elements(ply_header(path))
    return elements.get("face", 0) == 0 and elements.get("tristrips", 0) == 0


def input_files(paths):
    """The files named by ``paths``: files as given, folders as their mesh files sorted by name.

    Raises
    ------
    MeshError
        A folder with no mesh file, or no input at all.
    """
    files = []
    for p in map(Path, paths):
        if p.is_dir():
            found = sorted(f for f in p.iterdir() if f.suffix.lower() in MESH_FORMATS and f.is_file())
            if not found:
                raise MeshError(p, "folder holds no mesh files")
            files.extend(found)
        else:
            files.append(p)
    if not files:
        raise MeshError("<inputs>", "no input given")
    return files


def load_inputs(paths):
    """Load meshes, point clouds (PLY without faces) and folders of them as fragments.

    Parameters
    ----------
    paths : list of str or Path
        Files, or folders whose mesh files (sorted by name) are the fragments.

    Returns
    -------
    list of Fragment

    Raises
    ------
    MeshError
        An unreadable or invalid input (the message names the file), or no
        input at all.

    Example
    -------
    >>> [(f.is_mesh, len(f.F)) for f in load_inputs(["samples/spot-fragments"])]   # from the repository root
    [(True, 1852), (True, 2970), (True, 1658)]
    """
    fragments = []
    for f in input_files(paths):
        if f.suffix.lower() == ".ply" and f.is_file() and f.stat().st_size > 0 and _is_point_cloud_ply(f):
            V, N = load_points(f)
            fragments.append(Fragment(str(f), V, None, N))
        else:
            V, F = load_mesh(f)
            fragments.append(Fragment(str(f), V, F))
    return fragments


#: Inputs whose coordinates reach this many bounding-box diagonals from the origin are
#: repaired relative to a point near them: float32 (STL's and MeshLab's coordinates) keeps
#: about seven digits, so at 100 diagonals rounding moves a vertex by ~1e-5 of the diagonal,
#: and a scan in survey coordinates (1e5 units away) loses its shape.
FAR_FROM_ORIGIN = 100.0


def local_origin(fragments):
    """The point a far-off input is repaired relative to, or zeros when it lies near the origin.

    Far from the origin (:data:`FAR_FROM_ORIGIN`), the inputs' bounding-box
    centre rounded to the power of ten above their diagonal, so the shift is a
    number a user can read and add back (CloudCompare's "global shift").

    Parameters
    ----------
    fragments : list of Fragment

    Returns
    -------
    (3,) float

    Example
    -------
    >>> import numpy as np
    >>> piece = Fragment("a.ply", np.array([[412345.6, 5301234.5, 10.0], [412346.4, 5301235.2, 11.0]]))
    >>> local_origin([piece]).tolist()
    [412350.0, 5301230.0, 10.0]
    >>> local_origin([Fragment("b.ply", np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]))]).tolist()
    [0.0, 0.0, 0.0]
    """
    lo = np.min([f.V.min(axis=0) for f in fragments], axis=0)
    hi = np.max([f.V.max(axis=0) for f in fragments], axis=0)
    diag = float(np.linalg.norm(hi - lo))
    if diag == 0.0 or np.abs(np.concatenate([lo, hi])).max() < FAR_FROM_ORIGIN * diag:
        return np.zeros(3)
    step = 10.0 ** np.ceil(np.log10(diag))
    return np.round((lo + hi) / 2.0 / step) * step


def shifted(fragments, origin):
    """The fragments with ``origin`` subtracted from their coordinates (normals unchanged)."""
    return [dataclasses.replace(f, V=f.V - origin) for f in fragments]


def current_umask():
    """The process's file-creation mask (read without changing it for long)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path next to ``path``; rename it over ``path`` on success.

    An interrupted or failed write leaves no file that looks finished: the
    temporary file is removed and ``path`` is untouched.

    Example
    -------
    >>> import os, tempfile
    >>> d = tempfile.mkdtemp()
    >>> with atomic_path(os.path.join(d, "a.txt")) as tmp:
    ...     _ = open(tmp, "w").write("done")
    >>> open(os.path.join(d, "a.txt")).read()
    'done'
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}", dir=path.parent)
    os.fchmod(fd, 0o666 & ~current_umask())  # mkstemp makes 0600: give the file what open() would
    os.close(fd)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text_atomic(path, text):
    """Write ``text`` to ``path`` atomically (temporary file, then rename)."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
