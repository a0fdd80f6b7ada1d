"""Reduces the motion reports of a campaign (gs-analyze motion --json, docs/motion.md) to one
small HDF5 archive: per run D_yy with its error, the MSD curves, the D2min statistics, histogram
and spatial correlation; for the snapshot runs, the D2min map of their last window. Runs
without a report yet are left out (the archive grows as the campaign does).

Usage: granshear reduce-motion --runs DIR --snapshots "I:eta,..." --output OUT.h5 MOTION.json...
"""
import argparse
import json
import os

import h5py
import numpy as np

import granshear


def number(value):
    return np.nan if value is None else value


def store_motion(g, m):
    """One run's motion report into group g: attrs (D_yy as [mean, error], the fit range, the
    D2min statistics) and datasets (lags, MSD, histogram, correlation)."""
    d = m["diffusion"]
    g.attrs["D_yy"] = [number(d["D_yy"]), number(d["error"])]
    g.attrs["fit_range"] = [d["fit_from"], d["fit_to"]]
    g.attrs["origins"] = d["origins"]
    g.attrs["linearity"] = number(d["linearity"])
    for key in ("frames", "from_strain", "frame_interval", "affine_flow", "image_counts_reconstructed"):
        g.attrs[key] = number(m[key])
    g["strain_lag"] = np.array(m["strain_lag"], dtype=float)
    g["msd_y"] = np.array(m["msd_y"], dtype=float)
    g["msd_x"] = np.array(m["msd_x"], dtype=float)
    q = m["d2min"]
    for key in ("window", "cutoff", "windows", "residuals", "skipped", "mean", "median", "p90"):
        g.attrs[f"d2min_{key}"] = number(q[key])
    g.attrs["d2min_correlation_length"] = [number(q["correlation_length"]["scale"]),
                                           number(q["correlation_length"]["scale_error"])]
    for key in ("histogram_edges", "histogram", "r", "correlation"):
        g[f"d2min/{key}"] = np.array(q[key], dtype=float)


def last_window(path):
    """The rows (strain id x y d2min neighbours) of the last window of a --grain-values file."""
    table = np.loadtxt(path, comments="#", ndmin=2)
    return table[table[:, 0] == table[-1, 0]]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear reduce-motion", description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", required=True)
    parser.add_argument("--snapshots", default="")
    parser.add_argument("--output", required=True)
    parser.add_argument("reports", nargs="*")
    args = parser.parse_args(argv)
    temporary = args.output + ".tmp"
    with h5py.File(temporary, "w") as out:
        out.attrs["description"] = "granshear campaign, motion reduced: see docs/motion.md"
        runs = out.create_group("runs")
        for path in sorted(args.reports):
            if not os.path.exists(path):
                continue
            name = os.path.basename(path).replace(".motion.json", "")
            m = json.load(open(path))
            g = runs.create_group(name)
            i, e = name[1:].split("_eta")
            g.attrs["inertial_number"] = float(i)
            g.attrs["cohesion_number"] = float(e)
            store_motion(g, m)
        maps = out.create_group("maps")
        for spec in filter(None, args.snapshots.split(",")):
            i, e = spec.split(":")
            name = f"I{i}_eta{e}"
            values = os.path.join(args.runs, f"{name}.d2min.txt")
            run_path = os.path.join(args.runs, f"{name}.h5")
            if not (os.path.exists(values) and os.path.exists(run_path)):
                continue
            rows = last_window(values)
            run = granshear.Run(run_path)
            frame = next(f for f in (run.frame(k) for k in range(run.frame_count - 1, -1, -1))
                         if abs(f.strain - rows[0, 0]) < 1e-6 * max(1.0, abs(rows[0, 0])))
            order = np.argsort(frame.id)
            radius = frame.radius[order][np.searchsorted(frame.id[order], rows[:, 1].astype(np.int64))]
            s = maps.create_group(name)
            s["position"] = rows[:, 2:4]
            s["radius"] = radius
            s["d2min"] = rows[:, 4]
            box = frame.box
            s["edges"] = np.array([[box.length, 0.0], [box.offset, box.height]])
            s.attrs["from_strain"] = rows[0, 0]
            s.attrs["window"] = runs[name].attrs["d2min_window"] if name in runs else np.nan
            s.attrs["inertial_number"] = float(i)
            s.attrs["cohesion_number"] = float(e)
    os.replace(temporary, args.output)


if __name__ == "__main__":
    main()
