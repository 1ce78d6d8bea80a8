"""Whether a repair can be defended: the refusal rules and the verdict.

A replica is a claim about what the object looked like.  It is made only
when the evidence supports it: the plane maps enough of the surface onto
itself, closely (its mirror score and overlap), or, where a large part is
missing, its unmatched mirror image lands beyond the breaks rather than past
real surface or through the solid; the aligned mirror image lies on the
surface; the input is one object; and what the mirror image adds is attached
to the object (or is the mirror twin of a loose piece of it).
Otherwise the repair is *refused* with its reasons and writes no replica
(``--force`` overrides, and the report says so).  A replica that is made
but does not pass the print check is *repaired* but not printable.  The
thresholds and the measurements behind them are in ``docs/repair.md`` §7.

Exit codes of ``chrepair repair``: 0 repaired and printable; 3 refused (not
restorable by symmetry); 4 failed, or repaired but not printable.
"""
import dataclasses

import numpy as np

from . import mesh as _mesh

REPAIRED = "repaired"
REFUSED = "refused"
#: the verdict of ``chrepair detect`` on planes that pass the plane rules (the alignment and the union are judged by a repair)
TRUSTED = "trusted"


@dataclasses.dataclass(frozen=True)
class Thresholds:
    """Limits of the refusal rules (calibration: ``docs/repair.md`` §7).

    Attributes
    ----------
    min_score : float
        The plane's mirror score (the detector's consistency score with
        Tukey-weighted matches) must reach this: above the best planes of
        the non-symmetric meshes, cut or not (up to 0.667).
    min_overlap : float
        Share of the surface the plane maps onto the surface within 1 % of
        the diagonal (``inlier_fraction``); also what each of several
        separate components must map onto itself to be repaired together.
    min_fitness : float
        Share of the applied mirror image that the alignment maps onto the
        surface within 0.4 % of the diagonal (open3d's ``fitness``).
    min_part_share : float
        Components of the merged input holding at least this share of its
        volume are separate objects (a piece a cut detached from the rest,
        5 % of an armadillo, is not; two copies of an object, 50 % each, are);
        a loose piece under this share of the surface may get a mirror twin
        (:func:`added_parts`).
    min_rival_gap : float
        The best plane's mirror score must exceed that of any refined plane
        more than 20° from it (the detector's ``stats["rival"]``) by this much.
    min_score_unburied : float
        A plane scoring from this up to ``min_score`` passes when at most
        ``max_deep_buried`` of the scored samples' mirror image lies deeper
        than 3 % of the diagonal inside the solid (``deep_buried_share``): an
        approximate symmetry, or a large part missing, lowers the score;
        what is missing does not bury the mirror image deep in material that
        is there, and an approximate symmetry's mirror image dips under the
        surface only by the object's asymmetry.
    max_deep_buried : float
        See ``min_score_unburied``.
    min_score_broken : float
        A plane scoring from this up to ``min_score_unburied`` passes when
        its mirror image is buried for at most ``max_buried_broken`` and
        lands beyond the breaks or out in the air where it matches nothing:
        its ``checked_agreement`` is at least ``min_checked_agreement``.  A
        large part missing caps the score; it does not make the mirror image
        run past real surface or through the solid.
    max_buried_broken : float
        See ``min_score_broken``: a lower score asks for less buried.
    min_checked_agreement : float
        See ``min_score_broken``.
    min_break_agreement_gap : float
        A rival plane scoring near the best one is no rival when the best
        plane's break agreement exceeds the rival's by this much: the
        breaks explain the one plane's unmatched mirror image, not the other's.
    min_break_fitness : float
        The alignment of a plane the breaks explain (:func:`passes_as_broken`)
        passes under ``min_fitness`` when, of its mirror image that does not
        land beyond a break, at least this share lies on the surface within
        0.4 % of the diagonal (``break_fitness``,
        :func:`chrepair.align.fitness_beyond_breaks`).
    """

    min_score: float = 0.67
    min_overlap: float = 0.25
    min_fitness: float = 0.2
    min_part_share: float = 0.2
    min_rival_gap: float = 0.05
    min_score_unburied: float = 0.6
    max_deep_buried: float = 0.002
    min_score_broken: float = 0.5
    max_buried_broken: float = 0.005
    min_checked_agreement: float = 0.85
    min_break_agreement_gap: float = 0.15
    min_break_fitness: float = 0.45

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"Thresholds: {field.name} must be between 0 and 1, got {value!r}")


