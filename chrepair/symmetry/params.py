"""The detector's parameters: what a user tunes, and the variants the benchmarks compare.

:class:`DetectorParams` holds the paper's parameters (Section 6), the size of
the proxy and of the registration, and the selection rule's tolerances.
:class:`Ablation` holds the switches between the measured variants of each
step beyond the paper (``docs/algorithm.md``); its defaults are the variant
the benchmarks found best, and a user has no reason to change them.

Lengths are in units of the bounding-box diagonal; ``H`` is divided by its
maximum so that ``beta`` and ``rho`` are fractions of the feature's range.
"""
import dataclasses
import math

SCORES = ("consistency", "overlap")
SCORE_WEIGHTINGS = ("tukey", "count")
CAP_MODES = ("mixed", "off", "score", "all")


@dataclasses.dataclass(frozen=True)
class Ablation:
    """Variants of the detector's steps, for benchmarks (defaults: the measured best).

    Attributes
    ----------
    weights : {"mirror", "paper"}
        Vote weights of Eq. 9.  ``"paper"``: as printed (sign of the
        exponent of ``w_n`` fixed), ``w_d = exp(-dd^2)``,
        ``w_n = exp(-(|cos| - 1)^2)``, ``w_s = exp(-dH^2)``.  ``"mirror"``:
        ``w_d`` and ``w_n`` measure the offset of ``r`` from the reflection of
        ``q`` along and across the plane normal in units of the sample
        spacing, and pairs farther apart than ``mirror_radius`` spacings are
        rejected: the paper's weights are nearly 1 for every pair that passes
        the tests, so they favour planes that merely split the object into
        two large halves (``docs/algorithm.md`` §4).
    mirror_radius : float
        Rejection radius of the ``"mirror"`` weights, in sample spacings.
    orientation_test : {"angle", "paper"}
        ``"angle"`` rejects a pair whose segment makes an angle larger than
        ``alpha`` with the plane normal; ``"paper"`` applies the printed test
        ``1 - |cos| > alpha`` literally (an angle compared with a cosine).
    screen_stride : int
        Every vote is first estimated on samples thinned to one per grid
        cell ``screen_stride`` spacings wide (the spacing scaled to match);
        1 votes every candidate exactly.
    screen_radius : float
        Rejection radius of the screening estimate's ``"mirror"`` weights, in
        (thinned) sample spacings: pairs beyond 2 spacings carry at most
        ``e^-4`` each and about 2 % of a vote, and a smaller ball holds
        fewer pairs to test.
    screen_keep : int
        The ``screen_keep`` best estimates ...
    screen_ratio : float
        ... and all within ``screen_ratio`` of the best are then voted exactly.
    rescore : int
        Screen a pool of candidates (the ``rescore_pool`` heaviest distinct
        keypoint candidates, the ``pair_candidates`` and the ``multistart``
        planes) by their mirror score, refine the best ``rescore`` and apply
        the selection rule to the refined planes' score.  0: the paper's
        order, the rule on the votes, then refinement.
    rescore_pool : int
        Keypoint candidates in the screened pool.
    pair_candidates : int
        Candidates voted by pairs of samples whose normals mirror each other
        (a Hough grid, :func:`chrepair.symmetry.candidates.pair_candidate_planes`),
        added to the pool.  0: keypoint candidates only, as in the paper.
    pair_normal_angle : float
        Largest angle (degrees) between a sample's mirrored normal and its
        partner's normal for the pair to vote.
    multistart : int
        With ``rescore``: this many planes through the samples' centroid,
        directions spread over a hemisphere, are coarsely registered and join
        the pool, so a symmetry no voted candidate comes near can be found.
    multistart_iterations : int
        Registration iterations of each multi-start plane.
    multistart_offsets : int
        Offsets searched for each multi-start direction: besides the plane
        through the centroid, one starts at the offset that maps most surface
        onto itself.  0 or 1: through the centroid only.
    screen_refine : int
        When positive, each pooled plane is first registered coarsely (this
        many iterations on a quarter of the samples) and screened by the
        score of that coarse plane, from which the full refinement starts.
    score : {"consistency", "overlap"}
        The mirror score (:meth:`chrepair.symmetry.registration.MirrorRegistration.score`).
    score_power : float
        Exponent of the checkable share in the consistency score.
    score_weighting : {"tukey", "count"}
        How much a matched sample counts in the score: Tukey's biweight of
        its reflection's distance to the matched sample's tangent plane (a
        true symmetry maps the surface closely, a wrong plane loosely), or 1.
    score_inlier_distance : float
        A sample is matched when its reflection lands within this distance
        of a sample with agreeing normal; also the biweight's scale.
    break_air_distance : float
        In the checked agreement (``SymmetryPlane.checked_agreement``, which
        the verdict weighs), an unmatched reflection farther than this
        outside the solid is in the air, neither matched nor contradicted:
        where a limb or a large piece was lost, the intact side's mirror
        image floats where nothing is left to compare it with.  The break
        agreement counts it as contradicting.  ``inf``: the two are equal.
    revolution : bool
        With ``rescore``: when most of the surface is a surface of
        revolution, only the other samples (handles, spouts) are scored,
        since every plane through the axis maps the rotational part onto
        itself.
    revolution_share : float
        Share of the samples that rotations about the fitted axis must map
        onto the surface for the object to count as a body of revolution.
    ignore_caps : {"mixed", "off", "score", "all"}
        With ``rescore``: samples on large planar or spherical regions (a
        cut's cap, a sawn face, a dome: every plane perpendicular to a flat
        face maps it onto itself, every plane through a sphere's centre the
        sphere) are set aside.  ``"mixed"``: flat ones out of the
        registration, spherical ones not scored, rough fracture faces
        (``chrepair.breaks.fracture_regions``) neither; ``"score"``: none
        scored; ``"all"``: all out; ``"off"``: used like any surface.
    cap_max_share : float
        Caps are set aside only while they hold at most this share of the
        samples (a box or a machined part is mostly flat: its faces are the
        evidence).
    refine : bool
        Refine the selected planes by robust mirror registration.
    refine_iterations : int
        Gauss-Newton iterations of the refinement of a voted plane.
    polish_iterations : int
        Iterations of the refinement of a plane that a coarse registration
        (``screen_refine``, ``multistart``) produced: it starts near its optimum.
    refine_scale_start : float
        Tukey scale of the first refinement iteration; it shrinks
        geometrically to ``REFINE_SCALE_END``, so a wider start widens the basin.
    narrow_scale_start : float
        With ``screen_refine``: each voted candidate (keypoint and sample
        pair) is also registered from this narrower Tukey scale, coarse
        screening and polish alike, and joins the pool beside its wide
        registration.  On a heavily damaged mesh the wide scale's optimum
        is pulled off the symmetry by what is missing on one side; the
        narrow one keeps a nearby candidate in the symmetry's own basin.
        0: off.
    curvature_rings : int
        Rings of the normal-cycle averaging region.
    """

    weights: str = "mirror"
    mirror_radius: float = 3.0
    orientation_test: str = "angle"
    screen_stride: int = 2
    screen_radius: float = 2.0
    screen_keep: int = 64
    screen_ratio: float = 0.5
    rescore: int = 8
    rescore_pool: int = 16
    pair_candidates: int = 16
    pair_normal_angle: float = 20.0
    multistart: int = 30
    multistart_iterations: int = 12
    multistart_offsets: int = 21
    screen_refine: int = 20
    score: str = "consistency"
    score_power: float = 0.5
    score_weighting: str = "tukey"
    score_inlier_distance: float = 0.015
    break_air_distance: float = 0.075
    revolution: bool = True
    revolution_share: float = 0.4
    ignore_caps: str = "mixed"
    cap_max_share: float = 0.5
    refine: bool = True
    refine_iterations: int = 30
    polish_iterations: int = 20
    refine_scale_start: float = 0.1
    narrow_scale_start: float = 0.03
    curvature_rings: int = 1

    def __post_init__(self):
        _one_of(self, "weights", ("mirror", "paper"))
        _one_of(self, "orientation_test", ("angle", "paper"))
        _one_of(self, "ignore_caps", CAP_MODES)
        _one_of(self, "score", SCORES)
        _one_of(self, "score_weighting", SCORE_WEIGHTINGS)
        for name in ("score_inlier_distance", "refine_scale_start", "mirror_radius", "screen_radius", "break_air_distance"):
            if not getattr(self, name) > 0:
                raise ValueError(f"Ablation: {name} must be positive, got {getattr(self, name)!r}")
        if self.narrow_scale_start < 0:
            raise ValueError(f"Ablation: narrow_scale_start must not be negative, got {self.narrow_scale_start!r}")
        for name in ("screen_stride",):
            if getattr(self, name) < 1:
                raise ValueError(f"Ablation: {name} must be at least 1, got {getattr(self, name)!r}")
        for name in ("rescore", "rescore_pool", "pair_candidates", "screen_refine", "multistart",
                     "multistart_iterations", "multistart_offsets", "polish_iterations", "refine_iterations", "screen_keep", "curvature_rings"):
            if getattr(self, name) < 0:
                raise ValueError(f"Ablation: {name} must not be negative, got {getattr(self, name)!r}")
        for name in ("revolution_share", "cap_max_share", "screen_ratio"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"Ablation: {name} must be between 0 and 1, got {getattr(self, name)!r}")


