#!/usr/bin/env bash
# Runs the default test suite (labels unit and integration). Long validation runs are under
# the label 'validate': ctest --test-dir build -L validate
set -euo pipefail
cd "$(dirname "$0")"
ctest --test-dir build -L 'unit|integration' --output-on-failure -j2 "$@"
