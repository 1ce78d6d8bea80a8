"""``detect_symmetry``: the detector's steps in order, in a normalised frame.

1. heat accumulation ``H`` on the Laplace-Beltrami spectrum (:mod:`.features`);
2. keypoints, the local maxima of ``H`` (:mod:`.candidates`);
3. candidate planes, bisectors of keypoint pairs with similar ``H``, and
   beyond the paper sample-pair and multi-start candidates (:mod:`.candidates`);
4. partiality-aware voting (:mod:`.voting`);
5. selection by the ``best`` or ``all`` rule, re-scored by the mirror score
   beyond the paper (:mod:`.selection`);
6. refinement by robust mirror registration (:mod:`.registration`).

All work happens in a frame with the bounding-box centre at the origin and
the diagonal 1, so results depend neither on scale nor on placement; planes
are returned in the input's coordinates.
"""
import dataclasses
import math
import time

import numpy as np
from scipy.spatial import cKDTree

from .. import backends as _backends
from .. import mesh as _mesh
from ..planes import to_input_frame, to_normalized_frame
from . import features
from .candidates import Candidates, SAMPLE_PAIR, candidate_planes, keypoints, pair_candidate_planes
from .params import DetectorParams
from .result import NoSymmetry, SymmetryPlane, SymmetryResult
from .helper import Helper
from .selection import build_scorer, prepare_scorer, select_planes
from .voting import plane_support, vote, vote_candidates

#: A mesh whose smallest principal extent is below this share of its largest is flat (a sheet).
FLAT_THICKNESS = 1e-6
#: Larger meshes are detected on a quadric decimation to this many faces: the
#: spectrum and the votes run on a 4000-vertex proxy anyway, and the 8000
#: registration samples of a 250k-face decimation lie within a few 1e-5
#: diagonals of the full surface, while the caps, hull and sampling of the
#: full mesh grew with its size (3M faces: 21-28 s of 37-43).
DETECT_MAX_FACES = 250_000


