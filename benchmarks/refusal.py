"""Refusal benchmark: ``python -m benchmarks.refusal`` -- is every result the repair reports defensible?

Cases (from the shared meshes, :mod:`chrepair.damage`):

- ``symmetric``: every mesh with a reference plane, complete and with 25 and
  40 % cut away (a broken half 15 deg from the plane, the same broken along a
  rough fracture on closed meshes, and a ball): a repair
  is expected; a refusal is a miss, an accepted plane more than 5 deg or 2 %
  of the diagonal off is a *wrong plane accepted*, the worst outcome;
- ``not-symmetric``: the meshes planes.json lists as not symmetric, complete
  and with 25 and 40 % cut away (every cut of :func:`chrepair.damage.damage_cases`
  about a plane through the centre): a refusal is expected;
- ``two-objects``: two copies of a mesh side by side in one input: refused;
- ``fragments``: each closed symmetric mesh broken into pieces, up to two
  across its plane dropped (:func:`chrepair.damage.fragment_set`, seeds
  0-2, as ``benchmarks.detect --fragments``), the rest given as a folder of
  fragments: a repair is expected, as for ``symmetric``;
- ``fragments-not-symmetric``: the non-symmetric meshes (the bunny's holes
  closed first) broken the same way about each of the three axis planes
  through the centre, sets that drop the same pieces counted once: refused;
- ``hand-plane``: each symmetric mesh with a plane given by hand 15, 30 and
  60 deg off its reference plane: refused;
- ``nothing-to-restore``: each symmetric mesh with 25 % cut away by a
  half-space whose normal lies in the symmetry plane (both sides lose the
  same part, the mirror image has nothing to bring) and the complete
  meshes: nothing may be mirrored in; a replica whose mirrored pieces make
  more than 1 % of its surface is *accepted wrongly*.

Each case runs the repair with ``force`` (so every stage runs and every rule
is evaluated) and records the evidence the rules use: the plane's mirror
score and overlap, the alignment's fitness, separate objects, the parts the
mirror image adds, and the added share of the surface.  The tables then show
what the default thresholds (``chrepair.verdict.Thresholds``) decide, and
``--sweep`` what other thresholds would.
"""
import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import trimesh

from chrepair import backends, damage
from chrepair import mesh as _mesh
from chrepair.errors import MeshError
from chrepair.io import load_mesh
from chrepair.planes import plane_errors
from chrepair.repair import RepairOptions, RepairRefused, repair
from chrepair.verdict import Thresholds, alignment_reasons, passes_as_broken, plane_reasons, rival_reasons

from . import common

SUCCESS_ANGLE, SUCCESS_OFFSET = 5.0, 0.02
#: where nothing is missing, an added share above this is an invention
ADDED_LIMIT = 0.01


#: the damage kinds of the symmetric group (``chrepair.damage.damage_cases``; rough-15 on closed meshes)
SYMMETRIC_KINDS = ("complete", "broken-half-15", "rough-15", "sphere-a")


def symmetric_cases(meshes_dir, refs, names, levels, kinds=SYMMETRIC_KINDS):
    """``(group, name, kind, (V, F), ref, hand_plane)`` for the symmetric meshes."""
    for name in names:
        V, F = load_mesh(meshes_dir / name)
        for level in levels:
            for kind, Vc, Fc in damage.damage_cases(V, F, refs[name], level):
                if kind in kinds:
                    yield "symmetric", name, f"{level}%-{kind}", (V, Vc, Fc), refs[name], None


def nothing_to_restore_cases(meshes_dir, refs, names, level=25):
    """``(group, name, kind, ...)``: each symmetric mesh cut across its plane (``oblique-90``), and complete."""
    for name in names:
        V, F = load_mesh(meshes_dir / name)
        yield "nothing-to-restore", name, "complete", (V, V, F), refs[name], None
        for kind, Vc, Fc in damage.damage_cases(V, F, refs[name], level):
            if kind == "oblique-90":
                yield "nothing-to-restore", name, f"{level}%-{kind}", (V, Vc, Fc), refs[name], None


def hand_plane_cases(meshes_dir, refs, names, angles=(15.0, 30.0, 60.0)):
    for name in names:
        V, F = load_mesh(meshes_dir / name)
        ref = refs[name]
        center = 0.5 * (V.min(axis=0) + V.max(axis=0))
        for angle in angles:
            n = damage.tilted(ref["normal"], angle)
            # through the reference plane's point nearest the centre: the plane is turned, not moved
            p = center - (np.dot(ref["normal"], center) + ref["offset"]) * np.asarray(ref["normal"])
            yield "hand-plane", name, f"{angle:.0f}deg-off", (V, V, F), ref, (*n.tolist(), -float(n @ p))


