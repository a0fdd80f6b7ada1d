"""Reduces a campaign to one small HDF5 archive: per run the averages with errors, F(R), P(D),
L_c and D_p with their fit verdicts; the dilatancy and friction laws; a few snapshot frames
with their local solid fractions. The figures are drawn from this file alone.

Usage: reduce_campaign.py --runs DIR --laws laws.json --snapshots "I:eta,..." --output OUT.h5
       ANALYSIS.json...
"""
import argparse
import json
import os

import h5py
import numpy as np

parser = argparse.ArgumentParser()
parser.add_argument("--runs", required=True)
parser.add_argument("--laws", required=True)
parser.add_argument("--snapshots", default="")
parser.add_argument("--output", required=True)
parser.add_argument("analyses", nargs="+")
args = parser.parse_args()

os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
temporary = args.output + ".tmp"
with h5py.File(temporary, "w") as out:
    out.attrs["description"] = "granshear campaign, reduced: see data/workflow/README.md"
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
        with h5py.File(tess, "r") as f:
            d = f["particles/disks"]
            s = snapshots.create_group(name)
            s["position"] = d["position/value"][-1]
            s["radius"] = d["radius"][:]
            s["local_solid_fraction"] = d["local_solid_fraction/value"][-1]
            s["edges"] = d["box/edges/value"][-1]
            s.attrs["inertial_number"] = float(i)
            s.attrs["cohesion_number"] = float(e)
os.replace(temporary, args.output)
