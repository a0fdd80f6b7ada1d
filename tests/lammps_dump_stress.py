"""Why the stress recomputed from a LAMMPS dump local differs from LAMMPS's own virial.

LAMMPS's velocity Verlet evaluates the forces, and tallies the virial, with the half-step
velocities v(t + dt/2); `compute pair/local` is evaluated when the dump is written, after the
second half kick, with v(t + dt) = v(t + dt/2) + (dt/2) f/m. A pair's dashpot -eta_n v_n n
therefore differs between the two by eta_n (dt/2) ((f_i/m_i - f_j/m_j) . n) n, and so does the
stress recomputed from the dump (docs/trajectory-format.md, "Importing a LAMMPS run"). The
elastic part and the tangential spring do not depend on the velocities.

Usage: lammps_dump_stress.py SCENE LOG [--check]

SCENE is the directory of granshear lammps-scene --flow, after LAMMPS ran its in.flow: k_n, the
restitution e of `damping tsuji` and the time step come from in.flow, eta_n = alpha(e) (m_eff
k_n)^(1/2) (LAMMPS's pair_granular documentation); grains.dump carries id x y mass fx fy (fx fy:
the per-atom force of the step), contacts.dump patom1 patom2 and pair/local's fx fy p1 p2 (the
normal and the tangential force on patom1); LOG has in.flow's thermo rows (step time pyy pxy ly
xy c_virial[2] c_virial[4]).

Prints, per dump, LAMMPS's contact stress (virial), the dump's, and the dump's with the dashpot
taken at the half-step velocities, then the mean and RMS of the relative gaps. With --check,
exits 1 unless the correction removes at least 70 % of the mean gap and 75 % of its RMS, and the
first dump, written at setup before any kick, has no gap.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from granshear.steps.engines import lammps_virial  # noqa: E402
from granshear.steps.lammps_scene import tsuji_alpha  # noqa: E402


def snapshots(path):
    """(step, box rows, column names, values) of each snapshot of a LAMMPS dump."""
    with open(path) as f:
        lines = f.read().split("\n")
    k, out = 0, []
    while k < len(lines) and lines[k].strip():
        if lines[k].startswith("ITEM: TIME") and not lines[k].startswith("ITEM: TIMESTEP"):
            k += 2
            continue
        step, n = int(lines[k + 1]), int(lines[k + 3])
        box = [list(map(float, line.split())) for line in lines[k + 5:k + 8]]
        names = lines[k + 8].split()[2:]
        rows = lines[k + 9:k + 9 + n]
        values = np.array([list(map(float, line.split())) for line in rows]).reshape(n, len(names))
        out.append((step, box, names, values))
        k += 9 + n
    return out


def stresses(grains, contacts, kn, alpha, dt):
    """(sigma_yy, sigma_xy) from the dump, and the same with the dashpot at v(t + dt/2)."""
    _, box, names, a = grains
    col = {name: k for k, name in enumerate(names)}
    (xlo_b, xhi_b, xy), (ylo, yhi, _) = box[0], box[1]
    length, height = (xhi_b - max(0.0, xy)) - (xlo_b - min(0.0, xy)), yhi - ylo
    row_of = {int(tag): k for k, tag in enumerate(a[:, col["id"]])}
    x, m = a[:, [col["x"], col["y"]]], a[:, col["mass"]]
    acc = a[:, [col["fx"], col["fy"]]] / m[:, None]
    c = contacts[3]
    c = c[(c[:, 2] != 0) | (c[:, 3] != 0)]       # pair/local lists neighbours out of contact too
    i = np.array([row_of[int(t)] for t in c[:, 0]])
    j = np.array([row_of[int(t)] for t in c[:, 1]])
    d = x[i] - x[j]                               # branch, nearest image in the sheared lattice
    rows = np.round(d[:, 1] / height)
    d[:, 0] -= rows * xy
    d[:, 1] -= rows * height
    d[:, 0] -= length * np.round(d[:, 0] / length)
    n = d / np.linalg.norm(d, axis=1)[:, None]
    force = c[:, 2:4] + c[:, 4:6]
    meff = m[i] * m[j] / (m[i] + m[j])
    eta = alpha * np.sqrt(meff * kn)
    shift = (eta * 0.5 * dt * np.sum((acc[i] - acc[j]) * n, axis=1))[:, None] * n
    area = length * height

    def sigma(f):
        return np.sum(d[:, 1] * f[:, 1]) / area, np.sum(d[:, 0] * f[:, 1]) / area

    return sigma(force), sigma(force + shift)


def scene(path):
    """k_n, alpha and the time step of lammps-scene's in.flow."""
    kn = alpha = dt = None
    for line in open(path):
        words = line.split()
        if words[:3] == ["pair_coeff", "*", "*"] and words[3] == "hooke" and "tsuji" in words:
            kn, alpha = float(words[4]), tsuji_alpha(float(words[5]))
        elif words[:1] == ["timestep"]:
            dt = float(words[1])
    if None in (kn, alpha, dt):
        sys.exit(f"lammps_dump_stress: {path}: no 'pair_coeff * * hooke K_N E ... damping tsuji' or timestep")
    return kn, alpha, dt


def main(argv):
    check = "--check" in argv
    args = [a for a in argv if a != "--check"]
    if len(args) != 2:
        sys.exit(__doc__)
    kn, alpha, dt = scene(os.path.join(args[0], "in.flow"))
    grains = snapshots(os.path.join(args[0], "grains.dump"))
    contacts = snapshots(os.path.join(args[0], "contacts.dump"))
    own = {int(row[0]): (row[6], row[7]) for row in lammps_virial(args[1], -np.inf)}  # step: σ_yy, σ_xy
    ok, gaps, left = True, [], []
    print("step  virial_yy  dump_yy  corrected_yy  virial_xy  dump_xy  corrected_xy")
    for g, c in zip(grains, contacts):
        step = g[0]
        if step not in own or c[0] != step:
            continue
        (dyy, dxy), (cyy, cxy) = stresses(g, c, kn, alpha, dt)
        vyy, vxy = own[step]
        print(f"{step} {vyy:.6f} {dyy:.6f} {cyy:.6f} {vxy:.6f} {dxy:.6f} {cxy:.6f}")
        if step == 0:   # written at setup, before any kick: nothing to explain
            ok = ok and abs(dyy - vyy) < 1e-4 * abs(vyy)
        else:
            gaps.append(dyy / vyy - 1)
            left.append(cyy / vyy - 1)
    gaps, left = np.array(gaps), np.array(left)
    print(f"sigma_yy over {len(gaps)} dumps: dump/virial - 1 = {gaps.mean():+.2e} (RMS {np.sqrt((gaps ** 2).mean()):.2e}); "
          f"with the dashpot at v(t + dt/2): {left.mean():+.2e} (RMS {np.sqrt((left ** 2).mean()):.2e})")
    ok = ok and len(gaps) > 0 and abs(left.mean()) < 0.3 * abs(gaps.mean())
    ok = ok and np.sqrt((left ** 2).mean()) < 0.25 * np.sqrt((gaps ** 2).mean())
    if check and not ok:
        print("lammps_dump_stress: the half-step dashpot does not explain the dump's gap")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
