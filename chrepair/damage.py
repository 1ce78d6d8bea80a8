"""Simulated damage: remove a known share of a mesh's surface.

Used by the tests and benchmarks to make partial meshes with a known ground
truth, as in the paper's Fig. 5: a boolean cut (manifold3d) keeps a closed
mesh watertight; open meshes lose the faces inside the removed region.
"""
import numpy as np

from . import backends as _backends
from . import mesh as _mesh


def tilted(normal, degrees, seed=None):
    """A unit direction ``degrees`` away from ``normal``.

    The tilt is towards a fixed perpendicular (``seed=None``) or a random one
    drawn with ``seed``.
    """
    n = np.asarray(normal, float)
    if seed is None:
        other = [0.0, 1.0, 0.0] if abs(n[1]) < 0.9 else [1.0, 0.0, 0.0]
    else:
        other = np.random.default_rng(seed).normal(size=3)
    perp = np.cross(n, other)
    perp /= np.linalg.norm(perp)
    return np.cos(np.radians(degrees)) * n + np.sin(np.radians(degrees)) * perp


def halfspace_region(V, F, normal, share, samples=40000, seed=1):
    """The half-space ``normal . x > c`` holding ``share`` of the surface area.

    Returns
    -------
    normal : (3,) float
        Unit normal (the removed side).
    c : float
    """
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    P, _, _ = _mesh.sample_surface(V, F, samples, seed)
    proj = P @ n
    c = float(np.quantile(proj, 1.0 - share))
    return n, c


def sphere_region(V, F, center, share, samples=40000, seed=1):
    """Radius of the ball around ``center`` holding ``share`` of the surface area."""
    P, _, _ = _mesh.sample_surface(V, F, samples, seed)
    dist = np.linalg.norm(P - np.asarray(center, float), axis=1)
    return float(np.quantile(dist, share))


def cut_halfspace(V, F, normal, share):
    """Remove ``share`` of the surface on the side ``normal`` points to.

    Closed meshes are cut with a boolean (the cut is capped, the result stays
    watertight); open meshes lose the faces whose centroid is removed.

    Returns
    -------
    V, F : arrays
        The damaged mesh.
    region : dict
        ``{"type": "halfspace", "normal": [...], "offset": c}`` (removed where
        ``normal . x > offset``).
    """
    n, c = halfspace_region(V, F, normal, share)
    region = {"type": "halfspace", "normal": n.tolist(), "offset": c}
    if share <= 0:
        return V, F, region
    try:
        m = _backends.to_manifold(V, F)
    except ValueError:
        keep = (V[F].mean(axis=1) @ n) <= c
        return (*_mesh.clean(V, F[keep]), region)
    out = m.trim_by_plane((-n).tolist(), -c)
    return (*_backends.from_manifold(out), region)


def cut_spheres(V, F, centers, shares):
    """Remove balls around ``centers``, each holding its ``shares`` of the surface."""
    import manifold3d

    regions = []
    balls = []
    for center, share in zip(centers, shares):
        r = sphere_region(V, F, center, share)
        regions.append({"type": "sphere", "center": np.asarray(center, float).tolist(), "radius": r})
        balls.append((np.asarray(center, float), r))
    try:
        m = _backends.to_manifold(V, F)
    except ValueError:
        keep = np.ones(len(F), bool)
        cen = V[F].mean(axis=1)
        for c, r in balls:
            keep &= np.linalg.norm(cen - c, axis=1) > r
        return (*_mesh.clean(V, F[keep]), regions)
    for c, r in balls:
        ball = manifold3d.Manifold.sphere(r, 96).translate(c.tolist())
        m = m - ball
    return (*_backends.from_manifold(m), regions)


def removed_share(V, F, regions, samples=40000, seed=2):
    """Share of the surface of ``(V, F)`` inside the removed regions."""
    P, _, _ = _mesh.sample_surface(V, F, samples, seed)
    inside = np.zeros(len(P), bool)
    for reg in regions:
        if reg["type"] == "halfspace":
            inside |= P @ np.asarray(reg["normal"]) > reg["offset"]
        else:
            inside |= np.linalg.norm(P - np.asarray(reg["center"]), axis=1) < reg["radius"]
    return float(inside.mean())
