import json
import os
from pathlib import Path

import pytest

from chrepair import _threads

# the test process runs with the thread policy of chrepair's own programs
_threads.configure_process()

REPO = Path(__file__).resolve().parents[1]
SHARED = Path(os.environ.get("CHREPAIR_SHARED", REPO.parent / "shared"))
MESHES = SHARED / "data" / "meshes"


def pytest_collection_modifyitems(config, items):
    if not MESHES.is_dir():
        raise pytest.UsageError(f"shared test meshes not found at {MESHES} (set CHREPAIR_SHARED)")


@pytest.fixture(scope="session")
def reference_planes():
    return json.loads((MESHES / "planes.json").read_text())["planes"]


@pytest.fixture(scope="session")
def mesh_path():
    def get(name):
        return MESHES / name

    return get


@pytest.fixture(scope="session")
def sample_run(tmp_path_factory):
    """The bundled sample repaired by the API: its output folder and report."""
    from chrepair.repair import repair

    out = tmp_path_factory.mktemp("sample")
    report = repair([REPO / "samples" / "spot-fragments"], out)
    return out, report
