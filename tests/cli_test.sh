#!/usr/bin/env bash
# Command-line contract (README, "Using it"): --help everywhere, exit codes 0/1/2, data only on stdout,
# pipes, and kill -9 + --resume giving the uninterrupted run's bytes.
# Usage: cli_test.sh GS_SIM GS_ANALYZE
set -u
sim=$1
analyze=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
cd "$work" || exit 1
passed=0
failed=0
check() {  # check NAME EXPECTED_CODE COMMAND...: the exit code, and one line on stderr if failing
  local name=$1 expected=$2
  shift 2
  "$@" >out.txt 2>err.txt
  local code=$?
  if [ "$code" -ne "$expected" ]; then
    echo "FAIL $name: exit $code, expected $expected"; cat err.txt; failed=$((failed + 1)); return
  fi
  if [ "$expected" -ne 0 ]; then
    if [ "$(wc -l <err.txt)" -ne 1 ] || [ -s out.txt ]; then
      echo "FAIL $name: wanted one line on stderr and nothing on stdout"; cat err.txt out.txt
      failed=$((failed + 1)); return
    fi
  fi
  passed=$((passed + 1))
}
expect() {  # expect NAME CONDITION...
  local name=$1
  shift
  if "$@"; then passed=$((passed + 1)); else echo "FAIL $name"; failed=$((failed + 1)); fi
}

# A directory is not a run: the reason, not "empty file".
mkdir -p a_directory
check info-directory 1 "$analyze" info a_directory
expect info-directory-says grep -q 'cannot read a_directory: Is a directory' err.txt
# The progress bar is drawn for a person: under a pseudo-terminal, not with -q, never into a
# file or a pipe.
if command -v script >/dev/null; then
  script -qfec "$sim -N 200 --strain 0.5 -o bar.gs" /dev/null >bar.txt 2>&1
  expect progress-on-a-terminal grep -q 'strain 0.500/0.5' bar.txt
  script -qfec "$sim -N 200 --strain 0.5 -q -o bar.gs" /dev/null >bar-quiet.txt 2>&1
  expect progress-quiet test ! -s bar-quiet.txt
  "$sim" -N 200 --strain 0.5 -o bar.gs 2>bar-redirected.txt
  expect progress-not-into-a-file test ! -s bar-redirected.txt
  # ... and so do the commands that go through a run's frames.
  "$sim" -N 200 --strain 1 -q -o bar.h5
  script -qfec "$analyze tessellate bar.h5 -o bar-tess.h5" /dev/null >tess-bar.txt 2>&1
  expect progress-analyze-terminal grep -q 'frame 11/11' tess-bar.txt
  "$analyze" tessellate bar.h5 -o bar-tess2.h5 >/dev/null 2>tess-redirected.txt
  expect progress-analyze-not-into-a-file test ! -s tess-redirected.txt
fi
# --help on every command, on stdout, exit 0.
check sim-help 0 "$sim" --help
expect sim-help-text grep -q -- --inertial-number out.txt
check analyze-help 0 "$analyze" --help
for sub in info pack cat export import clusters profile network; do
  check "analyze-$sub-help" 0 "$analyze" "$sub" --help
  expect "analyze-$sub-help-text" grep -q usage out.txt
done

# Bad parameters: one line, exit 2 (usage) or 1 (bad input).
check zero-grains 2 "$sim" -N 0 -o x.h5
check nan-inertial 2 "$sim" -I nan -o x.h5
check negative-inertial 2 "$sim" -I -0.1 -o x.h5
check negative-cohesion 2 "$sim" --cohesion-number -1 -o x.h5
check unstable-step 2 "$sim" --time-step 0.9 -N 100 -o x.h5
check unknown-option 2 "$sim" --frobnicate -o x.h5
check missing-output 2 "$sim" -N 100
check unreadable-init 1 "$sim" -N 100 --init /nonexistent.h5 -o x.h5
check resume-without-checkpoint 1 "$sim" --resume -o nothing.h5
check unknown-command 2 "$analyze" frobnicate
: >empty.h5
check empty-file 1 "$analyze" info empty.h5
check missing-file 1 "$analyze" info /nonexistent.gs
expect no-partial-output test ! -e x.h5

# A short run streamed through a pipe and packed; data on stdout only.
"$sim" -N 200 --strain 0.2 --frame-every 0.1 -q -o - 2>sim.err | "$analyze" pack - -o piped.h5
expect pipe-pack test -s piped.h5
# The archive follows H5MD 1.1 as a generic reader checks it (tests/h5md_check.py, h5py).
expect h5md-rules /usr/bin/python3 "$here/h5md_check.py" piped.h5
# ... and the check can fail: a velocity unit of a length, a unit outside the grammar.
cp piped.h5 wrong-unit.h5
/usr/bin/python3 -c "
import h5py
with h5py.File('wrong-unit.h5', 'r+') as f:
    f['particles/disks/velocity/value'].attrs['unit'] = 'd'
    f['particles/disks/radius'].attrs['unit'] = 'd^2'
"
/usr/bin/python3 "$here/h5md_check.py" wrong-unit.h5 >wrong-unit.txt
expect h5md-wrong-unit test $? -eq 1
expect h5md-wrong-unit-named sh -c 'grep -q "velocity/value: unit .d., expected .d t-1." wrong-unit.txt && grep -q "breaks the unit grammar" wrong-unit.txt'
# A parameter edited with h5py is read in every string form a writer gives it: a str (variable
# length, UTF-8), numpy bytes (fixed, ASCII), variable ASCII, a one-string array, Fortran's
# space padding, C's null termination; a number there is refused, naming the attribute.
/usr/bin/python3 -c "
import h5py, numpy as np, shutil
forms = ['str', 'bytes', 'ascii', 'array', 'spacepad', 'nullterm', 'number']
for form in forms:
    shutil.copy('piped.h5', f'param-{form}.h5')
    with h5py.File(f'param-{form}.h5', 'r+') as f:
        g = f['parameters']
        del g.attrs['friction']
        if form == 'str': g.attrs['friction'] = '0.25'
        elif form == 'bytes': g.attrs['friction'] = np.bytes_('0.25')
        elif form == 'ascii': g.attrs.create('friction', b'0.25', dtype=h5py.string_dtype('ascii'))
        elif form == 'array': g.attrs['friction'] = ['0.25']
        elif form == 'number': g.attrs['friction'] = 0.25
        else:
            t = h5py.h5t.C_S1.copy()
            t.set_size(8)
            t.set_strpad(h5py.h5t.STR_SPACEPAD if form == 'spacepad' else h5py.h5t.STR_NULLTERM)
            a = h5py.h5a.create(g.id, b'friction', t, h5py.h5s.create(h5py.h5s.SCALAR))
            a.write(np.array(b'0.25' + (b'    ' if form == 'spacepad' else b'\0\0\0\0'), dtype='S8'))
"
for form in str bytes ascii array spacepad nullterm; do
  check "parameter-$form" 0 "$analyze" info "param-$form.h5"
  expect "parameter-$form-value" grep -Eq '^ +friction +0\.25$' out.txt
