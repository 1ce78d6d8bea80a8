"""Steps 5-6 of the detector: which candidates are refined, their refinement, and the selection rule.

Two orders are implemented (``Ablation.rescore``):

- the paper's: the rule (``best``, or ``all`` >= ``all_ratio`` x max) on the
  votes, then each selected plane refined;
- re-scored (default): a pool of keypoint, sample-pair and multi-start
  candidates is screened by the mirror score of coarsely registered planes,
  the best ``rescore`` distinct ones are refined, and the rule is applied to
  their mirror score (``docs/algorithm.md`` §5).
"""
import dataclasses

import numpy as np

from .. import mesh as _mesh
from ..planes import merge_planes, plane_angle_deg, plane_offset_error
from .candidates import MULTI_START, multistart_planes
from .caps import cap_masks
from .helper import Helper
from .registration import MirrorRegistration
from .result import NoSymmetry
from .revolution import body_of_revolution
from .voting import plane_support, vote

#: The multi-start planes are registered on every 8th sample, the coarse
#: screening on every 4th: both only need to reach a basin, the polish follows.
MULTISTART_SAMPLE_STRIDE = 8
SCREEN_SAMPLE_STRIDE = 4
#: A refined plane farther than this (degrees) from the best is another
#: symmetry, not a variant of it: its score is reported as the rival's.
RIVAL_ANGLE = 20.0


@dataclasses.dataclass
class Scorer:
    """The mirror registration of the surface samples and the score the selection ranks by.

    Attributes
    ----------
    registration : MirrorRegistration
        Over the samples the registration uses (flat caps left out).
    rows : (r,) int or None
        The samples the score reflects (``None``: all of them).
    """

    registration: MirrorRegistration
    rows: object
    ablation: object

    def __call__(self, n, d):
        ab = self.ablation
        return self.registration.score(n, d, ab.score, ab.score_inlier_distance, ab.score_power, ab.score_weighting, rows=self.rows)

    def buried(self, n, d, surface):
        """``(buried share, deep buried share)``: :meth:`MirrorRegistration.buried_shares` of the samples the score
        reflects, matched as the score matches."""
        return self.registration.buried_shares(n, d, surface, inlier_distance=self.ablation.score_inlier_distance, rows=self.rows)

    def break_agreements(self, n, d, surface, breaks):
        """:meth:`MirrorRegistration.break_agreements` (break agreement, checked agreement) of the samples the score reflects, matched as the score matches."""
        return self.registration.break_agreements(n, d, surface, breaks, inlier_distance=self.ablation.score_inlier_distance, rows=self.rows,
                                                  air=self.ablation.break_air_distance)


def build_scorer(Vn, Fn, extreme, params, stats, frame, invented=None):
    """Sample the surface, set caps and the rotational part aside, and build the :class:`Scorer`.

    Parameters
    ----------
    Vn, Fn : arrays
        The normalised mesh.
    extreme : (h, 3) float
        Its hull vertices (for the consistency score).
    frame : ((3,) float, float)
        Centre and scale of the normalised frame (for the reported axis).
    invented : (m,) bool, optional
        Faces that are not data (a reconstruction's bridge over a hole):
        their samples are neither registered nor scored.
    """
    ab = params.ablation
    geometry = _mesh.face_normals_and_areas(Vn, Fn)
    P, Np, sample_face = _mesh.sample_surface(Vn, Fn, params.refine_samples, seed=0, face_geometry=geometry)
    if ab.rescore > 0:
        registered, scored = cap_masks(Vn, Fn, sample_face, ab, stats, face_geometry=geometry)
    else:
        registered, scored = np.ones(len(P), bool), np.ones(len(P), bool)
    if invented is not None:
        real = ~np.asarray(invented, bool)[sample_face]
        stats["invented_share"] = float(1.0 - real.mean())
        registered, scored = registered & real, scored & real
    registration = MirrorRegistration(P[registered], Np[registered], hull_points=extreme)
    rows = None
    if ab.rescore > 0 and ab.revolution:
        # the axis is fitted to all samples, caps included (a pot's base is rotational)
        revolution = body_of_revolution(registration if registered.all() else MirrorRegistration(P, Np), ab.revolution_share)
        stats["revolution_share"] = revolution["share"]
        if revolution["decisive"] is not None:
            center, scale = frame
            stats["revolution_axis"] = {"direction": revolution["direction"].tolist(), "point": (revolution["point"] * scale + center).tolist()}
            decisive = np.zeros(len(registered), bool)
            decisive[revolution["decisive"]] = True
            rows = np.flatnonzero(decisive[registered])
    scored = scored[registered]
    if ab.rescore > 0 and not scored.all():
        base = np.arange(len(registration.P)) if rows is None else rows
        rows = base[scored[base]]
    return Scorer(registration, rows, ab)


