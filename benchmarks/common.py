"""What the benchmarks share: where the test meshes are, their reference planes, and detector flags."""
import argparse
import dataclasses
import json
import os
from pathlib import Path

from chrepair import _threads
from chrepair.symmetry import Ablation, DetectorParams

REPO = Path(__file__).resolve().parents[1]


def default_meshes():
    """``$CHREPAIR_SHARED/data/meshes``, else ``../shared/data/meshes`` beside the repository."""
    return Path(os.environ.get("CHREPAIR_SHARED", REPO.parent / "shared")) / "data" / "meshes"


def reference_planes(meshes_dir):
    """The ``planes`` of ``planes.json``: mesh name -> ``{"normal", "offset", ...}``."""
    path = Path(meshes_dir) / "planes.json"
    if not path.is_file():
        raise SystemExit(f"{path}: no planes.json (pass --meshes or set CHREPAIR_SHARED)")
    return json.loads(path.read_text())["planes"]


def _parse_bool(text):
    if text.lower() in ("1", "true", "yes", "on"):
        return True
    if text.lower() in ("0", "false", "no", "off"):
        return False
    raise argparse.ArgumentTypeError(f"expected true or false, got {text!r}")


def add_ablation_arguments(parser):
    """One ``--field-name VALUE`` option per :class:`Ablation` field, defaulting to the field's default."""
    group = parser.add_argument_group("detector variant (chrepair.symmetry.Ablation; docs/algorithm.md)")
    for field in dataclasses.fields(Ablation):
        default = field.default
        kind = _parse_bool if isinstance(default, bool) else type(default)
        group.add_argument(f"--{field.name.replace('_', '-')}", dest=f"ablation_{field.name}", type=kind, default=default, metavar=type(default).__name__.upper())


def params_from_args(args):
    """The :class:`DetectorParams` with the ablation the options chose."""
    values = {f.name: getattr(args, f"ablation_{f.name}") for f in dataclasses.fields(Ablation)}
    return DetectorParams(ablation=Ablation(**values))


def describe(params):
    """The ablation fields that differ from the defaults, as ``name=value`` (``defaults`` when none)."""
    changed = [f"{f.name}={getattr(params.ablation, f.name)}" for f in dataclasses.fields(Ablation) if getattr(params.ablation, f.name) != f.default]
    return ", ".join(changed) or "defaults"


def start():
    """The thread policy of chrepair's own programs (chrepair._threads)."""
    _threads.configure_process()
