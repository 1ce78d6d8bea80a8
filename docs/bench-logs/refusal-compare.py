"""Compare refusal rows (--out JSON) with the rows of a first --out JSON: verdicts, shares, printable.

    python docs/bench-logs/refusal-compare.py OLD.json NEW.json [...]
"""
import json
import sys

sys.path.insert(0, ".")
from benchmarks.refusal import decide
from chrepair.verdict import Thresholds


def compare(old_path, new_paths):
    """Print each row of ``new_paths`` that differs from ``old_path``'s (or is new there), then the count of identical ones."""
    old = {(r['group'], r['mesh'], r['kind']): r for r in json.load(open(old_path))}
    th = Thresholds()
    same = 0
    new = [r for f in new_paths for r in json.load(open(f))]
    for r in new:
        o = old.get((r['group'], r['mesh'], r['kind']))
        if o is None:
            print('new case', r['group'], r['mesh'], r['kind'], 'verdict', decide(r, th) or 'repaired', 'angle', round(r.get('angle') or 0, 1), 'added', round(r.get('added_share') or 0, 4), 'printable', r.get('printable'))
            continue
        dv = (decide(o, th), decide(r, th))
        keys = ['score', 'overlap', 'angle', 'fitness', 'added_share', 'mirrored_share']
        diffs = {k: (round(o.get(k) or 0, 4), round(r.get(k) or 0, 4)) for k in keys if abs((o.get(k) or 0) - (r.get(k) or 0)) > 1e-9}
        chg = [r.get('printable'), o.get('printable')]
        if diffs or dv[0] != dv[1] or o.get('forced_reasons') != r.get('forced_reasons') or chg[0] != chg[1]:
            print(r['group'], r['mesh'], r['kind'], 'verdict', dv[0] or 'repaired', '->', dv[1] or 'repaired', diffs, o.get('forced_reasons'), '->', r.get('forced_reasons'), 'printable', o.get('printable'), '->', r.get('printable'))
        else:
            same += 1
    print('identical rows', same, 'of', len(new))


if __name__ == "__main__":
    compare(sys.argv[1], sys.argv[2:])
