"""Merges the JSON outputs of one run's analyses (rheology, tessellate, correlate, persistence,
profile, clusters with lasting bonds and voids, clusters with tensile bonds, the contact network)
into one JSON object on stdout. Usage: granshear merge RUN_BASE (without extension)."""
import argparse
import json
import sys


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear merge", description=__doc__)
    parser.add_argument("base", help="RUN_BASE, the reports' common path without extension")
    base = parser.parse_args(argv).base
    merged = {}
    for part in ("rheology", "tessellate", "correlate", "persistence", "profile", "clusters", "tensile", "network"):
        with open(f"{base}.{part}.json") as f:
            merged[part] = json.load(f)
    json.dump(merged, sys.stdout, indent=1)


if __name__ == "__main__":
    main()
