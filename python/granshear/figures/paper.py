"""Draws the figures of Rognon et al. over our extended cohesion range, and two of our own, from a
reduced campaign archive, as PNG and PDF (run with /usr/bin/python3).

Usage: granshear paper REDUCED.h5 OUT_DIR
Fig. 1: snapshots at I = 0.1 (the archive's snapshot runs): power cells coloured by the local
        solid fraction (top), grains coloured by their lasting cluster (bottom).
Fig. 2: (a) dilatancy law nu(I), (b) friction law mu*(I), one series per eta, with the fits that
        hold; open symbols: runs that are not steady and homogeneous (not in the fits);
        (c) nu_max and mu*_min of the laws against eta.
Fig. 3: (a) F(R) at I = 0.1 and (b) L_c against eta for each I.
Fig. 4: (a) P(D) at I = 0.1, (b) D_p of the tail and (c) the strain at which P = 1/e, against eta.
Fig. 5: clusters and voids against eta: (a) mass-weighted cluster size, (b) mass fraction in
        spanning clusters, (c) void fraction, (d) cluster lifetime.
Fig. 6: state diagram in (I, eta): homogeneous, clustered, localised, fractured.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PatchCollection
import numpy as np

from granshear.measures import STATES, run_state, strain_to_one_over_e
from granshear.reduced import Reduced, series

MARKER_CYCLE = "Dv^<os>ph*XdP8H"
CURVE_ETAS = (0, 1, 2, 5, 10, 20, 50, 100)  # the curves drawn in panels (a) of Figs. 3 and 4


ERROR_BAR_NOTE = "Error bars: block-average standard errors; where none shows, it is smaller than the symbol"


def save(fig, out, name, caption=None, room=0.0):
    """Writes PNG and PDF; `caption` goes below the panels (notes that would cover data), with
    `room` (a fraction of the height) left free above it for a figure legend."""
    if caption:
        fig.text(0.01, 0.01, caption, fontsize=7, va="bottom", ha="left")
        fig.tight_layout(rect=(0, 0.045 * (1 + caption.count("\n")) + room, 1, 1))
    else:
        fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=150)
    plt.close(fig)


def eta_axis(ax):
    """Symmetric-log η axis: linear below 1 (η = 0 included), logarithmic above."""
    ax.set_xscale("symlog", linthresh=1.0, linscale=0.6)
    ax.set_xlim(-0.1, None)
    ax.set_xlabel("η")


def spread_labels(ax, labels, log=False, gap=0.03):
    """Writes labels (x, y, text, colour) at the right of x, moved apart vertically so that no two
    are closer than `gap` of the axis height (in log y on a log axis), with a thin leader from
    each line's end to its label."""
    if not labels:
        return
    low, high = ax.get_ylim()
    to = (lambda y: np.log(y)) if log else (lambda y: y)
    back = (lambda v: np.exp(v)) if log else (lambda v: v)
    span = to(high) - to(low)
    order = sorted(labels, key=lambda item: item[1])
    placed = []
    for x, y, text, colour in order:
        v = to(y)
        if placed and v - placed[-1] < gap * span:
            v = placed[-1] + gap * span
        placed.append(v)
    # Pushed past the top: shift the whole stack down, keeping the gaps.
    excess = placed[-1] - (to(high) - 0.5 * gap * span)
    if excess > 0:
        placed = [v - excess for v in placed]
    left, right = ax.get_xlim()
    for (x, y, text, colour), v in zip(order, placed):
        ax.annotate(text, (x, y), xytext=(x + 0.012 * (right - left), back(v)),
                    textcoords="data", fontsize=5, color=colour, va="center",
                    arrowprops=dict(arrowstyle="-", color=colour, lw=0.3, shrinkA=0, shrinkB=0))