def detect_symmetry(V, F, rule="best", params=None, source="<array>", invented=None, breaks=None):
    """Detect approximate reflective symmetry planes.

    Parameters
    ----------
    V : (n, 3) float
        Vertices.
    F : (m, 3) int
        Triangles.
    rule : {"best", "all"}
        ``best``: the best plane; ``all``: every plane scoring
        ``>= params.all_ratio x`` the best.
    params : DetectorParams, optional
    source : str
        Name used in error messages.
    invented : (m,) bool, optional
        Faces that are not the object's surface (a reconstruction's bridge
        over a hole, a fragment's uncovered break face, as the repair knows
        them): the mirror registration and score leave them out, as they
        leave out a cut's cap.
    breaks : (m,) bool, optional
        Faces where the object ends because it was damaged (caps, fracture
        faces, bridges over holes: what the repair may replace).  With them,
        each plane gets its ``break_agreement`` and ``checked_agreement``
        (:meth:`.registration.MirrorRegistration.break_agreements`), and of
        the best plane and its rival, scoring within
        :data:`BREAK_TIE_SCORE` of each other, the one whose unmatched mirror
        image the breaks explain better by :data:`BREAK_TIE_MARGIN` is chosen
        (``stats["break_tie"]``).

    A mesh of more than :data:`DETECT_MAX_FACES` faces is detected on its
    quadric decimation to that many (``stats["detected_faces"]``).

    Returns
    -------
    SymmetryResult
        ``planes`` in the input's coordinates, heaviest first; when none is
        found, ``planes`` is empty and ``reason`` says why.

    Raises
    ------
    MeshError
        Invalid arrays.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(1.0, 1.6, 2.3)).subdivide().subdivide().subdivide()
    >>> planes = detect_symmetry(box.vertices, box.faces, rule="all").planes
    >>> sorted(np.round(np.abs(p.normal), 3).tolist() for p in planes), [round(abs(p.offset), 3) for p in planes]
    ([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]], [0.0, 0.0, 0.0])
    """
    if rule not in ("best", "all"):
        raise ValueError("rule must be 'best' or 'all'")
    params = params or DetectorParams()
    V, F = _mesh.validate(V, F, source)
    timings, stats = {}, {"vertices": int(len(V)), "faces": int(len(F))}
    param_dict = dataclasses.asdict(params) | {"rule": rule}
    t_start = time.perf_counter()
    invented = _checked_mask(invented, F)
    breaks = _checked_mask(breaks, F, "breaks")
    if len(F) > DETECT_MAX_FACES:
        V, F, invented, breaks = _bounded(V, F, invented, breaks)
        timings["decimation"] = time.perf_counter() - t_start
    stats["detected_faces"] = int(len(F))
    try:
        center, scale, Vn, Fn = _normalized(V, F)
        with Helper() as helper:
            extreme = features.hull_points(Vn)
            # the score's samples do not depend on the spectrum: the helper draws them meanwhile
            prepared = helper.submit(prepare_scorer, Vn, Fn, extreme, params, (center, scale), invented)
            cand, samples = _voted_candidates(Vn, Fn, extreme, params, stats, timings, helper)
            t0 = time.perf_counter()
            try:
                scorer, scorer_stats, multistart = prepared.result()
                stats.update(scorer_stats)
                found = select_planes(cand, samples, scorer, rule, params, helper, multistart)
            finally:
                timings["refinement"] = time.perf_counter() - t0
            t0 = time.perf_counter()
            surface = _solid(Vn, Fn)
            for f in found:
                f["buried"], f["deep_buried"] = scorer.buried(f["n"], f["d"], surface) if surface is not None else (float("nan"), float("nan"))
            timings["buried"] = time.perf_counter() - t0
            t0 = time.perf_counter()
            break_surface = _break_surface(Vn, Fn, breaks) if surface is not None else None
            if break_surface is not None:
                found = _break_tie(found, scorer, surface, break_surface, rule, stats)
                timings["break_agreement"] = time.perf_counter() - t0
    except NoSymmetry as exc:
        timings["total"] = time.perf_counter() - t_start
        return SymmetryResult([], str(exc), timings, stats, param_dict)
    stats["rival"] = found[0].pop("rival", None)
    found[0].pop("rival_plane", None)
    planes = _reported_planes(found, cand, samples, V, Vn, center, scale, params)
    timings["total"] = time.perf_counter() - t_start
    return SymmetryResult(planes, None, timings, stats, param_dict)


def _solid(Vn, Fn):
    """Signed distances to the mesh (:class:`chrepair.backends.SurfaceQueries`) when it is closed, else None (no inside)."""
    return _backends.SurfaceQueries(Vn, Fn) if len(_mesh.open_half_edges(Fn)) == 0 else None


#: Of the best plane and its rival (another plane more than 20 deg from it), scoring within this of
#: each other, the one whose break agreement is higher by BREAK_TIE_MARGIN is the object's symmetry.
BREAK_TIE_SCORE = 0.05
BREAK_TIE_MARGIN = 0.15


def _break_surface(Vn, Fn, breaks):
    """Closest-point queries on the break faces alone, or None without any."""
    if breaks is None or not breaks.any():
        return None
    return _backends.SurfaceQueries(Vn, Fn[breaks])


