#!/usr/bin/env bash
# Our exports read back by the readers their users have (docs/trajectory-format.md, "Exports"):
# LAMMPS's read_dump (Debian's lmp), ASE's extended XYZ reader (python3-ase) and MDAnalysis's
# LAMMPS dump reader (python3-mdanalysis, which wants the dump without ITEM: TIME); and a dump that
# LAMMPS itself wrote, imported by gs-analyze import. Each part runs when its reader is
# installed; with none, the test is skipped (exit 77).
# Usage: exchange_test.sh GS_SIM GS_ANALYZE
set -u
sim=$1
analyze=$2
root=$(cd "$(dirname "$0")/.." && pwd)
have_lammps=0; command -v lmp >/dev/null && have_lammps=1
have_ase=0; /usr/bin/python3 -c "import ase.io" 2>/dev/null && have_ase=1
have_mda=0; /usr/bin/python3 -c "import MDAnalysis" 2>/dev/null && have_mda=1
[ $((have_lammps + have_ase + have_mda)) -eq 0 ] && { echo "exchange: none of lmp, ASE, MDAnalysis installed"; exit 77; }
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
# A sheared cell whose offset is far from 0, tessellated (ν_i), three frames exported.
"$sim" -N 300 --strain 3.3 --frame-every 0.55 -q -o run.h5
"$analyze" tessellate run.h5 -o tess.h5 >/dev/null
"$analyze" export tess.h5 --frames -3: -o run.dump --contacts run.local
"$analyze" export tess.h5 --frames -3: --format xyz -o run.xyz
step=$(/usr/bin/python3 -c "import h5py; print(h5py.File('tess.h5')['particles/disks/position/step'][-1])")

# The frame of the archive against what a reader got: ids, radii, masses, velocities, positions
# (the same point of the Lees-Edwards lattice), the cell.
cat >compare.py <<'PY'
import sys
import h5py
import numpy as np

def same_frame(frame, ids, position, velocity, cell, radius=None, mass=None, nu=None, tolerance=1e-9):
    with h5py.File("tess.h5") as f:
        d = f["particles/disks"]
        x, v = d["position/value"][frame], d["velocity/value"][frame]
        (L, _), (delta, H) = d["box/edges/value"][frame]
        r, m, our_ids = d["radius"][:], d["mass"][:], d["id"][:]
        local = d["local_solid_fraction/value"][frame]
    order = np.argsort(ids)
    ids, position, velocity = ids[order], position[order], velocity[order]
    checks = {"ids from 1": np.array_equal(ids, our_ids + 1),
              "cell": np.allclose(cell, [[L, 0], [delta, H]], rtol=0, atol=tolerance)}
    # positions: equal up to a lattice vector a = (L, 0), b = (delta, H)
    dr = position[:, :2] - x
    rows = np.round(dr[:, 1] / H)
    dr[:, 0] -= rows * delta
    dr[:, 1] -= rows * H
    dr[:, 0] -= L * np.round(dr[:, 0] / L)
    checks["positions"] = np.abs(dr).max() < tolerance
    checks["velocities"] = np.abs(velocity[:, :2] - v).max() < tolerance
    if radius is not None:
        checks["radii"] = np.abs(radius[order] - r).max() < 1e-12
    if mass is not None:
        checks["masses"] = np.abs(mass[order] - m).max() < 1e-12
    if nu is not None:
        checks["local solid fraction"] = np.abs(nu[order] - local).max() < 1e-12
    bad = [k for k, ok in checks.items() if not ok]
    if bad:
        print("differ:", ", ".join(bad))
    return not bad
PY

if [ $have_lammps -eq 1 ]; then
  cat >in.read <<EOF2
units lj
dimension 2
atom_style sphere
boundary p p p
region cell prism 0 1 0 1 -0.5 0.5 0 0 0
create_box 1 cell
read_dump run.dump $step x y vx vy box yes add keep
write_dump all custom lammps.dump id type x y z vx vy vz radius modify sort id format float %.17g
EOF2
  lmp -in in.read -log none -screen none
  expect lammps-read-dump test -s lammps.dump
  expect lammps-read-dump-frame /usr/bin/python3 -c "
import sys, numpy as np
sys.path.insert(0, '.')
from compare import same_frame
lines = open('lammps.dump').read().split('\n')
n = int(lines[3]); b = [list(map(float, l.split())) for l in lines[5:8]]
xy = b[0][2]; xlo = b[0][0] - min(0, xy); xhi = b[0][1] - max(0, xy)
a = np.array([list(map(float, l.split())) for l in lines[9:9 + n]])
sys.exit(0 if same_frame(-1, a[:, 0].astype(int), a[:, 2:5], a[:, 5:8], [[xhi - xlo, 0], [xy, b[1][1] - b[1][0]]]) else 1)"
  # LAMMPS's own dump (no ITEM: TIME, no mass column; radius 0.5, as read_dump reads no radii)
  # imported in the archive's units: the same frame.
  "$analyze" import lammps.dump --pressure 1 --shear-rate 0.1 --timestep 0.001 --density 1 \
    --diameter 1 --mass 1 -o from_lammps.h5 >/dev/null
  expect import-lammps-written /usr/bin/python3 -c "
