"""Draws Figs. 1-4 of Rognon et al. from a reduced campaign archive, as PNG and PDF.

Usage: make_figures.py REDUCED.h5 OUT_DIR   (run with /usr/bin/python3)
Fig. 1: snapshots (I = 0.1; eta = 0 and 2), the cells coloured by the local solid fraction.
Fig. 2: (a) dilatancy law nu(I) and (b) friction law mu*(I), one series per eta, with fits.
Fig. 3: (a) F(R) at I = 0.1 and (b) L_c against eta for each I.
Fig. 4: (a) P(D) at I = 0.1 and (b) D_p against eta for each I.
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PatchCollection
import numpy as np

from measures import strain_to_one_over_e

path, out = sys.argv[1], sys.argv[2]
os.makedirs(out, exist_ok=True)
MARKERS = {0: "D", 0.2: "^", 0.5: "v", 1: "<", 1.5: "o", 2: "s", 3: ">"}


def save(fig, name):
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=150)
    plt.close(fig)


with h5py.File(path, "r") as f:
    runs = [(g.attrs["inertial_number"], g.attrs["cohesion_number"], g) for g in f["runs"].values()]
    etas = sorted({e for _, e, _ in runs})
    inertials = sorted({i for i, _, _ in runs})

    # Fig. 1: rasterised power cells coloured by nu_i (the cell of grid point x is the grain of
    # smallest power distance |x - p|^2 - r^2, Lees-Edwards images included).
    snaps = list(f["snapshots"].values())
    fig, axes = plt.subplots(1, max(1, len(snaps)), figsize=(5.5 * max(1, len(snaps)), 4.5), squeeze=False)
    for ax, s in zip(axes[0], snaps):
        x, r, nu = s["position"][:], s["radius"][:], s["local_solid_fraction"][:]
        (L, _), (delta, H) = s["edges"][:]
        images = [(u * L + v * delta, v * H) for u in (-2, -1, 0, 1, 2) for v in (-1, 0, 1)]
        px = np.concatenate([x + np.array(shift) for shift in images])
        pr = np.tile(r, len(images))
        pv = np.tile(nu, len(images))
        # Only copies near the cell can own a grid point of it (power cells of dense frames
        # are a few d across), and each band of rows only needs the copies near the band.
        reach = 4.0
        near = (px[:, 0] > -reach) & (px[:, 0] < L + reach) & (px[:, 1] > -reach) & (px[:, 1] < H + reach)
        px, pr, pv = px[near], pr[near], pv[near]
        nx, ny = 360, max(60, int(360 * H / L))
        gx = (np.arange(nx) + 0.5) * L / nx
        gy = (np.arange(ny) + 0.5) * H / ny
        field = np.empty((ny, nx))
        band = max(1, int(ny * reach / H))
        for j0 in range(0, ny, band):
            rows = gy[j0:j0 + band]
            sel = (px[:, 1] > rows[0] - reach) & (px[:, 1] < rows[-1] + reach)
            qx, qr, qv = px[sel], pr[sel], pv[sel]
            points = np.stack(np.meshgrid(gx, rows), axis=-1).reshape(-1, 2)
            power = ((points[:, None, :] - qx[None, :, :]) ** 2).sum(-1) - qr[None, :] ** 2
            field[j0:j0 + len(rows)] = qv[power.argmin(1)].reshape(len(rows), nx)
        image = ax.imshow(field, origin="lower", extent=(0, L, 0, H), cmap="viridis", vmin=0.5, vmax=0.95)
        ax.add_collection(PatchCollection([plt.Circle(c, rad) for c, rad in zip(x, r)],
                                          facecolor="none", edgecolor="k", linewidths=0.3))
        ax.set_aspect("equal")
        ax.set_xlim(0, L)
        ax.set_ylim(0, H)
        ax.set_title(f"I = {s.attrs['inertial_number']:g}, η = {s.attrs['cohesion_number']:g}")
        fig.colorbar(image, ax=ax, label="local solid fraction ν")
    save(fig, "fig1")

    # Fig. 2: the constitutive laws.
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for e in etas:
        sel = sorted((i, g) for i, ee, g in runs if ee == e)
        I = np.array([g.attrs["measured_inertial_number"] for _, g in sel])
        nu = np.array([g.attrs["solid_fraction"] for _, g in sel])
        mu = np.array([g.attrs["effective_friction"] for _, g in sel])
        m = MARKERS.get(e, "o")
        a.errorbar(I, nu[:, 0], nu[:, 1], fmt=m, label=f"η = {e:g}", capsize=2)
        b.errorbar(I, mu[:, 0], mu[:, 1], fmt=m, label=f"η = {e:g}", capsize=2)
        law = f["laws"].get(f"eta{e:g}")
        if law is not None:  # fitted lines only where the law holds
            xs = np.linspace(0, max(I) * 1.05, 20)
            if "holds" in str(law.attrs["dilatancy_verdict"]):
                a.plot(xs, law.attrs["nu_max"] - law.attrs["a"] * xs, lw=0.8, color="gray")
            if "holds" in str(law.attrs["friction_verdict"]):
                b.plot(xs, law.attrs["mu_min"] + law.attrs["b"] * xs, lw=0.8, color="gray")
    a.set(xlabel="I", ylabel="ν", title="(a) dilatancy law")
    b.set(xlabel="I", ylabel="μ*", title="(b) friction law")
    a.legend(fontsize=7)
    save(fig, "fig2")

    reference = min(inertials, key=lambda i: abs(i - 0.1))

    def curves_and_scales(name, group, x, y, xlabel, ylabel, scale_label, title, extra=None):
        """(a) the curves of every eta at I ~ 0.1, (b) the fitted scale against eta per I,
        (c) optionally extra(axes) beside them."""
        if extra:
            fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4))
            extra(c)
        else:
            fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
        for i, e, g in sorted(runs, key=lambda t: t[1]):
            if i == reference:
                X, Y = g[f"{group}/{x}"][:], g[f"{group}/{y}"][:]
                a.semilogy(X[Y > 0], Y[Y > 0], label=f"η = {e:g}")
        for i in inertials:
            sel = sorted((e, g) for ii, e, g in runs if ii == i)
            values = np.array([g[group].attrs["scale"] for _, g in sel])
            b.plot([e for e, _ in sel], values, "o-", label=f"I = {i:g}")
        a.set(xlabel=xlabel, ylabel=ylabel, title=f"(a) I = {reference:g}")
        b.set(xlabel="η", ylabel=scale_label, title=f"(b) {title} (rejected fits omitted)")
        a.legend(fontsize=7)
        b.legend(fontsize=7)
        save(fig, name)

    curves_and_scales("fig3", "correlation", "R", "F", "R / d", "F(R)", "L_c / d",
                      "correlation length")
    def one_over_e(ax):
        """The strain at which P falls to 1/e, first drop included (docs/validation.md)."""
        for i in inertials:
            sel = sorted((e, g) for ii, e, g in runs if ii == i)
            ax.plot([e for e, _ in sel], [strain_to_one_over_e(g["persistence/D"][:],
                                                               g["persistence/P"][:])
                                          for _, g in sel], "o-", label=f"I = {i:g}")
        ax.set(xlabel="η", ylabel="D at which P = 1/e", title="(c) persistence with the first drop")
        ax.legend(fontsize=7)

    curves_and_scales("fig4", "persistence", "D", "P", "D = γ̇T", "P(D)", "D_p",
                      "tail decay strain", extra=one_over_e)
print("figures written to", out)
