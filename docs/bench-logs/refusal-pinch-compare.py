"""Each refusal row (live output) of this run against refusal-seampatch-*: reasons, score, buried, break and checked agreement, angle.
    python docs/bench-logs/refusal-pinch-compare.py NEW-SYMMETRIC-HAND.txt NEW-REST.txt   (from the repository root)
"""
import re
import sys


def parse(f):
    out = {}
    for line in open(f):
        m = re.match(r"\s+(\S+)\s+(\S+)\s+(\S+)\s+reasons (.*?)\s+score (\S+) buried (\S+) break (\S+) checked (\S+) .* angle (\S+)", line)
        if m:
            out[(m[1], m[2], m[3])] = (m[4].strip(), m[5], m[6], m[7], m[8], m[9])
    return out


old = {**parse("docs/bench-logs/refusal-seampatch-sym.txt"), **parse("docs/bench-logs/refusal-seampatch-rest.txt")}
new = {**parse(sys.argv[1]), **parse(sys.argv[2])}
same = 0
for k, v in new.items():
    o = old.get(k)
    if o is None:
        print("new", k, v)
    elif o != v:
        print(k, o, "->", v)
    else:
        same += 1
print(len(new), "compared,", same, "identical in reasons, score, buried, break and checked agreement, angle;", len(set(old) - set(new)), "rows of the old run not in this one")
