#!/usr/bin/env bash
# A small version of data/engines/run.sh (docs/validation.md, "A second engine"): 600 grains at
# eta = 0, I = 0.1 in gs-sim and in LAMMPS from the same start, the LAMMPS run imported and
# analysed by every step. The two engines must agree in nu and mu* within four combined error
# bars, and in L_c within 0.1 d. Skipped (exit 77) without LAMMPS.
# Usage: validate_engines.sh BUILD_DIR
set -u
command -v lmp >/dev/null || { echo "validate_engines: LAMMPS not installed (apt-get install lammps)"; exit 77; }
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
OUT=$work "$root/data/engines/run.sh" "$1" "$work/runs" 600 10 >"$work/table.md" || exit 1
cat "$work/table.md"
# Every subcommand takes the imported run.
analyze=$1/gs-analyze
run=$work/runs/lammps.h5
for command in "info $run" "cat $run --frames -3: -o $work/part.gs" \
    "export $run --frames -2: -o $work/run.dump --contacts $work/run.local" "rheology $run" \
    "laws $work/runs/lammps.rheology.json $work/runs/gs-sim.rheology.json" "tessellate $run -o $work/tess.gs" \
    "correlate $run --method grains" "persistence $run" "clusters $run" "profile $run"; do
  $analyze $command >/dev/null 2>"$work/err.txt" || { echo "FAIL gs-analyze $command"; cat "$work/err.txt"; exit 1; }
done
echo "every subcommand ran on the imported LAMMPS run"
/usr/bin/python3 - "$work/two_engines.json" <<'PY'
import json, math, sys
r = json.load(open(sys.argv[1]))
g, l = r["gs-sim"], r["lammps"]
bad = []
for key in ("solid_fraction", "effective_friction"):
    a, b = g[key], l[key]
    if abs(a["mean"] - b["mean"]) > 4 * math.hypot(a["error"], b["error"]):
        bad.append(f"{key}: {a['mean']:.4f} ± {a['error']:.4f} against {b['mean']:.4f} ± {b['error']:.4f}")
a, b = g["correlation_length"]["mean"], l["correlation_length"]["mean"]
if a is None or b is None or not abs(a - b) < 0.1:
    bad.append(f"L_c: {a} against {b}")
for engine in (g, l):
    if not engine["verdict"] == "steady":
        bad.append(f"verdict: {engine['verdict']}")
print("\n".join(bad) or "the two engines agree")
sys.exit(1 if bad else 0)
PY