import sys, h5py, numpy as np
sys.path.insert(0, '.')
from compare import same_frame
with h5py.File('from_lammps.h5') as f:
    d = f['particles/disks']
    (L, _), (delta, H) = d['box/edges/value'][0]
    ok = same_frame(-1, d['id'][:] + 1, d['position/value'][0], d['velocity/value'][0], [[L, 0], [delta, H]])
    ok = ok and d['position/step'][0] == $step
sys.exit(0 if ok else 1)"
fi

if [ $have_ase -eq 1 ]; then
  expect ase-extxyz /usr/bin/python3 -c "
import sys, numpy as np, ase.io, h5py
sys.path.insert(0, '.')
from compare import same_frame
frames = ase.io.read('run.xyz', ':')
ok = len(frames) == 3
with h5py.File('tess.h5') as f:
    time = f['particles/disks/position/time'][-3:]
for k, a in enumerate(frames):
    cell = a.cell.array
    ok = ok and same_frame(k - 3, a.arrays['id'] + 1, a.get_positions(), a.get_velocities(), cell[:2, :2],
                           radius=a.arrays['radius'], mass=a.get_masses(), nu=a.arrays['local_solid_fraction'])
    ok = ok and list(a.pbc) == [True, True, False] and abs(a.info['Time'] - time[k]) < 1e-9
    ok = ok and set(a.get_chemical_symbols()) == {'X'}
sys.exit(0 if ok else 1)"
fi

if [ $have_mda -eq 1 ]; then
  "$analyze" export tess.h5 --frames -3: --no-time -o mda.dump
  expect mdanalysis-dump /usr/bin/python3 -W ignore -c "
import sys, numpy as np, h5py, MDAnalysis as mda
sys.path.insert(0, '.')
from compare import same_frame
with h5py.File('tess.h5') as f:
    time = f['particles/disks/position/time'][-3:]
    step = f['particles/disks/position/step'][-3:]
# MDAnalysis takes a frame's time as frame x dt: right for evenly spaced frames (the last frame
# of a run, at its final step, is not).
u = mda.Universe('mda.dump', format='LAMMPSDUMP', dt=time[1] - time[0], time_offset=time[0])
ok = len(u.trajectory) == 3
for k, ts in enumerate(u.trajectory):
    a, b = ts.triclinic_dimensions[0], ts.triclinic_dimensions[1]
    ok = ok and same_frame(k - 3, u.atoms.ids, ts.positions.astype(float), ts.velocities.astype(float),
                           [a[:2], b[:2]], tolerance=1e-4) and ts.data['step'] == step[k]
    ok = ok and (k == 2 or abs(ts.time - time[k]) < 1e-9)
sys.exit(0 if ok else 1)"
fi

# A user whose runs outgrow one machine runs the scene in LAMMPS under MPI: the scene of
# granshear lammps-scene on 2 ranks, imported, is the serial run again (to the round-off that
# the ranks' other summation order leaves, growing with time: 1e-6 d over 3 dumps) with the
# same contacts.
if [ "$have_lammps" -eq 1 ] && command -v mpirun >/dev/null; then
  "$sim" -N 600 --strain 3 --frame-every 1 --seed 1 -q -o prep.h5
  dt=$(/usr/bin/python3 -c "import h5py; v = h5py.File('prep.h5')['parameters'].attrs['time_step_absolute']; print(v.decode() if isinstance(v, bytes) else v)")
  every=$(/usr/bin/python3 -c "print(max(1, round(0.05 / 0.1 / $dt)))")
  for ranks in 1 2; do
    mkdir -p "mpi$ranks"
    /usr/bin/python3 "$root/python/granshear" lammps-scene prep.h5 "mpi$ranks" $((every * 3)) --flow "$every"
    mpirun --allow-run-as-root --oversubscribe -np "$ranks" lmp -in "mpi$ranks/in.flow" -log "mpi$ranks/log.lammps" -screen none
    "$analyze" import "mpi$ranks/grains.dump" --contacts "mpi$ranks/contacts.dump" \
      --contact-columns 'id1=c_pairs[1],id2=c_pairs[2],fx=c_forces[1]+c_forces[3],fy=c_forces[2]+c_forces[4]' \
      --pressure 1 --shear-rate 0.1 --diameter 1 --mass 1 -o "mpi$ranks.h5" 2>/dev/null
  done
  expect lammps-mpi-ranks grep -q '1 by 2 by 1 MPI processor grid' mpi2/log.lammps
  # The stress recomputed from the dump local is below LAMMPS's own virial because pair/local
  # evaluates the dashpot at the end-of-step velocities, the integration at the half step's:
  # taking the dashpot at v(t + dt/2) from the dumped forces removes the gap (both ranks).
  expect lammps-dump-stress-serial /usr/bin/python3 "$root/tests/lammps_dump_stress.py" mpi1 mpi1/log.lammps --check
  expect lammps-dump-stress-mpi /usr/bin/python3 "$root/tests/lammps_dump_stress.py" mpi2 mpi2/log.lammps --check
  expect lammps-mpi-import /usr/bin/python3 -c "
import h5py, numpy as np, sys
a, b = h5py.File('mpi1.h5'), h5py.File('mpi2.h5')
pa, pb = a['particles/disks/position/value'][:], b['particles/disks/position/value'][:]
same = len(pa) == len(pb) == 4 and np.abs(pa - pb).max() < 1e-6
same = same and (a['contacts/offset'][:] == b['contacts/offset'][:]).all()
same = same and (a['contacts/pair'][:] == b['contacts/pair'][:]).all()
sys.exit(0 if same else 1)"
fi

echo "exchange: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