@dataclasses.dataclass(frozen=True)
class Reason:
    """One rule the repair fails: its name, what was measured and the limit."""

    rule: str
    message: str
    value: float = float("nan")
    limit: float = float("nan")

    def to_dict(self):
        return dataclasses.asdict(self)


def separate_objects(V, F, thresholds, planes=None, distance=None):
    """Reasons to refuse an input that holds several objects.

    Mirrored together, separate objects would be mirrored into each other.
    The components holding at least ``min_part_share`` of the volume count
    (a loose chip does not); two of them belong to one object when their
    convex hulls overlap, as the pieces of a broken or cut object do where
    they wrap around what is missing, and are separate objects when the
    components fall into groups whose hulls do not meet.

    With ``planes`` (the planes to mirror across), groups that each map
    onto themselves are not refused: a head and a body whose neck is
    missing, both halved by the plane, are mirrored each onto itself, not
    into each other.  A group maps onto itself when at least
    ``min_overlap`` of its surface, reflected, lies within ``distance`` of
    its own surface.  Without planes (none found, or not yet detected) every
    input of several groups is refused.

    Parameters
    ----------
    V : (n, 3) float
    F : (m, 3) int
    thresholds : Thresholds
    planes : list of ((3,) float, float), optional
        Unit normals and offsets ``n . x + d = 0``.
    distance : float, optional
        Default 1 % of the bounding-box diagonal.

    Example
    -------
    >>> import trimesh
    >>> a, b = trimesh.creation.box(), trimesh.creation.box().apply_translation((3, 0, 0))
    >>> two = trimesh.util.concatenate([a, b])
    >>> [r.rule for r in separate_objects(two.vertices, two.faces, Thresholds())]
    ['separate-objects']
    >>> [r.rule for r in separate_objects(two.vertices, two.faces, Thresholds(), planes=[((1.0, 0, 0), -1.5)])]   # between them
    ['separate-objects']
    >>> separate_objects(two.vertices, two.faces, Thresholds(), planes=[((0, 1.0, 0), 0.0)])   # halving both
    []
    """
    from scipy.sparse.csgraph import connected_components

    from . import backends as _backends

    V, F = np.asarray(V, float), np.asarray(F)
    labels = _mesh.component_labels(F, len(V))
    face_label = labels[F[:, 0]]
    components = np.unique(face_label)
    volumes = np.array([abs(_mesh.signed_volume(V, F[face_label == c])) for c in components])
    share = volumes / max(volumes.sum(), 1e-300)
    large = [c for c, s in zip(components, share) if s >= thresholds.min_part_share]
    if len(large) < 2:
        return []
    hulls = [_backends.manifold_hull(V[np.unique(F[face_label == c])]) for c in large]
    touching = np.eye(len(large), dtype=bool)
    for i in range(len(large)):
        for j in range(i + 1, len(large)):
            touching[i, j] = touching[j, i] = (hulls[i] ^ hulls[j]).volume() > 1e-6 * min(hulls[i].volume(), hulls[j].volume())
    groups, group_of = connected_components(touching, directed=False)
    if groups < 2:
        return []
    listed = ", ".join(f"{s:.0%}" for s in sorted(share, reverse=True)[: len(large)])
    if planes:
        distance = 0.01 * _mesh.bbox_diagonal(V) if distance is None else distance
        own = min(_self_overlap(V, F[np.isin(face_label, [c for c, g in zip(large, group_of) if g == k])], n, d, distance)
                  for k in range(groups) for n, d in planes)
        if own >= thresholds.min_overlap:
            return []
        return [Reason("separate-objects", f"the input holds {groups} separate objects (components of {listed} of the volume whose hulls do not meet), "
                       f"and the plane maps one of them onto itself for only {own:.0%} of its surface: they would be mirrored into each other: "
                       "repair each on its own", own, thresholds.min_overlap)]
    return [Reason("separate-objects", f"the input holds {groups} separate objects (components of {listed} of the volume whose hulls do not meet); "
                   "mirrored together they would be mirrored into each other: repair each on its own", groups, 1)]


