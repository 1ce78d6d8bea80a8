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
def folded_slab():
    """A 2 x 2 x 0.2 slab whose top (z = 0.1) is pushed down to z = -0.12 within 0.08 of its centre,
    through the bottom (z = -0.1): a fold, as a scan's thin part (a lip) crosses itself; with a
    scanner's hole in the top far from it (centre (0.7, 0), radius 0.1).  ``(V, F)``."""
    import numpy as np
    import trimesh

    from chrepair import mesh as M

    box = trimesh.creation.box([2.0, 2.0, 0.2])
    V, F = M.weld(*trimesh.remesh.subdivide_to_size(box.vertices, box.faces, 0.04))
    V = V.copy()
    V[np.isclose(V[:, 2], 0.1) & (np.hypot(V[:, 0], V[:, 1]) < 0.08), 2] = -0.12
    C = V[F].mean(axis=1)
    return V, F[~((np.hypot(C[:, 0] - 0.7, C[:, 1]) < 0.1) & np.isclose(C[:, 2], 0.1))]


@pytest.fixture(scope="session")
def sample_run(tmp_path_factory):
    """The bundled sample repaired by the API: its output folder and report."""
    from chrepair.repair import repair

    out = tmp_path_factory.mktemp("sample")
    report = repair([REPO / "samples" / "spot-fragments"], out)
    return out, report
