import numpy as np, sys, time, json
from chrepair import seams
d = np.load(sys.argv[1])
t = time.perf_counter()
V, F, rep = seams.clean_seams(d["V"], d["F"], float(d["diag"]), original=(d["V0"], d["F0"]))
print(round(time.perf_counter() - t, 1), json.dumps(rep.to_dict()))
np.savez(sys.argv[2], V=V, F=F)