def _self_overlap(V, F, normal, offset, distance):
    """Share of the area of ``(V, F)`` whose mirror image (face centroids) lies within ``distance`` of ``(V, F)``."""
    from . import backends as _backends
    from .planes import reflect_points

    n = np.asarray(normal, float)
    length = float(np.linalg.norm(n))
    _, A = _mesh.face_normals_and_areas(V, F)
    mirrored = reflect_points(V[F].mean(axis=1), n / length, float(offset) / length)
    d = _backends.closest_on_surface(V, F, mirrored, signed=False)[2]
    return float(A[d <= distance].sum() / max(A.sum(), 1e-300))


def plane_reasons(evidence, thresholds, hand_given=False, name="the best plane"):
    """Reasons to refuse a plane whose mirror agreement is too weak to trust.

    Parameters
    ----------
    evidence : dict
        ``score``, ``inlier_fraction``, and ``buried_share``,
        ``deep_buried_share`` and ``checked_agreement`` (nan or absent: not measured) of the plane,
        measured as the detector measures its planes
        (:func:`chrepair.symmetry.plane_evidence`).
    hand_given : bool
        The plane came from ``--plane``: the message says the data contradicts it.
    name : str
        What the messages call the plane (one of several asked for: "plane 2").

    Example
    -------
    >>> th = Thresholds()
    >>> plane_reasons({"score": 0.64, "inlier_fraction": 0.6, "buried_share": 0.013, "deep_buried_share": 0.0}, th)   # lower score, buried shallow only
    []
    >>> [r.message for r in plane_reasons({"score": 0.64, "inlier_fraction": 0.6, "buried_share": 0.03, "deep_buried_share": 0.01}, th)]   # doctest: +NORMALIZE_WHITESPACE
    ["the best plane's mirror agreement is too weak to trust: mirror score 0.640 < 0.67, and its mirror image lies buried deeper than
      3 % of the diagonal inside the solid for 1.0% of the surface (a score from 0.6 passes with at most 0.2%)"]
    >>> plane_reasons({"score": 0.55, "inlier_fraction": 0.35, "buried_share": 0.0, "checked_agreement": 0.95}, th)   # a large part missing
    []
    >>> [r.message for r in plane_reasons({"score": 0.55, "inlier_fraction": 0.5, "buried_share": 0.0, "checked_agreement": 0.6}, th)]   # doctest: +NORMALIZE_WHITESPACE
    ["the best plane's mirror agreement is too weak to trust: mirror score 0.550 < 0.6, and of its mirror image that lands neither beyond a
      break nor out in the air only 60% lies on the surface (a score from 0.5 passes with at least 85% and at most 0.5% buried)"]
    """
    rule = "plane-contradicted" if hand_given else "weak-mirror-agreement"
    what = "the plane given by hand is contradicted by the data" if hand_given else f"{name}'s mirror agreement is too weak to trust"
    reasons = []
    score, buried = evidence["score"], evidence.get("buried_share", float("nan"))
    deep = evidence.get("deep_buried_share", float("nan"))
    agreement = evidence.get("checked_agreement", float("nan"))
    unburied = score >= thresholds.min_score_unburied and deep <= thresholds.max_deep_buried  # False for nan
    broken = passes_as_broken(evidence, thresholds)
    if not score >= thresholds.min_score and not unburied and not broken:
        if not score >= thresholds.min_score_broken:
            message = f"{what}: mirror score {score:.3f} < {thresholds.min_score_broken}"
            limit = thresholds.min_score_broken
        elif not score >= thresholds.min_score_unburied:
            if np.isnan(buried) or np.isnan(agreement):
                message = f"{what}: mirror score {score:.3f} < {thresholds.min_score_unburied} (where its mirror image lands, inside the solid or beyond a break, is not known)"
            elif buried > thresholds.max_buried_broken:
                message = (f"{what}: mirror score {score:.3f} < {thresholds.min_score_unburied}, and its mirror image lies buried inside the solid for "
                           f"{buried:.1%} of the surface (a score from {thresholds.min_score_broken} passes with at most {thresholds.max_buried_broken:.1%})")
            else:
                message = (f"{what}: mirror score {score:.3f} < {thresholds.min_score_unburied}, and of its mirror image that lands neither beyond a "
                           f"break nor out in the air only {agreement:.0%} lies on the surface (a score from {thresholds.min_score_broken} passes with at "
                           f"least {thresholds.min_checked_agreement:.0%} and at most {thresholds.max_buried_broken:.1%} buried)")
            limit = thresholds.min_score_unburied
        elif np.isnan(deep):
            message = f"{what}: mirror score {score:.3f} < {thresholds.min_score} (the surface is not closed: whether its mirror image runs through the solid is not known)"
            limit = thresholds.min_score
        else:
            message = (f"{what}: mirror score {score:.3f} < {thresholds.min_score}, and its mirror image lies buried deeper than 3 % of the diagonal "
                       f"inside the solid for {deep:.1%} of the surface (a score from {thresholds.min_score_unburied} passes with at most "
                       f"{thresholds.max_deep_buried:.1%})")
            limit = thresholds.min_score
        reasons.append(Reason(rule, message, score, limit))
    if not evidence["inlier_fraction"] >= thresholds.min_overlap:
        reasons.append(Reason(rule, f"{what}: it maps {evidence['inlier_fraction']:.0%} of the surface onto the surface (< {thresholds.min_overlap:.0%})",
                              evidence["inlier_fraction"], thresholds.min_overlap))
    return reasons


