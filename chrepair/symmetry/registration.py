"""Robust mirror registration: the score and the refinement of a plane (beyond the paper).

The paper votes; it does not refine.  A voted plane has the granularity of
its keypoints, and on a partial mesh a local symmetry can out-vote the global
one, so the detector scores and refines planes by how well they map the
surface onto itself (``docs/algorithm.md`` §5, §6).
"""
import numpy as np
from scipy.spatial import Delaunay

from ..planes import in_plane_axes, reflect_points
from .nearest import NearestSamples

#: A reflected sample matches a sample whose normal agrees this well (cosine):
#: a reflection that lands on the other side of a thin part does not count.
NORMAL_AGREEMENT_COS = 0.5
#: The overlap of a plane, ``inlier_fraction`` in the results: the share of
#: reflected samples within this distance (diagonals) of a matching sample.
OVERLAP_DISTANCE = 0.01
#: The refinement's last Tukey scale (diagonals), about the sampling floor of 8000 samples.
REFINE_SCALE_END = 0.004
#: While its Tukey scale is above this multiple of the last, a refinement on at
#: least COARSE_MIN_SAMPLES samples reflects every COARSE_ROW_STRIDE-th one only.
COARSE_SCALE_FACTOR = 4.0
COARSE_ROW_STRIDE = 4
COARSE_MIN_SAMPLES = 4000
#: The refinement stops when fewer matches than this carry weight (3 unknowns).
MIN_WEIGHTED_MATCHES = 12
#: The consistency score's hull is shrunk by this much (diagonals).
HULL_MARGIN = 0.01
#: A reflected sample with no match lying deeper than this inside the solid
#: (diagonals) is buried: the mirror image runs through material that is there.
BURIED_DEPTH = 0.02
#: Deeper than this (diagonals), a reflection with no match is deeply buried: an approximate
#: symmetry's mirror image dips under the surface by its asymmetry; a wrong plane's runs through.
DEEP_BURIED_DEPTH = 0.03


