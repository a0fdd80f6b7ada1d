#!/usr/bin/env bash
# A/B throughput of two gs-sim builds on sim_bench.sh's scene, in one sitting, interleaved:
# every round runs each configuration with build A then build B (B first in even rounds), each
# single-thread run pinned to the round's core, and the figures are the best of REPEAT rounds
# (default 3). Prints Mparticle-steps/s of A and B and their ratio B/A.
# Usage: tests/bench/engine_ab.sh BUILD_A BUILD_B [WORK_DIR] [SIZES...]
# (for a restructuring that must not change speed, A is the engine before and B after).
set -euo pipefail
a=$1/gs-sim
b=$2/gs-sim
work=${3:-$(mktemp -d)}
shift $(( $# > 3 ? 3 : $# )) || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(1000 16000)
repeat=${REPEAT:-3}
mkdir -p "$work"
. "$(dirname "$0")/scene.sh"
pinned=0
command -v taskset >/dev/null && [ "$(nproc)" -ge 2 ] && pinned=1
mps() { /usr/bin/python3 -c "import json; print('%.3f' % (json.load(open('$1'))['particle_steps_per_second'] / 1e6))"; }
best() { printf '%s\n' "$@" | sort -g | tail -1; }
printf '%-7s %-4s %-8s %-8s %-8s %s\n' N eta threads A B B/A
for n in "${sizes[@]}"; do
  bench_scene "$b" "$n" "$work"  # sets prep, steps, strain
  declare -A runs=()
  for r in $(seq "$repeat"); do
    core=""
    [ "$pinned" -eq 1 ] && core=$(( (r - 1) % 2 ))
    order="a b"
    [ $(( r % 2 )) -eq 0 ] && order="b a"
    for eta in 0 1; do
      for threads in 1 2; do
        for which in $order; do
          bin=$a
          [ "$which" = b ] && bin=$b
          pin=""
          [ "$threads" -eq 1 ] && [ -n "$core" ] && pin="taskset -c $core"
          $pin "$bin" --init "$prep" --cohesion-number "$eta" --strain "$strain" --frame-every 100 \
            --observe-every 100 --threads "$threads" -q -o "$work/run.gs" --summary "$work/s.json"
          runs[$which$eta$threads]="${runs[$which$eta$threads]:-} $(mps "$work/s.json")"
        done
      done
    done
  done
  for eta in 0 1; do
    for threads in 1 2; do
      va=$(best ${runs[a$eta$threads]})
      vb=$(best ${runs[b$eta$threads]})
      printf '%-7s %-4s %-8s %-8s %-8s %s\n' "$n" "$eta" "$threads" "$va" "$vb" \
        "$(/usr/bin/python3 -c "print('%.3f' % ($vb / $va))")"
    done
  done
  unset runs
done
