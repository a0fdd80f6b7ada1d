#!/usr/bin/env bash
# Throughput of gs-sim against LAMMPS on the same scene (docs/performance.md).
# Usage: tests/bench/sim_bench.sh [BUILD_DIR] [WORK_DIR] [SIZES...]
# For each N: a dense sheared state is prepared once (cached in WORK_DIR), then gs-sim runs
# about 4e7 particle-steps from it at I = 0.1, eta = 0 and eta = 1, on 1 and 2 threads, and
# LAMMPS (Debian's lmp, pair gran/hooke/history, fix deform xy erate remap v, fix nve/sphere)
# runs the same grains, stiffness, damping, friction and time step on 1 process; so does its
# pair granular with Tsuji damping matched to e = 0.1 for every pair, as in gs-sim (the ratio
# the targets name is against gran/hooke/history, the faster of the two).
# Every figure (gs-sim and LAMMPS) is the best of REPEAT rounds (default 2), because these
# machines are noisy; each round runs every configuration once, LAMMPS included.
# The two cores of these virtual machines need not be equally fast: for long stretches one ran
# this code 28 % slower than the other. So every single-thread run (gs-sim and LAMMPS) of a
# round is pinned to one core, core 0 in odd rounds and core 1 in even ones; the script prints
# each core's best, and the ceiling of any 2-thread speed-up they allow, (v0 + v1) / max.
# The "2 processes" line runs two single-thread gs-sim at once, one on each core: their summed
# throughput over one alone is what the two cores give to independent work.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
. "$root/tests/bench/scene.sh"
bench_arguments "1000 4000 16000 64000" "$@"
repeat=${REPEAT:-2}
sim=$build/gs-sim
have_lammps=0
command -v lmp >/dev/null && have_lammps=1
pinned=0
command -v taskset >/dev/null && [ "$(nproc)" -ge 2 ] && pinned=1
mps() {  # throughput of a summary file, in millions
  /usr/bin/python3 -c "import json; print('%.2f' % (json.load(open('$1'))['particle_steps_per_second'] / 1e6))"
}
best() { printf '%s\n' "$@" | sort -g | tail -1; }
ratio() { /usr/bin/python3 -c "print('%.2f' % ($1 / $2))"; }
# What the 2-thread figures pay for every barrier and every line shared between the threads.
[ -x "$build/tests/core_latency" ] && "$build/tests/core_latency"
printf '%-7s %-4s %-8s %-14s %s\n' N eta threads "Mparticle-steps/s" note
for n in "${sizes[@]}"; do
  [ -x "$build/tests/core_latency" ] && printf '# N = %s: ' "$n" && "$build/tests/core_latency" --round-trip
  bench_scene "$sim" "$n" "$work"  # sets prep, steps, strain
  run() {  # eta threads tag [core]
    ${4:+taskset -c "$4"} "$sim" --init "$prep" --cohesion-number "$1" --strain "$strain" --frame-every 100 \
      --observe-every 100 --threads "$2" -q -o "$work/run$3.gs" --summary "$work/summary$3.json"
  }
  declare -A result=()
  [ "$have_lammps" -eq 1 ] && /usr/bin/python3 "$root/python/granshear" lammps-scene "$prep" "$work" "$steps"
  lammps_runs=""
  granular_runs=""
  for r in $(seq "$repeat"); do
    core=""
    [ "$pinned" -eq 1 ] && core=$(( (r - 1) % 2 ))
    pin=${core:+taskset -c $core}
    # LAMMPS in the same round as gs-sim, so that a change of the machine's speed during the
    # script touches both sides of the ratio alike.
    if [ "$have_lammps" -eq 1 ]; then
      $pin lmp -in "$work/in.scene" -log "$work/lammps.log" -screen none >/dev/null
      loop=$(awk '/^Loop time of/ {print $4}' "$work/lammps.log")
      lammps_runs="$lammps_runs $(/usr/bin/python3 -c "print('%.2f' % ($n * $steps / $loop / 1e6))")"
      $pin lmp -in "$work/in.granular" -log "$work/lammps.log" -screen none >/dev/null
      loop=$(awk '/^Loop time of/ {print $4}' "$work/lammps.log")
      granular_runs="$granular_runs $(/usr/bin/python3 -c "print('%.2f' % ($n * $steps / $loop / 1e6))")"
    fi
    for eta in 0 1; do
      for threads in 1 2; do
        if [ "$threads" -eq 1 ]; then run "$eta" 1 a "$core"; else run "$eta" "$threads" a; fi
        result[$eta.$threads]="${result[$eta.$threads]:-} $(mps "$work/summarya.json")"
        [ "$eta.$threads" = 0.1 ] && [ -n "$core" ] &&
          result[core$core]="${result[core$core]:-} $(mps "$work/summarya.json")"
      done
    done
    if [ "$pinned" -eq 1 ]; then run 0 1 a 0 & run 0 1 b 1 & wait
    else run 0 1 a & run 0 1 b & wait
    fi
    result[pair]="${result[pair]:-} $(/usr/bin/python3 -c "print('%.2f' % ($(mps "$work/summarya.json") + $(mps "$work/summaryb.json")))")"
  done
  for eta in 0 1; do
    for threads in 1 2; do
      v=$(best ${result[$eta.$threads]})
      printf '%-7s %-4s %-8s %-14s %s\n' "$n" "$eta" "$threads" "$v" "best of:${result[$eta.$threads]}"
      echo "$n $eta $threads $v" >>"$work/gs-sim.txt"
    done
  done
  if [ -n "${result[core0]:-}" ] && [ -n "${result[core1]:-}" ]; then
    v0=$(best ${result[core0]})
    v1=$(best ${result[core1]})
    printf '%-7s %-4s %-8s %-14s %s\n' "$n" 0 "1@core0" "$v0" "best of:${result[core0]}"
    printf '%-7s %-4s %-8s %-14s %s\n' "$n" 0 "1@core1" "$v1" "best of:${result[core1]}"
    ceiling=$(/usr/bin/python3 -c "print('%.2f' % (($v0 + $v1) / max($v0, $v1)))")
  fi
  pair=$(best ${result[pair]})
  printf '%-7s %-4s %-8s %-14s %s\n' "$n" 0 "2x1" "$pair" "2 processes of 1 thread at once, summed; best of:${result[pair]}"
  one=$(best ${result[0.1]})
  summary="speed-up on 2 threads $(ratio "$(best ${result[0.2]})" "$one") (eta 0), $(ratio "$(best ${result[1.2]})" "$(best ${result[1.1]})") (eta 1); 2 processes $(ratio "$pair" "$one")"
  [ -n "${ceiling:-}" ] && summary="$summary; the cores' speeds allow at most $ceiling"
  ceiling=""
  if [ "$have_lammps" -eq 1 ]; then
    lammps=$(best $lammps_runs)
    printf '%-7s %-4s %-8s %-14s %s\n' "$n" 0 1 "$lammps" "LAMMPS gran/hooke/history, nve/sphere; best of:$lammps_runs"
    echo "$n lammps 1 $lammps" >>"$work/gs-sim.txt"
    granular=$(best $granular_runs)
    printf '%-7s %-4s %-8s %-14s %s\n' "$n" 0 1 "$granular" "LAMMPS granular, e = 0.1 every pair (tsuji); best of:$granular_runs"
    summary="gs-sim/LAMMPS on 1 thread $(ratio "$one" "$lammps") (granular: $(ratio "$one" "$granular")); $summary"
  fi
  echo "# N = $n: $summary"
  unset result
done