def log_ticks(ax, candidates=(0.2, 0.3, 0.4, 0.5, 0.7, 1, 1.5, 2, 3, 5)):
    """Labelled ticks at round values on a log y axis that spans less than a decade."""
    from matplotlib.ticker import FixedLocator, FormatStrFormatter, NullFormatter
    low, high = ax.get_ylim()
    ticks = [t for t in candidates if low <= t <= high]
    ax.yaxis.set_major_locator(FixedLocator(ticks))
    ax.yaxis.set_major_formatter(FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(NullFormatter())


def power_field(s, nx=320):
    """Rasterised power cells of a snapshot: the grain of smallest power distance |x - p|^2 - r^2
    at each grid point, Lees-Edwards images included."""
    x, r, nu = s["position"][:], s["radius"][:], s["local_solid_fraction"][:]
    (L, _), (delta, H) = s["edges"][:]
    images = [(u * L + v * delta, v * H) for u in (-2, -1, 0, 1, 2) for v in (-1, 0, 1)]
    px = np.concatenate([x + np.array(shift) for shift in images])
    pr = np.tile(r, len(images))
    pv = np.tile(nu, len(images))
    # Only copies near the cell can own a grid point of it, and each band of rows only needs
    # the copies near the band (cells are a few d across, voids more: reach grows with them).
    reach = 12.0
    near = (px[:, 0] > -reach) & (px[:, 0] < L + reach) & (px[:, 1] > -reach) & (px[:, 1] < H + reach)
    px, pr, pv = px[near], pr[near], pv[near]
    ny = max(60, int(nx * H / L))
    gx = (np.arange(nx) + 0.5) * L / nx
    gy = (np.arange(ny) + 0.5) * H / ny
    field = np.empty((ny, nx))
    band = max(1, int(ny * 2.0 / H))
    for j0 in range(0, ny, band):
        rows = gy[j0:j0 + band]
        sel = (px[:, 1] > rows[0] - reach) & (px[:, 1] < rows[-1] + reach)
        qx, qr, qv = px[sel], pr[sel], pv[sel]
        points = np.stack(np.meshgrid(gx, rows), axis=-1).reshape(-1, 2)
        power = ((points[:, None, :] - qx[None, :, :]) ** 2).sum(-1) - qr[None, :] ** 2
        field[j0:j0 + len(rows)] = qv[power.argmin(1)].reshape(len(rows), nx)
    return field, L, H


def figure_1(f, out):
    snaps = f.snapshots()
    n = max(1, len(snaps))
    fig, axes = plt.subplots(2, n, figsize=(4.2 * n, 8.2), squeeze=False)
    for k, s in enumerate(snaps):
        top, bottom = axes[0][k], axes[1][k]
        field, L, H = power_field(s)
        image = top.imshow(field, origin="lower", extent=(0, L, 0, H), cmap="viridis", vmin=0.3, vmax=0.95)
        x, r = s["position"][:], s["radius"][:]
        top.add_collection(PatchCollection([plt.Circle(c, rad) for c, rad in zip(x, r)],
                                           facecolor="none", edgecolor="k", linewidths=0.2))
        fig.colorbar(image, ax=top, label="local solid fraction ν_i", shrink=0.8)
        # Clusters of lasting contacts: the ten largest in colours, the rest grey.
        colours = np.full((len(x), 4), (0.8, 0.8, 0.8, 1.0))
        if "cluster" in s:
            labels = s["cluster"][:]
            ids, counts = np.unique(labels, return_counts=True)
            palette = plt.get_cmap("tab10")
            for rank, c in enumerate(ids[np.argsort(-counts)][:10]):
                if counts[ids == c][0] < 10:
                    break
                colours[labels == c] = palette(rank)
        bottom.add_collection(PatchCollection([plt.Circle(c, rad) for c, rad in zip(x, r)],
                                              facecolor=colours, edgecolor="k", linewidths=0.2))
        title = f"I = {s.attrs['inertial_number']:g}, η = {s.attrs['cohesion_number']:g}"
        top.set_title(title)
        bottom.set_title(f"{title}: clusters of contacts lasting ≥ 1 strain", fontsize=8)
        for ax in (top, bottom):
            ax.set_aspect("equal")
            ax.set_xlim(0, L)
            ax.set_ylim(0, H)
            ax.set(xlabel="x / d", ylabel="y / d")
    save(fig, out, "fig1")


def figure_2(f, runs, etas, inertials, out):
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(16, 5.4))
    colours = plt.get_cmap("viridis")
    no_fit = []
    ends = {a: [], b: []}
    for k, e in enumerate(etas):
        sel = series(runs, eta=e)
        I = np.array([g.attrs["measured_inertial_number"] for _, g in sel])
        nu = np.array([g.attrs["solid_fraction"] for _, g in sel])
        mu = np.array([g.attrs["effective_friction"] for _, g in sel])
        point = np.array([bool(g.attrs["law_point"]) for _, g in sel])
        colour = colours(k / max(1, len(etas) - 1))
        m = MARKER_CYCLE[k % len(MARKER_CYCLE)]
        for ax, y in ((a, nu), (b, mu)):
            ax.errorbar(I[point], y[point, 0], y[point, 1], fmt=m, color=colour, capsize=2,
                        label=f"η = {e:g}")
            ax.errorbar(I[~point], y[~point, 0], y[~point, 1], fmt=m, color=colour, capsize=2,
                        mfc="none")
        # Every fit drawn and labelled with its η at its right end: solid where the law holds,
        # dotted where it fails (reduced χ² > 4); a rejected fit (too few runs) has no line.
        law = f.law(e)
        if law is None:
            continue
        xs = np.linspace(0, max(I) * 1.05, 20)
        for ax, verdict, line in ((a, "dilatancy_verdict", lambda x: law.attrs["nu_max"] - law.attrs["a"] * x),
                                  (b, "friction_verdict", lambda x: law.attrs["mu_min"] + law.attrs["b"] * x)):
            text = str(law.attrs[verdict])
            if "rejected" in text:
                if ax is a:
                    no_fit.append(f"η = {e:g}")
                continue
            holds = "holds" in text
            ax.plot(xs, line(xs), lw=0.9 if holds else 0.6, ls="-" if holds else ":", color=colour)
            ends[ax].append((xs[-1], line(xs[-1]), f"η={e:g}", colour))
    a.set(xlabel="I (measured)", ylabel="ν", title="(a) dilatancy law ν = ν_max − a I")
    b.set(xlabel="I (measured)", ylabel="μ*", title="(b) friction law μ* = μ*_min + b I", yscale="log")
    log_ticks(b)
    for ax in (a, b):
        ax.set_xlim(0, ax.get_xlim()[1] * 1.12)  # room for the lines' labels
        spread_labels(ax, ends[ax], log=ax is b)
    handles, labels = a.get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, ncol=len(labels), loc="lower center", bbox_to_anchor=(0.5, 0.075),
               handletextpad=0.2, columnspacing=0.8, frameon=False)
    # (c) the laws' intercepts; a rejected fit's value is drawn open (it is only a slope-intercept
    # of a line that misses its points), an absent one not at all.
    laws = f.laws()
    for key, label, colour in (("nu_max", "ν_max", "C0"), ("mu_min", "μ*_min", "C3")):
        verdict = "dilatancy_verdict" if key == "nu_max" else "friction_verdict"
        for holds in (True, False):
            sel = [g for g in laws if ("holds" in str(g.attrs[verdict])) == holds and
                   "rejected" not in str(g.attrs[verdict])]
            if not sel:
                continue
            c.errorbar([g.attrs["cohesion_number"] for g in sel], [g.attrs[key] for g in sel],
                       [g.attrs[key + "_error"] for g in sel], fmt="o", color=colour, capsize=2,
                       mfc=colour if holds else "none",
                       label=f"{label} ({'law holds' if holds else 'law fails: reduced χ² > 4'})")
    eta_axis(c)
    c.set(ylabel="intercept of the law", title="(c) ν_max(η) and μ*_min(η)")
    c.legend(fontsize=7)
    caption = ("filled: steady homogeneous runs (the fits' points); open: left out of the fits. Lines: each η's "
               "fit, solid where the law holds, dotted where it fails"
               + (f"; no fit for {', '.join(no_fit)} (fewer than 3 steady homogeneous runs)" if no_fit else "")
               + ".\n" + ERROR_BAR_NOTE + ".\n")
    save(fig, out, "fig2", caption=caption, room=0.05)


