# run from /tmp with PYTHONPATH=/work/main on the refusal benchmark's work folder of its fragments group (at c6b8cbd); one line per set:
# the set, merged exactly, (kept exactly, whether the fragments' surface was put back or why not), printable
import glob, sys, json
from chrepair.repair import repair, RepairRefused
rows = []
for folder in sorted(glob.glob("/tmp/rs/r3/*-fragments-fragments-*")):
    try:
        r = repair(sorted(glob.glob(folder + "/*.ply")), None)
    except RepairRefused as exc:
        print(folder.split("/")[-1], "refused", flush=True); continue
    ps = r.union.get("pieces_surface")
    print(folder.split("/")[-1], r.merge.get("exact"), None if ps is None else (round(ps.get("kept_exactly", float("nan")), 3), ps.get("reason", "kept")[:150]), r.verdict["printable"], flush=True)
