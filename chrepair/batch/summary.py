"""The report of a batch: ``summary.json``, ``summary.csv`` and ``index.html`` in the output folder.

``index.html`` is a static page to review a collection: one row per object,
failures and refusals first, with its verdict, the failing rule, the plane's
quality, the added share, the printable flag, the time and the before/after
picture; a button opens the object's ``overlay.glb`` in a 3D viewer
(three.js, vendored in ``chrepair/viewer`` and copied to ``viewer/``).  The
page needs no network and works opened from disk.
"""
import base64
import csv
import html
import io
import json
import shutil
from importlib import resources
from pathlib import Path

from ..io import atomic_path, write_text_atomic

#: review order: what needs a person's attention first
STATE_ORDER = {"failed": 0, "refused": 1, "pending": 2, "repaired": 3}
CSV_FIELDS = ("name", "object", "state", "kind", "verdict", "printable", "rule", "error", "plane_score", "plane_overlap",
              "fitness", "added_share", "parts", "volume_mm3", "seconds", "peak_rss_mb")
VIEWER_FILES = ("three-viewer.min.js", "viewer.js", "LICENSE-three.txt")


def _row(record):
    plane = record.get("plane") or {}
    reasons = record.get("reasons") or []
    return {
        "name": record["name"], "object": record.get("object", ""), "state": record["state"], "kind": record.get("kind", ""),
        "verdict": record.get("verdict") or "", "printable": record.get("printable"),
        "rule": ",".join(r["rule"] for r in reasons) or record.get("kind", ""), "error": record.get("error", ""),
        "plane_score": plane.get("score"), "plane_overlap": plane.get("inlier_fraction"), "fitness": record.get("fitness"),
        "added_share": record.get("added_share"), "parts": record.get("parts"), "volume_mm3": record.get("volume_mm3"),
        "seconds": record.get("seconds"), "peak_rss_mb": record.get("peak_rss_mb"),
    }


def review_order(records):
    """Records sorted for review: failed, refused, pending, repaired; by name within each."""
    return sorted(records, key=lambda r: (STATE_ORDER.get(r["state"], 2), r["name"]))


def write_summary(outroot, records):
    """Write ``summary.json``, ``summary.csv``, ``index.html`` and the viewer's files into ``outroot``.

    Parameters
    ----------
    outroot : Path
        The batch's output folder (object folders ``outroot/<name>``).
    records : list of dict
        One status per object (:func:`chrepair.batch.run_batch`).
    """
    outroot = Path(outroot)
    ordered = review_order(records)
    counts = {state: sum(r["state"] == state for r in records) for state in STATE_ORDER}
    write_text_atomic(outroot / "summary.json", json.dumps({"counts": counts, "units": "mm", "objects": ordered}, indent=1) + "\n")
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=CSV_FIELDS, lineterminator="\n")
    writer.writeheader()
    for r in ordered:
        writer.writerow({k: ("" if v is None else v) for k, v in _row(r).items()})
    write_text_atomic(outroot / "summary.csv", buf.getvalue())
    viewer = outroot / "viewer"
    (viewer / "models").mkdir(parents=True, exist_ok=True)
    for name in VIEWER_FILES:
        with resources.as_file(resources.files("chrepair.viewer") / name) as src, atomic_path(viewer / name) as tmp:
            shutil.copyfile(src, tmp)
    for r in ordered:
        _write_model_script(outroot, r["name"])
    write_text_atomic(outroot / "index.html", _page(outroot, ordered, counts))


def _write_model_script(outroot, name):
    """``viewer/models/<name>.js``: the object's overlay.glb as a script (a page from disk may not fetch files)."""
    glb, target = outroot / name / "overlay.glb", outroot / "viewer" / "models" / f"{name}.js"
    if not glb.exists():
        target.unlink(missing_ok=True)
        return
    if target.exists() and target.stat().st_mtime >= glb.stat().st_mtime:
        return
    data = base64.b64encode(glb.read_bytes()).decode("ascii")
    write_text_atomic(target, f"chrepairModel({json.dumps(name)}, \"{data}\");\n")


