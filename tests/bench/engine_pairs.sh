#!/usr/bin/env bash
# The median of per-round throughput ratios B/A of two gs-sim builds, run in pairs (the order
# alternating, single-thread runs pinned to core 1), 10^7 particle-steps each from the dense
# state that engine_ab.sh prepared in WORK: a slow drift of the machine's speed touches both
# runs of a pair alike, which a best-of figure does not guarantee.
# Usage: tests/bench/engine_pairs.sh WORK N ETA THREADS ROUNDS BUILD_A BUILD_B
set -euo pipefail
work=$1; n=$2; eta=$3; th=$4; rounds=$5; A=$6; B=$7
cd "$work"
prep=prep$n.h5
strain=$(/usr/bin/python3 -c "import h5py; dt=float(h5py.File('$prep')['parameters'].attrs['time_step_absolute'].decode()); print(10000000/$n*0.1*dt)")
one() { pin=""; [ $th -eq 1 ] && pin="taskset -c 1"; $pin $1/gs-sim --init $prep --cohesion-number $eta --strain $strain --frame-every 100 --observe-every 100 --threads $th -q -o x.gs --summary s.json; /usr/bin/python3 -c "import json; print(json.load(open('s.json'))['particle_steps_per_second']/1e6)"; }
ratios=()
for r in $(seq $rounds); do
  if [ $((r%2)) -eq 1 ]; then va=$(one $A); vb=$(one $B); else vb=$(one $B); va=$(one $A); fi
  ratios+=($(/usr/bin/python3 -c "print($vb/$va)"))
done
/usr/bin/python3 -c "
import statistics as s; r=[float(x) for x in '${ratios[*]}'.split()]
print('N=$n eta=$eta threads=$th B/A median %.3f  (quartiles %.3f %.3f, n=%d)' % (s.median(r), s.quantiles(r,n=4)[0], s.quantiles(r,n=4)[2], len(r)))"
