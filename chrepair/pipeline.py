"""Pipeline recipes: a TOML file that fixes the options of a batch (``chrepair run RECIPE INPUT -o OUT``).

A recipe has up to four tables, every key optional::

    [pipeline]              # name, description: for people
    [repair]                # planes, plane, depth, force_merge, keep_fracture, units, scale, force, outputs
    [print]                 # nozzle, min_wall: mm; the replica's walls must be at least the larger
    [batch]                 # workers, time_limit (s), memory_limit_gb, retry_failed

An unknown table or key, or a value of the wrong kind, is refused with a
:class:`RecipeError` naming the file and the key.  ``pipelines/`` holds the
recipes for the three uses: ``batch-repair.toml``, ``print-prep.toml`` and
``overlay-export.toml``.
"""
import dataclasses
import tomllib
from pathlib import Path

from .errors import MeshError

UNITS = ("mm", "cm", "m", "in")


class RecipeError(MeshError):
    """A recipe that cannot be used; the message names the file and the key."""


def _bool(v):
    if not isinstance(v, bool):
        raise TypeError("must be true or false")
    return v


def _positive(v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
        raise TypeError("must be a positive number")
    return float(v)


def _positive_int(v):
    if isinstance(v, bool) or not isinstance(v, int) or v < 1:
        raise TypeError("must be a whole number >= 1")
    return v


def _depth(v):
    if isinstance(v, bool) or not isinstance(v, int) or not 4 <= v <= 12:
        raise TypeError("must be a whole number from 4 to 12")
    return v


def _planes(v):
    if v in ("best", "all") or (isinstance(v, int) and not isinstance(v, bool) and v >= 1):
        return v
    raise TypeError('must be "best", "all" or a number >= 1')


def _plane(v):
    if not isinstance(v, list) or len(v) != 4 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
        raise TypeError("must be four numbers [nx, ny, nz, d]")
    return tuple(float(x) for x in v)


def _units(v):
    if v not in UNITS:
        raise TypeError(f"must be one of {', '.join(UNITS)}")
    return v


def _outputs(v):
    from .repair import REPLICA_OUTPUTS

    if not isinstance(v, list) or not v or not all(isinstance(x, str) for x in v):
        raise TypeError(f"must be a list of file names among {', '.join(REPLICA_OUTPUTS)}")
    unknown = [x for x in v if x not in REPLICA_OUTPUTS]
    if unknown:
        raise TypeError(f"names unknown outputs {', '.join(unknown)} (known: {', '.join(REPLICA_OUTPUTS)})")
    return tuple(v)


def _text(v):
    if not isinstance(v, str):
        raise TypeError("must be text")
    return v


SCHEMA = {
    "pipeline": {"name": _text, "description": _text},
    "repair": {"planes": _planes, "plane": _plane, "depth": _depth, "force_merge": _bool, "keep_fracture": _bool, "units": _units,
               "scale": _positive, "force": _bool, "outputs": _outputs},
    "print": {"nozzle": _positive, "min_wall": _positive},
    "batch": {"workers": _positive_int, "time_limit": _positive, "memory_limit_gb": _positive, "retry_failed": _bool},
}


@dataclasses.dataclass
class Recipe:
    """A validated recipe: the repair options (fields of ``RepairOptions``) and the batch options (``BatchOptions``)."""

    name: str
    description: str
    repair: dict
    batch: dict


def load_recipe(path):
    """Read and validate a recipe.

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    Recipe

    Raises
    ------
    RecipeError
        Unreadable TOML, an unknown table or key, or a bad value (named).

    Example
    -------
    >>> r = load_recipe("pipelines/print-prep.toml")   # from the repository root
    >>> r.repair["outputs"], r.repair["min_wall"]
    (('replica.stl', 'replica.3mf', 'before_after.png'), 0.8)
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise RecipeError(path, f"cannot read the recipe: {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise RecipeError(path, f"not valid TOML: {exc}") from None
    values = {}
    for table, entries in data.items():
        if table not in SCHEMA:
            raise RecipeError(path, f"unknown table [{table}] (known: {', '.join(f'[{t}]' for t in SCHEMA)})")
        if not isinstance(entries, dict):
            raise RecipeError(path, f"{table} must be a table [{table}]")
        for key, value in entries.items():
            if key not in SCHEMA[table]:
                raise RecipeError(path, f"[{table}] {key}: unknown key (known: {', '.join(SCHEMA[table])})")
            try:
                values[(table, key)] = SCHEMA[table][key](value)
            except TypeError as exc:
                raise RecipeError(path, f"[{table}] {key} = {value!r}: {exc}") from None
    repair = {key: v for (table, key), v in values.items() if table == "repair"}
    if "keep_fracture" in repair:
        repair["drop_fracture"] = not repair.pop("keep_fracture")
    walls = [values[("print", k)] for k in ("nozzle", "min_wall") if ("print", k) in values]
    if walls:
        repair["min_wall"] = max(walls)
    batch = {key: v for (table, key), v in values.items() if table == "batch"}
    if "memory_limit_gb" in batch:
        batch["memory_limit"] = batch.pop("memory_limit_gb") * 2**30
    return Recipe(values.get(("pipeline", "name"), path.stem), values.get(("pipeline", "description"), ""), repair, batch)
