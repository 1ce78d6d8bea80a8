"""Completion where data is missing, on a shape whose missing part is known exactly.

The object is a 2 x 2 x 2 box with a 1 x 1 x 1 wing on its left (x < -1);
its mirror image across x = 0 brings the wing on the right, which is missing.
"""
import manifold3d
import numpy as np
import pytest

from chrepair import backends
from chrepair import mesh as M
from chrepair.align import reflect_mesh
from chrepair.union import completion_regions, compose_replica


def _box(lo, hi):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return manifold3d.Manifold.cube((hi - lo).tolist()).translate(lo.tolist())


def _winged(wing_length):
    body = _box([-1, -1, -1], [1, 1, 1])
    wing = _box([-1 - wing_length, -0.5, -0.5], [-1, 0.5, 0.5])
    return backends.from_manifold(body + wing)


def _lengths(V):
    diag = M.bbox_diagonal(V)
    return {"tau": 0.01 * diag, "min_height": 0.03 * diag}


def test_the_missing_wing_is_one_region_and_the_replica_has_both_wings():
    O_V, O_F = _winged(1.0)
    real, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    min_area = 0.002 * M.surface_area(O_V, O_F)
    hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], min_area)
    assert len(hulls) == len(regions) == 1
    region = regions[0]
    # the wing's end and four sides (area 5), reaching 1 beyond the data
    assert region.area == pytest.approx(5.0, rel=0.05) and region.height == pytest.approx(1.0, rel=0.05)
    V, F, _, info = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], min_area)
    backends.to_manifold(V, F)
    assert M.signed_volume(V, F) == pytest.approx(10.0, rel=1e-4)  # body 8, two wings
    lo, hi = V.min(axis=0), V.max(axis=0)
    assert np.allclose(lo, [-2, -1, -1], atol=1e-6) and np.allclose(hi, [2, 1, 1], atol=1e-6)
    # the left half is the input, untouched
    left = V[:, 0] < -0.1
    _, _, d = backends.closest_on_surface(O_V, O_F, V[left], signed=False)
    assert d.max() < 1e-6


def test_a_stub_lower_than_min_height_is_asymmetry_not_missing_data():
    O_V, O_F = _winged(0.05)  # 0.05 long, min_height is 0.03 x diagonal (about 0.09)
    real, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    hulls, regions = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], 0.0)
    assert hulls == [] and regions == []
    V, F, all_regions, _ = compose_replica(O_V, O_F, [(R_V, R_F)], real, L["tau"], L["min_height"], 0.0)
    assert all_regions == [[]] and M.signed_volume(V, F) == pytest.approx(M.signed_volume(O_V, O_F), rel=1e-9)


def test_a_symmetric_object_gets_nothing_added():
    O_V, O_F = backends.from_manifold(_box([-1, -1, -1], [1, 1, 1]) + _box([-2, -0.5, -0.5], [2, 0.5, 0.5]))
    real, _, _ = M.sample_surface(O_V, O_F, 40000, seed=1)
    R_V, R_F = reflect_mesh(O_V, O_F, np.array([1.0, 0, 0]), 0.0)
    L = _lengths(O_V)
    hulls, _ = completion_regions(O_V, O_F, R_V, R_F, real, L["tau"], L["min_height"], 0.0)
    assert hulls == []