def _fmt(value, spec):
    return "–" if value is None else format(value, spec)


def _page(outroot, ordered, counts):
    e = html.escape
    rows = []
    for r in ordered:
        row = _row(r)
        name = r["name"]
        thumb = ""
        for picture, alt in (("before_after.png", "before and after"), ("input.png", "the input (refused)")):
            if (outroot / name / picture).exists():
                thumb = f'<img src="{e(name)}/{picture}" alt="{e(name)}: {alt}" loading="lazy">'
                break
        view = ""
        if (outroot / name / "overlay.glb").exists():
            view = (f'<button type="button" class="view" data-name="{e(name)}" '
                    f'onclick=\'chrepairOpen({e(json.dumps(name))}, {e(json.dumps("viewer/models/" + name + ".js"))}, {e(json.dumps(name))})\'>3D</button>')
        printable = {True: "yes", False: "no"}.get(row["printable"], "–")
        reason = e(row["error"] or "") + "".join(f'<div class="warning">warning: {e(w)}</div>' for w in r.get("warnings") or [])
        rows.append(
            f'<tr class="{e(r["state"])}" data-name="{e(name)}"><td class="name">{e(name)}<div class="src">{e(row["object"])}</div></td>'
            f'<td class="state">{e(r["state"])}</td><td class="rule">{e(row["rule"])}<div class="why">{reason}</div></td>'
            f'<td>{_fmt(row["plane_score"], ".3f")}</td><td>{_fmt(row["plane_overlap"], ".0%")}</td><td>{_fmt(row["fitness"], ".2f")}</td>'
            f'<td>{_fmt(row["added_share"], ".1%")}</td><td>{printable}</td><td>{_fmt(row["seconds"], ".1f")}</td>'
            f'<td class="thumb">{thumb}</td><td>{view}</td></tr>'
        )
    summary = ", ".join(f"{n} {state}" for state, n in counts.items() if n)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>chrepair batch: {e(outroot.name)}</title>
<link rel="icon" href="data:,">
<style>
body {{ font-family: sans-serif; margin: 1.5em; color: #222; }}
table {{ border-collapse: collapse; }}
th, td {{ border-bottom: 1px solid #ddd; padding: 0.3em 0.6em; text-align: left; vertical-align: top; }}
tr.failed td.state {{ color: #b00; font-weight: bold; }} tr.refused td.state {{ color: #b60; font-weight: bold; }}
tr.repaired td.state {{ color: #070; }} .src, .why {{ font-size: 0.8em; color: #666; max-width: 28em; }} .warning {{ color: #a60; }}
td.thumb img {{ width: 240px; }} dialog {{ width: 80vw; height: 80vh; padding: 0.5em; }}
#viewer-canvas {{ width: 100%; height: calc(100% - 2.5em); display: block; }}
</style></head>
<body>
<h1>chrepair batch</h1>
<p id="counts">{len(ordered)} objects: {e(summary)}. Units: mm. Files: <a href="summary.json">summary.json</a>, <a href="summary.csv">summary.csv</a>, <a href="manifest.json">manifest.json</a>.</p>
<table id="objects"><thead><tr><th>object</th><th>state</th><th>rule / reason</th><th>plane score</th><th>overlap</th><th>ICP fitness</th>
<th>added</th><th>printable</th><th>time (s)</th><th>before / after (added surface orange)</th><th></th></tr></thead>
<tbody>
{chr(10).join(rows)}
</tbody></table>
<dialog id="viewer"><div><strong id="viewer-title"></strong> <span id="viewer-status"></span>
<button type="button" onclick="chrepairClose()" style="float:right">close</button></div><canvas id="viewer-canvas"></canvas></dialog>
<script src="viewer/three-viewer.min.js"></script>
<script src="viewer/viewer.js"></script>
</body></html>
"""
