#!/usr/bin/env bash
# Archive input and output against the analyses (docs/performance.md, "Archive input and
# output"). Usage: tests/bench/io_bench.sh [BUILD_DIR] [WORK_DIR]
# 1. Per frame, at N = 1000, 16000 and 256000 (dense sheared states, cached in WORK_DIR):
#    reading and writing a frame (archive layouts, stream) beside every analysis kernel
#    (build/tests/bench_io).
# 2. On a 200-frame archive of 16000 grains: the whole commands info, cat, tessellate -o,
#    correlate, persistence and clusters; tessellate, correlate and clusters on 1 and 2 threads;
#    the in-process kernels over the same frames; h5py reading the whole archive.
# 3. gs-sim's output: a run with the default output against the same run writing almost
#    nothing.
# Every time is the best of REPEAT runs (default 2); the machine is noisy, so only ratios within
# one run of this script are quoted.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
work=${2:-$root/build/bench}
repeat=${REPEAT:-2}
sizes=${SIZES:-1000 16000 256000}
mkdir -p "$work"
. "$root/tests/bench/scene.sh"
sim=$build/gs-sim
analyze=$build/gs-analyze
seconds() {  # best wall time of REPEAT runs of a command, its output discarded
  local best=""
  for _ in $(seq "$repeat"); do
    local start end
    start=$(date +%s.%N)
    "$@" >/dev/null 2>&1
    end=$(date +%s.%N)
    best=$(/usr/bin/python3 -c "t = $end - $start; b = '$best'; print('%.3f' % (min(t, float(b)) if b else t))")
  done
  echo "$best"
}
ratio() { /usr/bin/python3 -c "print('%.2f' % ($1 / $2))"; }

echo "## Per frame"
preps=()
for n in $sizes; do
  bench_scene "$sim" "$n" "$work"
  preps+=("$prep")
done
"$build/tests/bench_io" "$work/io" "${preps[@]}"

echo "## A 200-frame archive of 16000 grains"
bench_scene "$sim" 16000 "$work"
run=$work/run200.h5
[ -e "$run" ] || "$sim" --init "$prep" --strain 2 --frame-every 0.01 -q -o "$run"
raw=$(/usr/bin/python3 - "$run" <<'EOF'
import sys, h5py
total = 0
def add(name, item):
    global total
    if isinstance(item, h5py.Dataset):
        total += item.size * item.dtype.itemsize
h5py.File(sys.argv[1]).visititems(add)
print(total)
EOF
)
echo "archive $(du -b "$run" | cut -f1) bytes on disk, $raw bytes of raw data"
h5dump -p -H -d /contacts/pair "$run" | sed -n '3,10p'  # many contacts a chunk
"$build/tests/bench_io" --over "$run"
cat >"$work/read_all.py" <<'EOF'
import sys, h5py
def read(name, item):
    if isinstance(item, h5py.Dataset):
        item[()]
h5py.File(sys.argv[1]).visititems(read)
EOF
read_s=$(seconds /usr/bin/python3 "$work/read_all.py" "$run")
echo "h5py, every dataset whole: $read_s s, $(/usr/bin/python3 -c "print('%.0f' % ($raw / $read_s / 1e6))") MB/s of raw data"
printf '%-40s %10s\n' command seconds
for cmd in "info $run" "cat $run -o $work/copy.gs" "persistence $run --from-strain 0" \
           "tessellate $run -o $work/tess.h5 --threads 1" "tessellate $run -o $work/tess.h5 --threads 2"; do
  # shellcheck disable=SC2086
  printf '%-40s %10s\n' "${cmd//$work\//}" "$(seconds "$analyze" $cmd)"
done
# 1 and 2 threads interleaved, and two 1-thread runs at once: what the two cores give to
# independent work, the ceiling of any 2-thread speed-up in this sitting.
pair() { "$@" & "$@"; wait; }
printf '%-40s %8s %8s %8s %8s %8s\n' command 1-thread 2-thread speed-up 2-procs ceiling
for cmd in "tessellate $run" "correlate $run --from-strain 0" "clusters $run --from-strain 0"; do
  one="" two="" both=""
  for _ in $(seq "$repeat"); do
    # shellcheck disable=SC2086
    one="$one $(REPEAT=1 seconds "$analyze" $cmd --threads 1)"
    # shellcheck disable=SC2086
    two="$two $(REPEAT=1 seconds "$analyze" $cmd --threads 2)"
    # shellcheck disable=SC2086
    both="$both $(REPEAT=1 seconds pair "$analyze" $cmd --threads 1)"
  done
  one=$(printf '%s\n' $one | sort -g | head -1)
  two=$(printf '%s\n' $two | sort -g | head -1)
  both=$(printf '%s\n' $both | sort -g | head -1)
  printf '%-40s %8s %8s %8s %8s %8s\n' "${cmd//$work\//}" "$one" "$two" "$(ratio "$one" "$two")" "$both" \
    "$(ratio "2 * $one" "$both")"
done
rm -f "$work/copy.gs" "$work/tess.h5"

echo "## gs-sim output, N = 16000, strain 2 from the dense state, 2 threads"
dflt=$(seconds "$sim" --init "$prep" --strain 2 -q -o "$work/out.h5")
least=$(seconds "$sim" --init "$prep" --strain 2 --frame-every 2 --observe-every 2 --checkpoint-every 2 -q -o "$work/out.h5")
rm -f "$work/out.h5"
echo "default output $dflt s, least output $least s: output costs $(/usr/bin/python3 -c "print('%.1f' % (100 * ($dflt - $least) / $dflt))") % of the run"
