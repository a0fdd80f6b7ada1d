"""Compares two campaigns that differ only in the seed, run by run: for ν, μ*, L_c and D_p the
difference, the combined error bar sqrt(e1² + e2²) and their ratio z. If the block-average
error bars are right, z is of order 1 (|z| < 2 in about 95 % of the runs).
Usage: granshear seed-check RUNS_A RUNS_B   (directories of *.analysis.json); prints a markdown table."""
import argparse
import glob
import json
import math
import os
import sys


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear seed-check", description=__doc__)
    parser.add_argument("first", help="directory of *.analysis.json of one seed")
    parser.add_argument("second", help="the same of the other seed")
    args = parser.parse_args(argv)
    first, second = args.first, args.second


    def quantities(analysis):
        r = analysis["rheology"]
        c = analysis["correlate"]["correlation_length"]
        p = analysis["persistence"]["runs"][0]["persistence_strain"]
        return {"ν": (r["solid_fraction"]["mean"], r["solid_fraction"]["error"]),
                "μ*": (r["effective_friction"]["mean"], r["effective_friction"]["error"]),
                "L_c": (c["scale"], c["scale_error"]),
                "D_p": (p["scale"], p["scale_error"])}


    rows, zs = [], {}
    for path in sorted(glob.glob(os.path.join(second, "*.analysis.json"))):
        name = os.path.basename(path)[:-len(".analysis.json")]
        other = os.path.join(first, name + ".analysis.json")
        if not os.path.exists(other):
            continue
        with open(other) as f:
            a = quantities(json.load(f))
        with open(path) as f:
            b = quantities(json.load(f))
        cells = [name]
        for key in a:
            (m1, e1), (m2, e2) = a[key], b[key]
            if m1 is None or m2 is None:
                cells.append("— (fit rejected)")
                continue
            z = (m2 - m1) / math.hypot(e1, e2)
            zs.setdefault(key, []).append(z)
            digits = 4 if key == "ν" else 3
            cells.append(f"{m1:.{digits}f} / {m2:.{digits}f} (z = {z:+.1f})")
        rows.append(cells)
    print("| run | ν (seed 1 / seed 2) | μ* | L_c / d | D_p |")
    print("|---|---|---|---|---|")
    for cells in rows:
        print("| " + " | ".join(cells) + " |")
    print()
    for key, values in zs.items():
        rms = math.sqrt(sum(z * z for z in values) / len(values))
        print(f"* {key}: RMS z = {rms:.2f} over {len(values)} runs, largest |z| = "
              f"{max(abs(z) for z in values):.1f}")


if __name__ == "__main__":
    main()