done
check parameter-number 1 "$analyze" info param-number.h5
expect parameter-number-named grep -q 'param-number.h5: /parameters: attribute friction is not a string' err.txt
# An archive is renamed over its name: what is not a regular file there is refused (a FIFO and a
# directory made here, nothing written to them), a symlink is followed and stays a link; gs-sim
# refuses before its run, not after it.
mkfifo a_fifo.h5 && check pack-onto-fifo 1 "$analyze" pack piped.h5 -o a_fifo.h5
expect pack-onto-fifo-says grep -q 'a_fifo.h5 is a FIFO' err.txt
expect pack-onto-fifo-kept test -p a_fifo.h5
mkdir -p a_dir.h5
check pack-onto-directory 1 "$analyze" pack piped.h5 -o a_dir.h5
check sim-onto-directory 1 "$sim" -N 150 --strain 0.05 -q -o a_dir.h5
expect sim-onto-directory-before-the-run test ! -e a_dir.h5.journal -a ! -e a_dir.h5.checkpoint
: >link_target.h5
ln -sf link_target.h5 a_link.h5
check pack-through-link 0 "$analyze" pack piped.h5 -o a_link.h5
expect pack-through-link-keeps-link test -L a_link.h5
expect pack-through-link-writes-target "$analyze" info link_target.h5
expect pipe-quiet test ! -s sim.err
check info-archive 0 "$analyze" info piped.h5 --json
expect info-frames grep -q '"frames": 3' out.txt
check cat-range 0 "$analyze" cat piped.h5 --frames 1:2 -o one.gs
check info-stream 0 "$analyze" info one.gs
expect cat-one-frame grep -q '^frames  *1$' out.txt
check cat-stride 0 "$analyze" cat piped.h5 --frames 0:3:2 -o strided.gs
check info-strided 0 "$analyze" info strided.gs
expect cat-every-second-frame grep -q '^frames  *2$' out.txt
check cat-zero-stride 2 "$analyze" cat piped.h5 --frames 0:3:0
# A frame range that selects nothing is an error, before any output.
check cat-empty-range 2 "$analyze" cat piped.h5 --frames 2:1 -o none.gs
check cat-range-past-end 2 "$analyze" cat piped.h5 --frames 5: -o none.gs
check cat-negative-past-end 0 "$analyze" cat piped.h5 --frames -9: -o all3.gs
check export-empty-range 2 "$analyze" export piped.h5 --frames 3:3 -o none.dump
check cat-stdin-empty-range 2 "$analyze" cat - --frames 2:1 -o none.gs
expect empty-range-no-output test ! -e none.gs -a ! -e none.dump
check info-negative-past-end 0 "$analyze" info all3.gs
expect cat-negative-past-end-keeps-all grep -q '^frames  *3$' out.txt
# Versions.
check sim-version 0 "$sim" --version
expect sim-version-text grep -q '^gs-sim (granshear) [0-9]' out.txt
check analyze-version 0 "$analyze" --version
expect analyze-version-text grep -q '^gs-analyze (granshear) [0-9]' out.txt
check export-lammps 0 "$analyze" export piped.h5 -o dump.lammps --contacts dump.local
expect export-header grep -q 'ITEM: BOX BOUNDS xy xz yz pp pp pp' dump.lammps
expect export-local grep -q 'ITEM: ENTRIES index id1 id2 fn ft overlap' dump.local
check export-xyz 0 "$analyze" export piped.h5 --format xyz -o run.xyz
expect export-xyz-lattice grep -q 'Lattice=' run.xyz
expect export-ids-from-one grep -q '^ITEM: TIME$' dump.lammps
expect export-ids-from-one awk '/^ITEM: ATOMS/ {getline; exit ($1 == 1) ? 0 : 1}' dump.lammps
expect export-xyz-species awk 'NR == 3 {exit ($1 == "X") ? 0 : 1}' run.xyz
# Import: the export read back is the run; what is missing or inconsistent is one line, no file.
check import 0 "$analyze" import dump.lammps --contacts dump.local --pressure 1 --shear-rate 0.1 \
  --diameter 1 --mass 1 -o imported.h5
expect import-frames /usr/bin/python3 -c "
import h5py, numpy as np, sys
a, b = h5py.File('piped.h5'), h5py.File('imported.h5')
p, q = a['particles/disks'], b['particles/disks']
same = np.abs(p['position/value'][:] - q['position/value'][:]).max() < 1e-12 and \
  (p['id'][:] == q['id'][:]).all() and (a['contacts/pair'][:] == b['contacts/pair'][:]).all() and \
  (a['contacts/normal_force'][:] == b['contacts/normal_force'][:]).all()
sys.exit(0 if same and b['observables/stress/value'].shape[0] == p['position/value'].shape[0] else 1)"
# The network of an imported run is the run's own; without its friction law in the parameters
# the mobilisation is left out, and named: with the law given it is the original's.
check network-original 0 "$analyze" network piped.h5 --from-strain 0 --rdf-max 0 --json
mv out.txt network-original.json
check network-imported 0 "$analyze" network imported.h5 --from-strain 0 --rdf-max 0 --json
mv out.txt network-imported.json
expect network-imported-says grep -q 'the mobilisation is not measured' err.txt
check network-imported-law 0 "$analyze" network imported.h5 --from-strain 0 --rdf-max 0 --friction 0.4 \
  --stiffness 10000 --coulomb-limit elastic --json
expect network-imported-same /usr/bin/python3 -c "
import json, sys
a, b, c = (json.load(open(f)) for f in ('network-original.json', 'network-imported.json', 'out.txt'))
near = lambda x, y: abs(x - y) <= 1e-9 * (1 + abs(x))
ok = all(near(a['anisotropy'][k]['mean'], b['anisotropy'][k]['mean']) for k in ('a_c', 'a_n', 'a_t', 'a_l'))
ok = ok and near(a['stress_parts']['tensile']['share_of_mu']['mean'], b['stress_parts']['tensile']['share_of_mu']['mean'])
ok = ok and b['contacts']['sliding_fraction']['mean'] is None
ok = ok and near(a['contacts']['sliding_fraction']['mean'], c['contacts']['sliding_fraction']['mean'])
sys.exit(0 if ok else 1)"
check network-bad-law 2 "$analyze" network imported.h5 --coulomb-limit wet
# Units: the same run in other units (lengths x2, masses x3, P = 5, so time x sqrt(3/5)),
# imported with those units, is the run again.
/usr/bin/python3 - <<'PY'
import math
L, M, P = 2.0, 3.0, 5.0
T = math.sqrt(M / P)
scale = {"x": L, "y": L, "z": L, "radius": L, "mass": M, "vx": L / T, "vy": L / T, "vz": L / T,
         "omegaz": 1 / T, "fn": P * L, "ft": P * L, "overlap": L}
for name in ("dump.lammps", "dump.local"):
    out, lines, k = [], open(name).read().split("\n"), 0
    while k < len(lines):
        line = lines[k]
        out.append(line)
        if line == "ITEM: TIME":
            k += 1
            out.append(repr(float(lines[k]) * T))
        elif line.startswith("ITEM: BOX BOUNDS"):
            for _ in range(3):
                k += 1
                a, b, t = map(float, lines[k].split())
                out.append(f"{a * L!r} {b * L!r} {t * L!r}")
        elif line.startswith("ITEM: ATOMS") or line.startswith("ITEM: ENTRIES"):
            columns = line.split()[2:]
            count = int(lines[k - 5]) if line.startswith("ITEM: ATOMS") else int(lines[k - 5])
            for _ in range(count):
                k += 1
                values = lines[k].split()
                out.append(" ".join(repr(float(v) * scale[c]) if c in scale else v for c, v in zip(columns, values)))
        k += 1
    open("units_" + name, "w").write("\n".join(out))
PY
check import-units 0 "$analyze" import units_dump.lammps --contacts units_dump.local --pressure 5 \
  --shear-rate "$(/usr/bin/python3 -c 'import math; print(repr(0.1 / math.sqrt(3 / 5)))')" --diameter 2 --mass 3 \
  -o imported_units.h5
expect import-units-same /usr/bin/python3 -c "
import h5py, numpy as np, sys
a, b = h5py.File('imported.h5'), h5py.File('imported_units.h5')
def close(path):
    x, y = a[path][:], b[path][:]
    return x.shape == y.shape and np.allclose(x, y, rtol=1e-12, atol=1e-12)
ok = all(close(p) for p in ('particles/disks/position/value', 'particles/disks/velocity/value',
    'particles/disks/angular_velocity/value', 'particles/disks/radius', 'particles/disks/mass',
    'particles/disks/position/time', 'particles/disks/box/strain/value', 'contacts/normal_force',
    'contacts/tangential_force', 'contacts/overlap', 'observables/stress/value',
    'observables/kinetic_energy/value'))
