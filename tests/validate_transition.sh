#!/usr/bin/env bash
# The cohesive transition, pinned (docs/validation.md): at I = 0.1 a run at eta = 50 is
# clustered (L_c above d, clusters of lasting contacts of hundreds of grains, mu* above 1), and
# one at eta = 0 is homogeneous (L_c below d, no lasting cluster). Usage: validate_transition.sh GS_SIM GS_ANALYZE
set -euo pipefail
sim=$1 analyze=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# Strain 24: at eta = 50 the localised flow's sigma_yy wanders slowly, and over strain 12 its
# block error sat at the 0.1 P that rheology's verdict allows (0.057-0.113 over seeds 1-4 of
# both this and the former pressure update), so the check was a coin toss.
for eta in 0 50; do
  "$sim" -N 1000 -I 0.1 --cohesion-number $eta --strain 24 --frame-every 0.1 --seed 1 \
    --initial-solid-fraction 0.5 -q -o "$work/eta$eta.h5"
  "$analyze" rheology "$work/eta$eta.h5" --json > "$work/eta$eta.rheology.json"
  "$analyze" tessellate "$work/eta$eta.h5" -o "$work/eta$eta.tess.h5" > /dev/null
  "$analyze" correlate "$work/eta$eta.tess.h5" --from-strain 4 --json > "$work/eta$eta.correlate.json"
  "$analyze" clusters "$work/eta$eta.h5" --from-strain 4 --bond lasting --json > "$work/eta$eta.clusters.json"
done
/usr/bin/python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
def load(eta, part):
    return json.load(open(f"{work}/eta{eta}.{part}.json"))
failures, passes = [], []
def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    (passes if ok else failures).append(what)
for eta, clustered in ((0, False), (50, True)):
    r, c, k = load(eta, "rheology"), load(eta, "correlate"), load(eta, "clusters")
    lc = c["correlation_length"]["scale"]
    size = k["mass_weighted_size"]["mean"]
    mu = r["effective_friction"]["mean"]
    print(f"eta {eta}: L_c {lc}, lasting-cluster size {size}, mu* {mu}, flow {r['flow_state']}")
    check(r["steady"], f"eta {eta}: steady ({r['verdict']})")
    if clustered:
        check(lc is not None and lc > 1.0, f"eta {eta}: L_c > d")
        check(size > 50, f"eta {eta}: clusters of lasting contacts of more than 50 grains")
        check(mu > 1.0, f"eta {eta}: mu* > 1")
    else:
        check(lc is not None and lc < 1.0, f"eta {eta}: L_c < d")
        check(size < 2, f"eta {eta}: no lasting cluster")
        check(r["flow_state"] == "homogeneous", f"eta {eta}: homogeneous flow")
print(f"validate_transition: {len(passes)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
PY
