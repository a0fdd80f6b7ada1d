"""Writes a LAMMPS data file and input script for the same scene as a gs-sim frame.

Usage: lammps_scene.py FRAME.h5 OUT_DIR STEPS
The scene: the last frame's grains (positions, diameters, masses, velocities) in a triclinic
2D box with the same Lees-Edwards tilt, pair gran/hooke/history with gs-sim's k_n, k_t = k_n/2,
mu = 0.4 and the damping of the mean pair (gamma_n = g_n / m_eff, m_eff = m/2), fix deform xy
erate gamma-dot remap v, fix nve/sphere at the cell height of the frame, and gs-sim's dt.
Beside it, in.granular: the same scene with pair granular (hooke, linear_history, damping
tsuji), whose damping alpha (m_eff k_n)^1/2 is gs-sim's for every pair when alpha(e) of Tsuji's
polynomial (LAMMPS's pair_granular documentation) is gs-sim's 2 zeta: e = 0.1 for every pair,
as in gs-sim, where gran/hooke/history gives it only to the mean pair.
"""
import math
import sys

import h5py

path, out, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
with h5py.File(path, "r") as f:
    d = f["particles/disks"]
    x = d["position/value"][-1]
    v = d["velocity/value"][-1]
    r = d["radius"][:]
    m = d["mass"][:]
    (L, _), (delta, H) = d["box/edges/value"][-1]
    p = {k: (val.decode() if isinstance(val, bytes) else val) for k, val in f["parameters"].attrs.items()}

kn = float(p["stiffness"])
kt = kn * float(p["stiffness_ratio"])
mu = float(p["friction"])
rate = float(p["inertial_number"])
dt = float(p["time_step_absolute"])
e = float(p["restitution"])
zeta = -math.log(e) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)
gamma_n = 2 * zeta * math.sqrt(0.5 * kn) / 0.5  # g_n / m_eff for the mean pair (m_eff = 1/2)
n = len(r)


def tsuji_alpha(x):
    return (1.2728 - 4.2783 * x + 11.087 * x ** 2 - 22.348 * x ** 3 + 27.467 * x ** 4
            - 18.022 * x ** 5 + 4.8218 * x ** 6)


# The input restitution whose Tsuji alpha is 2 zeta (alpha falls monotonically on [0, 1]).
low, high = 0.0, 1.0
for _ in range(200):
    mid = 0.5 * (low + high)
    low, high = (mid, high) if tsuji_alpha(mid) > 2 * zeta else (low, mid)
tsuji_e = 0.5 * (low + high)
assert abs(tsuji_alpha(tsuji_e) - 2 * zeta) < 1e-12 * 2 * zeta
density = m[0] / (math.pi * r[0] ** 2)

with open(f"{out}/scene.data", "w") as s:
    s.write(f"gs-sim frame {path}\n\n{n} atoms\n1 atom types\n\n")
    s.write(f"0 {L:.17g} xlo xhi\n0 {H:.17g} ylo yhi\n-0.5 0.5 zlo zhi\n{delta:.17g} 0 0 xy xz yz\n\n")
    s.write("Atoms # sphere\n\n")
    for k in range(n):
        s.write(f"{k + 1} 1 {2 * r[k]:.17g} {density:.17g} {x[k, 0]:.17g} {x[k, 1]:.17g} 0\n")
    s.write("\nVelocities\n\n")
    for k in range(n):
        s.write(f"{k + 1} {v[k, 0]:.17g} {v[k, 1]:.17g} 0 0 0 0\n")

pair = {
    "scene": f"pair_style gran/hooke/history {kn} {kt} {gamma_n} 0.0 {mu} 0\npair_coeff * *",
    "granular": f"pair_style granular\npair_coeff * * hooke {kn} {tsuji_e!r} tangential linear_history "
                f"{kt} 0.0 {mu} damping tsuji",
}
for name, style in pair.items():
    with open(f"{out}/in.{name}", "w") as s:
        s.write(f"""units lj
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
read_data {out}/scene.data
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
{style}
timestep {dt}
fix integrate all nve/sphere disc
fix shear all deform 1 xy erate {rate} remap v
fix plane all enforce2d
thermo {steps}
run {steps}
""")
