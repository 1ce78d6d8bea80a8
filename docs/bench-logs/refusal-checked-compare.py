"""Each refusal row (live output) of this run against refusal-offsets-*: reasons, score, buried, break agreement, angle.
    python docs/bench-logs/refusal-checked-compare.py NEW-SYMMETRIC-HAND.txt NEW-REST.txt   (from the repository root)
"""
import re, sys
def parse(f):
    out={}
    for line in open(f):
        m=re.match(r"\s+(\S+)\s+(\S+)\s+(\S+)\s+reasons (.*?)\s+score (\S+) buried (\S+) break (\S+) (?:checked (\S+) )?.* angle (\S+)",line)
        if m: out[(m[1],m[2],m[3])]=(m[4].strip(),m[5],m[6],m[7],m[8],m[9])
    return out
old={**parse("docs/bench-logs/refusal-offsets-symmetric-hand.txt"),**parse("docs/bench-logs/refusal-offsets-rest.txt")}
new={**parse(sys.argv[1]),**parse(sys.argv[2])}
same=0
for k,v in new.items():
    o=old.get(k)
    if o is None: print("new", k, v); continue
    if (o[0],o[1],o[2],o[3],o[5])!=(v[0],v[1],v[2],v[3],v[5]): print(k, o[0], o[1:4], o[5], "->", v[0], v[1:5], v[5])
    else: same+=1
print(len(new),"compared,", same, "identical in reasons, score, buried, break agreement, angle")
