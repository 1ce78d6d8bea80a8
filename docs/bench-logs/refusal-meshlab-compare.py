"""Each refusal row of this run against refusal-deep-* (d3d79da): the forced reasons, score, buried share, break and checked
agreement and angle of the live output, and the verdict of the per-case table (the default thresholds of each run).
    python docs/bench-logs/refusal-meshlab-compare.py NEW-SYMMETRIC-HAND.txt NEW-REST.txt   (from the repository root)
"""
import re
import sys


def evidence(f):
    out = {}
    for line in open(f):
        m = re.match(r"\s+(\S+)\s+(\S+)\s+(\S+)\s+reasons (.*?)\s+score (\S+) buried (\S+) break (\S+) checked (\S+) .* angle (\S+)", line)
        if m:
            out[(m[1], m[2], m[3])] = (m[4].strip(), m[5], m[6], m[7], m[8], m[9])
    return out


def verdicts(f):
    out = {}
    for line in open(f):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("| ") and len(cells) >= 15 and cells[0] not in ("group", "---"):
            out[(cells[0], cells[1], cells[2])] = cells[-1]
    return out


old_files = ("docs/bench-logs/refusal-deep-sym.txt", "docs/bench-logs/refusal-deep-rest.txt")
old_e = {k: v for f in old_files for k, v in evidence(f).items()}
old_v = {k: v for f in old_files for k, v in verdicts(f).items()}
new_e = {k: v for f in sys.argv[1:] for k, v in evidence(f).items()}
new_v = {k: v for f in sys.argv[1:] for k, v in verdicts(f).items()}
same = 0
for k, v in new_e.items():
    if old_e.get(k) != v:
        print("evidence", k, old_e.get(k), "->", v)
    else:
        same += 1
print(len(new_e), "compared,", same, "identical in forced reasons, score, buried, break and checked agreement, angle")
changed = [(k, old_v.get(k), v) for k, v in new_v.items() if old_v.get(k) != v]
for k, a, b in changed:
    print("verdict", k, a, "->", b)
print(len(new_v), "verdicts compared,", len(new_v) - len(changed), "the same")
