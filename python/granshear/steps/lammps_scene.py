"""Writes a LAMMPS data file and input scripts for gs-sim's scene, started from a gs-sim frame.

The model mapped onto LAMMPS (docs/validation.md, "A second engine"): the frame's grains
(positions, diameters, masses, velocities) in a triclinic 2D box with the same Lees-Edwards tilt,
k_n and k_t = ratio x k_n, mu, gs-sim's time step, fix deform xy erate gamma-dot remap v and
fix nve/sphere disc.
  in.scene     pair gran/hooke/history with the damping of the mean pair (gamma_n = g_n / m_eff,
               m_eff = m/2), at the frame's cell height (benchmark);
  in.granular  the same with pair granular (hooke, linear_history, damping tsuji), whose damping
               alpha (m_eff k_n)^1/2 is gs-sim's for every pair when alpha(e) of Tsuji's
               polynomial (LAMMPS's pair_granular documentation) is gs-sim's 2 zeta: e = 0.1 for
               every pair, as in gs-sim, where gran/hooke/history gives it only to the mean pair;
  in.flow      (--flow STEPS_PER_DUMP) pair granular at imposed pressure: fix nph/sphere disc
               on sigma_yy alone (a Nose-Hoover barostat of period 1000 steps: LAMMPS refuses
               its first-order press/berendsen in a triclinic box), fix deform on the tilt;
               dumps of the grains (ITEM: TIME, sorted by id, 17 digits; with the step's
               forces fx fy, which tests/lammps_dump_stress.py needs) and of the contacts
               (compute property/local patom1 patom2 and pair/local fx fy p1 p2: the normal
               and tangential force on patom1) for gs-analyze import, and the contact stress
               of LAMMPS's own virial at every dump in the log.
The masses are set atom by atom (scene.masses): LAMMPS 20220106 reads a 2D density as mass per
volume of the sphere, not per area.
"""
import argparse
import math

import granshear


def tsuji_alpha(x):
    return (1.2728 - 4.2783 * x + 11.087 * x ** 2 - 22.348 * x ** 3 + 27.467 * x ** 4
            - 18.022 * x ** 5 + 4.8218 * x ** 6)


def tsuji_restitution(zeta):
    """The input restitution whose Tsuji alpha is 2 zeta (alpha falls monotonically on [0, 1])."""
    low, high = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if tsuji_alpha(mid) > 2 * zeta else (low, mid)
    e = 0.5 * (low + high)
    assert abs(tsuji_alpha(e) - 2 * zeta) < 1e-12 * 2 * zeta
    return e


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear lammps-scene", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("frame", help="gs-sim archive; its last frame is the start")
    parser.add_argument("out", help="directory for scene.data and the in.* scripts")
    parser.add_argument("steps", type=int, help="steps to run")
    parser.add_argument("--flow", type=int, metavar="STEPS_PER_DUMP",
                        help="also write in.flow, dumping every STEPS_PER_DUMP steps")
    o = parser.parse_args(argv)

    run = granshear.Run(o.frame)
    frame = run.frame(run.frame_count - 1)
    x, v, w, r, m = frame.position, frame.velocity, frame.angular_velocity, frame.radius, frame.mass
    L, H, delta = frame.box.length, frame.box.height, frame.box.offset
    p = run.parameters

    kn = float(p["stiffness"])
    kt = kn * float(p["stiffness_ratio"])
    mu = float(p["friction"])
    rate = float(p["inertial_number"])  # gamma-dot in reduced units (P = m = 1)
    dt = float(p["time_step_absolute"])
    e = float(p["restitution"])
    g_p = float(p["pressure_damping"])
    zeta = granshear.damping_ratio(e)
    gamma_n = 2 * zeta * math.sqrt(0.5 * kn) / 0.5  # g_n / m_eff for the mean pair (m_eff = 1/2)
    n = len(r)
    density = m[0] / (math.pi * r[0] ** 2)  # LAMMPS reads a 2D density as mass per area

    with open(f"{o.out}/scene.data", "w") as s:
        s.write(f"gs-sim frame {o.frame}\n\n{n} atoms\n1 atom types\n\n")
        s.write(f"0 {L:.17g} xlo xhi\n0 {H:.17g} ylo yhi\n-0.5 0.5 zlo zhi\n{delta:.17g} 0 0 xy xz yz\n\n")
        s.write("Atoms # sphere\n\n")
        for k in range(n):
            s.write(f"{k + 1} 1 {2 * r[k]:.17g} {density:.17g} {x[k, 0]:.17g} {x[k, 1]:.17g} 0\n")
        s.write("\nVelocities\n\n")
        for k in range(n):
            s.write(f"{k + 1} {v[k, 0]:.17g} {v[k, 1]:.17g} 0 0 0 {w[k]:.17g}\n")

    with open(f"{o.out}/scene.masses", "w") as s:
        for k in range(n):
            s.write(f"set atom {k + 1} mass {m[k]:.17g}\n")

    granular = (f"pair_style granular\npair_coeff * * hooke {kn} {tsuji_restitution(zeta)!r} "
                f"tangential linear_history {kt} 0.0 {mu} damping tsuji")
    pair = {"scene": f"pair_style gran/hooke/history {kn} {kt} {gamma_n} 0.0 {mu} 0\npair_coeff * *",
            "granular": granular}
    head = f"""units lj
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
read_data {o.out}/scene.data
include {o.out}/scene.masses
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
"""
    for name, style in pair.items():
        with open(f"{o.out}/in.{name}", "w") as s:
            s.write(f"""{head}{style}
timestep {dt}
fix integrate all nve/sphere disc
fix shear all deform 1 xy erate {rate} remap v
fix plane all enforce2d
thermo {o.steps}
run {o.steps}
""")
    if o.flow:
        every = o.flow
        with open(f"{o.out}/in.flow", "w") as s:
            s.write(f"""{head}{granular}
timestep {dt}
fix integrate all nph/sphere y 1.0 1.0 {1000 * dt!r} disc
fix shear all deform 1 xy erate {rate} remap v flip yes
fix plane all enforce2d
compute virial all pressure NULL virial
compute pairs all property/local patom1 patom2
compute forces all pair/local fx fy p1 p2
dump grains all custom {every} {o.out}/grains.dump id type x y z vx vy vz radius mass omegaz fx fy
dump_modify grains time yes sort id format float %.17g
dump contacts all local {every} {o.out}/contacts.dump c_pairs[1] c_pairs[2] c_forces[1] c_forces[2] c_forces[3] c_forces[4]
dump_modify contacts format float %.17g
thermo_style custom step time pyy pxy ly xy c_virial[2] c_virial[4]
thermo_modify format float %.10g
thermo {every}
run {o.steps}
""")

if __name__ == "__main__":
    main()