def other_cases(meshes_dir, not_symmetric, pairs, levels=(0, 25, 40)):
    for name in not_symmetric:
        V, F = load_mesh(meshes_dir / name)
        # the cuts of the symmetric cases, about an arbitrary plane through the centre
        ref = {"normal": [1.0, 0.0, 0.0], "offset": float(-V[:, 0].mean())}
        for level in levels:
            for kind, Vc, Fc in damage.damage_cases(V, F, ref, level):
                yield "not-symmetric", name, f"{level}%-{kind}", (V, Vc, Fc), None, None
    for name in pairs:
        V, F = load_mesh(meshes_dir / name)
        shift = np.array([1.2 * (V[:, 0].max() - V[:, 0].min()), 0.0, 0.0])
        V2, F2 = _mesh.concatenate([(V, F), (V + shift, F)])
        yield "two-objects", name, "side-by-side", (V2, V2, F2), None, None


def fragment_cases(meshes_dir, refs, names, group, seeds=(0, 1, 2)):
    """``(group, name, kind, (V, pieces), ref, None)``: the fragment sets of the meshes among ``names``.

    A mesh with a reference plane is broken about it and, if open, skipped
    (an open mesh cannot be broken into closed pieces).  A mesh without one
    (``refs[name]`` None) is broken about each of the three planes through its
    centre normal to an axis, and an open one is first closed by MeshLab's
    hole filling (:func:`chrepair.backends.meshlab_repair_manifold`): the
    non-symmetric meshes are few, and each break leaves a differently
    self-similar remainder.
    """
    for name in names:
        V, F = load_mesh(meshes_dir / name)
        ref = refs.get(name)
        if ref is None:
            if backends.manifold_with_status(V, F)[1] != "NoError":
                V, F = backends.meshlab_repair_manifold(V, F)
            cuts = [(axis, np.eye(3)[k], float(-V[:, k].mean())) for k, axis in enumerate("xyz")]
        else:
            cuts = [(None, ref["normal"], ref["offset"])]
        seen = set()
        for axis, normal, offset in cuts:
            for seed in seeds:
                try:
                    kept, dropped = damage.fragment_set(V, F, normal, offset, seed=seed)
                except MeshError:
                    break
                # a seed breaks the mesh the same way whatever the plane; another plane may drop the same pieces
                key = (seed, tuple(sorted(round(_mesh.surface_area(*d), 9) for d in dropped)))
                if key in seen:
                    continue
                seen.add(key)
                kind = f"fragments-{seed}" if axis is None else f"fragments-{axis}-{seed}"
                yield group, name, kind, (V, kept), ref, None


def _write_case(group, name, kind, meshes, work):
    """The case's input: one PLY file, or a folder of one PLY file per fragment."""
    if isinstance(meshes[1], list):
        folder = work / f"{Path(name).stem}-{group}-{kind}"
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.glob("*.ply"):
            old.unlink()
        for k, (Vp, Fp) in enumerate(meshes[1]):
            trimesh.Trimesh(Vp, Fp, process=False).export(folder / f"piece-{k}.ply")
        return folder
    src = work / f"{Path(name).stem}-{group}-{kind}.ply"
    trimesh.Trimesh(meshes[1], meshes[2], process=False).export(src)
    return src


