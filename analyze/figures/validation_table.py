"""Prints, from a reduced campaign archive, the tables of docs/validation.md (markdown).

Usage: validation_table.py REDUCED.h5
"""
import sys

import h5py
import numpy as np

from measures import mean_persistence, strain_to_one_over_e


def fmt(value, error=None, digits=3):
    if value is None or not np.isfinite(value):
        return "—"
    if error is None or not np.isfinite(error):
        return f"{value:.{digits}f}"
    return f"{value:.{digits}f} ± {error:.{digits}f}"


with h5py.File(sys.argv[1], "r") as f:
    print("| η | ν_max | a | dilatancy verdict | μ*_min | b | friction verdict | steady runs |")
    print("|---|---|---|---|---|---|---|---|")
    for name in sorted(f["laws"], key=lambda n: float(n[3:])):
        g = dict(f["laws"][name].attrs)
        for law, keys in (("dilatancy", ("nu_max", "a")), ("friction", ("mu_min", "b"))):
            if "rejected" in str(g[f"{law}_verdict"]):
                for k in keys:
                    g[k] = g[k + "_error"] = np.nan
        print(f"| {g['cohesion_number']:g} | {fmt(g['nu_max'], g['nu_max_error'], 4)} | {fmt(g['a'], g['a_error'])} "
              f"| {g['dilatancy_verdict']} (χ²/dof {g['dilatancy_reduced_chi2']:.1f}) "
              f"| {fmt(g['mu_min'], g['mu_min_error'])} | {fmt(g['b'], g['b_error'])} "
              f"| {g['friction_verdict']} (χ²/dof {g['friction_reduced_chi2']:.1f}) | {g['runs']:g} |")
    print()
    runs = [(g.attrs["inertial_number"], g.attrs["cohesion_number"], g) for g in f["runs"].values()]
    inertials = sorted({i for i, _, _ in runs})
    etas = sorted({e for _, e, _ in runs})
    for title, key, group in (("ν", "solid_fraction", None), ("μ*", "effective_friction", None),
                              ("L_c / d", None, "correlation"), ("D_p", None, "persistence")):
        print(f"{title} by run (rows η, columns I; — where the run is not steady or the fit is rejected):\n")
        print("| η \\ I | " + " | ".join(f"{i:g}" for i in inertials) + " |")
        print("|---|" + "---|" * len(inertials))
        for e in etas:
            cells = []
            for i in inertials:
                g = next((g for ii, ee, g in runs if ii == i and ee == e), None)
                if g is None:
                    cells.append("")
                elif key is not None:
                    v, err = g.attrs[key]
                    cells.append(fmt(v, err, 4 if key == "solid_fraction" else 3) +
                                 ("" if g.attrs["steady"] else " (not steady)"))
                else:
                    a = g[group].attrs
                    cells.append(fmt(a["scale"], a["scale_error"], 2) if a["holds"] else "— (" + str(a["verdict"])[:40] + ")")
            print(f"| {e:g} | " + " | ".join(cells) + " |")
        print()

    # Persistence measured three ways from the stored P(D): the decay scale D_p of the tail, the
    # strain D_1/e at which P first falls below 1/e (the first drop included), and the mean
    # persistence strain, the integral of P over the stored lags.
    print("Persistence by run: amplitude A of the tail A exp(−D/D_p), D_1/e and ∫P dD "
          "(D ≤ 4) (rows η, columns I):\n")
    print("| η \\ I | " + " | ".join(f"{i:g}" for i in inertials) + " |")
    print("|---|" + "---|" * len(inertials))
    for e in etas:
        cells = []
        for i in inertials:
            g = next((g for ii, ee, g in runs if ii == i and ee == e), None)
            d, p = g["persistence/D"][:], g["persistence/P"][:]
            d_e, integral = strain_to_one_over_e(d, p), mean_persistence(d, p)
            amplitude = g["persistence"].attrs["amplitude"]
            cells.append(f"{amplitude:.2f} / {d_e:.2f} / {integral:.2f}")
        print(f"| {e:g} | " + " | ".join(cells) + " |")
    print()