@dataclasses.dataclass(frozen=True)
class DetectorParams:
    """Parameters of the detector (defaults: the paper's Section 6 values where it gives them).

    Attributes
    ----------
    n_eigen : int
        Eigenpairs of the Laplace-Beltrami operator (paper: 300).
    t_factor : float
        Diffusion time as a fraction of the surface area (paper: 0.01).
    keypoint_rings : int
        Neighbourhood of the local-maximum test (paper: 2-ring).
    beta : float
        Maximum ``|H_i - H_j|`` of a generating pair (the paper names beta
        but gives no value).
    theta : float
        Coherence on plane distance (paper: 0.1 x diagonal).
    alpha : float
        Orientation to plane, radians (paper: pi/18).
    rho : float
        Geometric similarity threshold on ``H`` (paper: 0.4).
    delta : float
        Mean-curvature threshold of voting samples (paper: 0.01).
    proxy_vertices : int
        Meshes with more vertices run the spectral step and the voting on a
        quadric-decimated proxy of about this many vertices.
    refine_samples : int
        Surface samples of the mirror registration and score.
    all_ratio : float
        The ``all`` rule keeps planes scoring ``>= all_ratio x`` the best.
    merge_angle : float
        Planes closer than this angle (degrees) ...
    merge_offset : float
        ... and this offset (diagonals) are one plane.
    max_refine_angle : float
        A refinement that turns the plane by more than this (degrees) or
        moves it by more than ``max_refine_offset`` diagonals is rejected
        and the voted plane is kept.
    max_refine_offset : float
    ablation : Ablation
        The variant of each step beyond the paper (benchmarks only).

    Example
    -------
    >>> DetectorParams(proxy_vertices=2000).ablation.rescore
    8
    >>> DetectorParams(beta=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: DetectorParams: beta must be positive, got -1.0
    """

    n_eigen: int = 300
    t_factor: float = 0.01
    keypoint_rings: int = 2
    beta: float = 0.05
    theta: float = 0.1
    alpha: float = math.pi / 18
    rho: float = 0.4
    delta: float = 0.01
    proxy_vertices: int = 4000
    refine_samples: int = 8000
    all_ratio: float = 0.8
    merge_angle: float = 5.0
    merge_offset: float = 0.02
    max_refine_angle: float = 15.0
    max_refine_offset: float = 0.05
    ablation: Ablation = dataclasses.field(default_factory=Ablation)

    def __post_init__(self):
        if not isinstance(self.ablation, Ablation):
            raise ValueError(f"DetectorParams: ablation must be an Ablation, got {type(self.ablation).__name__}")
        for name in ("n_eigen", "proxy_vertices", "refine_samples", "keypoint_rings"):
            if getattr(self, name) < 1:
                raise ValueError(f"DetectorParams: {name} must be positive, got {getattr(self, name)!r}")
        for name in ("t_factor", "beta", "theta", "alpha", "rho", "merge_angle", "merge_offset", "max_refine_angle", "max_refine_offset"):
            if not getattr(self, name) > 0:
                raise ValueError(f"DetectorParams: {name} must be positive, got {getattr(self, name)!r}")
        if not 0.0 < self.all_ratio <= 1.0:
            raise ValueError(f"DetectorParams: all_ratio must be in (0, 1], got {self.all_ratio!r}")


def _one_of(obj, name, allowed):
    value = getattr(obj, name)
    if value not in allowed:
        raise ValueError(f"{type(obj).__name__}: {name} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
