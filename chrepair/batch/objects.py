"""The objects of a collection, their output names and the content hash of their inputs."""
import hashlib
import json
from pathlib import Path

from ..io import MESH_FORMATS, input_files


def discover_objects(root):
    """Objects under ``root``: each mesh file and each folder of mesh files directly inside it.

    Parameters
    ----------
    root : str or Path

    Returns
    -------
    list of Path
        Sorted by name; hidden entries (names starting with ``.``) are skipped.

    Example
    -------
    >>> [p.name for p in discover_objects("samples")][:2]   # from the repository root
    ['spot-fragments', 'spot.obj']
    """
    root = Path(root)
    objects = []
    for p in sorted(root.iterdir()):
        if p.name.startswith("."):
            continue
        if p.is_file() and p.suffix.lower() in MESH_FORMATS:
            objects.append(p)
        elif p.is_dir() and any(f.suffix.lower() in MESH_FORMATS for f in p.iterdir() if f.is_file()):
            objects.append(p)
    return objects


def object_names(objects):
    """One output folder name per object, unique and stable.

    A file is named by its stem and its format (``vase.ply`` → ``vase-ply``,
    so that ``vase.stl`` beside it cannot collide), a folder by its name; a
    name already taken gets ``-2``, ``-3``, ... in input order.

    Example
    -------
    >>> object_names(["a/vase.ply", "b/vase.stl", "c/vase-ply", "d/frags"])
    ['vase-ply', 'vase-stl', 'vase-ply-2', 'frags']
    """
    names, taken = [], set()
    for obj in map(Path, objects):
        base = f"{obj.stem}-{obj.suffix[1:].lower()}" if obj.suffix.lower() in MESH_FORMATS and not obj.is_dir() else obj.name
        name, k = base, 1
        while name in taken:
            k += 1
            name = f"{base}-{k}"
        taken.add(name)
        names.append(name)
    return names


def input_hash(obj):
    """SHA-256 of an object's input files: their names (relative to the object) and contents.

    Raises
    ------
    chrepair.errors.MeshError
        A folder without mesh files.
    """
    obj = Path(obj)
    h = hashlib.sha256()
    for f in input_files([obj]):
        h.update(f.name.encode() + b"\0")
        with open(f, "rb") as fh:
            for chunk in iter(lambda: fh.read(1 << 20), b""):
                h.update(chunk)
        h.update(b"\0")
    return h.hexdigest()


def options_hash(options_dict):
    """SHA-256 of the repair options and chrepair's version (a new version redoes the objects)."""
    from .. import __version__

    text = json.dumps({"options": options_dict, "chrepair": __version__}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()
