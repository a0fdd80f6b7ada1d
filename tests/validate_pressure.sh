#!/usr/bin/env bash
# Validation (label validate, minutes): at I = 0.1, eta = 0 the steady-state <sigma_yy> equals
# the imposed P = 1 within 2 %, and within 3 error bars (block averaging). Also prints nu, mu*.
# Usage: validate_pressure.sh GS_SIM GS_ANALYZE
set -euo pipefail
sim=$1
analyze=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$sim" -N 1000 -I 0.1 --cohesion-number 0 --strain 20 --seed 3 -q -o "$work/run.h5"
"$analyze" rheology "$work/run.h5" --json | tee "$work/rheology.json"
/usr/bin/python3 - "$work/rheology.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
p, e = r["sigma_yy"]["mean"], r["sigma_yy"]["error"]
print(f"<sigma_yy> = {p:.4f} +- {e:.4f} (steady from strain {r['steady_from_strain']:.2f})")
ok = r["steady"] and abs(p - 1) < 0.02 and abs(p - 1) < 3 * e + 1e-3 and e < 0.02
print("pressure control:", "holds" if ok else "FAILS")
sys.exit(0 if ok else 1)
PY
