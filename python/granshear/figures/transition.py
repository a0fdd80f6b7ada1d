"""Where the cohesive transition lies (docs/validation.md), from reduced archives.

Usage: granshear transition --campaign data/campaign/reduced.h5 [--variants data/transition]
                            [--figure docs/figures]
Prints markdown: per I, the eta_c at which L_c crosses d, at which half the mass is in spanning
lasting clusters, and at which mu* first exceeds twice its eta = 0 value, each with W/(P d^2) and W/E
of docs/model.md at that eta; then, for each run set of data/transition, one row per run. With
--figure, draws Fig. 7: L_c, mu* and the void fraction of every run against eta and against
W/(P d^2) (at I = 0.1, proportional to W/E), campaign and run sets together.
"""
import argparse
import glob
import os

import numpy as np

from granshear.measures import run_state
from granshear.reduced import Reduced, series


def work_ratio(eta, stiffness, inertial):
    """W/E = (16/3) eta^2 (P/k_n) / I^2 (docs/model.md)."""
    return 16.0 / 3.0 * eta ** 2 / (stiffness * inertial ** 2)


def work_of_separation(eta, stiffness):
    """W / (P d^2) = (8/3) eta^2 P / k_n, the work to part a resting pair (docs/model.md)."""
    return 8.0 / 3.0 * eta ** 2 / stiffness


def crossing(eta, value, error, level):
    """The eta at which value first rises through level, interpolated linearly in log eta
    between the two runs around it, and its range from value -/+ error; NaN if it never does."""
    eta, value, error = (np.asarray(a, dtype=float) for a in (eta, value, error))

    def first(v):
        above = np.flatnonzero(v > level)
        if len(above) == 0:
            return np.nan
        k = above[0]
        if k == 0:
            return eta[0]
        x0, x1 = np.log(max(eta[k - 1], 1e-3)), np.log(eta[k])
        t = (level - v[k - 1]) / (v[k] - v[k - 1])
        return float(np.exp(x0 + t * (x1 - x0)))

    mid = first(value)
    low, high = first(value + error), first(value - error)
    return mid, low, high


def fmt_crossing(c, stiffness, inertial):
    mid, low, high = c
    if not np.isfinite(mid):
        return "not reached"
    lo = low if np.isfinite(low) else mid
    hi = high if np.isfinite(high) else np.inf
    span = f"{lo:.3g}–{hi:.3g}" if np.isfinite(hi) else f"≥ {lo:.3g}"
    return (f"{mid:.3g} ({span}); W/(P d²) {work_of_separation(mid, stiffness):.3g}, "
            f"W/E {work_ratio(mid, stiffness, inertial):.3g}")


def correlation_length(g):
    a = g["correlation"].attrs
    return (a["scale"], a["scale_error"]) if a["holds"] else (np.nan, np.nan)