def curves_and_scales(runs, inertials, out, name, group, x, y, xlabel, ylabel, scale_label,
                      title, extra=None, reference_line=None):
    """(a) the curves of a few η at I ~ 0.1, (b) the fitted scale against η per I (rejected fits
    shown as open symbols at the top of the axis), (c) optionally extra(axes)."""
    reference = min(inertials, key=lambda i: abs(i - 0.1))
    fig, axes = plt.subplots(1, 3 if extra else 2, figsize=(15 if extra else 10, 4.2))
    a, b = axes[0], axes[1]
    if extra:
        extra(axes[2])
    colours = plt.get_cmap("viridis")
    shown = [(e, g) for e, g in series(runs, inertial=reference) if e in CURVE_ETAS]
    for k, (e, g) in enumerate(shown):
        X, Y = g[f"{group}/{x}"][:], g[f"{group}/{y}"][:]
        positive = Y > 0
        # Drawn only where positive, each run of positive points as its own line: no straight
        # segments bridging masked points on the log axis.
        breaks = np.flatnonzero(np.diff(positive.astype(int)) != 0) + 1
        colour = colours(k / max(1, len(shown) - 1))
        for piece, (X_, Y_, p_) in enumerate(zip(np.split(X, breaks), np.split(Y, breaks), np.split(positive, breaks))):
            if p_.all():
                a.semilogy(X_, Y_, color=colour, label=f"η = {e:g}" if piece == 0 or not positive[0] else None)
        # The fit A exp(−x / scale) over its range, where it holds.
        fit = g[group].attrs
        if bool(fit["holds"]):
            xs = np.linspace(fit["range_min"], fit["range_max"], 30)
            a.semilogy(xs, fit["amplitude"] * np.exp(-xs / fit["scale"]), color=colour, ls="--", lw=0.8)
    for i in inertials:
        sel = series(runs, inertial=i)
        holds = np.array([bool(g[group].attrs["holds"]) for _, g in sel])
        e = np.array([e for e, _ in sel])
        values = np.array([g[group].attrs["scale"] for _, g in sel])
        errors = np.array([g[group].attrs["scale_error"] for _, g in sel])
        line = b.errorbar(e[holds], values[holds], errors[holds], fmt="o-", capsize=2, label=f"I = {i:g}")
        if (~holds).any():
            b.plot(e[~holds], np.full((~holds).sum(), 0.0), "x", color=line[0].get_color())
    if reference_line is not None:
        b.axhline(reference_line, color="gray", lw=0.8, ls="--")
    a.set(xlabel=xlabel, ylabel=ylabel, title=f"(a) I = {reference:g}")
    eta_axis(b)
    b.set(ylabel=scale_label, title=f"(b) {title}")
    a.legend(fontsize=7)
    b.legend(fontsize=7)
    rejected = any(line.get_marker() == "x" for line in b.get_lines())
    caption = ("(a) drawn where F > 0 on the log axis, each positive stretch on its own; "
               if group == "correlation" else "(a) ") + "dashed: the exponential fit over its range.\n" + ERROR_BAR_NOTE + (
        "; ×: fit rejected (not an exponential), drawn at 0" if rejected else "") + "."
    save(fig, out, name, caption=caption)


