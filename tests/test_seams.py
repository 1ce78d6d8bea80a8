import numpy as np
import trimesh

from chrepair import backends
from chrepair.seams import clean_seams


def _crossing_boxes():
    """Two closed boxes that pass through each other, as one mesh: faces of each cross faces of the other."""
    a = trimesh.creation.box(extents=(2.0, 2.0, 2.0)).subdivide().subdivide()
    b = trimesh.creation.box(extents=(1.0, 1.0, 3.0)).subdivide().subdivide()
    b.vertices += [0.6, 0.3, 0.2]
    V = np.vstack([a.vertices, b.vertices])
    F = np.vstack([a.faces, b.faces + len(a.vertices)])
    return V, F, (np.asarray(a.vertices), np.asarray(a.faces))


def test_crossings_the_input_already_has_are_left_alone_and_counted_apart():
    V, F, _ = _crossing_boxes()
    crossing = int(backends.self_intersecting_mask(V, F).sum())
    assert crossing > 0
    V2, F2, report = clean_seams(V, F, 4.0, original=(V, F))
    assert report.rounds == 0 and report.crossing_before == report.crossing_after == crossing
    assert report.inherited == crossing and report.original_crossing == crossing
    assert len(F2) == len(F) and np.allclose(np.sort(V2, axis=0), np.sort(V, axis=0))


def test_crossings_the_input_does_not_have_are_seams_and_remeshed():
    V, F, box_a = _crossing_boxes()
    _, _, report = clean_seams(V, F, 4.0, original=box_a)  # the input: box a alone, which crosses nothing
    assert report.original_crossing == 0 and report.inherited == 0
    assert report.rounds >= 1 and report.crossing_before > 0
