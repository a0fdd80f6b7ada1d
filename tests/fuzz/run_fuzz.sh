#!/usr/bin/env bash
# Fuzzes the stream reader, the archive reader, the checkpoint loader, the LAMMPS import and
# gs-sim --resume with libFuzzer (clang, with AddressSanitizer and UndefinedBehaviorSanitizer),
# each for SECONDS (default 1800), from
# the committed corpus in tests/fuzz/corpus/. New inputs go to WORK/corpus-TARGET, crashes to
# WORK/crashes-TARGET; the summary of each run (executions, coverage, crashes) is printed.
# Usage: tests/fuzz/run_fuzz.sh [SECONDS] [WORK] [TARGET...]   (TARGET: stream archive checkpoint dump resume)
# Needs Debian's clang and libclang-rt-14-dev (apt-get install clang libclang-rt-14-dev).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${1:-1800}
work=${2:-$root/build-fuzz/runs}
shift $(( $# > 2 ? 2 : $# )) || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(stream archive checkpoint dump resume)
build=$root/build-fuzz
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DGS_FUZZ=ON -DGS_NATIVE=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null
mkdir -p "$work"
for t in "${targets[@]}"; do
  mkdir -p "$work/corpus-$t" "$work/crashes-$t"
  echo "== fuzz_$t, ${seconds} s"
  # Memory beyond 2 GB for one input is a finding (a length field trusted without a check).
  ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 \
    "$build/tests/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -timeout=20 -print_final_stats=1 -artifact_prefix="$work/crashes-$t/" \
    "$work/corpus-$t" "$root/tests/fuzz/corpus/$t" 2>&1 | tee "$work/fuzz_$t.log" | \
    grep -E "^#[0-9]+.*(DONE|pulse)|stat::|ERROR|SUMMARY" | tail -12 || true
  echo "crashes: $(find "$work/crashes-$t" -type f | wc -l)"
done