def prepare_scorer(Vn, Fn, extreme, params, frame, invented=None):
    """:func:`build_scorer` and the multi-start planes registered on its samples: what needs no spectrum.

    Returns
    -------
    scorer : Scorer
    stats : dict
        What :func:`build_scorer` reports.
    multistart : ((s, 3) float, (s,) float)
        The multi-start planes (none without re-scoring).
    """
    stats = {}
    scorer = build_scorer(Vn, Fn, extreme, params, stats, frame, invented)
    ab = params.ablation
    found_n, found_d = np.zeros((0, 3)), np.zeros(0)
    if ab.rescore > 0 and ab.multistart > 0:
        P, Np = scorer.registration.P, scorer.registration.N
        coarse = MirrorRegistration(P[::MULTISTART_SAMPLE_STRIDE], Np[::MULTISTART_SAMPLE_STRIDE])
        found_n, found_d = multistart_planes(coarse, P.mean(axis=0), ab.multistart, ab.multistart_iterations, ab.refine_scale_start, ab.multistart_offsets)
    return scorer, stats, (found_n, found_d)


def rescored_pool(cand, scorer, params, helper=None, multistart=None):
    """The candidates to refine, re-scored order, and the coarse planes each starts from.

    The pool is the ``rescore_pool`` heaviest distinct keypoint candidates,
    the sample-pair candidates and (appended to ``cand``) the multi-start
    planes ``multistart`` (from :func:`prepare_scorer`).  When it holds more than ``rescore``, each is registered coarsely
    and screened by the score of its coarse plane; with
    ``narrow_scale_start``, each voted candidate is registered a second time
    from that narrower Tukey scale, as a copy appended to ``cand``.
    Near-duplicates are merged, and the ``rescore`` best remain.

    Returns
    -------
    pool : (p,) int
        Indices into ``cand``.
    starts : dict
        Candidate index -> ``(n, d)`` its refinement starts from (a coarse
        registration's result); the others start from their voted plane.
    scales : dict
        Candidate index -> the first Tukey scale of its registrations, for
        the narrow copies; the others use ``refine_scale_start``.
    """
    helper = helper or Helper(1)
    ab = params.ablation
    registration = scorer.registration
    n_kp = cand.n_keypoint
    kp_voted = np.flatnonzero(cand.weights[:n_kp] > 0)
    keep, _ = merge_planes(cand.normals[kp_voted], cand.offsets[kp_voted], cand.weights[kp_voted], params.merge_angle, params.merge_offset)
    pool = np.concatenate([kp_voted[keep][: ab.rescore_pool], np.arange(n_kp, len(cand.normals))]).astype(int)
    starts = {}
    if multistart is not None and len(multistart[0]):
        found_n, found_d = multistart
        supports = [plane_support(cand.extreme_points, n, d) for n, d in zip(found_n, found_d)]
        added = cand.extend(found_n, found_d, np.zeros(len(found_n)), supports, MULTI_START)
        for c in added:
            starts[c] = (cand.normals[c], cand.offsets[c])
        pool = np.concatenate([pool, added])
    scales = {}
    if len(pool) <= ab.rescore:
        return pool, starts, scales
    coarse = None
    if ab.screen_refine > 0:
        coarse = MirrorRegistration(registration.P[::SCREEN_SAMPLE_STRIDE], registration.N[::SCREEN_SAMPLE_STRIDE])
        if ab.narrow_scale_start > 0:
            voted = [c for c in pool if c not in starts]
            narrow = cand.copy_rows(voted)
            scales = dict.fromkeys(narrow.tolist(), ab.narrow_scale_start)
            pool = np.concatenate([pool, narrow])
    items = [(starts.get(c, (cand.normals[c], cand.offsets[c])), c in starts, scales.get(c, ab.refine_scale_start)) for c in pool]
    screened = helper.map(screened_start, items, coarse, scorer, ab)
    planes = [plane for plane, _ in screened]
    if coarse is not None:
        starts.update(zip(pool.tolist(), planes))
    screen = np.array([score for _, score in screened])
    if starts:
        # coarse registration makes candidates converge onto one another:
        # keep the best of each group, so the refined ones differ
        distinct, _ = merge_planes(np.array([n for n, _ in planes]), np.array([d for _, d in planes]), screen, params.merge_angle, params.merge_offset)
        pool, screen = pool[distinct], screen[distinct]
    return pool[np.argsort(-screen, kind="stable")[: ab.rescore]], starts, scales


def screened_start(item, coarse, scorer, ablation):
    """The plane a pooled candidate's refinement starts from, and its score.

    ``item`` is ``((n, d), registered, scale_start)``: a plane not yet
    registered is registered on ``coarse`` first (``screen_refine``
    iterations from that Tukey scale) when ``coarse`` is given.
    """
    (n, d), registered, scale_start = item
    if coarse is not None and not registered:
        n, d = coarse.refine(n, d, ablation.screen_refine, scale_start=scale_start)
    return (n, d), scorer(n, d)


def paper_pool(cand, rule, params):
    """The paper's order: the rule applied to the votes, near-duplicates merged."""
    weights = cand.weights
    wmax = weights.max()
    pool = np.flatnonzero(weights >= params.all_ratio * wmax) if rule == "all" else np.array([np.argmax(weights)])
    keep, _ = merge_planes(cand.normals[pool], cand.offsets[pool], weights[pool], params.merge_angle, params.merge_offset)
    return pool[keep]


