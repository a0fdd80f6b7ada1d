#!/usr/bin/env bash
# gs-sim against N, up to a million grains (docs/performance.md, "A million grains").
# Usage: tests/bench/scale_bench.sh [BUILD_DIR] [WORK_DIR] [SIZES...]
# For each N (default 10000 100000 1000000): a dense sheared state from the random start
# (tests/bench/scene.sh, cached in WORK_DIR), then STEPS steps (default 3000) from it at I = 0.1
# on 1 and 2 threads, writing a frame at the start and the end. Prints the throughput (particle
# steps per second), the peak resident memory per grain, and the time of every analysis on the
# dense frame. Runs of 1e6 grains take about 20 minutes to prepare and 1-2 minutes each.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
. "$root/tests/bench/scene.sh"
bench_arguments "10000 100000 1000000" "$@"
steps=${STEPS:-3000}
sim=$build/gs-sim
analyze=$build/gs-analyze
peak() { awk '/Maximum resident set size/ {print $6}' "$1"; }  # kB
mps() { /usr/bin/python3 -c "import json; print('%.2f' % (json.load(open('$1'))['particle_steps_per_second'] / 1e6))"; }
printf '%-8s %-8s %-10s %-20s %s\n' N threads contacts "Mparticle-steps/s" "peak bytes/grain"
for n in "${sizes[@]}"; do
  bench_scene "$sim" "$n" "$work"  # prep, and dt via strain of 4e7 particle-steps
  strain=$(/usr/bin/python3 -c "import h5py; p = h5py.File('$prep')['parameters'].attrs; print($steps * 0.1 * float(p['time_step_absolute'].decode()))")
  contacts=$(/usr/bin/python3 -c "import h5py; f = h5py.File('$prep'); o = f['contacts/offset']; print(o[-1] - o[-2])")
  for threads in 1 2; do
    /usr/bin/time -v "$sim" --init "$prep" --strain "$strain" --frame-every "$strain" --observe-every "$strain" \
      --checkpoint-every "$strain" --threads "$threads" -q -o "$work/scale.gs" --summary "$work/scale.json" \
      2>"$work/scale.time"
    printf '%-8s %-8s %-10s %-20s %s\n' "$n" "$threads" "$contacts" "$(mps "$work/scale.json")" \
      "$(( $(peak "$work/scale.time") * 1024 / n ))"
  done
  # Every analysis on the dense frame (the last of the prepared state), with its time and peak
  # memory per grain.
  "$analyze" cat "$prep" --frames -1: -o "$work/dense.gs"
  timed() {  # timed LABEL COMMAND...: wall time, peak memory per grain, exit status
    local label=$1 start end status=0
    shift
    start=$(date +%s.%N)
    /usr/bin/time -v "$@" >/dev/null 2>"$work/scale.time" || status=$?
    end=$(date +%s.%N)
    printf '  %-34s %8.2f s  %6s bytes/grain  exit %s\n' "$label" \
      "$(/usr/bin/python3 -c "print($end - $start)")" "$(( $(peak "$work/scale.time") * 1024 / n ))" "$status"
  }
  d=$work/dense.gs
  timed info "$analyze" info "$d"
  timed "tessellate -o" "$analyze" tessellate "$d" -o "$work/dense-tess.h5"
  timed "correlate (fft)" "$analyze" correlate "$d" --from-strain 0
  timed "correlate --method grains" "$analyze" correlate "$work/dense-tess.h5" --method grains --from-strain 0
  timed "clusters" "$analyze" clusters "$d" --from-strain 0
  timed "profile" "$analyze" profile "$d" --from-strain 0 --shear-rate 0.1
  timed "persistence (prepared run)" "$analyze" persistence "$prep" --from-strain 0
  timed "rheology (prepared run)" "$analyze" rheology "$prep"
  rm -f "$work/scale.gs" "$work/dense.gs" "$work/dense-tess.h5"
done
