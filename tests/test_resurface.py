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


def test_the_deep_disagreement_grown_ring_by_ring_is_the_brute_force_one():
    # a fast path equal to the brute-force one: every cell's centre tested, then the cells connected
    # (26-neighbours) to the start through cells that pass; two balls apart by half a radius
    import trimesh
    from scipy import ndimage

    a = trimesh.creation.icosphere(3, radius=1.0)
    b = trimesh.creation.icosphere(3, radius=1.0)
    b.apply_translation([0.5, 0.0, 0.0])
    qa, qb = backends.SurfaceQueries(a.vertices, a.faces), backends.SurfaceQueries(b.vertices, b.faces)
    origin, size, depth = np.array([-1.3, -1.3, -1.3]), 0.1, 0.05
    shape = (32, 27, 27)
    start = np.zeros(shape, bool)
    start[:4, :, 13] = True  # cells at x < -0.9 in the plane z = 0
    centres = origin + (np.argwhere(np.ones(shape, bool)) + 0.5) * size
    da, db = qa.closest(centres, signed=True)[2], qb.closest(centres, signed=True)[2]
    passes = (((da < 0) != (db < 0)) & (np.minimum(np.abs(da), np.abs(db)) > depth)).reshape(shape) & ~start
    labels, _ = ndimage.label(passes, np.ones((3, 3, 3), bool))
    touching = np.unique(labels[ndimage.binary_dilation(start, np.ones((3, 3, 3), bool)) & passes])
    expected = np.isin(labels, touching[touching > 0])
    found = resurface.deep_disagreement(start, origin, size, qa, qb, depth)
    assert expected.sum() > 100 and np.array_equal(found, expected)
    # the left crescent (inside the first ball only) is reached, not the right one: the lens between them is inside both
    assert (centres[found.ravel()][:, 0] < 0.0).all()
    near = resurface.deep_disagreement(start, origin, size, qa, qb, depth, rings=1)
    assert 0 < near.sum() < found.sum() and not (near & ~found).any()
