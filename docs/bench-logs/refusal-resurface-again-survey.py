# run from /tmp with PYTHONPATH=/work/main on the refusal benchmark's work folder of its fragments group (at the commit named in docs/benchmarks.md); one line per set:
# the set, merged exactly, (kept exactly, whether the fragments' surface was put back or why not, crossing faces of a first put-back, cells added where the solids part deeply), printable, seconds
import glob, sys, json
from chrepair.repair import repair, RepairRefused
rows = []
for folder in sorted(glob.glob("/tmp/rs/r3/*-fragments-fragments-*")):
    try:
        r = repair(sorted(glob.glob(folder + "/*.ply")), None)
    except RepairRefused as exc:
        print(folder.split("/")[-1], "refused", flush=True); continue
    ps = r.union.get("pieces_surface")
    print(folder.split("/")[-1], r.merge.get("exact"), None if ps is None else (round(ps.get("kept_exactly", float("nan")), 3), ps.get("reason", "kept")[:150], ps.get("first_round_crossing"), ps.get("deep_cells")), r.verdict["printable"], round(r.timings["total"], 1), flush=True)
