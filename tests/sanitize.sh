#!/usr/bin/env bash
# The default test suite (labels unit and integration) built with AddressSanitizer and
# UndefinedBehaviorSanitizer (GS_SANITIZE=ON) in BUILD_DIR (default build-sanitize): any
# report fails the test that made it. Takes a while: the whole project is rebuilt.
# Usage: tests/sanitize.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-sanitize}
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGS_SANITIZE=ON -DGS_NATIVE=OFF >/dev/null
cmake --build "$build" -j"$(nproc)"
# Leaks are not errors here (CGAL and HDF5 keep caches to the end); every other report is.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
ctest --test-dir "$build" -L 'unit|integration' --output-on-failure -j"$(nproc)"
