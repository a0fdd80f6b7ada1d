#!/usr/bin/env bash
# The eta = 0, I = 0.1 scene in two engines (docs/validation.md, "A second engine"): gs-sim, and
# Debian's LAMMPS (pair granular, fix nph/sphere, fix deform) started from the same gs-sim
# state, imported with gs-analyze import; then rheology, tessellate, correlate and persistence
# on both. Each stage is skipped when its output exists, so a killed run resumes.
# Usage: data/engines/run.sh [BUILD] [WORK] [N] [STRAIN]   (defaults: build, data/engines/work, 2000, 20)
# Reduced outputs: data/engines/{gs-sim,lammps}.json.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
work=${2:-$root/data/engines/work}
grains=${3:-2000}
strain=${4:-20}
out=${OUT:-$root/data/engines}
sim=$build/gs-sim
analyze=$build/gs-analyze
mkdir -p "$work"
cd "$work"
command -v lmp >/dev/null || { echo "run.sh: needs LAMMPS (apt-get install lammps)" >&2; exit 77; }

# The common start: gs-sim compacted and sheared to its steady state.
[ -e prep.h5 ] || "$sim" --grains "$grains" --inertial-number 0.1 --cohesion-number 0 --strain 6 \
  --frame-every 1 --seed 1 -q -o prep.h5
[ -e gs-sim.h5 ] || "$sim" --init prep.h5 --strain "$strain" --frame-every 0.1 -q -o gs-sim.h5
if [ ! -e lammps.h5 ]; then
  dt=$(/usr/bin/python3 -c "import h5py; v = h5py.File('prep.h5')['parameters'].attrs['time_step_absolute']; print(v.decode() if isinstance(v, bytes) else v)")
  every=$(/usr/bin/python3 -c "print(max(1, round(0.1 / 0.1 / $dt)))")          # strain 0.1 a dump
  steps=$(/usr/bin/python3 -c "print($every * round($strain / 0.1))")
  mkdir -p lammps
  /usr/bin/python3 "$root/python/granshear" lammps-scene prep.h5 lammps "$steps" --flow "$every"
  start=$(date +%s.%N)
  lmp -in lammps/in.flow -log lammps/log.lammps -screen none
  echo "lammps wall seconds $(/usr/bin/python3 -c "import time; print(round(time.time() - $start, 1))")" \
    >lammps/wall.txt
  "$analyze" import lammps/grains.dump --contacts lammps/contacts.dump \
    --contact-columns 'id1=c_pairs[1],id2=c_pairs[2],fx=c_forces[1]+c_forces[3],fy=c_forces[2]+c_forces[4]' \
    --pressure 1 --shear-rate 0.1 --diameter 1 --mass 1 -o lammps.h5
fi
[ "${STAGE:-all}" = runs ] && exit 0

for engine in gs-sim lammps; do
  [ -e "$engine.rheology.json" ] || "$analyze" rheology "$engine.h5" --json >"$engine.rheology.json"
  [ -e "$engine.tess.h5" ] || "$analyze" tessellate "$engine.h5" -o "$engine.tess.h5"
  [ -e "$engine.correlate.json" ] || "$analyze" correlate "$engine.tess.h5" --json >"$engine.correlate.json"
  [ -e "$engine.persistence.json" ] || "$analyze" persistence "$engine.h5" --max-lag 40 --json \
    >"$engine.persistence.json"
done
/usr/bin/python3 "$root/python/granshear" engines "$work" "$out" | tee "$out/table.md"
