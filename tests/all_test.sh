#!/bin/bash
# gs-analyze all against the commands one by one: on the same run, each of its eight reports is
# the bytes its command prints, and its tessellated frames the same as tessellate -o's; on one
# and on two threads. A stream and bad options are refused in one line.
# Usage: all_test.sh GS_SIM GS_ANALYZE
set -u
sim=$1; analyze=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail=0
"$sim" --grains 400 --inertial-number 0.1 --cohesion-number 10 --strain 6 --frame-every 0.1 --seed 7 -q -o "$work/run.h5" || exit 1
one=$work/one
"$analyze" rheology "$work/run.h5" --json > $one.rheology.json
"$analyze" tessellate "$work/run.h5" -o $one.tess.h5 --json > $one.tessellate.json
"$analyze" correlate $one.tess.h5 --json > $one.correlate.json
"$analyze" persistence "$work/run.h5" --max-lag 20 --json > $one.persistence.json 2> /dev/null
"$analyze" profile "$work/run.h5" --json > $one.profile.json
"$analyze" clusters "$work/run.h5" --bond lasting --duration 0.5 --void-threshold 0.6 --labels --json > $one.clusters.json 2> /dev/null
"$analyze" clusters "$work/run.h5" --bond tensile --no-voids --json > $one.tensile.json
"$analyze" network "$work/run.h5" --json > $one.network.json 2> /dev/null
for threads in 1 2; do
  all=$work/all$threads
  "$analyze" all "$work/run.h5" --reports $all -o $all.tess.h5 --max-lag 20 --duration 0.5 --void-threshold 0.6 \
    --threads $threads 2> /dev/null || { echo "all: failed on $threads threads"; fail=1; continue; }
  for part in rheology tessellate correlate persistence profile clusters tensile network; do
    cmp -s $one.$part.json $all.$part.json || { echo "all: $part differs from its command ($threads threads)"; fail=1; }
  done
  h5diff -q $one.tess.h5 $all.tess.h5 > /dev/null || { echo "all: -o differs from tessellate -o"; fail=1; }
done
# The reports are real: a steady run with contacts and a fitted D_p.
grep -q '"steady": true' $one.rheology.json || { echo "all: the test run is not steady"; fail=1; }
grep -q '"holds": true' $one.persistence.json || { echo "all: no D_p fitted on the test run"; fail=1; }
# --json is the same reports, by part.
"$analyze" all "$work/run.h5" --max-lag 20 --duration 0.5 --void-threshold 0.6 --json 2> /dev/null > $work/merged.json
/usr/bin/python3 - "$work" <<'PY' || fail=1
import json, sys
w = sys.argv[1]
merged = json.load(open(f"{w}/merged.json"))
for part in ("rheology", "tessellate", "correlate", "persistence", "profile", "clusters", "tensile", "network"):
    if merged[part] != json.load(open(f"{w}/one.{part}.json")):
        sys.exit(f"all --json: {part} differs from its command")
PY
# Refusals: one line, exit 2, naming the value.
"$analyze" cat "$work/run.h5" -o "$work/run.gs"
out=$("$analyze" all "$work/run.gs" 2>&1); rc=$?
[ $rc = 2 ] && [ "$(echo "$out" | wc -l)" = 1 ] && echo "$out" | grep -q "run.gs: all reads an archive" ||
  { echo "all: a stream: rc $rc, '$out'"; fail=1; }
out=$("$analyze" all "$work/run.h5" --max-lag -3 2>&1); rc=$?
[ $rc = 2 ] && echo "$out" | grep -q "got -3" || { echo "all: --max-lag -3: rc $rc, '$out'"; fail=1; }
[ $fail = 0 ] && echo "all: eight reports the same bytes as their commands, on 1 and 2 threads"
exit $fail
