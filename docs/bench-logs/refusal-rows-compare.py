"""Compare refusal rows (``--out`` JSON) with the logged rows of refusal-rival.json and refusal-fragments.json.

    PYTHONPATH=. python docs/bench-logs/refusal-rows-compare.py NEW.json
"""
import json, sys
old = {(r['group'], r['mesh'], r['kind']): r for f in ('docs/bench-logs/refusal-rival.json', 'docs/bench-logs/refusal-fragments.json') for r in json.load(open(f))}
new = json.load(open(sys.argv[1]))
from benchmarks.refusal import decide
from chrepair.verdict import Thresholds
th = Thresholds()
same = 0
for r in new:
    o = old.get((r['group'], r['mesh'], r['kind']))
    if o is None:
        print('no old row', r['mesh'], r['kind']); continue
    dv = (decide(o, th), decide(r, th))
    keys = ['score', 'overlap', 'angle', 'fitness', 'added_share', 'mirrored_share']
    diffs = {k: (round(o.get(k) or 0, 4), round(r.get(k) or 0, 4)) for k in keys if abs((o.get(k) or 0) - (r.get(k) or 0)) > 1e-9}
    if diffs or dv[0] != dv[1] or o.get('forced_reasons') != r.get('forced_reasons'):
        print(r['group'], r['mesh'], r['kind'], 'verdict', dv[0] or 'repaired', '->', dv[1] or 'repaired', diffs, o.get('forced_reasons'), '->', r.get('forced_reasons'))
    else:
        same += 1
print('identical rows', same, 'of', len(new))
