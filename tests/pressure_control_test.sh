#!/usr/bin/env bash
# The pressure control holds for the contact-law variants (docs/model.md, "Pressure control"):
# N = 1000, I = 0.1, eta = 10, strain 12, at the default g_P. The default law is the baseline;
# the frictionless law and the total-force Coulomb limit, whose lasting unfrictioned contacts
# raise the dashpots' loop gain above 1, must each give a steady flow with <sigma_yy> = P within
# two of its block-average error bars (an error bar below 0.03 P: a wild series cannot pass on
# its width) and a spread of sigma_yy over the steady state no more than twice the default's.
# Usage: pressure_control_test.sh GS_SIM GS_ANALYZE
set -euo pipefail
sim=$1
analyze=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common=(-N 1000 -I 0.1 --cohesion-number 10 --strain 12 --seed 2 --threads 1 -q)
"$sim" "${common[@]}" -o "$work/default.h5" &
"$sim" "${common[@]}" --friction 0 -o "$work/frictionless.h5" &
wait
"$sim" "${common[@]}" --coulomb-limit total -o "$work/total.h5"
for run in default frictionless total; do
  "$analyze" rheology "$work/$run.h5" --json > "$work/$run.json"
done
/usr/bin/python3 - "$work" <<'PY'
import json, sys
import h5py
import numpy as np

work = sys.argv[1]
def measure(run):
    r = json.load(open(f"{work}/{run}.json"))
    with h5py.File(f"{work}/{run}.h5", "r") as f:
        strain = f["observables/strain/value"][()] if "observables/strain" in f else None
        time = f["observables/stress/time"][()]
        sigma = f["observables/stress/value"][:, 1, 1]
    # The steady state rheology detected, in strain = I t (P = m = d = 1).
    steady = sigma[0.1 * time >= r["steady_from_strain"] - 1e-9]
    return r, float(np.std(steady))

base, base_spread = measure("default")
print(f"default law: <sigma_yy> = {base['sigma_yy']['mean']:.4f} +- {base['sigma_yy']['error']:.4f}, "
      f"spread {base_spread:.3f}, {base['verdict']}")
failures = 0
for run in ("frictionless", "total"):
    r, spread = measure(run)
    mean, error = r["sigma_yy"]["mean"], r["sigma_yy"]["error"]
    ok = (r["steady"] and abs(mean - 1.0) <= 2 * error and error < 0.03
          and spread <= 2 * base_spread)
    print(f"{run}: <sigma_yy> = {mean:.4f} +- {error:.4f}, spread {spread:.3f} "
          f"(limit {2 * base_spread:.3f}), {r['verdict']}: {'holds' if ok else 'FAILS'}")
    failures += not ok
sys.exit(1 if failures else 0)
PY