ok = ok and abs(float(b['parameters'].attrs['inertial_number']) - 0.1) < 1e-12
sys.exit(0 if ok else 1)"
# Sheared through several wraps of the offset (LAMMPS's tilt flips): the strain from the tilt.
"$sim" -N 200 --strain 3 --frame-every 0.1 -q -o sheared.h5
"$analyze" export sheared.h5 -o sheared.dump
check import-flips 0 "$analyze" import sheared.dump --pressure 1 --shear-rate 0.1 --diameter 1 --mass 1 -o sheared_back.h5
expect import-flips-strain /usr/bin/python3 -c "
import h5py, numpy as np, sys
a, b = h5py.File('sheared.h5'), h5py.File('sheared_back.h5')
want = a['particles/disks/box/strain/value'][:]
got = b['particles/disks/box/strain/value'][:]
delta = a['particles/disks/box/edges/value'][:, 1, 0]
L = a['particles/disks/box/edges/value'][0, 0, 0]
wraps = int(np.sum(np.abs(np.diff(delta)) > L / 2))
error = np.abs((got - got[0]) - (want - want[0])).max()
print('offset wraps', wraps, 'largest strain difference', error)
sys.exit(0 if wraps >= 3 and error < 1e-3 * want[-1] else 1)"
# Our own export of frames every 0.5 of strain (the tilt moves by more than L/2 between them)
# imports with the run's strain: the imposed shear rate places each change of the tilt; a
# --shear-rate that cannot have made the run is refused, and nothing is written.
"$sim" -N 300 --strain 6 --frame-every 0.5 -q -o sparse.h5
"$analyze" export sparse.h5 -o sparse.dump --contacts sparse.contacts
check import-sparse 0 "$analyze" import sparse.dump --contacts sparse.contacts --pressure 1 --shear-rate 0.1 -o sparse_back.h5
expect import-sparse-strain /usr/bin/python3 -c "
import h5py, numpy as np, sys
a, b = h5py.File('sparse.h5'), h5py.File('sparse_back.h5')
sa, sb = a['particles/disks/box/strain/value'][:], b['particles/disks/box/strain/value'][:]
# (the tilt gives ∫dδ/H with H averaged over each interval: 0.003 off at strain 6 here, where H
# halves between the first frames; it was -3.8 instead of 6 when the nearest image was taken)
sys.exit(0 if len(sa) == len(sb) == 13 and sa[-1] > 5.9 and np.abs((sb - sb[0]) - (sa - sa[0])).max() < 0.01 else 1)"
check import-wrong-rate 1 "$analyze" import sparse.dump --contacts sparse.contacts --pressure 1 --shear-rate 0.3 -o never_sparse.h5
expect import-wrong-rate-says grep -q 'snapshots too sparse to follow the cell, or another --shear-rate' err.txt
expect import-wrong-rate-wrote-nothing test ! -e never_sparse.h5
# A contact dump as LAMMPS users write it, compute pair/local dist force (the normal force only)
# with property/local patom1 patom2: imported, said so; rheology refuses (mu* needs the
# tangential force), the network runs and names the absence.
awk '/^ITEM: ENTRIES/{print "ITEM: ENTRIES c_ids[1] c_ids[2] c_pl[1] c_pl[2]"; e=1; next} /^ITEM:/{e=0} e{print $2, $3, 1.0, $4; next} {print}' \
  sparse.contacts >sparse.normal
check import-normal-only 0 "$analyze" import sparse.dump --contacts sparse.normal --pressure 1 --shear-rate 0.1 \
  --contact-columns 'id1=c_ids[1],id2=c_ids[2],force=c_pl[2]' -o normal_only.h5
expect import-normal-only-says grep -q 'the normal force only (no tangential force)' err.txt
check rheology-normal-only 1 "$analyze" rheology normal_only.h5
expect rheology-normal-only-says grep -q 'imported with the normal contact force only' err.txt
check network-normal-only 0 "$analyze" network normal_only.h5 --from-strain 3 --json
expect network-normal-only-json grep -q '"tangential_force": "absent"' out.txt
# A gzipped dump (LAMMPS's dump custom/gz) imports as the plain one.
gzip -c dump.lammps >dump.lammps.gz
gzip -c dump.local >dump.local.gz
check import-gzip 0 "$analyze" import dump.lammps.gz --contacts dump.local.gz --pressure 1 --shear-rate 0.1 \
  --diameter 1 --mass 1 -o imported_gz.h5
expect import-gzip-same h5diff -q imported.h5 imported_gz.h5 /particles /particles
expect import-gzip-same-contacts h5diff -q imported.h5 imported_gz.h5 /contacts /contacts
head -c 3000 dump.lammps.gz >cut.lammps.gz
check import-gzip-truncated 1 "$analyze" import cut.lammps.gz --pressure 1 --shear-rate 0.1 --mass 1 -o never.h5
expect import-gzip-truncated-says grep -q "the compressed file is truncated" err.txt
check import-no-pressure 2 "$analyze" import dump.lammps --shear-rate 0.1 -o never.h5
check import-contacts-empty 1 "$analyze" import dump.lammps --pressure 1 --shear-rate 0.1 -o never.h5 \
  --contacts /dev/null
expect import-contacts-empty-says grep -q '/dev/null: ends at snapshot 0' err.txt
sed 's/ radius mass omegaz/ radius omegaz/; /^ITEM: ATOMS/,/^ITEM:/ s/^\([0-9]* 1 [^ ]* [^ ]* 0 [^ ]* [^ ]* 0 [^ ]*\) [^ ]* /\1 /' \
  dump.lammps >massless.lammps
check import-needs-density 1 "$analyze" import massless.lammps --pressure 1 --shear-rate 0.1 -o never.h5
expect import-needs-density-says grep -q 'no mass column; give --density' err.txt
check import-density 0 "$analyze" import massless.lammps --pressure 1 --shear-rate 0.1 --density 1.27 -o massless.h5
sed '0,/^ITEM: NUMBER OF ENTRIES/ s/^ITEM: TIMESTEP$/ITEM: TIMESTEP/; 0,/^ITEM: TIMESTEP$/!b; n; s/^.*$/1/' \
  dump.local >shifted.local
check import-steps-differ 1 "$analyze" import dump.lammps --contacts shifted.local --pressure 1 --shear-rate 0.1 \
  --mass 1 -o never.h5
expect import-steps-differ-says grep -q 'must share their steps' err.txt
head -c 2000 dump.lammps >cut.lammps
check import-truncated 1 "$analyze" import cut.lammps --pressure 1 --shear-rate 0.1 --mass 1 -o never.h5
expect import-truncated-says grep -q 'cut.lammps: snapshot 0 (step 0), line [0-9]*:' err.txt
check import-not-a-dump 1 "$analyze" import piped.h5 --pressure 1 --shear-rate 0.1 -o never.h5
check import-local-as-atoms 1 "$analyze" import dump.local --pressure 1 --shear-rate 0.1 -o never.h5
expect import-wrote-nothing test ! -e never.h5