def _break_tie(found, scorer, surface, break_surface, rule, stats):
    """Each plane's break agreement, and of the best plane and a near-tied rival the one the breaks explain.

    On an object with a large part missing, a wrong plane (one through a
    body of revolution's axis, or a partial symmetry of what is left) can
    score as well as the true one, whose overlap the missing part caps.
    The true plane's unmatched mirror image lands beyond the breaks; the
    wrong one's runs past real surface.  With every plane asked for
    (``rule="all"``), the plane set aside leaves the list and the others
    follow the one chosen.
    """
    for f in found:
        f["break_agreement"], f["checked_agreement"] = scorer.break_agreements(f["n"], f["d"], surface, break_surface)
    best, rival = found[0], found[0].get("rival_plane")
    if rival is None:
        return found
    rival_agreement, rival_checked = scorer.break_agreements(rival["n"], rival["d"], surface, break_surface)
    best["rival"] = dict(best["rival"], break_agreement=rival_agreement)
    if rival["score"] < best["score"] - BREAK_TIE_SCORE or rival_agreement < best["break_agreement"] + BREAK_TIE_MARGIN:
        return found
    buried, deep_buried = scorer.buried(rival["n"], rival["d"], surface)
    chosen = dict(rival, break_agreement=rival_agreement, checked_agreement=rival_checked, buried=buried, deep_buried=deep_buried)
    chosen["rival"] = {"score": float(best["score"]), "angle": float(best["rival"]["angle"]), "break_agreement": best["break_agreement"],
                       "set_aside_by_breaks": True}
    stats["break_tie"] = {"score": float(best["score"]), "break_agreement": best["break_agreement"],
                          "chosen_score": float(rival["score"]), "chosen_break_agreement": rival_agreement, "angle": float(best["rival"]["angle"])}
    return [chosen] + ([f for f in found[1:] if f is not rival] if rule == "all" else [])


def _checked_mask(mask, F, name="invented"):
    if mask is None:
        return None
    mask = np.asarray(mask)
    if mask.shape != (len(F),) or mask.dtype != bool:
        raise ValueError(f"{name} must be a (m,) bool mask over the {len(F)} faces, got {mask.dtype} {mask.shape}")
    return mask


def plane_evidence(V, F, normal, offset, params=None, source="<array>", invented=None, breaks=None):
    """How well a given plane maps the surface onto itself, measured as the detector measures its planes.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    normal : (3,) float
        Normal of the plane ``normal . x + offset = 0`` in the input's
        coordinates (need not be unit).
    offset : float
    params : DetectorParams, optional
    invented, breaks : (m,) bool, optional
        As for :func:`detect_symmetry`.

    Returns
    -------
    dict
        ``score`` (the selection's mirror score), ``inlier_fraction`` (share
        of the surface mapped onto the surface within 1 % of the diagonal),
        ``mirror_error``, ``buried_share``, ``deep_buried_share``,
        ``break_agreement`` and ``checked_agreement``, as in
        :class:`SymmetryPlane`; all 0 (error inf, buried shares and
        agreements nan) for a flat or degenerate mesh.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(1.0, 1.6, 2.3)).subdivide().subdivide()
    >>> good = plane_evidence(box.vertices, box.faces, [1.0, 0, 0], 0.0)
    >>> bad = plane_evidence(box.vertices, box.faces, [1.0, 1.0, 0], 0.0)
    >>> good["score"] > 0.9, bad["score"] < 0.3   # random samples: even an exact symmetry maps about 80 % within 1 %
    (True, True)
    """
    return planes_evidence(V, F, [(normal, offset)], params, source, invented, breaks)[0]


