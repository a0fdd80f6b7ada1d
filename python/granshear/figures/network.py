"""Where mu* comes from (docs/validation.md): the contact network of every campaign run, from
the reduced archive's `network` groups (gs-analyze network).

Usage: granshear network REDUCED.h5 [--variants data/transition] [--figure OUT_DIR]
Prints markdown: per run, mu* and its stress-force-fabric estimate with the error, the four
anisotropies, the shares of mu* carried by normal and tangential forces and by tensile contacts
(and friction on tensile contacts), the tensile and sliding fractions; with --variants, the same
for the reference and total-force Coulomb-limit runs at I = 0.1. With --figure, draws
Fig. 8: for each I, (top) mu* and its parts against eta, (bottom) a_c, a_n, a_t, a_l and their
        half sum against eta;
Fig. 9: at I = 0.1, (a) P(f_n/<f_n>), (b) the friction mobilisation at a few eta, (c) the
        stress-force-fabric estimate's error for every I, (d) the counter-test: the shares of
        mu* with the elastic and the total-force Coulomb limit.
"""
import argparse
import os

import numpy as np

from granshear.figures.paper import eta_axis, save

ERROR_BAR_NOTE = ("Error bars: jackknife over 16 blocks of frames of the ratio of the frames' totals "
                  "(docs/structure.md); where none shows, it is smaller than the symbol")
from granshear.reduced import Reduced, series

CURVE_ETAS = (0, 2, 10, 20, 50, 100)
PARTS = (("normal", "normal forces"), ("tangential", "tangential forces"),
         ("tensile", "tensile contacts"), ("tangential_tensile", "friction on tensile contacts"))


def share(n, part, of="share_of_mu"):
    return n["stress_parts"][part].attrs[of]


def row(i, eta, g):
    n = g["network"]
    a = n.attrs
    cells = [f"{i:g}", f"{eta:g}", f"{a['mu'][0]:.3f} ± {a['mu'][1]:.3f}",
             f"{a['mu_sff'][0]:.3f}", f"{a['error'][0]:+.3f} ± {a['error'][1]:.3f}"]
    cells += [f"{a[k][0]:.3f}" for k in ("a_c", "a_n", "a_t", "a_l")]
    cells += [f"{share(n, p)[0]:+.3f}" for p, _ in PARTS]
    cells += [f"{a['tensile_fraction'][0]:.2f}",
              "—" if not np.isfinite(a["sliding_fraction"][0]) else f"{a['sliding_fraction'][0]:.3f}",
              f"{a['rattler_fraction'][0]:.2f}"]
    return "| " + " | ".join(cells) + " |"


HEADER = ("| I | η | μ* | μ*_sff | μ*_sff − μ* | a_c | a_n | a_t | a_l | normal | tangential | tensile | "
          "friction on tensile | tensile contacts | sliding | rattlers |\n|" + "---|" * 16)


def table(runs, title):
    print(f"**{title}** (shares of μ*: −σ_xy of the part over σ_yy)\n")
    print(HEADER)
    for i, eta, g in sorted(runs, key=lambda r: (r[0], r[1])):
        if "network" in g:
            print(row(i, eta, g))
    print()


