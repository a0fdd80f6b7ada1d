"""Reduces a campaign to one small HDF5 archive: per run the averages with errors, F(R), P(D),
L_c and D_p with their fit verdicts, the contact network's stress parts, anisotropies and
distributions, how grains move (D_yy, MSD, D2min, when the run's motion report exists); the dilatancy and friction laws; a few snapshot frames with their local solid
fractions. The figures are drawn from this file alone.

Usage: granshear reduce --runs DIR --laws laws.json --snapshots "I:eta,..." --output OUT.h5
       ANALYSIS.json...
"""
import argparse
import json
import os

import h5py
import numpy as np

import granshear
from granshear.steps.reduce_motion import store_motion


def pair(estimate):
    return [np.nan if estimate[k] is None else estimate[k] for k in ("mean", "error")]


def store_network(g, n):
    """One run's `gs-analyze network` report: attrs as [mean, error] (anisotropies as [mean,
    error, direction in degrees]); groups stress_parts (attrs share_of_p, share_of_mu per part),
    and the distributions as datasets."""
    g.attrs["frames"] = n["frames"]
    g.attrs["friction_law"] = n["friction_law"]
    g.attrs["mu"] = pair(n["mu"])
    g.attrs["sigma_yy"] = pair(n["sigma_yy"])
    for key, value in n["anisotropy"].items():
        g.attrs[key] = pair(value) + [np.nan if value["direction_deg"] is None else value["direction_deg"]]
    for key, value in n["stress_force_fabric"].items():
        g.attrs[key] = pair(value)
    for key, value in n["contacts"].items():
        g.attrs[key] = pair(value)
    parts = g.create_group("stress_parts")
    for key, value in n["stress_parts"].items():
        h = parts.create_group(key)
        h.attrs["share_of_p"] = pair(value["share_of_p"])
        h.attrs["share_of_mu"] = pair(value["share_of_mu"])
    for group, fields in (("normal_force_distribution", ("x", "density")),
                          ("mobilisation_distribution", ("x", "density")),
                          ("angular", ("theta_deg", "density", "normal_force", "tangential_force", "branch")),
                          ("pair_correlation", ("r", "g"))):
        for field in fields:
            g[f"{group}/{field}"] = np.array(n[group][field], dtype=float)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear reduce", description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", required=True)
    parser.add_argument("--laws", required=True)
    parser.add_argument("--snapshots", default="")
    parser.add_argument("--settings", help="the campaign's settings (JSON), stored in the archive")
    parser.add_argument("--output", required=True)
    parser.add_argument("analyses", nargs="+")
    args = parser.parse_args(argv)

    os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
    temporary = args.output + ".tmp"
    with h5py.File(temporary, "w") as out:
        out.attrs["description"] = "granshear campaign, reduced: see data/workflow/README.md"
        if args.settings:
            with open(args.settings) as f:
                out.attrs["campaign_settings"] = f.read()
        runs = out.create_group("runs")
        for path in sorted(args.analyses):
            name = os.path.basename(path).replace(".analysis.json", "")
            a = json.load(open(path))
            g = runs.create_group(name)
            r = a["rheology"]
            g.attrs["inertial_number"] = r["inertial_number"]
            g.attrs["measured_inertial_number"] = r["measured_inertial_number"]
            g.attrs["cohesion_number"] = r["cohesion_number"]
            g.attrs["steady"] = r["steady"]
            g.attrs["verdict"] = r["verdict"]
            g.attrs["steady_from_strain"] = r["steady_from_strain"]
            for key in ("solid_fraction", "sigma_yy", "shear_stress", "effective_friction", "coordination"):
                g.attrs[key] = [r[key]["mean"], r[key]["error"]]
            c = a["correlate"]
            g["correlation/R"] = np.array(c["R"])
            g["correlation/F"] = np.array(c["F"])
            g["correlation"].attrs["anisotropy"] = c["anisotropy"]
            for key, value in c["correlation_length"].items():
                g["correlation"].attrs[key] = np.nan if value is None else value
            p = a["persistence"]["runs"][0]
            g["persistence/D"] = np.array(p["D"])
            g["persistence/P"] = np.array(p["P"])
            for key, value in p["persistence_strain"].items():
                g["persistence"].attrs[key] = np.nan if value is None else value
            g.attrs["hidden_grains"] = a["tessellate"]["hidden_grains"]
            run = granshear.Run(os.path.join(args.runs, f"{name}.h5"))
            g.attrs["grains"] = len(run.frame(0))
            parameters = run.parameters
            g.attrs["stiffness"] = float(parameters.get("stiffness", "1e4"))
            # The contact law's variants (docs/model.md); runs from before them had the defaults.
            g.attrs["law"] = "coulomb_limit {}, dashpot_pull {}".format(
                parameters.get("coulomb_limit", "elastic"), parameters.get("dashpot_pull", "yes"))
            for key in ("flow_state", "flow_verdict", "law_point", "localisation", "loosest_ratio"):
                g.attrs[key] = np.nan if r.get(key) is None else r[key]
            f = a["profile"]
            for key in ("s", "v_x", "solid_fraction", "sigma_xy", "sigma_yy", "local_shear_rate"):
                g[f"profile/{key}"] = np.array(f[key], dtype=float)
            for key in ("state", "verdict", "localisation", "loosest_ratio", "banded_fraction",
                        "fractured_fraction", "bins"):
                g["profile"].attrs[key] = np.nan if f[key] is None else f[key]
            for part in ("clusters", "tensile"):
                c = a[part]
                h = g.create_group(part)
                h.attrs["bond_rule"] = c["bond_rule"]
                h.attrs["duration"] = np.nan if c["duration"] is None else c["duration"]
                for key in ("mass_weighted_size", "largest_fraction", "clusters_per_frame",
                            "percolating_mass_fraction"):
                    h.attrs[key] = [np.nan if c[key][k] is None else c[key][k] for k in ("mean", "error")]
                h.attrs["percolates_x"] = c["percolates_x"]
                h.attrs["percolates_y"] = c["percolates_y"]
                h["size"] = np.array(c["size_distribution"]["size"], dtype=float)
                h["clusters_per_frame"] = np.array(c["size_distribution"]["clusters_per_frame"], dtype=float)
                for key, value in c["lifetime"].items():
                    h["size"].attrs[f"lifetime_{key}"] = np.nan if value is None else value
                if "voids" in c:
                    v = c["voids"]
                    w = g.create_group("voids")
                    w.attrs["threshold"] = v["threshold"]
                    for key in ("void_fraction", "largest_area", "voids_per_frame"):
                        w.attrs[key] = [np.nan if v[key][k] is None else v[key][k] for k in ("mean", "error")]
                    w.attrs["spans_x"] = v["spans_x"]
                    w.attrs["spans_y"] = v["spans_y"]
                    w["edges"] = np.array(v["area_distribution"]["edges"], dtype=float)
                    w["voids_per_frame"] = np.array(v["area_distribution"]["voids_per_frame"], dtype=float)
            if "network" in a:
                store_network(g.create_group("network"), a["network"])
            motion = os.path.join(args.runs, f"{name}.motion.json")
            if os.path.exists(motion):  # gs-analyze motion (docs/motion.md): D_yy, D2min
                store_motion(g.create_group("motion"), json.load(open(motion)))
        laws = out.create_group("laws")
        for entry in json.load(open(args.laws)):
            g = laws.create_group(f"eta{entry['cohesion_number']:g}")
            for key, value in entry.items():
                g.attrs[key] = np.nan if value is None else value
        snapshots = out.create_group("snapshots")
        for spec in filter(None, args.snapshots.split(",")):
            i, e = spec.split(":")
            name = f"I{i}_eta{e}"
            tess = os.path.join(args.runs, f"{name}.tess.h5")
            if not os.path.exists(tess):
                continue
            tessellated = granshear.Run(tess)
            last_frame = tessellated.frame(tessellated.frame_count - 1)
            s = snapshots.create_group(name)
            s["position"] = last_frame.position
            s["radius"] = last_frame.radius
            s["local_solid_fraction"] = last_frame.local_solid_fraction
            box = last_frame.box
            s["edges"] = np.array([[box.length, 0.0], [box.offset, box.height]])
            labels = os.path.join(args.runs, f"{name}.clusters.json")
            if os.path.exists(labels):
                last = json.load(open(labels)).get("last_frame", {})
                for key in ("cluster", "cluster_spans", "void"):
                    if key in last:
                        s[key] = np.array(last[key], dtype=np.int64)
            s.attrs["inertial_number"] = float(i)
            s.attrs["cohesion_number"] = float(e)
    os.replace(temporary, args.output)


if __name__ == "__main__":
    main()
