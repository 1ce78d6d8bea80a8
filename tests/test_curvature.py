import numpy as np
import trimesh

from chrepair.curvature import principal_curvatures


def test_sphere_is_umbilic_with_curvature_one_over_radius():
    for radius in (0.5, 2.0):
        s = trimesh.creation.icosphere(subdivisions=4, radius=radius)
        k1, k2 = principal_curvatures(s.vertices, s.faces)
        assert np.allclose(k1, 1 / radius, rtol=0.02)
        assert np.allclose(k2, 1 / radius, rtol=0.02)


def test_sphere_inward_winding_flips_the_sign():
    s = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    k1, k2 = principal_curvatures(s.vertices, s.faces[:, ::-1])
    assert np.all(k1 < -0.95) and np.all(k2 < -0.95)


def test_torus_principal_curvatures_including_saddles():
    R, r = 3.0, 1.0
    t = trimesh.creation.torus(major_radius=R, minor_radius=r, major_sections=128, minor_sections=64)
    V = t.vertices
    k1, k2 = principal_curvatures(V, t.faces)
    rho = np.hypot(V[:, 0], V[:, 1])
    cos_phi = (rho - R) / r
    expected_k1 = np.full(len(V), 1 / r)
    expected_k2 = cos_phi / (R + r * cos_phi)  # negative on the inner (saddle) side
    assert np.abs(k1 - expected_k1).max() < 0.02
    assert np.abs(k2 - expected_k2).max() < 0.02
    inner = cos_phi < -0.9
    assert np.all(k2[inner] < -0.4)  # saddles are not "near zero"


def test_resolution_independence():
    # the estimate is normalised by area: two resolutions of one sphere agree
    coarse = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    fine = trimesh.creation.icosphere(subdivisions=5, radius=1.0)
    kc = np.mean(principal_curvatures(coarse.vertices, coarse.faces))
    kf = np.mean(principal_curvatures(fine.vertices, fine.faces))
    assert abs(kc - kf) < 0.02 and abs(kf - 1.0) < 0.01
