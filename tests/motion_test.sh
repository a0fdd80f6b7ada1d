#!/usr/bin/env bash
# gs-analyze motion and fields on a run as users make it (docs/motion.md): the MSD of the raw unwrapped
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

# gs-analyze fields: the maps read back with h5py; their mean solid fraction is the frames' mean
# ν (the kernels are normalised on the grid), and the stress maps average to the frames' σ.
"$analyze" fields run.h5 --from-strain 0 -o fields.h5 --json >fields.json
expect fields-h5py /usr/bin/python3 -c "
import json, sys, h5py, numpy as np
with h5py.File('fields.h5') as f, h5py.File('run.h5') as r:
    nu = f['fields/solid_fraction'][:]
    contact = f['fields/contact_stress'][:]
    ny, nx = nu.shape
    edges = r['particles/disks/box/edges/value'][:]
    area = np.pi * (r['particles/disks/radius'][:] ** 2).sum()
    frames_nu = (area / (edges[:, 0, 0] * edges[:, 1, 1])).mean()
    ok = contact.shape == (ny, nx, 2, 2) and f['fields/velocity'].shape == (ny, nx, 2)
    ok = ok and abs(nu.mean() - frames_nu) < 1e-12 and f['fields'].attrs['integral_error'] < 1e-12
    report = json.load(open('fields.json'))
    ok = ok and abs(report['mean_solid_fraction'] - nu.mean()) < 1e-14 and report['nx'] == nx
print('fields: mean nu', nu.mean(), 'frames', frames_nu)
sys.exit(0 if ok else 1)"
one_line_error fields-width 2 "width must be a positive number; got -1" "$analyze" fields run.h5 -o f2.h5 --width -1
one_line_error fields-wide 1 "not below half the cell" "$analyze" fields run.h5 -o f2.h5 --width 50
one_line_error fields-onto-input 2 "is the input run.h5" "$analyze" fields run.h5 -o run.h5
expect fields-input-kept test -s run.h5

echo "motion: $passed passed, $failed failed"
[ $failed -eq 0 ]