# The analyses on a short dense run.
"$sim" -N 300 --strain 6 --frame-every 0.1 -q -o dense.h5
check rheology 0 "$analyze" rheology dense.h5 --json
expect rheology-pressure grep -q '"sigma_yy"' out.txt
# A pressure that is not P is a verdict, not a mean: with the height fixed (g_P = inf) the dilute
# start never reaches it. (g_P = 5 used to make the explicit update oscillate; it holds P now,
# docs/model.md, "Pressure control".)
"$sim" -N 300 --strain 6 --frame-every 1 --pressure-damping inf -q -o wobbly.h5
check rheology-fixed-height 0 "$analyze" rheology wobbly.h5 --json
expect rheology-pressure-not-controlled grep -q '"verdict": "pressure not controlled' out.txt
check tessellate 0 "$analyze" tessellate dense.h5 -o tess.h5 --json
expect tessellate-hidden grep -q '"hidden_grains": 0' out.txt
expect tessellate-field /usr/bin/python3 -c "import h5py,sys; f=h5py.File('tess.h5'); sys.exit(0 if f['particles/disks/local_solid_fraction/value'].shape == f['particles/disks/position/value'].shape[:2] else 1)"
check correlate-fft 0 "$analyze" correlate dense.h5 --json
mv out.txt fft.json
check correlate-direct 0 "$analyze" correlate dense.h5 --method direct --max-radius 4 --json
mv out.txt direct.json
expect fft-matches-direct /usr/bin/python3 -c "
import json, sys
a, b = json.load(open('fft.json')), json.load(open('direct.json'))
n = len(b['F'])
d = max(abs(x - y) for x, y in zip(a['F'][:n], b['F']))
print('max |F_fft - F_direct| =', d)
sys.exit(0 if d < 0.02 and abs(a['F'][0] - 1) < 1e-12 else 1)"
check persistence 0 "$analyze" persistence dense.h5 --json
expect persistence-fit grep -q '"persistence_strain"' out.txt
# By default correlate and persistence start where rheology finds the steady state, and say so.
"$analyze" rheology dense.h5 --json >dense.rheology.json
expect correlate-starts-steady /usr/bin/python3 -c "
import json, sys
r, c, p = json.load(open('dense.rheology.json')), json.load(open('fft.json')), json.load(open('out.txt'))['runs'][0]
start = r['steady_from_strain']
ok = c['frames_from'] == p['frames_from'] == 'the steady state rheology detects'
ok = ok and start > 0 and start <= c['from_strain'] < start + 0.1 and start <= p['from_strain'] < start + 0.1
sys.exit(0 if ok else 1)"
check correlate-from-strain 0 "$analyze" correlate dense.h5 --from-strain 5 --json
expect correlate-from-strain-says /usr/bin/python3 -c "
import json, sys
c = json.load(open('out.txt'))
sys.exit(0 if c['frames_from'] == '--from-strain' and 5 <= c['from_strain'] < 5.1 else 1)"
check persistence-says-frames 0 "$analyze" persistence dense.h5
expect persistence-says-frames-text grep -q 'frames from strain [0-9.]* (the steady state rheology detects)' out.txt
# Frames analysed on 2 threads give what 1 thread gives, byte for byte, in the same order
# (61 frames, observables between them).
for t in 1 2; do
  check "tessellate-threads-$t" 0 "$analyze" tessellate dense.h5 --threads "$t" -o "tess$t.gs" --json
  mv out.txt "tess$t.json"
  check "correlate-threads-$t" 0 "$analyze" correlate dense.h5 --threads "$t" --json
  mv out.txt "corr$t.json"
  check "correlate-grains-threads-$t" 0 "$analyze" correlate tess.h5 --method grains --threads "$t" --json
  mv out.txt "grains$t.json"
  check "clusters-threads-$t" 0 "$analyze" clusters dense.h5 --threads "$t" --from-strain 0 --json
  mv out.txt "clusters$t.json"
