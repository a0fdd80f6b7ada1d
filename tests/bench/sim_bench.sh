#!/usr/bin/env bash
# Throughput of gs-sim against LAMMPS on the same scene (docs/performance.md).
# Usage: tests/bench/sim_bench.sh [BUILD_DIR] [WORK_DIR] [SIZES...]
# For each N: a dense sheared state is prepared once (cached in WORK_DIR), then gs-sim runs
# about 4e7 particle-steps from it at I = 0.1, eta = 0 and eta = 1, on 1 and 2 threads, and
# LAMMPS (Debian's lmp, pair gran/hooke/history, fix deform xy erate remap v, fix nve/sphere)
# runs the same grains, stiffness, damping, friction and time step on 1 process.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
work=${2:-$root/build/bench}
shift $(( $# > 2 ? 2 : $# )) || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 4000 16000 64000)
mkdir -p "$work"
sim=$build/gs-sim
have_lammps=0
command -v lmp >/dev/null && have_lammps=1
rate=0.1
printf '%-7s %-4s %-8s %-14s %s\n' N eta threads "Mparticle-steps/s" note
for n in "${sizes[@]}"; do
  prep=$work/prep$n.h5
  [ -e "$prep" ] || "$sim" -N "$n" --strain 1.2 --pressure-damping 10 --initial-solid-fraction 0.5 \
    --frame-every 0.6 -q -o "$prep"
  steps=$(( 40000000 / n ))
  for eta in 0 1; do
    for threads in 1 2; do
      # strain = steps x shear rate x dt; dt from the prepared run's parameters
      dt=$(/usr/bin/python3 -c "import h5py; print(h5py.File('$prep')['parameters'].attrs['time_step_absolute'].decode())")
      strain=$(/usr/bin/python3 -c "print($steps * $rate * $dt)")
      OMP_WAIT_POLICY=active "$sim" --init "$prep" --cohesion-number "$eta" --strain "$strain" \
        --frame-every 100 --observe-every 100 --threads "$threads" -q -o "$work/run.gs" \
        --summary "$work/summary.json"
      mps=$(/usr/bin/python3 -c "import json; print('%.2f' % (json.load(open('$work/summary.json'))['particle_steps_per_second'] / 1e6))")
      printf '%-7s %-4s %-8s %-14s\n' "$n" "$eta" "$threads" "$mps"
      echo "$n $eta $threads $mps" >>"$work/gs-sim.txt"
    done
  done
  if [ "$have_lammps" -eq 1 ]; then
    /usr/bin/python3 "$root/tests/bench/lammps_scene.py" "$prep" "$work" "$steps"
    lmp -in "$work/in.scene" -log "$work/lammps.log" -screen none >/dev/null
    loop=$(awk '/^Loop time of/ {print $4}' "$work/lammps.log")
    mps=$(/usr/bin/python3 -c "print('%.2f' % ($n * $steps / $loop / 1e6))")
    printf '%-7s %-4s %-8s %-14s %s\n' "$n" 0 1 "$mps" "LAMMPS gran/hooke/history, nve/sphere"
    echo "$n lammps 1 $mps" >>"$work/gs-sim.txt"
  fi
done
