"""The batch manifest: each object's state, the hash of its inputs and of its options.

``manifest.json`` in the output folder is rewritten atomically after every
object, so that a batch killed at any moment resumes from it: an object is
skipped when it is ``repaired`` or ``refused`` (``failed`` too, unless
retried) with the same input and options hashes and its folder is there.
"""
import json
from pathlib import Path

from ..errors import MeshError
from ..io import write_text_atomic

FORMAT = "chrepair-batch-manifest/1"
MANIFEST = "manifest.json"
FINISHED = ("repaired", "refused")
#: fields of a status that depend on the run, not on the input and options
VOLATILE = ("seconds", "peak_rss_mb", "log")


class Manifest:
    """Object records by output name, read from and written to ``<outroot>/manifest.json``."""

    def __init__(self, outroot, objects=None):
        self.path = Path(outroot) / MANIFEST
        self.objects = dict(objects or {})

    @classmethod
    def load(cls, outroot):
        """The manifest of ``outroot`` (empty when there is none).

        Raises
        ------
        chrepair.errors.MeshError
            The file is not a chrepair manifest (named in the message).
        """
        path = Path(outroot) / MANIFEST
        if not path.exists():
            return cls(outroot)
        try:
            data = json.loads(path.read_text())
        except (OSError, ValueError) as exc:
            raise MeshError(path, f"unreadable batch manifest ({exc}); move it away to start the batch afresh") from None
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise MeshError(path, f"not a chrepair batch manifest (format {data.get('format') if isinstance(data, dict) else None!r}, expected {FORMAT!r})")
        return cls(outroot, data.get("objects", {}))

    def is_done(self, name, input_hash, options_hash, retry_failed=False):
        """Whether the object's recorded result stands for these inputs and options."""
        rec = self.objects.get(name)
        if rec is None or rec.get("input_hash") != input_hash or rec.get("options_hash") != options_hash:
            return False
        if rec.get("state") == "failed":
            return not retry_failed
        if rec.get("state") not in FINISHED:
            return False
        return (self.path.parent / name / "report.json").exists()

    def record(self, name, status):
        self.objects[name] = status
        self.save()

    def save(self):
        from .. import __version__

        data = {"format": FORMAT, "chrepair": __version__, "objects": dict(sorted(self.objects.items()))}
        write_text_atomic(self.path, json.dumps(data, indent=1, sort_keys=False) + "\n")