def refine_plane(registration, n0, d0, params, registered=False, scale_start=None):
    """Refined plane, or the starting one when refinement is off, diverges or does not help.

    ``registered``: ``(n0, d0)`` comes from a coarse registration already, so
    the refinement takes ``polish_iterations`` instead of ``refine_iterations``.
    ``scale_start``: the first Tukey scale (default ``refine_scale_start``).
    A refinement is accepted when it stays within ``max_refine_angle`` and
    ``max_refine_offset`` of the start and maps at least as much surface onto
    the surface (the mean error alone grows on partial meshes).

    Returns
    -------
    n, d : (3,) float, float
        Oriented like the start.
    refined : bool
    """
    ab = params.ablation
    n1, d1, refined = n0, d0, False
    if ab.refine:
        iterations = ab.polish_iterations if registered else ab.refine_iterations
        n_r, d_r = registration.refine(n0, d0, iterations, scale_start=ab.refine_scale_start if scale_start is None else scale_start)
        moved = plane_offset_error(n_r, d_r, n0, d0, np.zeros(3))
        if plane_angle_deg(n_r, n0) <= params.max_refine_angle and moved <= params.max_refine_offset:
            if registration.overlap(n_r, d_r) >= registration.overlap(n0, d0):
                n1, d1, refined = n_r, d_r, True
    if np.dot(n1, n0) < 0:
        n1, d1 = -n1, -d1  # keep the voted orientation (i < j)
    return n1, d1, refined


def refined_candidate(item, scorer, samples, extreme, params):
    """One pooled candidate refined and measured: the dict :func:`select_planes` lists.

    ``item`` is ``(c, n0, d0, registered, voted_weight, scale_start)``.
    """
    c, n0, d0, registered, voted_weight, scale_start = item
    registration = scorer.registration
    rescore = params.ablation.rescore > 0
    n1, d1, refined = refine_plane(registration, n0, d0, params, registered=registered, scale_start=scale_start)
    err, overlap = registration.mirror_error(n1, d1)
    weight = vote(samples, extreme, n1, d1, params)[0] if rescore else voted_weight
    score = scorer(n1, d1) if rescore else weight
    return {"c": c, "n": n1, "d": d1, "refined": refined, "weight": float(weight), "score": float(score), "error": err, "overlap": overlap}


def select_planes(cand, samples, scorer, rule, params, helper=None, multistart=None):
    """Refine the pooled candidates and apply the selection rule.

    ``helper`` (a :class:`~.helper.Helper`) splits the coarse registrations
    and the refinements between two processes; ``multistart``: the planes
    of :func:`prepare_scorer`.

    Returns
    -------
    list of dict
        Per selected plane (best score first): candidate index ``c``, refined
        ``n``, ``d``, ``refined``, ``weight`` (vote), ``score``, ``error``
        and ``overlap`` (mirror error and inlier share), ``merged``; the
        first also ``rival``: ``score`` and ``angle`` of the best refined
        plane more than :data:`RIVAL_ANGLE` from it (another symmetry the
        data may support as well), or None, and ``rival_plane``: that
        plane's own dict (or None).

    Raises
    ------
    NoSymmetry
        When no refined plane scores above zero.
    """
    helper = helper or Helper(1)
    rescore = params.ablation.rescore > 0
    pool, starts, scales = rescored_pool(cand, scorer, params, helper, multistart) if rescore else (paper_pool(cand, rule, params), {}, {})
    items = [(int(c), *starts.get(c, (cand.normals[c], cand.offsets[c])), c in starts, float(cand.weights[c]), scales.get(c)) for c in pool]
    found = helper.map(refined_candidate, items, scorer, samples, cand.extreme_points, params)
    # refined planes may converge onto one another: merge, then apply the rule
    scores = np.array([f["score"] for f in found])
    keep, sizes = merge_planes(np.array([f["n"] for f in found]), np.array([f["d"] for f in found]), scores, params.merge_angle, params.merge_offset)
    found = [dict(found[k], merged=s) for k, s in zip(keep, sizes)]
    top = max(f["score"] for f in found)
    best = max(found, key=lambda f: f["score"])
    rivals = [f for f in found if plane_angle_deg(f["n"], best["n"]) > RIVAL_ANGLE]
    rival = max(rivals, key=lambda f: f["score"]) if rivals else None
    found = [f for f in found if f["score"] >= params.all_ratio * top] if rule == "all" else [best]
    found.sort(key=lambda f: -f["score"])
    if len(found) > 1:
        # a bounded object has no two parallel mirror planes (together they would be a translation):
        # of near-parallel planes only the best is a symmetry, the others are local optima beside it
        parallel, _ = merge_planes(np.array([f["n"] for f in found]), np.array([f["d"] for f in found]),
                                   np.array([f["score"] for f in found]), params.merge_angle, np.inf)
        found = [found[k] for k in sorted(parallel)]
    if top <= 0:
        raise NoSymmetry("no refined plane received a vote")
    found[0] = dict(found[0], rival=None if rival is None else {"score": float(rival["score"]), "angle": float(plane_angle_deg(rival["n"], best["n"]))},
                    rival_plane=rival)
    return found