def passes_as_broken(evidence, thresholds):
    """Whether the breaks explain what a plane's mirror image misses: the break band's conditions.

    The score reaches ``min_score_broken``, at most ``max_buried_broken``
    is buried, and the checked agreement reaches ``min_checked_agreement``.
    ``evidence`` as for :func:`plane_reasons`; False when the buried share
    or the break agreement was not measured.
    """
    return bool(evidence["score"] >= thresholds.min_score_broken and evidence.get("buried_share", float("nan")) <= thresholds.max_buried_broken
                and evidence.get("checked_agreement", float("nan")) >= thresholds.min_checked_agreement)


def rival_reasons(best_score, rival, thresholds, best_agreement=float("nan")):
    """Reasons to refuse when another plane, far from the best, agrees with the data almost as well.

    ``rival``: ``{"score", "angle"}`` of the best refined plane more than 20°
    from the best one, and its ``break_agreement`` when measured, or None.
    A body of revolution broken on one side is symmetric about many planes
    through its axis; which one the object had is then not in the data,
    unless the breaks tell: the best plane's unmatched mirror image lands
    beyond them (``best_agreement``) and the rival's, by
    ``min_break_agreement_gap`` less of it, does not.

    Example
    -------
    >>> th = Thresholds()
    >>> [r.rule for r in rival_reasons(0.80, {"score": 0.79, "angle": 76.0}, th)]
    ['ambiguous-plane']
    >>> rival_reasons(0.79, {"score": 0.80, "angle": 76.0, "break_agreement": 0.70}, th, best_agreement=0.98)
    []
    """
    if rival is None or not best_score - rival["score"] < thresholds.min_rival_gap:
        return []
    rival_agreement = rival.get("break_agreement", float("nan"))
    if best_agreement - rival_agreement >= thresholds.min_break_agreement_gap:  # False for nan
        return []
    breaks = ("" if np.isnan(best_agreement) or np.isnan(rival_agreement) else
              f"; nor do the breaks: of the mirror image not beyond a break, {rival_agreement:.0%} matches against {best_agreement:.0%} "
              f"(a gap < {thresholds.min_break_agreement_gap})")
    return [Reason("ambiguous-plane", f"a plane {rival['angle']:.0f}° from the best one maps the surface onto itself almost as well "
                   f"(mirror score {rival['score']:.3f} against {best_score:.3f}, a gap < {thresholds.min_rival_gap}){breaks}: "
                   "the data do not tell which is the object's symmetry", best_score - rival["score"], thresholds.min_rival_gap)]