done
check threads-negative 2 "$analyze" tessellate dense.h5 --threads -1
check threads-too-many 2 "$analyze" correlate dense.h5 --threads 5000
expect tessellate-threads-same-frames cmp -s tess1.gs tess2.gs
expect tessellate-threads-same-report cmp -s tess1.json tess2.json
expect correlate-threads-same cmp -s corr1.json corr2.json
expect correlate-grains-threads-same cmp -s grains1.json grains2.json
expect clusters-threads-same cmp -s clusters1.json clusters2.json
# A damaged frame in the middle is reported as one thread reports it: the first in order.
"$analyze" cat dense.h5 --frames 0:30 -o head.gs
cp head.gs damaged.gs
/usr/bin/python3 -c "
import os
size = os.path.getsize('damaged.gs')
with open('damaged.gs', 'r+b') as f:
    f.seek(size // 2); b = f.read(1); f.seek(size // 2); f.write(bytes([b[0] ^ 0xFF]))"
check tessellate-damaged-1 0 "$analyze" tessellate damaged.gs --threads 1 -o d1.gs
cp err.txt d1.err
check tessellate-damaged-2 0 "$analyze" tessellate damaged.gs --threads 2 -o d2.gs
expect tessellate-damaged-same-frames cmp -s d1.gs d2.gs
expect tessellate-damaged-same-warning cmp -s d1.err err.txt
"$sim" -N 300 --strain 0.5 --frame-every 0.1 -q -o - | "$analyze" tessellate - -o - | "$analyze" correlate - --json >pipe.json
expect pipeline-correlate grep -q '"correlation_length"' pipe.json
"$sim" -N 100 --strain 0.0002 --frame-every 0.00005 -q -o dilute.gs
check persistence-no-contacts 1 "$analyze" persistence dilute.gs
# Frames coarser than P(D) needs are named; the default interval is fine.
"$sim" -N 300 --strain 6 --frame-every 0.5 -q -o coarse.h5
check persistence-coarse 0 "$analyze" persistence coarse.h5
expect persistence-coarse-warns grep -q 'frames every 0.5 of strain, coarser than the 0.1' err.txt
"$sim" -N 300 --strain 3 -q -o default-interval.h5
check persistence-default-interval 0 "$analyze" persistence default-interval.h5 --from-strain 0
expect persistence-default-no-warning bash -c '! grep -q coarser err.txt'
# Structure: clusters and profiles, their JSON, their bad options, a stream on stdin.
check clusters 0 "$analyze" clusters dense.h5 --bond lasting --duration 0.5 --labels --json
expect clusters-json /usr/bin/python3 -c "
import json, sys
c = json.load(open('out.txt'))
ok = (c['bond_rule'] == 'lasting' and 1 <= c['mass_weighted_size']['mean'] <= 300
      and 0 <= c['voids']['void_fraction']['mean'] < 1 and len(c['last_frame']['cluster']) == 300
      and c['from_strain'] > 0)  # from the detected steady state, not the contact-free start
sys.exit(0 if ok else 1)"
check clusters-bad-bond 2 "$analyze" clusters dense.h5 --bond every
check clusters-bad-threshold 2 "$analyze" clusters dense.h5 --void-threshold 1.5
check profile 0 "$analyze" profile dense.h5 --bins 5 --json
expect profile-json /usr/bin/python3 -c "
import json, sys
p = json.load(open('out.txt'))
g = p['local_shear_rate']
sys.exit(0 if len(g) == 5 and abs(sum(g) / 5 - 1) < 1e-9 and p['state'] in ('homogeneous', 'localised', 'fractured') else 1)"
"$sim" -N 300 --strain 1 --frame-every 0.1 -q -o - | "$analyze" profile - --json >pipe-profile.json
expect profile-from-stdin grep -q '"state"' pipe-profile.json
check profile-bad-window 2 "$analyze" profile dense.h5 --window 0
# Sizes bounded before anything is allocated, resolutions the data cannot support refused.
check profile-negative-bins 2 "$analyze" profile dense.h5 --bins -1
expect profile-negative-bins-says grep -q -- '--bins must be in \[0, 10^6\] (0: automatic); got -1' err.txt
check profile-huge-bins 2 "$analyze" profile dense.h5 --bins 2147483648
check profile-bins-finer-than-a-grain 1 "$analyze" profile dense.h5 --bins 100
expect profile-bins-finer-says grep -q 'thinner than a grain' err.txt
check clusters-negative-tracked 2 "$analyze" clusters dense.h5 --tracked-size -1
check correlate-tiny-spacing 2 "$analyze" correlate dense.h5 --spacing 1e-20
check correlate-huge-radius 2 "$analyze" correlate dense.h5 --max-radius 1e19
check correlate-huge-grid 1 "$analyze" correlate dense.h5 --spacing 1e-4 --max-radius 0.01
expect correlate-huge-grid-says grep -q 'more than 2^26' err.txt
# The contact network: its parts add up to the stress it reports, on an archive and a stream,
# and the same on 1 and 2 threads; bad options and frames without contacts are one line.
check network 0 "$analyze" network dense.h5 --json
expect network-json /usr/bin/python3 -c "
import json, sys
n = json.load(open('out.txt'))
p = n['stress_parts']
share = lambda k, q: p[k]['share_of_' + q]['mean']
ok = all(abs(share('kinetic', q) + share(a, q) + share(b, q) - (1 if q == 'p' else n['mu']['mean'])) < 1e-9
         for q in ('p', 'mu') for a, b in (('normal', 'tangential'), ('compressive', 'tensile'), ('strong', 'weak')))
ok = ok and 0 < n['anisotropy']['a_c']['mean'] < 1 and n['from_strain'] > 0
ok = ok and abs(sum(n['angular']['density']) * 3.141592653589793 / 18 - 1) < 1e-9
sys.exit(0 if ok else 1)"
for t in 1 2; do
  check "network-threads-$t" 0 "$analyze" network dense.h5 --threads "$t" --json
  mv out.txt "network$t.json"
done
expect network-threads-same cmp -s network1.json network2.json
"$analyze" cat dense.h5 -o - | "$analyze" network - --from-strain 2 --json >pipe-network.json
expect network-from-stdin grep -q '"stress_force_fabric"' pipe-network.json
check network-bad-bin 2 "$analyze" network dense.h5 --force-bin 0
expect network-bad-bin-says grep -q -- '--force-bin must be > 0' err.txt
check network-rdf-too-far 1 "$analyze" network dense.h5 --rdf-max 40
expect network-rdf-too-far-says grep -q 'g(r) up to 40 d needs a cell' err.txt
check network-no-contacts 1 "$analyze" network dilute.gs --from-strain 0
expect network-no-contacts-says grep -q 'no frame with contacts at strain >= 0' err.txt
"$sim" -N 300 --strain 1 --frame-every 0.1 -q -o - | "$analyze" rheology - --json >pipe-rheology.json
expect rheology-from-stdin grep -q '"flow_state": "unknown"' pipe-rheology.json
check rheology-flow 0 "$analyze" rheology dense.h5 --json
expect rheology-flow-state grep -q '"flow_state": "homogeneous"' out.txt
check tessellate-empty 1 "$analyze" tessellate empty.h5
check tessellate-small-margin 1 "$analyze" tessellate dense.h5 --margin 0.01 -o never.h5
expect tessellate-nothing-half-written test ! -e never.h5
cp dense.h5 nan.h5
/usr/bin/python3 -c "import h5py; f=h5py.File('nan.h5','r+'); d=f['particles/disks/position/value']; x=d[2]; x[7,0]=float('nan'); d[2]=x"
check frame-with-nan 1 "$analyze" tessellate nan.h5
expect nan-names-particle grep -q 'particle 7' err.txt

# --config takes the long options' keys; --init FILE:FRAME starts from a frame of a run.
printf 'grains = 150\ninertial-number = 0.2\nstrain = 0.05\nseed = 7\n' >run.ini
check config-file 0 "$sim" --config run.ini -q -o config.h5
"$analyze" info config.h5 --json >config.json
expect config-grains grep -q '"grains": 150' config.json
expect config-inertial grep -q '"inertial_number": "0.2"' config.json
# A run's own parameters replay: info --config prints them as /parameters stores them
# (underscore keys, provenance included), and gs-sim --config takes that file as it is.
check info-config 0 "$analyze" info config.h5 --config
cp out.txt replay.ini
expect info-config-underscore-keys grep -q '^inertial_number = 0.2$' replay.ini
check config-replay 0 "$sim" --config replay.ini -q -o replayed.h5
check info-replayed 0 "$analyze" info replayed.h5 --config
expect config-replay-same-parameters cmp -s <(grep -v -e '^#' -e '^command_line' replay.ini) <(grep -v -e '^#' -e '^command_line' out.txt)
printf 'frobnicate_level = 3\n' >bad.ini
check config-unknown-key 2 "$sim" --config bad.ini -q -o never.gs
check info-config-json 2 "$analyze" info config.h5 --config --json
# A derived value that contradicts the run (here the time step in time units, which time_step
# and the grains set) is refused before any output, naming the file, the key and both values.
sed 's/^time_step_absolute = .*/time_step_absolute = 0.001/' replay.ini >contradicts.ini
check config-derived-contradicts 1 "$sim" --config contradicts.ini -q -o never.gs
expect config-derived-says grep -q 'contradicts.ini: time_step_absolute = 0.001 contradicts this run' err.txt
expect config-derived-wrote-nothing test ! -e never.gs
check init-frame 0 "$sim" --init dense.h5:3 --cohesion-number 2 --strain 0.05 -q -o init.h5
"$analyze" info init.h5 --json >init.json
expect init-records-source grep -q '"init": "dense.h5:3"' init.json
check init-bad-frame 1 "$sim" --init dense.h5:999 --strain 0.05 -q -o never2.h5
# init in a --config file (as info --config writes it): the start; --init on the line wins.
"$analyze" info init.h5 --config >init.ini
check init-from-config 0 "$sim" --config init.ini --strain 0.05 -q -o init-config.h5
"$analyze" info init-config.h5 --json >init-config.json
expect init-from-config-records grep -q '"init": "dense.h5:3"' init-config.json
check init-line-wins 0 "$sim" --config init.ini --init dense.h5:2 --strain 0.05 -q -o init-line.h5
"$analyze" info init-line.h5 --json >init-line.json
expect init-line-wins-records grep -q '"init": "dense.h5:2"' init-line.json
# --aspect-ratio with --init: the frame's cell decides, and /parameters records its value.
check init-aspect-refused 2 "$sim" --init dense.h5:3 --aspect-ratio 2 --strain 0.05 -q -o init-aspect.h5
expect init-aspect-says grep -q "differs from the --init frame's cell" err.txt
"$sim" -N 100 --aspect-ratio 2 --strain 0.02 -q -o wide.h5
check init-aspect-from-frame 0 "$sim" --init wide.h5 --strain 0.02 -q -o from-wide.h5
"$analyze" info from-wide.h5 --json >from-wide.json
expect init-aspect-recorded /usr/bin/python3 -c "
import json, sys
a = float(json.load(open('from-wide.json'))['parameters']['aspect_ratio'])
sys.exit(0 if abs(a - 2.0) < 1e-9 else 1)"
"$analyze" info dense.h5 --config >deposition.ini
check init-deposition-config 0 "$sim" --config deposition.ini --strain 0.05 -q -o init-deposition.h5

# A truncated stream: every complete frame is kept and the damage is reported.
"$sim" -N 200 --strain 0.2 --frame-every 0.05 -q -o full.gs
size=$(stat -c %s full.gs)
head -c $((size - 100)) full.gs >cut.gs
"$analyze" info cut.gs >cut.txt 2>cut.err
expect truncated-exit test $? -eq 0
expect truncated-reported grep -q 'truncated\|without an end' cut.err
"$analyze" info full.gs >full.txt
expect truncated-frames test "$(grep '^frames' cut.txt)" = "$(grep '^frames' full.txt)"

# Copies of a damaged source say so, through pipes too: cat to a stream, cat | pack, tessellate -o.
"$analyze" cat cut.gs -o copy-of-cut.gs 2>/dev/null
"$analyze" info copy-of-cut.gs >copy-of-cut.txt 2>/dev/null
expect cat-copy-incomplete grep -q "^complete  *no: a copy of an incomplete source (cut.gs: " copy-of-cut.txt
"$analyze" cat cut.gs -o - 2>/dev/null | "$analyze" pack - -o piped-cut.h5 2>/dev/null
"$analyze" info piped-cut.h5 >piped-cut.txt 2>/dev/null
expect pipe-copy-incomplete grep -q "^complete  *no: .*cut.gs" piped-cut.txt
"$analyze" tessellate cut.gs -o tess-cut.gs >/dev/null 2>&1
"$analyze" info tess-cut.gs >tess-cut.txt 2>/dev/null
expect tessellate-copy-incomplete grep -q "^complete  *no: a copy of an incomplete source" tess-cut.txt
"$analyze" cat full.gs -o copy-of-full.gs
"$analyze" info copy-of-full.gs >copy-of-full.txt
expect cat-copy-complete grep -q "^complete  *yes" copy-of-full.txt

# --init of a truncated stream, and of a running run's output: each starts, and says from what.
"$sim" --init cut.gs --strain 0.05 -q -o from-cut.h5 2>from-cut.err
expect init-truncated-starts test $? -eq 0
expect init-truncated-said grep -q "warning: --init cut.gs is incomplete" from-cut.err
"$sim" -N 400 --strain 50 --frame-every 0.05 -q -o running.gs 2>/dev/null &
writer=$!
for _ in $(seq 100); do [ "$(stat -c %s running.gs 2>/dev/null || echo 0)" -gt 100000 ] && break; sleep 0.1; done
"$sim" --init running.gs --strain 0.05 -q -o from-running.h5 2>from-running.err
expect init-running-starts test $? -eq 0
expect init-running-said grep -q "is being written by a running gs-sim" from-running.err
kill "$writer" 2>/dev/null
wait "$writer" 2>/dev/null

# Divergence: stops naming the step, exit 1, keeps the frames written before it.
"$sim" -N 300 --strain 8 --time-step 0.41 --pressure-damping 10 -q -o diverged.h5 2>div.err
expect divergence-exit test $? -eq 1
expect divergence-names-step grep -q 'diverged at step' div.err
"$analyze" info diverged.h5 >div.txt 2>&1
expect divergence-keeps-frames grep -q '^frames  *[1-9]' div.txt
# ... and says that it stopped: info reports it incomplete with the step, rheology as ended early.
expect divergence-recorded grep -q '^complete  *no: diverged at step [0-9]*:' div.txt
check divergence-rheology 0 "$analyze" rheology diverged.h5 --json
expect divergence-rheology-ended-early /usr/bin/python3 -c "
import json, sys
r = json.load(open('out.txt'))
sys.exit(0 if not r['steady'] and r['verdict'].startswith('ended early (diverged at step') else 1)"

# Nothing already written is lost (docs/reliability.md).
"$sim" -N 150 --strain 0.1 --frame-every 0.02 -q -o keep.gs
cp keep.gs keep.orig
check cat-onto-input 2 "$analyze" cat keep.gs -o keep.gs
expect cat-onto-input-keeps cmp -s keep.gs keep.orig
ln -sf keep.gs alias.gs
check tessellate-onto-input-alias 2 "$analyze" tessellate keep.gs -o alias.gs
expect tessellate-onto-input-keeps cmp -s keep.gs keep.orig
"$analyze" pack keep.gs -o keep.h5
cp keep.h5 keep.h5.orig
check export-onto-input 2 "$analyze" export keep.h5 -o keep.h5
expect export-onto-input-keeps cmp -s keep.h5 keep.h5.orig
check sim-onto-init 2 "$sim" --init keep.gs --strain 0.05 -q -o keep.gs
expect sim-onto-init-keeps cmp -s keep.gs keep.orig
if [ -e /dev/full ]; then
  check info-to-full-stdout 1 sh -c "\"$analyze\" info keep.h5 >/dev/full"
  check cat-to-full-stdout 1 sh -c "\"$analyze\" cat keep.h5 >/dev/full"
  check help-to-full-stdout 1 sh -c "\"$analyze\" --help >/dev/full"
  check version-to-full-stdout 1 sh -c "\"$analyze\" --version >/dev/full"
fi
check huge-strain 2 "$sim" -N 150 --strain 1e300 -o huge.gs
check huge-skin 2 "$sim" -N 200 --skin 1e19 -o never.gs
expect huge-skin-names-skin grep -q -- '--skin: a skin of 1e+19' err.txt
check tiny-inertial 2 "$sim" -N 150 -I 1e-300 -o tiny.gs
check tiny-time-step 2 "$sim" -N 150 --time-step 1e-300 -o tiny.gs
check huge-inertial 2 "$sim" -N 150 -I 1e300 -o tiny.gs
check tiny-strain 2 "$sim" -N 150 --strain 1e-15 -o tiny.gs
check huge-stiffness 2 "$sim" -N 150 --stiffness 1e300 -o tiny.gs
expect no-litter-of-refused-runs test ! -e huge.gs -a ! -e tiny.gs
"$sim" -N 150 --strain 0.05 --frame-every 1e20 -q -o sparse.gs
expect frame-every-huge-two-frames sh -c "\"$analyze\" info sparse.gs | grep -q 'frames *2$'"
check init-negative-frame 2 "$sim" --init keep.gs:-5 --strain 0.05 -q -o init2.gs
check init-huge-frame 2 "$sim" --init keep.gs:99999999999999999999 --strain 0.05 -q -o init2.gs
check init-other-grains 2 "$sim" --init keep.gs --grains 300 --strain 0.05 -q -o init2.gs
check init-diameters 2 "$sim" --init keep.gs --diameter-min 0.5 --strain 0.05 -q -o init2.gs
check unwritable-summary 1 "$sim" -N 150 --strain 0.05 -q -o summ.gs --summary /nonexistent/s.json
# laws: what a report may not say, and a threshold that is no number.
"$sim" -N 150 --strain 0.3 -q -o laws-run.gs
"$analyze" rheology laws-run.gs --json >good-report.json
expect laws-report-made test -s good-report.json
if [ -s good-report.json ]; then
  sed 's/"error": [0-9.e+-]*/"error": -0.5/' good-report.json >negative-error.json
  check laws-negative-error 1 "$analyze" laws negative-error.json
  expect laws-negative-error-says grep -q "is negative: -0.5" err.txt
  sed 's/"inertial_number": [0-9.e+-]*/"inertial_number": -0.1/' good-report.json >negative-i.json
  check laws-negative-i 1 "$analyze" laws negative-i.json
fi
check laws-max-chi2-nan 2 "$analyze" laws keep.h5 --max-chi2 nan
# A run's /parameters read as numbers only when the whole text is one, and I, eta in range;
# an analysis that cannot find the steady state says that it takes every frame.
"$sim" -N 150 --strain 0.3 --inertial-number 0.123456 --cohesion-number 10 -q -o params-bad.h5
cp params-bad.h5 params-negative.h5
/usr/bin/python3 -c "
import h5py
with h5py.File('params-bad.h5', 'r+') as f:
    f['parameters'].attrs.modify('inertial_number', b'0.12abcd')  # same length: the same string type
with h5py.File('params-negative.h5', 'r+') as f:
    f['parameters'].attrs.modify('cohesion_number', b'-1')
"
check parameters-not-a-number 1 "$analyze" rheology params-bad.h5
expect parameters-not-a-number-says grep -q "give no inertial_number" err.txt
check parameters-negative-eta 1 "$analyze" rheology params-negative.h5
expect parameters-negative-eta-says grep -q "eta must be >= 0" err.txt
# An archive's values with valid checksums that no run writes: refused at open, naming the frame.
"$sim" -N 150 --strain 0.6 --frame-every 0.1 -q -o values.h5
for case in backwards offset ids; do cp values.h5 values-$case.h5; done
/usr/bin/python3 -c "
import h5py
with h5py.File('values-backwards.h5', 'r+') as f:
    s = f['particles/disks/box/strain/value']; v = s[:]; v[3] = v[1]; s[...] = v
with h5py.File('values-offset.h5', 'r+') as f:
    s = f['particles/disks/box/lees_edwards_offset/value']; v = s[:]; v[2] = 1e300; s[...] = v
with h5py.File('values-ids.h5', 'r+') as f:
    s = f['particles/disks/id']; v = s[:]; v[5] = v[9]; s[...] = v
"
check values-strain-backwards 1 "$analyze" info values-backwards.h5
expect values-strain-backwards-says grep -q "frame 3: .*runs backwards" err.txt
check values-offset 1 "$analyze" info values-offset.h5
expect values-offset-says grep -q "frame 2: .*offset 1.0*1e+300 outside" err.txt
check values-duplicate-ids 1 "$analyze" info values-ids.h5
expect values-duplicate-ids-says grep -q "appears twice" err.txt
"$analyze" clusters keep.h5 >/dev/null 2>fallback.txt
expect fallback-said grep -q "no steady state to detect.*analysed every frame" fallback.txt
# An output that is another file of the same run: refused before anything is written, in any
# spelling (the name, another path to it, a link to a file not made yet), and what was there kept.
cp run.ini same.ini
check same-summary-output 2 "$sim" -N 150 --strain 0.05 -q -o same.gs --summary same.gs
check same-summary-other-path 2 "$sim" -N 150 --strain 0.05 -q -o same.gs --summary ./a_directory/../same.gs
ln -sf same2.gs same-link.json
check same-summary-link 2 "$sim" -N 150 --strain 0.05 -q -o same2.gs --summary same-link.json
check same-summary-checkpoint 2 "$sim" -N 150 --strain 0.05 -q -o same.h5 --summary same.h5.checkpoint
check same-summary-journal 2 "$sim" -N 150 --strain 0.05 -q -o same.h5 --summary same.h5.journal
check same-config-output 2 "$sim" --config same.ini -q -o same.ini
check same-config-summary 2 "$sim" --config same.ini -q -o same3.gs --summary same.ini
expect same-config-kept cmp -s same.ini run.ini
expect same-nothing-written sh -c 'test ! -e same.gs -a ! -e same2.gs -a ! -e same.h5 -a ! -e same3.gs'
check same-export-outputs 2 "$analyze" export keep.gs -o both.dump --contacts ./a_directory/../both.dump
check same-all-reports 2 "$analyze" all keep.h5 --reports keep -o keep.rheology.json
expect unwritable-summary-before-the-run test ! -e summ.gs
# A killed run is not overwritten by a fresh one, and not by a second one running beside it.
(exec "$sim" -N 3000 --strain 50 --checkpoint-every 0.001 -q -o busy.h5) &
busy=$!
for _ in $(seq 600); do [ -e busy.h5.checkpoint ] && break; sleep 0.1; done
check second-run-same-output 1 "$sim" -N 150 --strain 0.05 -q -o busy.h5
# Writers respect another run's files: its locked journal while it runs, ...
check cat-onto-running-journal 1 "$analyze" cat keep.gs -o busy.h5.journal
expect cat-onto-running-journal-says grep -q "being written by a running gs-sim" err.txt
kill -9 "$busy" 2>/dev/null
wait "$busy" 2>/dev/null
check fresh-over-killed-run 1 "$sim" -N 150 --strain 0.05 -q -o busy.h5
expect killed-run-kept test -e busy.h5.checkpoint -a -e busy.h5.journal
# ... and its checkpoint and journal once killed: refused by gs-sim and every gs-analyze writer.
cp busy.h5.checkpoint busy.checkpoint.orig
cp busy.h5.journal busy.journal.orig
check sim-onto-checkpoint 1 "$sim" -N 150 --strain 0.05 -q -o busy.h5.checkpoint
expect sim-onto-checkpoint-says grep -q "is a gs-sim checkpoint" err.txt
check sim-onto-killed-journal 1 "$sim" -N 150 --strain 0.05 -q -o busy.h5.journal
check cat-onto-checkpoint 1 "$analyze" cat keep.gs -o busy.h5.checkpoint
check cat-onto-killed-journal 1 "$analyze" cat keep.gs -o busy.h5.journal
expect cat-onto-killed-journal-says grep -q "the journal of a killed run" err.txt
check pack-onto-checkpoint 1 "$analyze" pack keep.gs -o busy.h5.checkpoint
expect killed-run-files-kept sh -c 'cmp -s busy.h5.checkpoint busy.checkpoint.orig && cmp -s busy.h5.journal busy.journal.orig'
# a running stream output: cat onto it is refused while its writer runs.
(exec "$sim" -N 3000 --strain 50 -q -o busy2.gs) &
busy=$!
for _ in $(seq 600); do [ -s busy2.gs ] && break; sleep 0.1; done
check cat-onto-running-stream 1 "$analyze" cat keep.gs -o busy2.gs
kill -9 "$busy" 2>/dev/null
wait "$busy" 2>/dev/null
check resume-other-strain 2 "$sim" --resume --strain 7 -q -o busy.h5
# --resume checks the journal against the checkpoint before it cuts or continues anything:
# another run's stream, a journal cut short and one with a flipped byte are refused, both files
# kept as they were.
for case in other cut flipped; do cp busy.h5.checkpoint "j-$case.h5.checkpoint"; done
cp keep.gs j-other.h5.journal
head -c 3000 busy.h5.journal >j-cut.h5.journal
cp busy.h5.journal j-flipped.h5.journal
/usr/bin/python3 -c "
with open('j-flipped.h5.journal', 'r+b') as f:
    f.seek(1500); b = f.read(1); f.seek(1500); f.write(bytes([b[0] ^ 0x40]))"
for case in other cut flipped; do cp "j-$case.h5.journal" "j-$case.kept"; done
check resume-another-journal 1 "$sim" --resume -q -o j-other.h5
expect resume-another-journal-says grep -q 'not the journal of the run in j-other.h5.checkpoint' err.txt
check resume-cut-journal 1 "$sim" --resume -q -o j-cut.h5
expect resume-cut-journal-says grep -q 'its complete records end at byte' err.txt
check resume-flipped-journal 1 "$sim" --resume -q -o j-flipped.h5
for case in other cut flipped; do
  expect "resume-$case-keeps-both" test -e "j-$case.h5.checkpoint" -a -e "j-$case.h5.journal"
  expect "resume-$case-journal-untouched" cmp -s "j-$case.h5.journal" "j-$case.kept"
done
check force-over-killed-run 0 "$sim" -N 150 --strain 0.05 -q -o busy.h5 --force
expect force-cleans-up test -e busy.h5 -a ! -e busy.h5.checkpoint

# A full disk (a file-size limit, with SIGXFSZ ignored so that writes fail with EFBIG): one line,
# exit 1, no crash, nothing half-written left under the output's name.
"$sim" -N 600 --strain 0.3 --frame-every 0.02 -q -o fat.gs
full() { bash -c 'trap "" XFSZ; ulimit -f 100; exec "$@"' full "$@"; }
check full-disk-pack 1 full "$analyze" pack fat.gs -o fat.h5
check full-disk-tessellate 1 full "$analyze" tessellate fat.gs -o fat-tess.h5
expect full-disk-no-archive test ! -e fat.h5 -a ! -e fat-tess.h5
expect full-disk-no-temporaries sh -c '! ls -a | grep -q "^\.fat.*tmp"'
check full-disk-export-contacts 1 "$analyze" export fat.gs -o /dev/null --contacts /dev/full
check full-disk-export 1 "$analyze" export fat.gs -o /dev/full
check full-disk-summary 1 "$sim" -N 150 --strain 0.05 -q -o summary-full.gs --summary /dev/full
expect summary-fail-no-litter test -e summary-full.gs -a ! -e summary-full.gs.checkpoint
check summary-fail-then-run 0 "$sim" -N 150 --strain 0.05 -q -o summary-full.gs
# A run that diverges keeps its frames and leaves no checkpoint or journal behind: the next run
# on that output is not taken for a killed one.
"$sim" -N 300 --time-step 0.41 --cohesion-number 50 --strain 2 --checkpoint-every 0.05 -q -o diverged.h5 2>diverged.txt
expect diverged-run-fails test $? = 1
expect diverged-run-says grep -q "diverged at step" diverged.txt
expect diverged-no-litter test -e diverged.h5 -a ! -e diverged.h5.checkpoint -a ! -e diverged.h5.journal
check diverged-then-run 0 "$sim" -N 150 --strain 0.05 -q -o diverged.h5
# Stream and text outputs too appear only complete: a failure keeps the file that was there.
for out in cat.gs tess.gs import.gs export.dump export.contacts export.xyz; do echo "earlier $out" >"kept-$out"; done
check half-written-cat 1 full "$analyze" cat fat.gs -o kept-cat.gs
check half-written-tessellate 1 full "$analyze" tessellate fat.gs -o kept-tess.gs
"$analyze" export fat.gs -o fat.dump --contacts fat.contacts
# A count the file cannot hold (10^12 atoms) is the file ending early, not out of memory.
head -20 fat.dump | sed '6s/.*/1000000000000/' >claim.dump
check import-claimed-count 1 "$analyze" import claim.dump --pressure 1 --shear-rate 0.1 -o claim.h5
expect import-claimed-count-says grep -q "claim.dump: snapshot 0 (step 0), line 20: the file ends after 9 of 1000000000000 rows" err.txt
# import -o -: stdout is the stream alone (its report goes to stderr), so that it pipes.
"$analyze" import fat.dump --contacts fat.contacts --pressure 1 --shear-rate 0.1 -o - 2>import-report.txt | "$analyze" info - >import-piped.txt
expect import-stdout-is-the-stream grep -q "^complete *yes" import-piped.txt
expect import-report-on-stderr grep -q "^imported" import-report.txt
check half-written-import 1 full "$analyze" import fat.dump --contacts fat.contacts --pressure 1 --shear-rate 0.1 -o kept-import.gs
check half-written-export 1 full "$analyze" export fat.gs -o kept-export.dump --contacts kept-export.contacts
check half-written-xyz 1 full "$analyze" export fat.gs --format xyz -o kept-export.xyz
for out in cat.gs tess.gs import.gs export.dump export.contacts export.xyz; do
  expect "half-written-$out-kept" test "$(cat "kept-$out")" = "earlier $out"
done
expect half-written-no-temporaries sh -c '! ls -a | grep -q "^\.kept.*tmp"'
# A FIFO is written through, not replaced (a stream to a pipe is what streams are for).
mkfifo pipe.gs
"$analyze" cat keep.gs -o pipe.gs & writer=$!
"$analyze" info pipe.gs >fifo-info.txt
wait $writer
expect fifo-written-through test -p pipe.gs
expect fifo-read-back grep -q "^frames" fifo-info.txt
# A pipe given by name (a shell's <(...)) is read once, as stdin is: no second reading.
check pipe-by-name-rheology 0 "$analyze" rheology <("$analyze" cat fat.gs -o -)
expect pipe-by-name-says-why grep -q "is a pipe, which cannot be read again" out.txt
check full-disk-run 1 full "$sim" -N 600 --strain 0.3 --frame-every 0.02 -q -o full-run.h5
expect full-disk-run-resumable test -e full-run.h5.checkpoint -a -e full-run.h5.journal
# A stale temporary of a writer that was killed is removed by the next writer of that name.
: >.fat2.h5.tmp999999
"$analyze" pack keep.gs -o fat2.h5
expect stale-temporary-removed test ! -e .fat2.h5.tmp999999
# A dataset of strings where numbers belong: named as such, not as damaged data.
cp keep.h5 strings.h5
/usr/bin/python3 -c "
import h5py, numpy as np
with h5py.File('strings.h5', 'r+') as f:
    n = f['particles/disks/radius'].shape[0]
    del f['particles/disks/radius']
    f['particles/disks/radius'] = np.array([b'x'] * n, dtype='S3')
"
check string-dataset 1 "$analyze" info strings.h5
expect string-dataset-says grep -q "radius holds strings; it should be of type float64" err.txt
# A flipped byte in an archive's data is an error (Fletcher-32 checksums), not a wrong number.
cp keep.h5 flipped.h5
/usr/bin/python3 -c "
import h5py
with h5py.File('flipped.h5', 'r') as f:
    c = f['particles/disks/position/value'].id.get_chunk_info(1)
with open('flipped.h5', 'r+b') as g:
    g.seek(c.byte_offset + c.size // 2); b = g.read(1); g.seek(-1, 1); g.write(bytes([b[0] ^ 0x20]))
"
check flipped-archive-byte 1 "$analyze" cat flipped.h5 -o flipped.gs
expect flipped-names-dataset grep -q 'position/value' err.txt

# Damaged archives made by h5py: one line naming the file and the item, exit 1.
"$analyze" pack keep.gs -o parts.h5
for item in parameters particles/disks/position/value observables/pressure/value; do
  cp parts.h5 cut.h5
  /usr/bin/python3 -c "import h5py; f = h5py.File('cut.h5', 'r+'); del f['$item']"
  case $item in
    parameters) check "archive-without-$item" 1 "$analyze" rheology cut.h5 ;;
    *) check "archive-without-${item//\//-}" 1 "$analyze" info cut.h5 ;;
  esac
  expect "archive-without-${item//\//-}-names-file" grep -q 'cut.h5' err.txt
