"""Reduces the two-engine comparison of data/engines/run.sh: for gs-sim and LAMMPS, the steady
state's nu, mu*, z (rheology), L_c (correlate) and D_p (persistence) with their error bars, and
LAMMPS's own stress from its virial (its log) beside the stress recomputed from its dump local.
Writes OUT/two_engines.json and prints the table of docs/validation.md ("A second engine").
Usage: granshear engines WORK OUT"""
import argparse
import json
import math
import os

import numpy as np

import granshear

ENGINES = ("gs-sim", "lammps")


def block_error(series):
    """Standard error of the mean of a correlated series by blocking, as gs-analyze computes it
    for its own series (granshear.block_average): here for LAMMPS's thermo rows, which are in
    its log, not in a trajectory."""
    return granshear.block_average(np.asarray(series, float))["error"]


def lammps_virial(log, from_time):
    """LAMMPS's thermo rows (step time pyy pxy ly xy virial_yy virial_xy) from `from_time` on."""
    rows, columns = [], None
    with open(log) as f:
        for line in f:
            words = line.split()
            if words[:2] == ["Step", "Time"]:
                columns = words
                continue
            if columns and len(words) == len(columns):
                try:
                    rows.append([float(w) for w in words])
                except ValueError:
                    columns = None
            elif columns and words[:1] == ["Loop"]:
                columns = None
    rows = np.array(rows)
    return rows[rows[:, 1] >= from_time]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear engines", description=__doc__)
    parser.add_argument("work")
    parser.add_argument("out")
    o = parser.parse_args(argv)
    result = {}
    for engine in ENGINES:
        base = os.path.join(o.work, engine)
        with open(base + ".rheology.json") as f:
            r = json.load(f)
        with open(base + ".correlate.json") as f:
            c = json.load(f)
        with open(base + ".persistence.json") as f:
            p = json.load(f)["runs"][0]
        result[engine] = {
            "steady_from_strain": r["steady_from_strain"],
            "steady_samples": r["steady_samples"],
            "verdict": r["verdict"],
            "solid_fraction": r["solid_fraction"],
            "sigma_yy": r["sigma_yy"],
            "effective_friction": r["effective_friction"],
            "coordination": r["coordination"],
            "correlation_length": {"mean": c["correlation_length"]["scale"],
                                   "error": c["correlation_length"]["scale_error"],
                                   "frames": c["frames"], "from_strain": c["from_strain"]},
            "persistence_strain": {"mean": p["persistence_strain"]["scale"],
                                   "error": p["persistence_strain"]["scale_error"],
                                   "frames": p["frames"], "from_strain": p["from_strain"]},
        }
    # LAMMPS's own stress over the same steady state (time = strain / gamma-dot, gamma-dot = 0.1).
    rows = lammps_virial(os.path.join(o.work, "lammps", "log.lammps"),
                         result["lammps"]["steady_from_strain"] / 0.1)
    pyy, pxy, vyy, vxy = rows[:, 2], rows[:, 3], rows[:, 6], rows[:, 7]
    mu = -vxy.mean() / pyy.mean()
    result["lammps"]["own_stress"] = {
        "samples": len(rows),
        "sigma_yy": {"mean": pyy.mean(), "error": block_error(pyy)},
        "contact_sigma_yy": {"mean": vyy.mean(), "error": block_error(vyy)},
        "contact_mu": {"mean": mu, "error": block_error((-vxy - mu * pyy) / pyy.mean())},
    }
    with open(os.path.join(o.out, "two_engines.json"), "w") as f:
        json.dump(result, f, indent=1)

    def cell(e, digits):
        if e["mean"] is None:
            return "fit rejected"
        return f"{e['mean']:.{digits}f} ± {e['error']:.{digits}f}"

    g, l = result["gs-sim"], result["lammps"]
    print("| quantity | gs-sim | LAMMPS | difference / combined error |")
    print("|---|---|---|---|")
    for name, key, digits in (("ν", "solid_fraction", 4), ("σ_yy / P", "sigma_yy", 4),
                              ("μ*", "effective_friction", 4), ("z", "coordination", 3),
                              ("L_c / d", "correlation_length", 3), ("D_p", "persistence_strain", 2)):
        a, b = g[key], l[key]
        z = "–" if None in (a["mean"], b["mean"]) else \
            f"{(b['mean'] - a['mean']) / math.hypot(a['error'], b['error']):+.1f}"
        print(f"| {name} | {cell(a, digits)} | {cell(b, digits)} | {z} |")
    own = l["own_stress"]
    print(f"\nLAMMPS's own virial over the same state: σ_yy = {cell(own['sigma_yy'], 4)}, "
          f"contact μ* = {cell(own['contact_mu'], 4)} ({own['samples']} thermo rows)")


if __name__ == "__main__":
    main()