def campaign(path, stiffness):
    with Reduced(path) as f:
        runs = f.runs()
        inertials = f.inertials()
        print("| I | η_c: L_c = d | η_c: half the mass in spanning lasting clusters | η_c: μ* > 2 μ*(η = 0) | first localised or fractured η |")
        print("|---|---|---|---|---|")
        for i in inertials:
            sel = series(runs, inertial=i)
            eta = [e for e, _ in sel]
            lc = np.array([correlation_length(g) for _, g in sel])
            perc = np.array([g["clusters"].attrs["percolating_mass_fraction"] for _, g in sel])
            mu = np.array([g.attrs["effective_friction"] for _, g in sel])
            states = [run_state(g) for _, g in sel]
            # A rejected L_c fit (not an exponential) is not a crossing.
            lc_value = np.where(np.isfinite(lc[:, 0]), lc[:, 0], 0.0)
            lc_error = np.where(np.isfinite(lc[:, 1]), lc[:, 1], 0.0)
            first_bad = next((e for e, s in zip(eta, states) if s in ("localised", "fractured")), None)
            print(f"| {i:g} | {fmt_crossing(crossing(eta, lc_value, lc_error, 1.0), stiffness, i)} "
                  f"| {fmt_crossing(crossing(eta, perc[:, 0], perc[:, 1], 0.5), stiffness, i)} "
                  f"| {fmt_crossing(crossing(eta, mu[:, 0], mu[:, 1], 2 * mu[0, 0]), stiffness, i)} "
                  f"| {format(first_bad, 'g') if first_bad is not None else 'none'} |")
        print()
        print("Per run (I, η): state, ν, μ*, L_c/d, lasting-cluster size/N, spanning mass fraction, "
              "void fraction, Λ")
        print()
        print("| I | η | W/E | state | ν | μ* | L_c / d | size / N | spanning | voids | Λ | D_p |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for i, e, g in sorted(runs, key=lambda t: (t[0], t[1])):
            row(g, i, e, stiffness)


def row(g, i, e, stiffness):
    nu, mu = g.attrs["solid_fraction"], g.attrs["effective_friction"]
    lc = correlation_length(g)
    c = g["clusters"].attrs
    v = g["voids"].attrs
    p = g["persistence"].attrs
    dp = f"{p['scale']:.2f}" if p["holds"] else "—"
    lc_text = f"{lc[0]:.2f} ± {lc[1]:.2f}" if np.isfinite(lc[0]) else "—"
    steady = "" if g.attrs["steady"] else " (not steady: " + str(g.attrs["verdict"]).split(":")[0] + ")"
    print(f"| {i:g} | {e:g} | {work_ratio(e, stiffness, i):.3g} | {run_state(g)}{steady} "
          f"| {nu[0]:.4f} ± {nu[1]:.4f} | {mu[0]:.3f} ± {mu[1]:.3f} | {lc_text} "
          f"| {c['mass_weighted_size'][0] / g.attrs['grains']:.3f} | {c['percolating_mass_fraction'][0]:.2f} "
          f"| {v['void_fraction'][0]:.3f} | {g['profile'].attrs['localisation']:.2f} | {dp} |")


def variants(directory):
    for path in sorted(glob.glob(os.path.join(directory, "*", "reduced.h5"))):
        name = os.path.basename(os.path.dirname(path))
        with Reduced(path) as f:
            runs = f.runs()
            first = runs[0][2]
            stiffness = float(first.attrs.get("stiffness", 1e4))
            print(f"**{name}** (k_n/P = {stiffness:g}{', ' + str(first.attrs['law']) if 'law' in first.attrs else ''})")
            print()
            print("| I | η | W/E | state | ν | μ* | L_c / d | size / N | spanning | voids | Λ | D_p |")
            print("|---|---|---|---|---|---|---|---|---|---|---|---|")
            for i, e, g in sorted(runs, key=lambda t: (t[0], t[1])):
                row(g, i, e, stiffness)
            print()


def figure_7(campaign_path, variant_dir, stiffness, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sets = [("campaign, k_n/P = 10⁴", campaign_path, "o")]
    if variant_dir:
        markers = {"stiffness_1e3": "v", "stiffness_1e5": "^", "coulomb_total": "s",
                   "no_dashpot_pull": "D", "reference_1e4": "x"}
        for path in sorted(glob.glob(os.path.join(variant_dir, "*", "reduced.h5"))):
            name = os.path.basename(os.path.dirname(path))
            sets.append((name.replace("_", " "), path, markers.get(name, "P")))
    fig, axes = plt.subplots(2, 3, figsize=(15, 8))
    any_open = False
    quantities = (("L_c / d", lambda g: correlation_length(g)[:2]),
                  ("μ*", lambda g: g.attrs["effective_friction"][:2]),
                  ("void fraction", lambda g: g["voids"].attrs["void_fraction"][:2]))
    for label, path, marker in sets:
        with Reduced(path) as f:
            # The campaign at I = 0.1 only, beside the run sets (all at I = 0.1).
            runs = [(i, e, g) for i, e, g in f.runs() if abs(i - 0.1) < 1e-9]
            runs.sort(key=lambda t: t[1])
            k = [float(g.attrs.get("stiffness", stiffness)) for _, _, g in runs]
            eta = np.array([e for _, e, _ in runs])
            ratio = np.array([work_of_separation(e, kk) for (i, e, _), kk in zip(runs, k)])
            steady = np.array([bool(g.attrs["steady"]) for _, _, g in runs])
            for column, (name, value) in enumerate(quantities):
                v = np.array([value(g) for _, _, g in runs], dtype=float)
                y, err = v[:, 0], v[:, 1]
                for row, x in ((0, eta), (1, ratio)):
                    ax = axes[row][column]
                    # Runs that are not steady are drawn open: measured, but not a steady state.
                    line = ax.errorbar(x[steady], y[steady], err[steady], marker=marker, capsize=2,
                                       ls="-" if "campaign" in label else "none", label=label)[0]
                    if (~steady).any():
                        any_open = True
                        ax.errorbar(x[~steady], y[~steady], err[~steady], marker=marker, ls="none",
                                    mfc="none", capsize=2, color=line.get_color())
                axes[0][column].set(ylabel=name)
                axes[1][column].set(ylabel=name)
    for ax in axes[0]:
        ax.set_xscale("symlog", linthresh=1.0, linscale=0.6)
        ax.set_xlabel("η")
    for ax in axes[1]:
        ax.set_xscale("log")
        ax.set_xlabel("W / (P d²) = (8/3) η² P / k_n")
    for ax in axes[:, 0]:
        ax.axhline(1.0, color="gray", lw=0.8, ls="--")
    axes[0][0].set_title("(a) against η, I = 0.1")
    axes[1][0].set_title("(b) against the work of separation W")
    axes[0][0].legend(fontsize=7)
    fig.text(0.01, 0.01, "Error bars: block-average standard errors (L_c: the fit's); where none shows, it is "
             "smaller than the symbol." + (" Open symbols: runs that are not steady." if any_open else ""),
             fontsize=7, va="bottom")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    os.makedirs(out, exist_ok=True)
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"fig7.{ext}"), dpi=150)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear transition", description=__doc__.splitlines()[0])
    parser.add_argument("--campaign", required=True)
    parser.add_argument("--variants")
    parser.add_argument("--stiffness", type=float, default=1e4, help="k_n/P of the campaign")
    parser.add_argument("--figure", help="directory for Fig. 7")
    args = parser.parse_args(argv)
    if args.figure:
        figure_7(args.campaign, args.variants, args.stiffness, args.figure)
    campaign(args.campaign, args.stiffness)
    if args.variants:
        print()
        variants(args.variants)


if __name__ == "__main__":
    main()
