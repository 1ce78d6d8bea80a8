"""The fragments' own surface put back on a replica built on Poisson's surface (chrepair.resurface)."""
import numpy as np
import pytest

from chrepair import backends, resurface
from chrepair import mesh as M


def test_cells_made_well_composed_bound_a_solid_of_their_volume():
    rng = np.random.default_rng(1)
    for _ in range(20):
        grid = np.zeros((12, 12, 12), bool)
        grid[2:-2, 2:-2, 2:-2] = rng.random((8, 8, 8)) < rng.uniform(0.1, 0.6)
        composed = resurface.well_composed(grid)
        assert (composed >= grid).all()
        V, F = resurface.cells_boundary(composed, [0.5, -1.0, 2.0], 0.25)
        assert M.EdgeTable(F).counts() == (0, 0, 0)
        assert backends.to_manifold(V, F).volume() == pytest.approx(composed.sum() * 0.25**3, rel=1e-9)
    # two cells that share only an edge, as they are: an edge of four faces
    grid = np.zeros((4, 4, 4), bool)
    grid[1, 1, 1] = grid[2, 2, 1] = True
    assert M.EdgeTable(resurface.cells_boundary(grid, [0.0, 0.0, 0.0], 1.0)[1]).counts()[1] == 1