done
cp parts.h5 scalar.h5
/usr/bin/python3 -c "import h5py; f = h5py.File('scalar.h5', 'r+'); del f['contacts/pair']; f['contacts/pair'] = 5"
check archive-scalar-dataset 1 "$analyze" info scalar.h5
expect archive-scalar-names-dataset grep -q 'contacts/pair' err.txt
"$analyze" pack fat.gs -o nan-obs.h5
/usr/bin/python3 -c "import h5py; f = h5py.File('nan-obs.h5', 'r+'); d = f['observables/pressure/value']; x = d[...]; x[3] = float('nan'); d[...] = x"
check rheology-nan-sample 1 "$analyze" rheology nan-obs.h5
expect rheology-nan-names-sample grep -q 'sample 3' err.txt
# A truncated stream packed: the archive says it is incomplete.
head -c 20000 keep.gs >trunc.gs
"$analyze" pack trunc.gs -o trunc.h5 2>/dev/null
expect packed-truncated-is-incomplete sh -c "\"$analyze\" info trunc.h5 | grep -q 'complete  *no'"
# Two streams concatenated: the bytes after the first end are reported.
cat keep.gs keep.gs >twice.gs
"$analyze" info twice.gs >twice.txt 2>&1
expect concatenated-reported grep -q 'after the end-of-stream record' twice.txt
# A stray word, a directory as --config, and nonsense numbers are refused.
check seed-negative 2 "$sim" -N 150 --seed -1 -o stray.gs
check sim-stray-argument 2 "$sim" -N 150 --strain 0.05 -q -o stray.gs stray
check config-directory 1 "$sim" --config . -o stray.gs
check max-lag-negative 2 "$analyze" persistence keep.gs --max-lag -1
check from-strain-nan 2 "$analyze" correlate keep.gs --from-strain nan
check max-radius-inf 2 "$analyze" correlate keep.gs --max-radius inf
# A producer whose reader went away is ended by SIGPIPE, quietly (status 141 in the shell).
"$sim" -N 400 --strain 2 --frame-every 0.01 -q -o - 2>pipe-err.txt | head -c 1000 >/dev/null
status=${PIPESTATUS[0]}
expect sigpipe-status test "$status" -eq 141
expect sigpipe-quiet test ! -s pipe-err.txt