def figures(reduced, variants, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = [r for r in reduced.runs() if "network" in r[2]]
    inertials = sorted({i for i, _, _ in runs})
    fig, axes = plt.subplots(2, len(inertials), figsize=(3.0 * len(inertials) + 2.2, 5.6), squeeze=False,
                             sharey="row")
    for col, inertial in enumerate(inertials):
        s = series(runs, inertial=inertial)
        eta = [e for e, _ in s]
        ax = axes[0][col]
        mu = np.array([g["network"].attrs["mu"] for _, g in s])
        ax.errorbar(eta, mu[:, 0], yerr=mu[:, 1], color="k", marker="o", ms=3, label="μ*")
        for (part, label), marker in zip(PARTS, "sD^v"):
            v = np.array([share(g["network"], part) for _, g in s])
            ax.errorbar(eta, v[:, 0], yerr=v[:, 1], marker=marker, ms=3, label=label)
        ax.axhline(0, color="grey", lw=0.5)
        ax.set_title(f"I = {inertial:g}", fontsize=9)
        eta_axis(ax)
        ax = axes[1][col]
        total = np.zeros(len(s))
        for key, marker in zip(("a_c", "a_n", "a_t", "a_l"), "os^v"):
            v = np.array([g["network"].attrs[key][:2] for _, g in s])
            total += v[:, 0]
            ax.errorbar(eta, v[:, 0], yerr=v[:, 1], marker=marker, ms=3, label=key)
        ax.plot(eta, 0.5 * total, "k--", lw=1, label="(a_c+a_n+a_t+a_l)/2")
        ax.plot(eta, mu[:, 0], "k-", lw=0.7, label="μ*")
        eta_axis(ax)
    axes[0][0].set_ylabel("share of μ*")
    axes[1][0].set_ylabel("anisotropy")
    for r in (0, 1):
        axes[r][-1].legend(*axes[r][0].get_legend_handles_labels(), loc="center left",
                           bbox_to_anchor=(1.02, 0.5), fontsize=7)
    save(fig, out, "fig8", caption=ERROR_BAR_NOTE + ". Shares of μ*: −σ_xy of each part over σ_yy; "
         "the kinetic part (below 0.002) is not drawn.")

    fig, axes = plt.subplots(1, 4, figsize=(14, 3.4))
    at = dict(series(runs, inertial=0.1))
    for eta in CURVE_ETAS:
        if eta not in at:
            continue
        n = at[eta]["network"]
        x, p = n["normal_force_distribution/x"][:], n["normal_force_distribution/density"][:]
        keep = p > 0
        axes[0].semilogy(x[keep], p[keep], lw=1, label=f"η = {eta:g}")
        m, q = n["mobilisation_distribution/x"][:], n["mobilisation_distribution/density"][:]
        if len(m):
            axes[1].semilogy(m, q, lw=1, marker=".", label=f"η = {eta:g}")
    axes[0].axvline(0, color="grey", lw=0.5)
    axes[0].set_xlabel("f_n / ⟨f_n⟩")
    axes[0].set_ylabel("probability density")
    axes[0].set_xlim(-6, 8)
    axes[0].set_title("(a) normal forces, I = 0.1", fontsize=9)
    axes[0].legend(fontsize=6)
    axes[1].set_xlabel("|f_t| / (μ k_n h)")
    axes[1].set_ylabel("probability density")
    axes[1].set_title("(b) friction mobilisation, I = 0.1", fontsize=9)
    for inertial in inertials:
        s = series(runs, inertial=inertial)
        err = np.array([g["network"].attrs["error"] for _, g in s])
        axes[2].errorbar([e for e, _ in s], err[:, 0], yerr=err[:, 1], marker="o", ms=3, label=f"I = {inertial:g}")
    axes[2].axhline(0, color="grey", lw=0.5)
    eta_axis(axes[2])
    axes[2].set_ylabel("μ*_sff − μ*")
    axes[2].set_title("(c) stress–force–fabric estimate", fontsize=9)
    axes[2].legend(fontsize=6)
    ax = axes[3]
    sets = [(name, [r for r in v.runs() if "network" in r[2]]) for name, v in variants]
    width = 0.8 / max(1, 2 * len(sets))
    labels = []
    for k, (name, vruns) in enumerate(sets):
        s = series(vruns, inertial=0.1)
        for j, (part, label) in enumerate((("tangential", "tangential"), ("tangential_tensile", "friction on tensile"))):
            x = np.arange(len(s)) + (2 * k + j - len(sets) + 0.5) * width
            v = np.array([share(g["network"], part) for _, g in s])
            ax.bar(x, v[:, 0], width, yerr=v[:, 1], label=f"{name}: {label}", alpha=0.6 + 0.4 * j)
        labels = [f"η = {e:g}" for e, _ in s]
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels)
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_ylabel("share of μ*")
    ax.set_title("(d) Coulomb limit: elastic against total, I = 0.1", fontsize=9)
    if sets:
        ax.legend(fontsize=6)
    else:
        ax.text(0.5, 0.5, "no run sets given (--variants)", ha="center", transform=ax.transAxes, fontsize=8)
    save(fig, out, "fig9", caption=ERROR_BAR_NOTE + ". (b): the elastic limit of gs-sim's law; "
         "a contact at 1 slides.")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear network", description=__doc__.splitlines()[0])
    parser.add_argument("reduced")
    parser.add_argument("--variants", help="the folder of the transition's run sets (data/transition)")
    parser.add_argument("--figure", help="draw Figs. 8 and 9 into this folder")
    args = parser.parse_args(argv)
    variants = []
    with Reduced(args.reduced) as reduced:
        runs = reduced.runs()
        if not any("network" in g for _, _, g in runs):
            raise SystemExit(f"granshear network: {args.reduced}: no run has a network group (gs-analyze network)")
        table(runs, "campaign")
        opened = []
        try:
            if args.variants:
                for name in ("reference_1e4", "coulomb_total"):
                    path = os.path.join(args.variants, name, "reduced.h5")
                    if os.path.exists(path):
                        v = Reduced(path)
                        opened.append(v)
                        if any("network" in g for _, _, g in v.runs()):
                            table(v.runs(), name)
                            variants.append((name, v))
            if args.figure:
                os.makedirs(args.figure, exist_ok=True)
                figures(reduced, variants, args.figure)
        finally:
            for v in opened:
                v.__exit__()


if __name__ == "__main__":
    main()