def run_case(group, name, kind, meshes, ref, hand_plane, work):
    """Repair one case with every rule evaluated (``force``); the evidence and what the default thresholds decide."""
    V = meshes[0]
    src = _write_case(group, name, kind, meshes, work)
    row = {"group": group, "mesh": name, "kind": kind}
    t0 = time.perf_counter()
    try:
        report = repair([src], None, RepairOptions(plane=hand_plane, force=True))
        row["forced_reasons"] = [r["rule"] for r in report.verdict["reasons"]]
    except RepairRefused as exc:  # no plane at all: nothing to force
        report = exc.report
        row["forced_reasons"] = [r["rule"] for r in report.verdict["reasons"]]
    except Exception as exc:  # a failed stage is a result of the benchmark, not a crash
        row.update(error=f"{type(exc).__name__}: {exc}", time=time.perf_counter() - t0)
        return row
    row["time"] = time.perf_counter() - t0
    if report.merge:  # the input as is, kept exactly (united, or its holes filled), or Poisson's surface
        row["merge"] = "as-is" if report.merge.get("skipped") else "exact" if report.merge.get("exact") else "poisson"
    if report.planes:
        p = report.planes[0]
        row.update(score=p["score"], overlap=p["inlier_fraction"], mirror_error=p["mirror_error"], buried=p.get("buried_share"), deep_buried=p.get("deep_buried_share"),
                   break_agreement=p.get("break_agreement"), checked_agreement=p.get("checked_agreement"))
        if ref is not None:
            row["angle"], row["offset"] = plane_errors(p["normal"], p["offset"], ref["normal"], ref["offset"], V)
    if report.rival is not None:
        row["rival_score"], row["rival_angle"] = report.rival["score"], report.rival["angle"]
        row["rival_break_agreement"] = report.rival.get("break_agreement")
        row["set_aside_by_breaks"] = bool(report.rival.get("set_aside_by_breaks", False))
    if report.alignments:
        al = report.alignments[0]
        row["fitness"] = al["fitness"] if al["accepted"] else al["plain_fitness"]
        row["break_fitness"] = al.get("break_fitness")
    if report.areas:
        row["added_share"] = report.areas["added"] / report.areas["replica"]
        # the mirror image's share (the added share also counts Poisson's closure of an open mesh's holes)
        row["mirrored_share"] = sum(r["area"] for rs in report.regions for r in rs) / report.areas["replica"]
        row["printable"] = report.verdict["printable"]
    return row


def _measured(value):
    return float("nan") if value is None else value


def decide(row, th):
    """The reasons the rules give for a recorded row under thresholds ``th`` (a list of rule names).

    The plane and alignment rules are those of :mod:`chrepair.verdict`, applied to the recorded
    evidence; the others come from the forced repair itself.
    """
    if "error" in row:
        return ["error"]
    reasons = [r for r in row["forced_reasons"] if r in ("no-symmetry", "separate-objects", "detached-addition")]
    if "score" in row:
        # rows recorded before the detector measured the buried share or the checked agreement have none (nan): those rules do not pass
        evidence = {"score": row["score"], "inlier_fraction": row["overlap"], "buried_share": _measured(row.get("buried")),
                    "deep_buried_share": _measured(row.get("deep_buried")),
                    "break_agreement": _measured(row.get("break_agreement")), "checked_agreement": _measured(row.get("checked_agreement"))}
        found = plane_reasons(evidence, th, hand_given=row["group"] == "hand-plane")
        reasons += sorted({r.rule for r in found})
        if "rival_score" in row:  # rows recorded before the report named the rival have none
            rival = {"score": row["rival_score"], "angle": row["rival_angle"], "break_agreement": _measured(row.get("rival_break_agreement"))}
            reasons += [r.rule for r in rival_reasons(row["score"], rival, th, evidence["break_agreement"])]
    if "fitness" in row:  # the fitness recorded is already that of what was applied
        explained = "score" in row and passes_as_broken(evidence, th)
        reasons += [r.rule for r in alignment_reasons({"fitness": row["fitness"], "plain_fitness": row["fitness"], "accepted": True,
                                                       "break_fitness": _measured(row.get("break_fitness"))}, th, explained)]
    return reasons


def summary(rows, th):
    """Per group: cases, refused, accepted with a right plane, accepted with a wrong plane."""
    out = {}
    for group in ("symmetric", "fragments", "not-symmetric", "fragments-not-symmetric", "two-objects", "hand-plane", "nothing-to-restore"):
        rs = [r for r in rows if r["group"] == group]
        if not rs:
            continue
        refused = [r for r in rs if decide(r, th)]
        accepted = [r for r in rs if not decide(r, th)]
        if group in ("symmetric", "fragments"):
            wrong = [r for r in accepted if r.get("angle", 0.0) >= SUCCESS_ANGLE or r.get("offset", 0.0) >= SUCCESS_OFFSET]
        elif group == "nothing-to-restore":
            wrong = [r for r in accepted if r.get("mirrored_share", r.get("added_share", 0.0)) > ADDED_LIMIT]
        else:
            wrong = accepted
        out[group] = {"cases": len(rs), "refused": len(refused), "accepted": len(accepted), "accepted_wrong": len(wrong)}
    return out


