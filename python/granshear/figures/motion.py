"""How grains move through the cohesive transition (docs/motion.md, docs/validation.md): from the
motion archive (granshear reduce-motion) of the campaign's runs.

Usage: granshear motion MOTION.h5 [--figure OUT_DIR]
Prints markdown: per run, D_yy/(shear rate d^2) with its error and the D2min statistics. With
--figure, draws
motion_diffusion: (a) D_yy/(shear rate d^2) against eta for every I, (b) MSD_y/(2 strain lag)
                  at I = 0.1 (flat where the motion is diffusive);
motion_d2min:     (a) the distributions of D2min at I = 0.1, (b) their spatial correlation,
                  (c-f) the maps of the snapshot runs' last window;
motion_fields:    with --fields FILE..., the coarse-grained maps of those runs.
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from granshear.figures.paper import eta_axis, save  # noqa: E402

CURVE_ETAS = (0, 2, 20, 100)


def runs_of(f):
    out = []
    for name, g in f["runs"].items():
        out.append((g.attrs["inertial_number"], g.attrs["cohesion_number"], name, g))
    return sorted(out, key=lambda r: (r[0], r[1]))


def table(f):
    print("| I | η | D_yy/(γ̇d²) | fit range | D²min mean | median | 90 % | ξ(D²min) |\n|" + "---|" * 8)
    for i, eta, _, g in runs_of(f):
        a = g.attrs
        d, e = a["D_yy"]
        xi = a["d2min_correlation_length"][0]
        print(f"| {i:g} | {eta:g} | {d:.4f} ± {e:.4f} | {a['fit_range'][0]:.1f}–{a['fit_range'][1]:.1f} | "
              f"{a['d2min_mean']:.3f} | {a['d2min_median']:.3f} | {a['d2min_p90']:.3f} | "
              + ("—" if not np.isfinite(xi) else f"{xi:.2f}") + " |")


def diffusion_figure(f, out):
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    rows = runs_of(f)
    for i in sorted({r[0] for r in rows}):
        points = [(eta, g.attrs["D_yy"]) for ii, eta, _, g in rows if ii == i]
        eta = np.array([p[0] for p in points])
        d = np.array([p[1] for p in points])
        left.errorbar(eta, d[:, 0], yerr=d[:, 1], marker="o", ms=4, capsize=2, label=f"I = {i:g}")
    eta_axis(left)
    left.set_yscale("log")
    left.set_ylabel("D_yy / (γ̇ d²)")
    left.set_title("(a) self-diffusion across the flow")
    left.legend(fontsize=8)
    for ii, eta, _, g in rows:
        if ii != 0.1 or eta not in CURVE_ETAS:
            continue
        lag, msd = g["strain_lag"][1:], g["msd_y"][1:]
        right.plot(lag, msd / (2 * lag), label=f"η = {eta:g}")
        a = g.attrs
        right.axvspan(a["fit_range"][0], a["fit_range"][1], color="0.92", zorder=0)
    right.set_xscale("log")
    right.set_yscale("log")
    right.set_xlabel("strain lag Δγ")
    right.set_ylabel("MSD_y / (2 Δγ d²)")
    right.set_title("(b) I = 0.1: flat where diffusive (grey: the fit range)")
    right.legend(fontsize=8)
    save(fig, out, "motion_diffusion", caption="Error bars: the larger of blocking over time origins and the "
         "scatter over segments of 2 fit_to of strain (docs/motion.md); where none shows, it is smaller than the symbol")


def draw_map(ax, m):
    (L, _), (delta, H) = m["edges"][:]
    position, radius, d2 = m["position"][:], m["radius"][:], m["d2min"][:]
    value = np.log10(np.clip(d2, 1e-4, None))
    patches = [Circle((x, y), r) for (x, y), r in zip(position, radius)]
    collection = PatchCollection(patches, cmap="magma", linewidths=0)
    collection.set_array(np.where(np.isfinite(value), value, np.nan))
    collection.set_clim(-2, 1)
    ax.add_collection(collection)
    ax.set_xlim(0, L)
    ax.set_ylim(0, H)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    a = m.attrs
    ax.set_title(f"η = {a['cohesion_number']:g}: strain {a['from_strain']:.1f} + {a['window']:.1f}", fontsize=9)
    return collection


def d2min_figure(f, out):
    maps = sorted(f["maps"].values(), key=lambda m: m.attrs["cohesion_number"]) if "maps" in f else []
    fig = plt.figure(figsize=(12, 8.5))
    grid = fig.add_gridspec(2, max(4, len(maps)), hspace=0.3, height_ratios=(1, 1.2))
    dist, corr = fig.add_subplot(grid[0, :2]), fig.add_subplot(grid[0, 2:])
    for ii, eta, _, g in runs_of(f):
        if ii != 0.1 or eta not in CURVE_ETAS:
            continue
        edges, h = g["d2min/histogram_edges"][:], g["d2min/histogram"][:]
        centre = np.sqrt(edges[1:] * edges[:-1])
        dist.plot(centre, h / np.diff(np.log10(edges)), label=f"η = {eta:g}")
        corr.plot(g["d2min/r"][:], g["d2min/correlation"][:], label=f"η = {eta:g}")
    dist.set_xscale("log")
    dist.set_xlim(1e-5, 1e2)
    dist.set_xlabel("D²min (d²)")
    dist.set_ylabel("density per decade")
    dist.set_title(f"(a) I = 0.1: D²min over windows of {f['runs'][next(iter(f['runs']))].attrs['d2min_window']:.1f}")
    dist.legend(fontsize=8)
    corr.axhline(0, color="0.6", lw=0.5)
    corr.set_xlabel("r / d")
    corr.set_ylabel("C(r)")
    corr.set_title("(b) spatial correlation of D²min")
    corr.legend(fontsize=8)
    collection = None
    for k, m in enumerate(maps):
        collection = draw_map(fig.add_subplot(grid[1, k]), m)
    if collection is not None:
        fig.colorbar(collection, ax=fig.axes[2:], shrink=0.8, label="log₁₀ D²min")
    fig.savefig(os.path.join(out, "motion_d2min.png"), dpi=150)
    fig.savefig(os.path.join(out, "motion_d2min.pdf"))
    plt.close(fig)


def fields_figure(paths, out):
    """motion_fields: per coarse-grained run (rows), the maps of nu, v_x / (shear rate H) and
    −sigma_xy / ⟨sigma_yy⟩ (the local mu*) of the cell (docs/fields.md)."""
    if not paths:
        return
    fig, axes = plt.subplots(len(paths), 3, figsize=(11, 3.6 * len(paths)), squeeze=False)
    for row, path in zip(axes, paths):
        with h5py.File(path, "r") as f:
            g = f["fields"]
            L, H = g.attrs["length"], g.attrs["mean_height"]
            nu = g["solid_fraction"][:]
            v = g["velocity"][:, :, 0]
            stress = g["kinetic_stress"][:] + g["contact_stress"][:]
            name = os.path.basename(path).replace(".fields.h5", "")
        i, e = name[1:].split("_eta")
        rate = float(i)  # the inertial number is the shear rate in units of sqrt(P/m)
        mean_yy = stress[:, :, 1, 1].mean()
        panels = ((nu, "ν", "viridis", None), (v / (rate * H), "v_x / (γ̇ H)", "coolwarm", (-0.6, 0.6)),
                  (-stress[:, :, 0, 1] / mean_yy, "−σ_xy / ⟨σ_yy⟩", "magma", None))
        for ax, (values, label, cmap, limits) in zip(row, panels):
            image = ax.imshow(values, origin="lower", extent=(0, L, 0, H), cmap=cmap,
                              vmin=None if limits is None else limits[0], vmax=None if limits is None else limits[1])
            fig.colorbar(image, ax=ax, shrink=0.8, label=label)
            ax.set_title(f"I = {i}, η = {e}: {label}", fontsize=9)
            ax.set_xlabel("x / d")
            ax.set_ylabel("y / d")
    save(fig, out, "motion_fields", caption="Gaussian kernel w = 1 d on a grid of 0.5 d, averaged over the "
         "steady state's frames (gs-analyze fields, docs/fields.md)")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear motion", description=__doc__.split("\n\n")[0])
    parser.add_argument("archive")
    parser.add_argument("--figure", help="directory for the figures")
    parser.add_argument("--fields", nargs="*", default=[], help="gs-analyze fields outputs to draw")
    args = parser.parse_args(argv)
    with h5py.File(args.archive, "r") as f:
        table(f)
        if args.figure:
            diffusion_figure(f, args.figure)
            d2min_figure(f, args.figure)
            fields_figure(sorted(args.fields), args.figure)


if __name__ == "__main__":
    main()