def figure_5(runs, inertials, out):
    fig, axes = plt.subplots(1, 4, figsize=(19, 4.2))
    panels = (
        ("(a) mass-weighted cluster size / N", lambda g: g["clusters"].attrs["mass_weighted_size"], True),
        ("(b) mass fraction in spanning clusters", lambda g: g["clusters"].attrs["percolating_mass_fraction"], False),
        ("(c) void fraction (ν_i < 0.5)", lambda g: g["voids"].attrs["void_fraction"], False),
        ("(d) cluster lifetime (≥ 10 grains), strain", None, True),
    )
    for ax, (title, value, log) in zip(axes, panels):
        for i in inertials:
            sel = series(runs, inertial=i)
            e = [e for e, _ in sel]
            if value is None:
                y = [g["clusters/size"].attrs["lifetime_size_weighted_mean"] for _, g in sel]
                ax.plot(e, y, "o-", label=f"I = {i:g}")
                continue
            v = np.array([value(g) for _, g in sel], dtype=float)
            if "size" in title:
                v = v / np.array([[g.attrs["grains"]] for _, g in sel], dtype=float)
            ax.errorbar(e, v[:, 0], v[:, 1], fmt="o-", capsize=2, label=f"I = {i:g}")
        eta_axis(ax)
        if log and any(np.nanmax(line.get_ydata(), initial=0) > 0 for line in ax.get_lines()):
            ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
    axes[0].legend(fontsize=7)
    axes[0].set_ylabel("clusters of contacts lasting ≥ 1 strain")
    # (d) has a point only where some tracked cluster was born and died within the frames.
    def lifetime(g):
        return np.isfinite(g["clusters/size"].attrs["lifetime_size_weighted_mean"])
    grid = sorted({e for _, e, _ in runs})
    empty = sorted({e for _, e, g in runs if not lifetime(g)})
    none = [e for e in empty if not any(lifetime(g) for _, e2, g in runs if e2 == e)]
    missing = ""
    if none:
        where = (f"η ≤ {max(none):g}" if none == [e for e in grid if e <= max(none)]
                 else "η = " + ", ".join(f"{e:g}" for e in none))
        missing = f" (d) has no point at {where}: no lasting cluster of ≥ 10 grains formed and broke up within the frames"
    for e in empty:
        if e not in none:
            have = sorted(i for i, e2, g in runs if e2 == e and lifetime(g))
            missing += ((";" if missing else " (d):") + f" at η = {e:g} a completed lifetime only for I = "
                        + ", ".join(f"{i:g}" for i in have))
    missing += "." if missing else ""
    save(fig, out, "fig5", caption=ERROR_BAR_NOTE + "; (d) a mean over the clusters' lifetimes, without error bars."
         + missing)


