"""Prints, from a reduced campaign archive, the tables of docs/validation.md (markdown).

Usage: granshear validation-table REDUCED.h5
"""
import argparse

import numpy as np

from granshear.measures import mean_persistence, strain_to_one_over_e
from granshear.reduced import Reduced


def fmt(value, error=None, digits=3):
    if value is None or not np.isfinite(value):
        return "—"
    if error is None or not np.isfinite(error):
        return f"{value:.{digits}f}"
    return f"{value:.{digits}f} ± {error:.{digits}f}"


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear validation-table", description=__doc__.splitlines()[0])
    parser.add_argument("reduced", help="reduced campaign archive (reduced.h5)")
    args = parser.parse_args(argv)
    with Reduced(args.reduced) as f:
        print("| η | ν_max | a | dilatancy verdict | μ*_min | b | friction verdict | runs |")
        print("|---|---|---|---|---|---|---|---|")
        for law_group in f.laws():
            g = dict(law_group.attrs)
            for law, keys in (("dilatancy", ("nu_max", "a")), ("friction", ("mu_min", "b"))):
                if "rejected" in str(g[f"{law}_verdict"]):
                    for k in keys:
                        g[k] = g[k + "_error"] = np.nan
            print(f"| {g['cohesion_number']:g} | {fmt(g['nu_max'], g['nu_max_error'], 4)} | {fmt(g['a'], g['a_error'])} "
                  f"| {g['dilatancy_verdict']} (χ²/dof {g['dilatancy_reduced_chi2']:.1f}) "
                  f"| {fmt(g['mu_min'], g['mu_min_error'])} | {fmt(g['b'], g['b_error'])} "
                  f"| {g['friction_verdict']} (χ²/dof {g['friction_reduced_chi2']:.1f}) | {g['runs']:g} |")
        print()
        runs = f.runs()
        inertials = f.inertials()
        etas = f.etas()

        def grid(title, cell):
            """A table with rows η and columns I; cell(group) renders one run ('' if missing)."""
            print(title + " (rows η, columns I):\n")
            print("| η \\ I | " + " | ".join(f"{i:g}" for i in inertials) + " |")
            print("|---|" + "---|" * len(inertials))
            for e in etas:
                groups = [next((g for ii, ee, g in runs if ii == i and ee == e), None) for i in inertials]
                print(f"| {e:g} | " + " | ".join("" if g is None else cell(g) for g in groups) + " |")
            print()

        def average(key):
            def cell(g):
                v, err = g.attrs[key]
                return (fmt(v, err, 4 if key == "solid_fraction" else 3) +
                        ("" if g.attrs["steady"] else " (not steady)"))
            return cell

        def scale(group):
            def cell(g):
                a = g[group].attrs
                return (fmt(a["scale"], a["scale_error"], 2) if a["holds"]
                        else "— (" + str(a["verdict"])[:40] + ")")
            return cell

        rejected = "; — where the run is not steady or the fit is rejected"
        grid("ν by run" + rejected, average("solid_fraction"))
        grid("μ* by run" + rejected, average("effective_friction"))
        grid("L_c / d by run" + rejected, scale("correlation"))
        grid("D_p by run" + rejected, scale("persistence"))

        # Persistence measured three ways from the stored P(D): the decay scale D_p of the tail, the
        # strain D_1/e at which P first falls below 1/e (the first drop included), and the mean
        # persistence strain, the integral of P over the stored lags.
        def persistence(g):
            d, p = g["persistence/D"][:], g["persistence/P"][:]
            return (f"{g['persistence'].attrs['amplitude']:.2f} / {strain_to_one_over_e(d, p):.2f} / "
                    f"{mean_persistence(d, p):.2f}")

        grid("Persistence by run: amplitude A of the tail A exp(−D/D_p), D_1/e and ∫P dD (D ≤ 4)",
             persistence)


if __name__ == "__main__":
    main()
