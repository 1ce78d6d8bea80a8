"""The rows of the refusal run that recorded each plane's deep buried share, decided again with the band rule on it."""
import json, sys
sys.path.insert(0, ".")
from benchmarks.refusal import print_tables, summary, decide
from chrepair.verdict import Thresholds
rows = [r for f in sys.argv[1:] for r in json.load(open(f))]
for r in rows:
    if "buried_deep" in r:
        r["deep_buried"] = r.pop("buried_deep")
print_tables(rows, Thresholds(), sweep=True)