# kill -9 at a random moment, then --resume: the same bytes as an uninterrupted run.
mkdir -p ref killed
args=(-N 400 --strain 3 --checkpoint-every 0.1 --frame-every 0.25 --threads 2 -q -o run.h5)
(cd ref && "$sim" "${args[@]}")
expect reference-run test -s ref/run.h5
for attempt in 1 2; do
  rm -f killed/run.h5*
  (cd killed && exec "$sim" "${args[@]}") &
  pid=$!
  sleep "$(awk -v s=$RANDOM 'BEGIN { printf "%.2f", 0.5 + (s % 200) / 100 }')"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if [ ! -e killed/run.h5 ]; then
    (cd killed && "$sim" "${args[@]}" --resume)
  fi
  expect "resume-bitwise-$attempt" cmp -s ref/run.h5 killed/run.h5
  expect "resume-cleans-up-$attempt" test ! -e killed/run.h5.checkpoint
done

# The same for a stream output, whose end record counts every record.
sargs=(-N 300 --strain 2 --checkpoint-every 0.1 --frame-every 0.25 --threads 2 -q -o run.gs)
(cd ref && "$sim" "${sargs[@]}")
rm -f killed/run.gs*
(cd killed && exec "$sim" "${sargs[@]}") &
pid=$!
sleep 1
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
[ -e killed/run.gs.checkpoint ] && (cd killed && "$sim" "${sargs[@]}" --resume)
expect resume-stream-bitwise cmp -s ref/run.gs killed/run.gs

echo "cli: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