def print_tables(rows, th, sweep):
    print(f"\nVerdicts with {th}")
    print("| group | cases | refused | accepted | accepted wrongly |")
    print("|---|---|---|---|---|")
    for group, s in summary(rows, th).items():
        print(f"| {group} | {s['cases']} | {s['refused']} | {s['accepted']} | {s['accepted_wrong']} |")
    print("\nPer case")
    print("| group | mesh | case | score | buried | buried deep | break agreement | checked agreement | overlap | lead over rival | fitness | angle | added share | mirrored share | forced reasons | verdict (defaults) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        f = lambda k, fmt: format(r[k], fmt) if isinstance(r.get(k), float) else "-"  # noqa: E731
        verdict = ",".join(decide(r, th)) or "repaired"
        lead = format(r["score"] - r["rival_score"], ".3f") if "rival_score" in r else "-"
        if r.get("set_aside_by_breaks"):
            lead += " (set aside by the breaks)"
        print(f"| {r['group']} | {r['mesh']} | {r['kind']} | {f('score', '.3f')} | {f('buried', '.3f')} | {f('deep_buried', '.4f')} | {f('break_agreement', '.3f')} | {f('checked_agreement', '.3f')} | {f('overlap', '.3f')} | {lead} | {f('fitness', '.3f')} | {f('angle', '.1f')} "
              f"| {f('added_share', '.3f')} | {f('mirrored_share', '.3f')} | {','.join(r.get('forced_reasons', [])) or r.get('error', '')} | {verdict} |")
    if sweep:
        print("\nSweep: symmetric and fragment sets refused / wrong accepted, not-symmetric (cut and fragments) accepted, hand planes accepted")
        print("| min_score | min_overlap | min_fitness | symmetric refused | fragment sets refused | wrong accepted | not-symmetric accepted | hand planes accepted |")
        print("|---|---|---|---|---|---|---|---|")
        for s in (0.5, 0.55, 0.6, 0.62, 0.65, 0.67, 0.68, 0.7):
            for o in (0.15, 0.25, 0.35):
                for fit in (0.1, 0.2, 0.3):
                    print(f"| {s} | {o} | {fit} | " + " | ".join(_sweep_counts(rows, Thresholds(min_score=s, min_overlap=o, min_fitness=fit))[:5]) + " |")
        print("\nSweep of the deeply buried mirror image's rule (min_score, min_overlap, min_fitness at their defaults)")
        print("| min_score_unburied | max_deep_buried | symmetric refused | fragment sets refused | wrong accepted | not-symmetric accepted | hand planes accepted | nothing to restore accepted wrongly |")
        print("|---|---|---|---|---|---|---|---|")
        for low in (0.5, 0.55, 0.58, 0.6, 0.62, 0.67):
            for most in (0.0, 0.001, 0.002, 0.004, 0.008, 0.015):
                print(f"| {low} | {most} | " + " | ".join(_sweep_counts(rows, Thresholds(min_score_unburied=low, max_deep_buried=most))) + " |")
        print("\nSweep of the break rule (the other limits at their defaults)")
        print("| min_score_broken | max_buried_broken | min_checked_agreement | symmetric refused | fragment sets refused "
              "| wrong accepted | not-symmetric accepted | hand planes accepted | nothing to restore accepted wrongly |")
        print("|---|---|---|---|---|---|---|---|---|")
        for low in (0.4, 0.45, 0.5, 0.55, 0.6):
            for most in (0.005, 0.01, 0.02):
                for least in (0.75, 0.8, 0.85, 0.9):
                    t = Thresholds(min_score_broken=low, max_buried_broken=most, min_checked_agreement=least)
                    print(f"| {low} | {most} | {least} | " + " | ".join(_sweep_counts(rows, t)) + " |")
        print("\nSweep of the rival's break agreement gap (1.0: no rival set aside by the verdict; the detector's break tie is in the rows)")
        print("| min_break_agreement_gap | symmetric refused | fragment sets refused | wrong accepted | not-symmetric accepted | hand planes accepted |")
        print("|---|---|---|---|---|---|")
        for gap in (0.05, 0.1, 0.15, 0.2, 0.25, 1.0):
            print(f"| {gap} | " + " | ".join(_sweep_counts(rows, Thresholds(min_break_agreement_gap=gap))[:5]) + " |")
        print("\nSweep of the alignment's limit beyond the breaks (the other limits at their defaults)")
        print("| min_fitness | min_break_fitness | symmetric refused | fragment sets refused | wrong accepted | not-symmetric accepted | hand planes accepted "
              "| nothing to restore accepted wrongly |")
        print("|---|---|---|---|---|---|---|---|")
        for fit in (0.15, 0.2, 0.25):
            for least in (0.3, 0.4, 0.45, 0.5, 0.6, 1.0):
                print(f"| {fit} | {least} | " + " | ".join(_sweep_counts(rows, Thresholds(min_fitness=fit, min_break_fitness=least))) + " |")


def _sweep_counts(rows, th):
    """A sweep row's counts under ``th``, as text: symmetric refused, fragment sets refused, wrong planes
    accepted, non-symmetric (cut and fragments) accepted, hand planes accepted, nothing to restore accepted wrongly."""
    m = summary(rows, th)
    g = lambda k, v: m.get(k, {}).get(v, 0)  # noqa: E731
    return [str(v) for v in (g("symmetric", "refused"), g("fragments", "refused"), g("symmetric", "accepted_wrong") + g("fragments", "accepted_wrong"),
                             g("not-symmetric", "accepted") + g("fragments-not-symmetric", "accepted"), g("hand-plane", "accepted"),
                             g("nothing-to-restore", "accepted_wrong"))]

def main(argv=None):
    common.start()
    parser = argparse.ArgumentParser(prog="python -m benchmarks.refusal", description=__doc__.split("\n\n")[0])
    parser.add_argument("--meshes", default=str(common.default_meshes()))
    parser.add_argument("--names", nargs="+", help="symmetric meshes (default: all with a reference plane)")
    parser.add_argument("--levels", type=int, nargs="+", default=[0, 25, 40])
    parser.add_argument("--groups", nargs="+", default=["symmetric", "fragments", "not-symmetric", "fragments-not-symmetric", "two-objects", "hand-plane", "nothing-to-restore"])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2], help="the fragment sets' seeds")
    parser.add_argument("--kinds", nargs="+", default=list(SYMMETRIC_KINDS), help="the symmetric group's damage kinds")
    parser.add_argument("--work", default="bench-out/refusal", help="folder for the case inputs")
    parser.add_argument("--sweep", action="store_true", help="also tabulate other thresholds")
    parser.add_argument("--out", help="write all rows as JSON here")
    parser.add_argument("--rows", help="re-tabulate rows written by --out instead of running")
    args = parser.parse_args(argv)
    th = Thresholds()
    if args.rows:
        print_tables(json.loads(Path(args.rows).read_text()), th, args.sweep)
        return 0
    meshes_dir = Path(args.meshes)
    planes_json = json.loads((meshes_dir / "planes.json").read_text())
    refs = planes_json["planes"]
    names = args.names or sorted(refs)
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    generators = {
        "symmetric": lambda: symmetric_cases(meshes_dir, refs, names, args.levels, args.kinds),
        "hand-plane": lambda: hand_plane_cases(meshes_dir, refs, names),
        "nothing-to-restore": lambda: nothing_to_restore_cases(meshes_dir, refs, names),
        "not-symmetric": lambda: other_cases(meshes_dir, sorted(planes_json.get("no_symmetry", {})), []),
        "two-objects": lambda: other_cases(meshes_dir, [], ["spot.obj", "max-planck.obj"]),
        "fragments": lambda: fragment_cases(meshes_dir, refs, names, "fragments", args.seeds),
        "fragments-not-symmetric": lambda: fragment_cases(meshes_dir, {}, sorted(planes_json.get("no_symmetry", {})), "fragments-not-symmetric", args.seeds),
    }
    rows = []
    for group in args.groups:
        for case in generators[group]():
            row = run_case(*case, work)
            rows.append(row)
            print(f"  {row['group']:13s} {row['mesh']:18s} {row['kind']:20s} reasons {','.join(decide(row, th)) or 'none':40s} "
                  f"score {row.get('score', float('nan')):.3f} buried {_measured(row.get('buried')):.3f} break {_measured(row.get('break_agreement')):.3f} "
                  f"checked {_measured(row.get('checked_agreement')):.3f} "
                  f"break-fit {_measured(row.get('break_fitness')):.3f} overlap {row.get('overlap', float('nan')):.3f} fitness {row.get('fitness', float('nan')):.3f} "
                  f"angle {row.get('angle', float('nan')):.1f} {row.get('time', 0):.1f}s", flush=True)
            if args.out:
                Path(args.out).write_text(json.dumps(rows, indent=1, default=float))
    print_tables(rows, th, args.sweep)
    return 0


if __name__ == "__main__":
    sys.exit(main())