def alignment_reasons(alignment, thresholds, explained=False):
    """Reasons to refuse when the aligned mirror image maps too little of itself onto the surface.

    ``alignment`` is an :class:`chrepair.align.AlignmentResult` as a dict;
    the fitness of what is applied counts (the correction's when accepted,
    the plain reflection's otherwise).  For a plane the breaks explain
    (``explained``: :func:`passes_as_broken` of its evidence), its
    ``break_fitness`` may pass instead: where a large part is missing, the
    mirror image of the rest lands beyond the breaks, not on the surface.

    Example
    -------
    >>> th = Thresholds()
    >>> [r.rule for r in alignment_reasons({"fitness": 0.17, "accepted": True, "break_fitness": 0.8}, th)]
    ['alignment-maps-too-little']
    >>> alignment_reasons({"fitness": 0.17, "accepted": True, "break_fitness": 0.8}, th, explained=True)   # the rest lands beyond the breaks
    []
    """
    fitness = alignment["fitness"] if alignment["accepted"] else alignment["plain_fitness"]
    beyond = alignment.get("break_fitness", float("nan")) if explained else float("nan")
    if not fitness >= thresholds.min_fitness and not beyond >= thresholds.min_break_fitness:
        also = "" if np.isnan(beyond) else f"; of it that does not land beyond a break, {beyond:.0%} (< {thresholds.min_break_fitness:.0%})"
        return [Reason("alignment-maps-too-little",
                       f"the aligned mirror image lies on the surface for {fitness:.0%} of its area (< {thresholds.min_fitness:.0%}){also}",
                       fitness, thresholds.min_fitness)]
    return []


@dataclasses.dataclass(frozen=True)
class AddedParts:
    """The replica's parts that do not lie on the input: detached additions, and mirror twins of loose pieces."""

    detached: int = 0
    twins: int = 0

    def reasons(self):
        """``detached-addition`` when the mirror image adds a part that is no mirror twin."""
        if not self.detached:
            return []
        return [Reason("detached-addition", f"the mirror image adds {self.detached} part(s) not attached to the object "
                       f"(and {self.twins} mirror twin(s) of loose pieces of the input)", self.detached, 0)]


