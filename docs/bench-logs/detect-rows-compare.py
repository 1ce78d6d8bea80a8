import re, sys
def rows(path):
    out = []
    for line in open(path):
        if "angle" in line and ("ok" in line or "FAIL" in line):
            out.append(re.sub(r"\s+\d+(\.\d+)?s(?=\s|$)", "", line.rstrip()))
    return out
for tag in "ab":
    old = rows(f"docs/bench-logs/detect-nearest-samples-{tag}.txt")
    new = rows(f"docs/bench-logs/detect-helper-kept-{tag}.txt")
    same = sum(o == n for o, n in zip(old, new))
    print(tag, "old rows", len(old), "new rows", len(new), "identical", same)
    for o, n in zip(old, new):
        if o != n:
            print("  OLD", o); print("  NEW", n)