def planes_evidence(V, F, planes, params=None, source="<array>", invented=None, breaks=None):
    """:func:`plane_evidence` of several planes ``[(normal, offset), ...]``, measured on one set of samples.

    The scorer (samples, caps, hull) is built once, so the planes are compared
    on equal terms and at the cost of one.

    Example
    -------
    >>> import trimesh
    >>> box = trimesh.creation.box(extents=(1.0, 1.6, 2.3)).subdivide().subdivide()
    >>> a, b = planes_evidence(box.vertices, box.faces, [([1.0, 0, 0], 0.0), ([1.0, 0.02, 0], 0.0)])
    >>> a["score"] > b["score"]
    True
    """
    params = params or DetectorParams()
    V, F = _mesh.validate(V, F, source)
    unit = []
    for normal, offset in planes:
        normal = np.asarray(normal, float)
        length = float(np.linalg.norm(normal))
        if not length > 0 or not np.isfinite(offset):
            raise ValueError(f"plane_evidence: the plane needs a non-zero normal and a finite offset, got {normal.tolist()}, {offset}")
        unit.append((normal / length, float(offset) / length))
    V, F, invented, breaks = _bounded(V, F, _checked_mask(invented, F), _checked_mask(breaks, F, "breaks"))
    try:
        center, scale, Vn, Fn = _normalized(V, F)
    except NoSymmetry:
        return [{"score": 0.0, "inlier_fraction": 0.0, "mirror_error": float("inf"), "buried_share": float("nan"), "deep_buried_share": float("nan"),
                 "break_agreement": float("nan"), "checked_agreement": float("nan")}
                for _ in unit]
    scorer = build_scorer(Vn, Fn, features.hull_points(Vn), params, {}, (center, scale), invented)
    surface = _solid(Vn, Fn)
    break_surface = _break_surface(Vn, Fn, breaks) if surface is not None else None
    out = []
    for normal, offset in unit:
        n, d = to_normalized_frame(normal, offset, center, scale)
        error, overlap = scorer.registration.mirror_error(n, d)
        buried, deep_buried = scorer.buried(n, d, surface) if surface is not None else (float("nan"), float("nan"))
        agreement, checked = scorer.break_agreements(n, d, surface, break_surface) if break_surface is not None else (float("nan"), float("nan"))
        out.append({"score": float(scorer(n, d)), "inlier_fraction": overlap, "mirror_error": error, "buried_share": buried,
                    "deep_buried_share": deep_buried, "break_agreement": agreement, "checked_agreement": checked})
    return out


def _bounded(V, F, *masks, max_faces=None):
    """``(V, F)`` quadric-decimated to ``max_faces`` (:data:`DETECT_MAX_FACES`) when larger, and each face mask carried over.

    A decimated face is marked (invented, a break) when the input face nearest its centroid is.
    """
    max_faces = DETECT_MAX_FACES if max_faces is None else max_faces
    if len(F) <= max_faces:
        return (V, F, *masks)
    Vd, Fd = _backends.decimate(V, F, 1.0 - max_faces / len(F))
    nearest = None
    carried = []
    for mask in masks:
        if mask is not None and nearest is None:
            nearest = cKDTree(V[F].mean(axis=1)).query(Vd[Fd].mean(axis=1))[1]
        carried.append(None if mask is None else mask[nearest])
    return (Vd, Fd, *carried)


def _normalized(V, F):
    """Centre, scale and the mesh in the normalised frame, wound outward (convex = positive curvature)."""
    lo, hi = V.min(axis=0), V.max(axis=0)
    center = 0.5 * (lo + hi)
    scale = float(np.linalg.norm(hi - lo))
    if scale <= 0:
        raise NoSymmetry("degenerate mesh: all vertices coincide")
    Vn = (V - center) / scale
    centered = Vn - Vn.mean(axis=0)
    sv = np.linalg.svd(centered, compute_uv=False, full_matrices=False)
    flat = float(sv[-1] / max(sv[0], 1e-300))
    if flat < FLAT_THICKNESS:
        raise NoSymmetry(f"flat mesh: it has no thickness (relative thickness {flat:.1e}), so it has no 3D features to match")
    Fn = _mesh.wound_outwards(Vn, F)
    return center, scale, Vn, Fn


