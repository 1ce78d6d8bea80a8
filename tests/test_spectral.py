import numpy as np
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
