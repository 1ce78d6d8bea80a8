import numpy as np
import pytest
import trimesh

from chrepair import mesh as M
from chrepair.spectral import eigenpairs, heat_accumulation, laplacian


def _feature(V, F, k=100):
    L, Mass = laplacian(V, F)
    evals, evecs = eigenpairs(L, Mass, k)
    t = 0.01 * M.surface_area(V, F)
    return evals, evecs, t, heat_accumulation(evals, evecs, t)


def test_eigenvectors_are_mass_orthonormal_and_first_eigenvalue_is_zero():
    s = trimesh.creation.icosphere(subdivisions=3)
    L, Mass = laplacian(s.vertices, s.faces)
    evals, evecs = eigenpairs(L, Mass, 30)
    assert abs(evals[0]) < 1e-8 * evals[-1]
    gram = evecs.T @ (Mass @ evecs)
    assert np.allclose(gram, np.eye(30), atol=1e-6)
    # the unit sphere's spectrum: l(l+1) with multiplicity 2l+1
    assert np.allclose(evals[1:4], 2.0, rtol=0.02)
    assert np.allclose(evals[4:9], 6.0, rtol=0.02)


def test_heat_accumulation_matches_the_integral_of_the_heat_kernel_signature():
    V, F = trimesh.creation.icosphere(subdivisions=2).vertices, trimesh.creation.icosphere(subdivisions=2).faces
    evals, evecs, t, H = _feature(V, F, 60)
    keep = evals > 1e-8 * evals.max()
    ts = np.linspace(0, t, 2001)
    hks = (evecs[:, keep] ** 2) @ np.exp(-np.outer(evals[keep], ts))
    integral = np.trapezoid(hks, ts, axis=1)
    assert np.allclose(H, integral, rtol=1e-5)
    # Proposition 1: each filter value is below t, so H < t * sum v^2
    assert np.all(H < t * (evecs[:, keep] ** 2).sum(axis=1))


def test_feature_is_invariant_to_scale_and_placement(mesh_path):
    from chrepair.io import load_mesh

    V, F = load_mesh(mesh_path("spot.obj"))
    _, _, _, H1 = _feature(V, F)
    _, _, _, H2 = _feature(V * 1000.0 + 5e4, F)
    assert np.allclose(H1 / H1.max(), H2 / H2.max(), atol=1e-6)


@pytest.mark.parametrize("slice_size", [5, 8, 12, 20])
def test_sliced_spectrum_equals_one_run_with_clusters_and_several_pieces(slice_size):
    # the icosphere's eigenvalues come in clusters of 2l + 1 (up to 11 here, larger
    # than most slices); two spheres give two zero eigenvalues and double every cluster
    s = trimesh.creation.icosphere(subdivisions=3)
    two = trimesh.util.concatenate([s, s.copy().apply_translation([3.0, 0, 0])])
    for V, F, k in ((s.vertices, s.faces, 60), (two.vertices, two.faces, 50)):
        L, Mass = laplacian(V, F)
        a, va = eigenpairs(L, Mass, k, slice_size=slice_size)
        b, vb = eigenpairs(L, Mass, k, slice_size=None)
        assert np.allclose(a, b, rtol=1e-8, atol=1e-8 * b.max())
        assert np.allclose(va.T @ (Mass @ va), np.eye(k), atol=1e-6)
        # H sums v^2 over whole clusters: equal unless the k-th eigenvalue splits one
        inner = a < a[-1] - 1e-6 * a[-1]
        t = 0.01 * M.surface_area(V, F)
        assert np.allclose(heat_accumulation(a[inner], va[:, inner], t), heat_accumulation(b[inner], vb[:, inner], t), rtol=1e-7, atol=1e-12)


def test_sliced_spectrum_of_a_scan_equals_one_run(mesh_path):
    from chrepair.io import load_mesh

    V, F = load_mesh(mesh_path("spot.obj"))
    L, Mass = laplacian(V, F)
    a, va = eigenpairs(L, Mass, 300)
    b, vb = eigenpairs(L, Mass, 300, slice_size=None)
    assert np.abs(a - b).max() < 1e-9 * b.max()
    t = 0.01 * M.surface_area(V, F)
    assert np.abs(heat_accumulation(a, va, t) - heat_accumulation(b, vb, t)).max() < 1e-9 * heat_accumulation(b, vb, t).max()