def _voted_candidates(Vn, Fn, extreme, params, stats, timings, helper):
    """Steps 1-4 on the normalised mesh: the candidates with their votes, and the voting samples."""
    t0 = time.perf_counter()
    Vp, Fp = features.proxy_mesh(Vn, Fn, params.proxy_vertices)
    stats["proxy_vertices"] = int(len(Vp))
    H, stats["eigenpairs"] = features.heat_feature(Vp, Fp, params)
    timings["spectrum"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    mean_curv = features.mean_curvature(Vp, Fp, params.ablation.curvature_rings)
    kp = keypoints(H, Fp, params.keypoint_rings)
    stats["keypoints"] = int(len(kp))
    if len(kp) < 2:
        raise NoSymmetry(f"featureless surface: {len(kp)} keypoint(s) (local maxima of H), at least 2 are needed")
    normals, offsets, pairs = candidate_planes(Vp[kp], H[kp], params.beta)
    stats["candidates"] = int(len(normals))
    if len(normals) == 0:
        raise NoSymmetry(f"no keypoint pair has similar features (|dH| <= beta = {params.beta})")
    stats["voting_samples"] = int((mean_curv > params.delta).sum())
    samples = features.voting_samples(Vp, Fp, H, mean_curv, params.delta)
    timings["keypoints"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    ab = params.ablation
    pair_later = helper.submit(sample_pair_candidates, samples, extreme, params) if ab.pair_candidates > 0 else None
    weights, supports = vote_candidates(samples, extreme, normals, offsets, params, stats, helper)
    cand = Candidates(normals, offsets, weights, supports, pairs, Vp[kp], len(normals), extreme)
    if pair_later is not None:
        pn, pd, pw, ps = pair_later.result(steal=True)
        cand.extend(pn, pd, pw, ps, SAMPLE_PAIR)
        stats["pair_candidates"] = len(pn)
    timings["voting"] = time.perf_counter() - t0
    if cand.weights.max() <= 0:
        raise NoSymmetry("no candidate plane received a vote")
    return cand, samples


def sample_pair_candidates(samples, extreme, params):
    """The sample-pair candidates (:func:`.candidates.pair_candidate_planes`): normals, offsets, votes and supports.

    With re-scoring they are ranked by mirror score, so only their supports
    are computed here (the vote of a reported one is taken later).
    """
    ab = params.ablation
    pn, pd, _ = pair_candidate_planes(samples, params.beta, math.cos(math.radians(ab.pair_normal_angle)), ab.pair_candidates)
    pw, ps = np.zeros(len(pn)), np.zeros(len(pn))
    for c in range(len(pn)):
        if ab.rescore > 0:
            ps[c] = plane_support(extreme, pn[c], pd[c])
        else:
            pw[c], ps[c] = vote(samples, extreme, pn[c], pd[c], params)
    return pn, pd, pw, ps


def _reported_planes(found, cand, samples, V, Vn, center, scale, params):
    """The selected planes in the input's frame, keypoints mapped to vertices of the detected mesh, heaviest first."""
    full_tree = cKDTree(Vn)
    rescore = params.ablation.rescore > 0
    planes = []
    for f in found:
        c = f["c"]
        source = cand.source(c)
        keypoint_vertices = []
        if source == "keypoints":
            _, vid = full_tree.query(cand.keypoint_points[cand.pairs[c]])
            keypoint_vertices = V[vid].tolist()
        elif rescore:
            cand.weights[c] = vote(samples, cand.extreme_points, cand.normals[c], cand.offsets[c], params)[0]
        n_in, d_in = to_input_frame(f["n"], f["d"], center, scale)
        nv, dv = to_input_frame(cand.normals[c], cand.offsets[c], center, scale)
        planes.append(
            SymmetryPlane(
                normal=n_in.tolist(),
                offset=d_in,
                weight=f["weight"],
                support=float(cand.supports[c] * scale),
                keypoints=keypoint_vertices,
                voted_normal=nv.tolist(),
                voted_offset=dv,
                voted_weight=float(cand.weights[c]),
                refined=bool(f["refined"]),
                mirror_error=f["error"],
                inlier_fraction=f["overlap"],
                buried_share=f.get("buried", float("nan")),
                deep_buried_share=f.get("deep_buried", float("nan")),
                break_agreement=f.get("break_agreement", float("nan")),
                checked_agreement=f.get("checked_agreement", float("nan")),
                merged=int(f["merged"]),
                score=f["score"] if rescore else float("nan"),
                source=source,
            )
        )
    planes.sort(key=lambda p: -p.weight)
    return planes