def added_parts(O_V, O_F, V, F, mirrored, distance, max_share=0.2):
    """The parts of the replica that do not lie on the input, told apart.

    A part of the replica ``(V, F)`` that does not lie on the input ``(O_V,
    O_F)`` is a detached addition, unless it is the mirror twin of a loose
    piece of the input (less than ``max_share`` of its surface) whose own twin
    is missing: an ear or a horn tip whose attachment was among the lost
    fragments, mirrored to the other side, is what a restorer adds.  A
    detached piece of the mirror image of the body (a third copy, a mirrored
    limb floating beside the object) is not.

    Parameters
    ----------
    O_V : (n, 3) float
    O_F : (m, 3) int
        The merged input.
    V : (k, 3) float
    F : (l, 3) int
        The replica.
    mirrored : list of (n, 3) float
        Each applied mirror image of ``O_V`` (vertex for vertex: the
        reflection and its accepted alignment).
    distance : float
        How close counts as on a surface (``tau`` of the diagonal).
    max_share : float
        Largest share of the input's surface a loose piece may hold
        (``Thresholds.min_part_share``: larger pieces are separate objects).

    Returns
    -------
    AddedParts

    Example
    -------
    >>> import trimesh
    >>> body = trimesh.creation.box(extents=(2.0, 1.0, 1.0))
    >>> loose = trimesh.creation.icosphere(radius=0.2).apply_translation((0.6, 0.0, 1.0))
    >>> twin = trimesh.creation.icosphere(radius=0.2).apply_translation((-0.6, 0.0, 1.0))
    >>> O = trimesh.util.concatenate([body, loose])
    >>> R = trimesh.util.concatenate([O, twin])
    >>> mirrored = O.vertices * [-1.0, 1.0, 1.0]
    >>> added_parts(O.vertices, O.faces, R.vertices, R.faces, [mirrored], 0.02)
    AddedParts(detached=0, twins=1)
    >>> added_parts(O.vertices, O.faces, R.vertices, R.faces, [mirrored], 0.02).reasons()
    []
    """
    from scipy.spatial import cKDTree

    from . import backends as _backends

    def on_input(points):
        return _backends.closest_on_surface(O_V, O_F, points, signed=False)[2] <= distance

    def sample(index, count=256):  # a few of a part's vertices, evenly by index: the tests are majorities
        return index[:: max(1, len(index) // count)]

    O_labels = _mesh.component_labels(O_F, len(O_V))
    _, O_A = _mesh.face_normals_and_areas(O_V, O_F)
    piece_share = np.bincount(O_labels[O_F[:, 0]], weights=O_A, minlength=len(O_V)) / O_A.sum()
    labels = _mesh.component_labels(F, len(V))
    used = np.unique(F)
    order = used[np.argsort(labels[used], kind="stable")]
    parts, starts = np.unique(labels[order], return_index=True)
    samples = [sample(index) for index in np.split(order, starts[1:])]
    # one query for every part's samples: the replica is mostly one part on the input
    near = on_input(V[np.concatenate(samples)])
    shares = np.add.reduceat(near.astype(int), np.cumsum([0] + [len(s) for s in samples[:-1]])) / [len(s) for s in samples]
    trees = [cKDTree(Mv) for Mv in mirrored]
    detached, twins = 0, 0
    for index in (s for s, share in zip(samples, shares) if share < 0.5):
        points = V[index]
        twin = False
        for Mv, tree in zip(mirrored, trees):
            source = np.bincount(O_labels[tree.query(points)[1]]).argmax()  # the input piece it is nearest the mirror image of
            if piece_share[source] >= max_share:
                continue
            source_faces = O_F[O_labels[O_F[:, 0]] == source]
            on_image = _backends.closest_on_surface(Mv, source_faces, points, signed=False)[2] <= distance
            piece = sample(np.flatnonzero(O_labels == source))
            # it is that piece's mirror image, and the piece's mirror image lies off the input
            twin |= bool(on_image.mean() >= 0.5 and on_input(Mv[piece]).mean() < 0.5)
        twins += twin
        detached += not twin
    return AddedParts(int(detached), int(twins))


def print_reasons(check, input_crossing=None, min_wall=None):
    """Why a replica is not printable (an empty list when it is).

    ``input_crossing``: self-intersecting faces of the input itself, when
    counted (a replica keeps the input's own defects where it is the input).
    ``min_wall``: the thinnest wall the printer makes, in the check's units.
    """
    reasons = []
    if min_wall is not None and check.min_wall_thickness < min_wall:
        reasons.append(Reason("thin-wall", f"estimated minimum wall thickness {check.min_wall_thickness:.3g} mm is below the printer's "
                              f"{min_wall:.3g} mm", check.min_wall_thickness, min_wall))
    if not check.solid:
        reasons.append(Reason("not-a-solid", f"the written replica is not a closed solid once welded: {check.open_edges} open, "
                              f"{check.non_manifold_edges} non-manifold edges, {check.reversed_facets} reversed facets, "
                              f"manifold3d {check.manifold3d_status}"))
    if check.self_intersecting_faces:
        own = "" if input_crossing is None else f" (the input itself has {input_crossing})"
        reasons.append(Reason("self-intersecting", f"{check.self_intersecting_faces} of {check.faces} faces intersect another face{own}",
                              check.self_intersecting_faces, 0))
    return reasons


@dataclasses.dataclass
class Verdict:
    """The outcome of a repair.

    Attributes
    ----------
    verdict : {"repaired", "refused"}
    reasons : list of dict
        The rules it failed (``rule``, ``message``, ``value``, ``limit``);
        with ``forced`` the refusal reasons that were overridden.
    forced : bool
        ``--force`` overrode a refusal.
    printable : bool or None
        Whether the written replica passes the print check (None when refused).
    """

    verdict: str
    reasons: list
    forced: bool = False
    printable: object = None

    @property
    def exit_code(self):
        """0 repaired and printable, 3 refused, 4 repaired but not printable."""
        if self.verdict == REFUSED:
            return 3
        return 0 if self.printable else 4

    def to_dict(self):
        return dataclasses.asdict(self)
