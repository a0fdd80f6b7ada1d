"""Merges the JSON outputs of one run's analyses (rheology, tessellate, correlate, persistence,
profile, clusters with lasting bonds and voids, clusters with tensile bonds)
into one JSON object on stdout. Usage: merge_analysis.py RUN_BASE (without extension)."""
import json
import sys

base = sys.argv[1]
merged = {}
for part in ("rheology", "tessellate", "correlate", "persistence", "profile", "clusters", "tensile"):
    with open(f"{base}.{part}.json") as f:
        merged[part] = json.load(f)
json.dump(merged, sys.stdout, indent=1)
