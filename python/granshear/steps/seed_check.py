"""Compares campaigns that differ only in the seed, run by run.

With two directories: for ν, μ*, L_c, D_p and the lasting clusters' measures, the difference,
the combined error bar sqrt(e1² + e2²) and their ratio z. If the block-average error bars are
right, z is of order 1 (|z| < 2 in about 95 % of the runs).

With three or more: per run and measure, the seeds' mean, their scatter s (sample standard
deviation), the RMS of the runs' own error bars e, the ratio s/e (1 when the error bars are
right; its own uncertainty is about 1/sqrt(2(n - 1)) for n seeds), and how many of the runs'
errors reached their blocking plateau (docs/structure.md, "Error bars").

Usage: granshear seed-check RUNS_A RUNS_B [RUNS_C ...]   (directories of *.analysis.json);
prints markdown."""
import argparse
import glob
import json
import math
import os


def quantities(analysis):
    """(mean, error, plateau or None) of each measure of a run's analysis.json."""
    r = analysis["rheology"]
    c = analysis["correlate"]["correlation_length"]
    p = analysis["persistence"]["runs"][0]["persistence_strain"]
    out = {"ν": (r["solid_fraction"]["mean"], r["solid_fraction"]["error"], None),
           "μ*": (r["effective_friction"]["mean"], r["effective_friction"]["error"], None),
           "L_c": (c["scale"], c["scale_error"], None),
           "D_p": (p["scale"], p["scale_error"], None)}
    clusters = analysis.get("clusters", {})
    for key, name in (("mass_weighted_size", "cluster size"), ("largest_fraction", "largest fraction"),
                      ("clusters_per_frame", "clusters per frame")):
        if key in clusters:
            e = clusters[key]
            out[name] = (e["mean"], e["error"], e.get("plateau"))
    return out


def runs_of(directory):
    found = {}
    for path in sorted(glob.glob(os.path.join(directory, "*.analysis.json"))):
        with open(path) as f:
            found[os.path.basename(path)[:-len(".analysis.json")]] = quantities(json.load(f))
    return found


def digits(key):
    return 4 if key == "ν" else 3


def pair(first, second):
    rows, zs = [], {}
    keys = None
    for name, b in second.items():
        if name not in first:
            continue
        a = first[name]
        keys = keys or [k for k in a if k in b]
        cells = [name]
        for key in keys:
            (m1, e1, _), (m2, e2, _) = a[key], b[key]
            if m1 is None or m2 is None:
                cells.append("— (fit rejected)")
                continue
            z = (m2 - m1) / math.hypot(e1, e2)
            zs.setdefault(key, []).append(z)
            cells.append(f"{m1:.{digits(key)}f} / {m2:.{digits(key)}f} (z = {z:+.1f})")
        rows.append(cells)
    if not rows:
        return
    print("| run | " + " | ".join(f"{k} (seed 1 / seed 2)" if i == 0 else k for i, k in enumerate(keys)) + " |")
    print("|---" * (len(keys) + 1) + "|")
    for cells in rows:
        print("| " + " | ".join(cells) + " |")
    print()
    for key, values in zs.items():
        rms = math.sqrt(sum(z * z for z in values) / len(values))
        print(f"* {key}: RMS z = {rms:.2f} over {len(values)} runs, largest |z| = "
              f"{max(abs(z) for z in values):.1f}")


def ensemble(campaigns):
    names = sorted(set.intersection(*(set(c) for c in campaigns)))
    print("| run | measure | seeds' mean | scatter s | RMS error bar e | s / e | plateaus |")
    print("|---|---|---|---|---|---|---|")
    for name in names:
        for key in campaigns[0][name]:
            values = [c[name].get(key) for c in campaigns]
            if any(v is None or v[0] is None for v in values):
                continue
            n = len(values)
            means = [v[0] for v in values]
            mean = sum(means) / n
            s = math.sqrt(sum((m - mean) ** 2 for m in means) / (n - 1))
            e = math.sqrt(sum(v[1] ** 2 for v in values) / n)
            flags = [v[2] for v in values if v[2] is not None]
            plateaus = f"{sum(flags)} of {len(flags)}" if flags else "—"
            d = digits(key)
            print(f"| {name} | {key} | {mean:.{d}f} | {s:.{d}f} | {e:.{d}f} | "
                  f"{s / e if e > 0 else math.inf:.1f} | {plateaus} |")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear seed-check", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("campaigns", nargs="+", help="directories of *.analysis.json, one per seed")
    args = parser.parse_args(argv)
    if len(args.campaigns) < 2:
        parser.error("give two directories or more")
    campaigns = [runs_of(d) for d in args.campaigns]
    if len(campaigns) == 2:
        pair(*campaigns)
    else:
        ensemble(campaigns)


if __name__ == "__main__":
    main()
