#!/usr/bin/env bash
# Two seeds in the same flow state agree within the cluster measures' error bars
# (docs/validation.md, "Five seeds"): at I = 0.1, eta = 30, the campaign's N = 2000, strain 80 and
# frame interval, seeds 3 and 4 give lasting clusters (duration 1) whose mass-weighted size,
# largest fraction and number per frame differ by less than three combined error bars, and
# the size's blocking error reached its plateau. (Seed 2 sits in another state at every
# eta >= 20, 42 % larger clusters at eta = 30: one run's error bar holds within its state.)
# Usage: validate_seeds.sh GS_SIM GS_ANALYZE
set -euo pipefail
sim=$1 analyze=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for seed in 3 4; do
  "$sim" -N 2000 -I 0.1 --cohesion-number 30 --strain 80 --frame-every 0.1 --seed $seed \
    --initial-solid-fraction 0.5 -q -o "$work/seed$seed.h5"
  "$analyze" clusters "$work/seed$seed.h5" --bond lasting --duration 1 --json > "$work/seed$seed.json" 2> "$work/seed$seed.err"
done
/usr/bin/python3 - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
a, b = (json.load(open(f"{work}/seed{s}.json")) for s in (3, 4))
failed = 0
for key in ("mass_weighted_size", "largest_fraction", "clusters_per_frame"):
    (m1, e1), (m2, e2) = (a[key]["mean"], a[key]["error"]), (b[key]["mean"], b[key]["error"])
    z = (m2 - m1) / math.hypot(e1, e2)
    ok = abs(z) < 3 and e1 > 0 and e2 > 0
    failed += not ok
    print(("ok   " if ok else "FAIL ") + f"{key}: {m1:.4g} +- {e1:.2g} / {m2:.4g} +- {e2:.2g}, z = {z:+.2f}")
for s, r in ((3, a), (4, b)):
    ok = r["mass_weighted_size"]["plateau"]
    failed += not ok
    print(("ok   " if ok else "FAIL ") + f"seed {s}: the size's error reached its plateau")
sys.exit(1 if failed else 0)
PY
