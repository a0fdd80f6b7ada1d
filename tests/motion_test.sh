#!/usr/bin/env bash
# gs-analyze motion on a run as users make it (docs/motion.md): the MSD of the raw unwrapped
# centres against LAMMPS's compute msd over our export (its ix iy; skipped without lmp), an
# archive without image counts reconstructed to the same D_yy and said so, and one-line errors
# for runs too sparse in frames and bad options.
# Usage: motion_test.sh GS_SIM GS_ANALYZE
set -u
sim=$1
analyze=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
passed=0
failed=0
expect() {  # expect NAME COMMAND...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else echo "FAIL $name"; failed=$((failed + 1)); fi
}
one_line_error() {  # one_line_error NAME CODE PATTERN COMMAND...: exit CODE, one stderr line matching
  local name=$1 want=$2 pattern=$3
  shift 3
  "$@" >out.txt 2>err.txt
  local code=$?
  if [ $code -eq "$want" ] && [ "$(wc -l <err.txt)" -eq 1 ] && grep -q -- "$pattern" err.txt; then
    passed=$((passed + 1))
  else
    echo "FAIL $name (exit $code): $(cat err.txt)"
    failed=$((failed + 1))
  fi
}

"$sim" -N 400 --strain 20 --frame-every 0.1 -q -o run.h5
"$analyze" motion run.h5 --json >motion.json
expect motion-diffusion /usr/bin/python3 -c "
import json, math, sys
d = json.load(open('motion.json'))
D = d['diffusion']
# a dense flow at I = 0.1 diffuses: D_yy/(shear rate d^2) of order 0.1, with an error bar
ok = 0.01 < D['D_yy'] < 1 and 0 < D['error'] < 0.5 * D['D_yy'] and d['image_counts_reconstructed'] is False
ok = ok and all(b > a for a, b in zip(d['msd_y'][1:], d['msd_y'][2:]))
ok = ok and d['d2min']['residuals'] > 0 and d['d2min']['median'] > 0
sys.exit(0 if ok else 1)"

# The raw MSD from the first frame (one time origin, no affine part removed) is LAMMPS's
# compute msd over the export, whose ix iy carry the image counts.
"$analyze" motion run.h5 --from-strain 0 --affine none --origin-every 1000 --max-lag 19.8 --json >raw.json
if command -v lmp >/dev/null; then
  "$analyze" export run.h5 -o run.dump
  cat >in.msd <<'LMP'
units lj
dimension 2
atom_style sphere
boundary p p p
region cell prism 0 1 0 1 -0.5 0.5 0 0 0
create_box 1 cell
read_dump run.dump 0 x y ix iy box yes add keep
compute msd all msd
thermo_style custom step c_msd[1] c_msd[2]
thermo_modify format float %.17g
thermo 1
rerun run.dump dump x y ix iy box yes
LMP
  lmp -in in.msd -log msd.log -screen none
  expect lammps-compute-msd /usr/bin/python3 -c "
import json, sys
d = json.load(open('raw.json'))
rows, on = [], False
for line in open('msd.log'):
    w = line.split()
    if w[:1] == ['Step']: on = True; continue
    if on and len(w) == 3 and w[0].isdigit(): rows.append((float(w[1]), float(w[2])))
    elif on and w[:1] == ['Loop']: break
worst = 0.0
for k in range(1, len(d['msd_y'])):
    for ours, theirs in ((d['msd_x'][k], rows[k][0]), (d['msd_y'][k], rows[k][1])):
        worst = max(worst, abs(ours - theirs) / theirs)
print('largest relative difference from LAMMPS compute msd', worst, 'over', len(d['msd_y']) - 1, 'lags')
sys.exit(0 if len(rows) > len(d['msd_y']) - 1 and worst < 1e-9 else 1)"
else
  echo "motion: lmp not installed, LAMMPS compute msd not compared"
fi

# An archive written before image counts (the dataset removed): reconstructed, said, the same.
/usr/bin/python3 -c "
import h5py, shutil
shutil.copy('run.h5', 'old.h5')
with h5py.File('old.h5', 'a') as f: del f['particles/disks/image']"
"$analyze" motion old.h5 --json >old.json 2>old.err
expect reconstructed-said grep -q "frames without image counts: reconstructed" old.err
expect reconstructed-same /usr/bin/python3 -c "
import json, sys
a, b = json.load(open('motion.json')), json.load(open('old.json'))
sys.exit(0 if b['image_counts_reconstructed'] and abs(a['diffusion']['D_yy'] - b['diffusion']['D_yy']) < 1e-9 else 1)"

# Too sparse, too short, bad options: one line naming the value.
"$sim" -N 400 --strain 6 --frame-every 0.5 -q -o sparse.h5
one_line_error sparse-window 1 "D2min window 0.1" "$analyze" motion sparse.h5
one_line_error short-run 1 "fit range" "$analyze" motion run.h5 --fit-to 20 --max-lag 20
one_line_error bad-cutoff 2 "cutoff must be a positive number; got -1" "$analyze" motion run.h5 --cutoff -1
one_line_error bad-affine 2 "'sideways' is not imposed" "$analyze" motion run.h5 --affine sideways
one_line_error big-cutoff 1 "not below half the cell" "$analyze" motion run.h5 --cutoff 50

echo "motion: $passed passed, $failed failed"
[ $failed -eq 0 ]