def figure_6(runs, etas, inertials, out):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    style = {"homogeneous": ("o", "C0"), "clustered": ("s", "C2"), "localised": ("^", "C1"),
             "fractured": ("X", "C3")}
    for state in STATES:
        points = [(e, i) for i, e, g in runs if run_state(g) == state]
        if points:
            m, c = style[state]
            ax.scatter([p[0] for p in points], [p[1] for p in points], marker=m, color=c, s=60, label=state)
    eta_axis(ax)
    ax.set_yscale("log")
    ax.set_yticks(inertials)
    ax.set_yticklabels([f"{i:g}" for i in inertials])
    ax.set(ylabel="I", title="flow states (docs/structure.md)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    save(fig, out, "fig6")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear paper", description=__doc__.split("\n\n")[0])
    parser.add_argument("reduced", help="reduced campaign archive (reduced.h5)")
    parser.add_argument("out", help="directory for the PNG and PDF files")
    args = parser.parse_args(argv)
    out = args.out
    os.makedirs(out, exist_ok=True)
    # Progress for a person watching (stderr a terminal): the figure being drawn.
    watching = sys.stderr.isatty()

    def drawing(n):
        if watching:
            print(f"\rdrawing Fig. {n} of 6", end="" if n < 6 else "\n", file=sys.stderr, flush=True)

    with Reduced(args.reduced) as f:
        runs = f.runs()
        etas = f.etas()
        inertials = f.inertials()
        drawing(1)
        figure_1(f, out)
        drawing(2)
        figure_2(f, runs, etas, inertials, out)
        drawing(3)
        curves_and_scales(runs, inertials, out, "fig3", "correlation", "R", "F", "R / d", "F(R)",
                          "L_c / d", "correlation length", reference_line=1.0)

        def one_over_e(ax):
            """The strain at which P falls to 1/e, first drop included (docs/validation.md)."""
            for i in inertials:
                sel = series(runs, inertial=i)
                ax.plot([e for e, _ in sel], [strain_to_one_over_e(g["persistence/D"][:], g["persistence/P"][:])
                                              for _, g in sel], "o-", label=f"I = {i:g}")
            eta_axis(ax)
            ax.set(ylabel="D at which P = 1/e", title="(c) persistence with the first drop")
            ax.legend(fontsize=7)

        drawing(4)
        curves_and_scales(runs, inertials, out, "fig4", "persistence", "D", "P", "D = γ̇T", "P(D)",
                          "D_p", "tail decay strain", extra=one_over_e)
        drawing(5)
        figure_5(runs, inertials, out)
        drawing(6)
        figure_6(runs, etas, inertials, out)
    print("figures written to", out)


if __name__ == "__main__":
    main()
