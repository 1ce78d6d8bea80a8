"""Noisy point clouds repaired by a checkout, against the complete mesh (docs/benchmarks.md, "Point clouds").

``python docs/bench-logs/noisy-clouds.py make WORK`` writes the clouds into WORK; then
``python docs/bench-logs/noisy-clouds.py CHECKOUT WORK/CLOUD.ply:MESH ...`` prints, per cloud: verdict,
printable, the added share the report gives, the replica's volume over the complete mesh's, the share
of the complete mesh's samples within 1 % of the diagonal of the replica and their 99th percentile
distance, the replica's samples more than 1 % outside the complete mesh, the time.  The clouds: 60k
oriented samples (seed 3) of spot's and homer's broken half at 25 % (``damage.damage_cases``,
``broken-half-15``) and of the complete meshes, moved by N(0, sigma diagonals), written without normals.
"""
import sys, json, time, numpy as np

if sys.argv[1] == "make":
    from pathlib import Path
    from chrepair import damage
    from chrepair import mesh as M
    from chrepair.io import load_mesh
    work = Path(sys.argv[2]); work.mkdir(parents=True, exist_ok=True)
    ref = json.load(open('/work/shared/data/meshes/planes.json'))['planes']
    for name, seed, sigmas in (('spot', 0, (0.0003, 0.0005)), ('homer', 1, (0.0005,))):
        V, F = load_mesh(f'/work/shared/data/meshes/{name}.obj'); diag = M.bbox_diagonal(V)
        (_, Vc, Fc), = [c for c in damage.damage_cases(V, F, ref[name + '.obj'], 25) if c[0] == 'broken-half-15']
        for kind, (Vs, Fs) in (('broken-half', (Vc, Fc)), ('complete', (V, F))):
            P, _, _ = M.sample_surface(Vs, Fs, 60000, seed=3)
            for sigma in sigmas:
                Q = P + np.random.default_rng(seed).normal(0, sigma * diag, P.shape)
                (work / f'{name}-{kind}-sigma{sigma}.ply').write_bytes(
                    b"ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\nend_header\n" % len(Q)
                    + Q.astype('<f4').tobytes())
    sys.exit()
sys.path.insert(0, sys.argv[1])
from chrepair.repair import repair, RepairOptions
from chrepair.repair import RepairRefused
from chrepair.io import load_mesh
from chrepair import mesh as M, backends as B
cases = sys.argv[2:]
for case in cases:
    path, truth = case.split(':')
    Vt, Ft = load_mesh('/work/shared/data/meshes/' + truth)
    diag = M.bbox_diagonal(Vt)
    t = time.time()
    try:
        r = repair([path], None, RepairOptions())
    except RepairRefused as e:
        print(f'{path:28s} refused {[x["rule"] for x in e.report.verdict["reasons"]]}'); continue
    V, F = r.replica; V = V / r.scale_to_output
    Pt, _, _ = M.sample_surface(Vt, Ft, 50000, seed=9)
    d_t = B.closest_on_surface(V, F, Pt, signed=False)[2] / diag      # truth -> replica
    Pr, _, _ = M.sample_surface(V, F, 50000, seed=9)
    d_r = B.closest_on_surface(Vt, Ft, Pr, signed=True)[2] / diag     # replica -> truth, signed
    print(f'{path:28s} {r.verdict["verdict"]:9s} printable {r.verdict["printable"]} added {r.areas["added"]/r.areas["replica"]:.3f} '
          f'vol/truth {M.signed_volume(V,F)/M.signed_volume(Vt,Ft):.4f} truth within 1% {np.mean(d_t<0.01):.4f} p99 {np.percentile(d_t,99):.4f} '
          f'outside>1% {np.mean(d_r>0.01):.4f} {time.time()-t:.1f}s', flush=True)