class MirrorRegistration:
    """Robust mirror registration: refine a plane so the surface maps onto itself.

    Minimises the Tukey-weighted point-to-plane distance between reflected
    surface samples and their nearest samples on the surface over the plane's
    three degrees of freedom (Gauss-Newton, coarse to fine).  Reflected
    samples that land where the surface is missing get zero weight, so partial
    meshes are handled.

    Parameters
    ----------
    P : (k, 3) float
        Surface samples.
    N : (k, 3) float
        Their unit outward normals.
    hull_points : (h, 3) float, optional
        Points whose convex hull bounds the object (for the consistency
        score of :meth:`score`).
    hull_margin : float
        The hull is shrunk by about this much (the points' units).

    Example
    -------
    >>> t = np.linspace(0.0, 2.0 * np.pi, 400, endpoint=False)
    >>> P = np.stack([2.0 * np.cos(t), np.sin(t), np.zeros_like(t)], axis=1)   # an ellipse
    >>> N = np.stack([np.cos(t), 2.0 * np.sin(t), np.zeros_like(t)], axis=1)
    >>> N /= np.linalg.norm(N, axis=1)[:, None]
    >>> n, d = MirrorRegistration(P, N).refine(np.array([0.995, 0.0998, 0.0]), 0.02)
    >>> bool(abs(n[0]) > 0.99999 and abs(d) < 1e-4)
    True
    """

    def __init__(self, P, N, hull_points=None, hull_margin=HULL_MARGIN):
        self.P = np.asarray(P, float)
        self.N = np.asarray(N, float)
        self._nearest = None
        self._hull_points, self._hull_margin = hull_points, hull_margin
        self.hull = None
        if hull_points is not None:
            # the hull shrunk by about hull_margin: its points moved toward the centroid
            X = np.asarray(hull_points, float)
            c = X.mean(axis=0)
            r = np.linalg.norm(X - c, axis=1)
            shrunk = c + (X - c) * np.clip(1.0 - hull_margin / np.maximum(r, 1e-300), 0.0, 1.0)[:, None]
            try:
                # joggled: the hull points of a smooth or turned object are often cospherical, and the flat
                # simplices of an exact triangulation make point location fall back to a brute-force search
                self.hull = Delaunay(shrunk, qhull_options="QJ")
            except Exception:  # qhull's own errors on flat or degenerate input: no hull test
                self.hull = None

    def __reduce__(self):
        # pickles as its arrays: the helper process builds its own grid, tree and hull
        return MirrorRegistration, (self.P, self.N, self._hull_points, self._hull_margin)

    @property
    def nearest(self):
        """The samples' :class:`.nearest.NearestSamples`, built on first use."""
        if self._nearest is None:
            self._nearest = NearestSamples(self.P)
        return self._nearest

    @property
    def tree(self):
        """A ``cKDTree`` of the samples (the body-of-revolution test's queries), built on first use."""
        return self.nearest.tree

    def residuals(self, n, d, rows=None, bound=np.inf):
        """Reflected samples (``rows`` of them, default all), their normals, nearest-sample distances and indices.

        With a finite ``bound``, samples with no sample nearer than it get
        distance ``inf`` and index 0 (the search then stops early: faster).
        The nearest samples are those of a k-d tree query, distances equal
        bit for bit (:class:`.nearest.NearestSamples`).
        """
        P, N = (self.P, self.N) if rows is None else (self.P[rows], self.N[rows])
        return self._matches(P, N, n, d, bound)

    def _matches(self, P, N, n, d, bound):
        """:meth:`residuals` of the points ``P`` with normals ``N``; ``d`` a float or one offset per point."""
        Pr = reflect_points(P, n, d)
        Nr = reflect_points(N, n, 0.0)  # a direction: the plane through the origin
        dist, idx = self.nearest.query(Pr, bound)
        idx = np.where(idx < len(self.P), idx, 0)
        return Pr, Nr, dist, idx

    def mirror_error(self, n, d, inlier_distance=OVERLAP_DISTANCE):
        """Mean distance of reflected samples to the samples, and the inlier share.

        A sample is an inlier when its reflection lies within
        ``inlier_distance`` of a sample whose normal agrees (cos > 0.5): the
        inlier share is the part of the surface that the plane maps onto the
        surface, a global measure of the symmetry.
        """
        _, dist, _, inlier = self._inliers(n, d, inlier_distance)
        return float(dist.mean()), float(inlier.mean())

    def overlap(self, n, d, inlier_distance=OVERLAP_DISTANCE):
        """The inlier share of :meth:`mirror_error` alone (a bounded query: faster)."""
        return float(self._inliers(n, d, inlier_distance, bound=inlier_distance)[3].mean())

    def _inliers(self, n, d, inlier_distance, rows=None, bound=np.inf):
        """Reflected samples, their nearest-sample distances (``inf`` beyond ``bound``) and indices, and the inlier mask."""
        Pr, Nr, dist, idx = self.residuals(n, d, rows, bound)
        return Pr, dist, idx, (dist < inlier_distance) & (np.einsum("ij,ij->i", Nr, self.N[idx]) > NORMAL_AGREEMENT_COS)

    def score(self, n, d, kind="consistency", inlier_distance=OVERLAP_DISTANCE, power=0.5, weighting="count", rows=None):
        """Mirror score of a plane, higher is better.

        ``"overlap"``: the inlier share of :meth:`mirror_error`.
        ``"consistency"``: ``overlap / checkable**power`` (``power`` 0.5: the
        square root), where a
        sample is *checkable* when it is an inlier or its reflection lies
        inside the convex hull of ``hull_points`` (shrunk by ``hull_margin``):
        a reflection that leaves the hull lands where the surface may be
        missing, so it neither confirms nor refutes the plane.  The ratio
        alone would favour planes that shave off a small self-similar tip;
        the geometric mean with the overlap keeps the amount of evidence.
        Without ``hull_points`` it is the overlap.  ``weighting``:
        ``"count"``, each inlier counts 1 in the overlap; ``"tukey"``, it
        counts ``(1 - (r / inlier_distance)**2)**2``, ``r`` the distance of
        its reflection to the matched sample's tangent plane (0 beyond).
        With ``rows`` (indices of samples), only those samples are reflected
        and counted; they are still matched against all samples (the
        detector passes the non-rotational samples of a body of revolution
        and leaves out caps).
        """
        if kind not in ("overlap", "consistency"):
            raise ValueError(f"unknown mirror score {kind!r}: use 'overlap' or 'consistency'")
        if weighting not in ("count", "tukey"):
            raise ValueError(f"unknown score weighting {weighting!r}: use 'count' or 'tukey'")
        Pr, _, idx, inlier = self._inliers(n, d, inlier_distance, rows, bound=inlier_distance)
        if weighting == "count":
            overlap = float(inlier.mean())
        else:
            # Tukey's biweight of the distance to the matched sample's tangent
            # plane: a close match is better evidence than a loose one
            u = np.einsum("ij,ij->i", Pr - self.P[idx], self.N[idx]) / inlier_distance
            overlap = float(np.where(inlier & (np.abs(u) < 1.0), (1.0 - u**2) ** 2, 0.0).mean())
        if kind == "overlap" or self.hull is None:
            return overlap
        inside = inlier.copy()
        inside[~inlier] = self.hull.find_simplex(Pr[~inlier]) >= 0
        checkable = float(inside.mean())
        # power 0.5: the geometric mean of the overlap and of the share of
        # checkable samples that are confirmed
        return overlap / checkable**power if checkable > 0 else 0.0

    def _unmatched(self, n, d, surface, inlier_distance, rows):
        """The inlier mask of the reflected samples, the unmatched reflections, and their signed distances to ``surface``."""
        Pr, _, _, inlier = self._inliers(n, d, inlier_distance, rows, bound=inlier_distance)
        loose = Pr[~inlier]
        signed = surface.closest(loose, signed=True)[2] if len(loose) else np.zeros(0)
        return inlier, loose, signed

    def buried_share(self, n, d, surface, depth=BURIED_DEPTH, inlier_distance=OVERLAP_DISTANCE, rows=None):
        """Share of reflected samples that match no sample and lie deeper than ``depth`` inside the solid.

        Where the surface is missing, a true symmetry's mirror image lands in
        the air (or on a break); it does not run through the material that is
        there.  A wrong plane's, or a non-symmetric object's, often does.

        Parameters
        ----------
        n : (3,) float
        d : float
        surface : object
            The closed surface's signed distances: ``surface.closest(Q,
            signed=True)`` returns ``(points, face, distance)``, the distance
            negative inside (:class:`chrepair.backends.SurfaceQueries`).
        depth, inlier_distance : float
            In the samples' units.
        rows : (r,) int, optional
            The samples reflected (default all), matched against all samples.

        Example
        -------
        >>> import trimesh
        >>> from chrepair.backends import SurfaceQueries
        >>> box = trimesh.creation.box(extents=(1.0, 0.6, 0.4)).subdivide().subdivide()
        >>> P, face = trimesh.sample.sample_surface_even(box, 3000, seed=0)
        >>> reg = MirrorRegistration(P, box.face_normals[face])
        >>> surface = SurfaceQueries(box.vertices, box.faces)
        >>> reg.buried_share(np.array([1.0, 0, 0]), 0.0, surface)   # its symmetry: nothing buried
        0.0
        >>> bool(reg.buried_share(np.array([1.0, 0, 0]), -0.3, surface) > 0.05)   # a plane off the middle buries the far end's walls
        True
        """
        return self.buried_shares(n, d, surface, (depth,), inlier_distance, rows)[0]

    def buried_shares(self, n, d, surface, depths=(BURIED_DEPTH, DEEP_BURIED_DEPTH), inlier_distance=OVERLAP_DISTANCE, rows=None):
        """:meth:`buried_share` at each of ``depths``, from one query: a tuple of floats.

        Example
        -------
        >>> import trimesh
        >>> from chrepair.backends import SurfaceQueries
        >>> box = trimesh.creation.box(extents=(1.0, 0.6, 0.4)).subdivide().subdivide()
        >>> P, face = trimesh.sample.sample_surface_even(box, 3000, seed=0)
        >>> reg = MirrorRegistration(P, box.face_normals[face])
        >>> shallow, deep = reg.buried_shares(np.array([1.0, 0, 0]), -0.3, SurfaceQueries(box.vertices, box.faces), (0.02, 0.1))
        >>> bool(shallow > deep > 0.0)   # the end wall at x = 0.5 reflected to x = 0.1: up to 0.2 inside, a third of it more than 0.1
        True
        """
        inlier, _, signed = self._unmatched(n, d, surface, inlier_distance, rows)
        return tuple(float(np.count_nonzero(signed < -depth) / len(inlier)) for depth in depths)

    def break_agreements(self, n, d, surface, breaks, depth=BURIED_DEPTH, inlier_distance=OVERLAP_DISTANCE, rows=None, air=np.inf):
        """Of the reflected samples that either match or are contradicted, the share that matches, with and without the air.

        A reflected sample that matches no sample is *explained* when it
        lands outside the solid (or less than ``depth`` inside) and a break
        is as near it as any surface (within ``inlier_distance``): there the
        object ends because it was damaged, and a true symmetry's mirror
        image of the lost part lands just beyond it.  Every other unmatched
        reflection (beside real surface, buried in the solid, or out in the
        air) contradicts the plane in the first ratio, the *break
        agreement*: which of two planes the breaks explain better.  The
        second, the *checked agreement*, leaves out the reflections farther
        than ``air`` outside the solid: nothing is there to check them
        against, and where a limb or an ear was lost, the intact side's
        mirror image floats there, nearer the real surface beside it than
        the break it was attached to.  Where a large part is missing the
        score falls with the overlap; these ratios do not, while a wrong
        plane's mirror image still runs past real surface.

        Parameters
        ----------
        n : (3,) float
        d : float
        surface : object
            The closed surface's closest points and signed distances:
            ``surface.closest(Q, signed=True)`` returns ``(points, face,
            distance)`` (:class:`chrepair.backends.SurfaceQueries`).
        breaks : object
            The same queries on the surface's break faces alone (caps,
            fracture faces, bridges over holes).
        depth, inlier_distance, air : float
            In the samples' units (the detector's ``air`` is
            ``Ablation.break_air_distance``; by default nothing is in the air
            and the two ratios are equal).
        rows : (r,) int, optional
            The samples reflected (default all), matched against all samples.

        Returns
        -------
        agreement, checked : float
            ``matched / (matched + contradicted)`` each; 1.0 when nothing is either.

        Example
        -------
        >>> import trimesh
        >>> from chrepair.backends import SurfaceQueries
        >>> box = trimesh.creation.box(extents=(0.7, 0.6, 0.4)).subdivide().subdivide().subdivide()
        >>> _ = box.apply_translation([-0.15, 0, 0])   # a box from x = -0.5 to 0.5 with its end beyond 0.2 cut off
        >>> P, face = trimesh.sample.sample_surface_even(box, 4000, seed=0)
        >>> cap = np.isclose(box.triangles_center[:, 0], 0.2)   # the cut's cap is the break
        >>> reg = MirrorRegistration(P, box.face_normals[face])
        >>> surface, breaks = SurfaceQueries(box.vertices, box.faces), SurfaceQueries(box.vertices, box.faces[cap])
        >>> walls = np.flatnonzero(~cap[face])
        >>> round(reg.overlap(np.array([1.0, 0, 0]), 0.0, inlier_distance=0.05), 2)   # the far end has no mirror image
        0.42
        >>> [round(a, 2) for a in reg.break_agreements(np.array([1.0, 0, 0]), 0.0, surface, breaks, inlier_distance=0.05, rows=walls, air=0.075)]
        [0.99, 0.99]
        >>> [round(a, 2) for a in reg.break_agreements(np.array([0.8, 0.6, 0]), 0.0, surface, breaks, inlier_distance=0.05, rows=walls, air=0.075)]
        [0.51, 0.68]
        """
        inlier, loose, signed = self._unmatched(n, d, surface, inlier_distance, rows)
        matched = int(np.count_nonzero(inlier))
        if len(loose) == 0:
            return 1.0, 1.0
        _, _, to_break = breaks.closest(loose, signed=False)
        explained = (signed >= -depth) & (to_break <= np.abs(signed) + inlier_distance)
        contradicted = len(loose) - int(np.count_nonzero(explained))
        checked = contradicted - int(np.count_nonzero(~explained & (signed > air)))
        return tuple(float(matched / (matched + c)) if matched + c else 1.0 for c in (contradicted, checked))

    def _tukey(self, P, N, n, d, c):
        """Points ``P`` (normals ``N``) reflected: point-to-plane residuals to their nearest samples, Tukey weights at scale ``c``, matched normals.

        ``d`` is a float or one offset per point.
        """
        # matches at 3 c or beyond get zero weight: the query need not find them
        Pr, Nr, dist, idx = self._matches(P, N, n, d, 3 * c)
        Ny = self.N[idx]
        res = np.einsum("ij,ij->i", Pr - self.P[idx], Ny)
        normal_ok = np.einsum("ij,ij->i", Nr, Ny) > NORMAL_AGREEMENT_COS
        u = res / c
        w = np.where((np.abs(u) < 1) & normal_ok & (dist < 3 * c), (1 - u**2) ** 2, 0.0)
        return res, w, Ny

    def support(self, n, d, scale):
        """The sum of the refinement's Tukey weights at ``scale``: how much surface the plane maps onto the surface.

        Example
        -------
        >>> t = np.linspace(0.0, 2.0 * np.pi, 400, endpoint=False)
        >>> P = np.stack([2.0 * np.cos(t), np.sin(t), np.zeros_like(t)], axis=1)   # an ellipse
        >>> N = np.stack([np.cos(t), 2.0 * np.sin(t), np.zeros_like(t)], axis=1)
        >>> N /= np.linalg.norm(N, axis=1)[:, None]
        >>> reg = MirrorRegistration(P, N)
        >>> bool(reg.support(np.array([1.0, 0, 0]), 0.0, 0.02) > 399.0 > 2.0 * reg.support(np.array([1.0, 0, 0]), -0.3, 0.02))
        True
        """
        return float(self._tukey(self.P, self.N, n, d, scale)[1].sum())

    def best_offset(self, n, point, span, steps, scale):
        """Of ``steps`` offsets spread over ``point`` +- ``span`` along ``n``, the one of most :meth:`support`.

        Where a large part is missing, the centroid of what is left lies far
        off the symmetry plane, and a registration started through it
        converges to another basin; the offset is the one unknown a
        one-dimensional search finds robustly.

        Example
        -------
        >>> t = np.linspace(0.0, 2.0 * np.pi, 400, endpoint=False)
        >>> P = np.stack([2.0 * np.cos(t), np.sin(t), np.zeros_like(t)], axis=1)   # an ellipse
        >>> N = np.stack([np.cos(t), 2.0 * np.sin(t), np.zeros_like(t)], axis=1)
        >>> N /= np.linalg.norm(N, axis=1)[:, None]
        >>> round(MirrorRegistration(P, N).best_offset(np.array([1.0, 0, 0]), np.array([0.5, 0, 0]), 1.0, 21, 0.05), 6)
        0.0
        """
        n = np.asarray(n, float)
        offsets = -float(n @ point) + np.linspace(-span, span, steps)
        # every offset's reflections in one query: the same matches as one query per offset
        k = len(self.P)
        w = self._tukey(np.tile(self.P, (steps, 1)), np.tile(self.N, (steps, 1)), n, np.repeat(offsets, k), scale)[1]
        return float(offsets[int(np.argmax(w.reshape(steps, k).sum(axis=1)))])

    def refine(self, n, d, iterations=30, scale_start=0.05, scale_end=REFINE_SCALE_END):
        """Refined ``(n, d)``; lengths are in the samples' units.

        Gauss-Newton on the Tukey-weighted point-to-plane residuals of the
        reflected samples against their nearest samples, over the plane's
        three degrees of freedom (two tangent rotations of ``n`` and ``d``),
        with the Tukey scale shrinking geometrically from ``scale_start`` to
        ``scale_end``.  While the scale is above
        :data:`COARSE_SCALE_FACTOR` x ``scale_end``, a registration on at
        least :data:`COARSE_MIN_SAMPLES` samples reflects every
        :data:`COARSE_ROW_STRIDE`-th sample only (each is still matched
        against all samples): three unknowns need few rows, and the wide
        scale tolerates their spacing.  Stops early when fewer than
        :data:`MIN_WEIGHTED_MATCHES` matches carry weight or the step
        vanishes.
        """
        n = np.asarray(n, float) / np.linalg.norm(n)
        d = float(d)
        coarse_rows = np.arange(0, len(self.P), COARSE_ROW_STRIDE) if len(self.P) >= COARSE_MIN_SAMPLES else None
        for k in range(iterations):
            c = scale_start * (scale_end / scale_start) ** (k / max(iterations - 1, 1))
            rows = coarse_rows if coarse_rows is not None and c > COARSE_SCALE_FACTOR * scale_end else None
            P, N = (self.P, self.N) if rows is None else (self.P[rows], self.N[rows])
            res, w, Ny = self._tukey(P, N, n, d, c)
            if np.count_nonzero(w) < MIN_WEIGHTED_MATCHES:
                break
            t1, t2 = in_plane_axes(n)
            s = P @ n + d
            J = np.empty((len(res), 3))
            for col, t in enumerate((t1, t2)):
                dP = -2.0 * (P @ t)[:, None] * n[None, :] - 2.0 * s[:, None] * t[None, :]
                J[:, col] = np.einsum("ij,ij->i", dP, Ny)
            J[:, 2] = -2.0 * (Ny @ n)
            A = J.T @ (w[:, None] * J)
            g = J.T @ (w * res)
            try:
                step = -np.linalg.solve(A + 1e-9 * np.trace(A) * np.eye(3), g)
            except np.linalg.LinAlgError:
                break
            n = n + step[0] * t1 + step[1] * t2
            n /= np.linalg.norm(n)
            d = d + step[2]
            if np.linalg.norm(step) < 1e-7:
                break
        return n, d
