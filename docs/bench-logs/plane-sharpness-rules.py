"""Experiment (issue 10): the score rule with a second chance for sharp optima; every single-feature rule that accepts no non-symmetric case, best first."""
import json, itertools, sys
import numpy as np
sys.path.insert(0,'.')
from benchmarks import refusal
from chrepair.verdict import Thresholds
# usage: PYTHONPATH=. python docs/bench-logs/plane-sharpness-rules.py docs/bench-logs/rim-fit-rows.json docs/bench-logs/plane-sharpness-rows.json
rows = {(r['group'],r['mesh'],r['kind']): r for r in json.load(open(sys.argv[1]))}
sharp = {(r['group'],r['mesh'],r['kind']): r for r in json.load(open(sys.argv[2]))}
def feats(s):
    b=s['best']
    return {'s01':s['shift0.01_max']/b,'s02':s['shift0.02_max']/b,'s04':s['shift0.04_max']/b,'r4':s['rot4_max']/b,'r8':s['rot8_max']/b,'r15':s['rot15_max']/b,
            'rnd90':s['random_p90']/b,'rndmax':s['random_max']/b, 'sr':(s['shift0.02_max']+s['rot8_max'])/(2*b)}
def other_reasons(r, th):
    # every rule but the score's own
    rs = [x for x in refusal.decide(r, th) if x != 'weak-mirror-agreement']
    # the overlap part of weak-mirror-agreement
    if r.get('overlap', 1) < th.min_overlap: rs.append('overlap')
    return rs
th = Thresholds()
def evaluate(accept_score):
    out={'sym_partial_right_refused':0,'sym_partial_right':0,'wrong_acc':0,'nonsym_acc':0,'frag_acc':0,'frag':0,'complete_refused':0, 'who':[]}
    for k,r in rows.items():
        if 'score' not in r: continue
        s = sharp.get(k)
        ok_score = accept_score(r['score'], feats(s) if s else None)
        acc = ok_score and not other_reasons(r, th)
        g=r['group']
        right = r.get('angle',99) < 5 and r.get('offset',1) < 0.02
        if g=='symmetric':
            if r['kind'].startswith('0%'):
                out['complete_refused'] += (not acc) and right
            elif right:
                out['sym_partial_right'] += 1; out['sym_partial_right_refused'] += not acc
            if acc and not right: out['wrong_acc'] += 1; out['who'].append(('WRONG',)+k)
        elif g=='fragments':
            out['frag'] += 1; out['frag_acc'] += acc
            if acc and not right: out['wrong_acc'] += 1
        elif g=='not-symmetric':
            out['nonsym_acc'] += acc
            if acc: out['who'].append(k)
    return out
base = evaluate(lambda sc, f: sc >= 0.67)
print('baseline 0.67', {k:v for k,v in base.items()})
print('baseline 0.6', {k:v for k,v in evaluate(lambda sc,f: sc>=0.6).items() if k!='who'})
best=[]
for fname in ['s01','s02','s04','r4','r8','r15','rnd90','rndmax','sr']:
    vals = sorted({round(feats(s)[fname],2) for s in sharp.values()})
    for lo in (0.45,0.5,0.55,0.6):
        for L in vals:
            e = evaluate(lambda sc,f,lo=lo,L=L,fn=fname: sc>=0.67 or (sc>=lo and f is not None and f[fn] <= L))
            if e['nonsym_acc']==0 and e['wrong_acc']<=base['wrong_acc']:
                best.append((e['sym_partial_right_refused']+ (e['frag']-e['frag_acc']), fname, lo, L, {k:v for k,v in e.items() if k!='who'}))
best.sort(key=lambda x: x[0])
seen=set()
for b in best[:40]:
    print(b)
# per-case table
print()
for k,r in sorted(rows.items()):
    s=sharp.get(k)
    if not s or 'score' not in r: continue
    f=feats(s)
    print(f"{k[0][:6]:6s} {k[1][:12]:12s} {k[2]:22s} score {r['score']:.3f} ang {r.get('angle',-1) if r.get('angle') is not None else -1:5.1f} " + " ".join(f"{n} {f[n]:.2f}" for n in ['s01','s02','r8','r15','rndmax']) + f" other {other_reasons(r,th)}")
