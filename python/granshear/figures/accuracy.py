"""Charts and tables of docs/accuracy.md, regenerated from the data kept in data/accuracy/ alone:
scan/*.json (data/accuracy/Snakefile), correlation_scan.json, restitution_scan.txt and
pressure_damping_*.json. Usage: granshear accuracy DATA_DIR FIGURE_DIR
Writes FIGURE_DIR/accuracy_{timestep,size,stiffness,pressure,correlation,persistence}.{png,pdf}
and prints the tables (markdown) on stdout."""
import argparse
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear accuracy", description=__doc__.split("\n")[0])
    parser.add_argument("data", help="data/accuracy")
    parser.add_argument("figures", help="directory for the charts")
    args = parser.parse_args(argv)
    data, figures = args.data, args.figures
    os.makedirs(figures, exist_ok=True)
    plt.rcParams.update({"font.size": 8, "figure.dpi": 150})


    def load_scan():
        points = []
        for path in sorted(glob.glob(os.path.join(data, "scan", "*.json"))):
            with open(path) as f:
                points.append(json.load(f))
        return points


    def value(point, key):
        r = point.get("rheology", {})
        return (r[key]["mean"], r[key]["error"]) if key in r else (math.nan, math.nan)


    def load_optional(name):
        """The JSON data/accuracy/NAME, or None when that scan was not run."""
        path = os.path.join(data, name)
        if not os.path.exists(path):
            return None
        with open(path) as f:
            return json.load(f)


    def save(fig, name):
        fig.tight_layout()
        for ext in ("png", "pdf"):
            fig.savefig(os.path.join(figures, f"{name}.{ext}"))
        plt.close(fig)


    def table(header, rows):
        print("| " + " | ".join(header) + " |")
        print("|" + "---|" * len(header))
        for row in rows:
            print("| " + " | ".join(row) + " |")
        print()


    def pm(mean, error, digits=4):
        if mean is None or (isinstance(mean, float) and math.isnan(mean)):
            return "—"
        return f"{mean:.{digits}f} ± {error:.{digits}f}"


    points = load_scan()
    by_scan = {}
    for p in points:
        by_scan.setdefault(p["scan"], []).append(p)
    arg = lambda p, k: float(p["args"][k])  # noqa: E731

    # --- time step -----------------------------------------------------------------------------
    restitution = {}
    path = os.path.join(data, "restitution_scan.txt")
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                if line.startswith("#") or not line.strip():
                    continue
                dt, pair, lo, hi = line.split()
                worst = max(abs(float(lo) - 0.1), abs(float(hi) - 0.1)) / 0.1
                restitution[float(dt)] = max(restitution.get(float(dt), 0.0), worst)
    steps = sorted(by_scan.get("dt", []) + by_scan.get("unstable", []),
                   key=lambda p: (arg(p, "cohesion-number"), arg(p, "time-step")))
    if steps:
        print("### Time step (N = 1000, I = 0.1, strain 16; unstable: strain 4)\n")
        rows = []
        for p in steps:
            nu, mu = value(p, "solid_fraction"), value(p, "effective_friction")
            s = p["summary"]
            outcome = (p.get("rheology", {}).get("verdict", "") if p["exit_code"] == 0
                       else f"exit {p['exit_code']}: {p['message']}")
            rows.append([f"{arg(p, 'cohesion-number'):g}", f"{arg(p, 'time-step'):g}",
                         pm(*nu), pm(*mu, 3), f"{s.get('steps', 0) / 1e3:.0f}",
                         f"{s.get('wall_seconds', math.nan):.1f}", outcome])
        table(["η", "dt/t_c", "ν", "μ*", "10³ steps", "wall s", "outcome"], rows)
        fig, axes = plt.subplots(1, 3, figsize=(9, 2.8))
        for eta, marker in ((0, "o"), (2, "s")):
            ps = [p for p in by_scan.get("dt", []) if arg(p, "cohesion-number") == eta
                  and "rheology" in p]
            if not ps:
                continue
            ps.sort(key=lambda p: arg(p, "time-step"))
            ref = ps[0]  # the smallest step
            dts = [arg(p, "time-step") for p in ps]
            for ax, key in ((axes[0], "solid_fraction"), (axes[1], "effective_friction")):
                m0 = value(ref, key)[0]
                ax.errorbar(dts, [value(p, key)[0] - m0 for p in ps],
                            yerr=[value(p, key)[1] for p in ps], marker=marker, capsize=2,
                            label=f"η = {eta}")
            axes[2].loglog([p["summary"]["steps"] / ref["summary"]["steps"] for p in ps[1:]],
                           [abs(value(p, "solid_fraction")[0] - value(ref, "solid_fraction")[0])
                            for p in ps[1:]], marker=marker, label=f"|Δν|, η = {eta}")
            axes[2].loglog([p["summary"]["steps"] / ref["summary"]["steps"] for p in ps[1:]],
                           [value(p, "solid_fraction")[1] for p in ps[1:]], ls=":", color="grey",
                           label="error bar of ν" if eta == 0 else None)
        if restitution:
            ref_steps = max(p["summary"]["steps"] for p in by_scan.get("dt", []))
            ref_wall = {arg(p, "time-step"): p["summary"]["steps"] / ref_steps
                        for p in by_scan.get("dt", []) if arg(p, "cohesion-number") == 0}
            xs = [ref_wall[d] for d in sorted(restitution) if d in ref_wall]
            ys = [restitution[d] for d in sorted(restitution) if d in ref_wall]
            if xs:
                axes[2].loglog(xs, ys, "k^--", label="|Δe|/e (binary collision)")
        for ax, label in ((axes[0], "ν − ν(dt = t_c/200)"), (axes[1], "μ* − μ*(dt = t_c/200)")):
            ax.set_xscale("log")
            ax.set_xlabel("dt / t_c")
            ax.set_ylabel(label)
            ax.axvline(0.02, color="grey", lw=0.5)
            ax.legend()
        axes[2].set_xlabel("cost: steps / steps at dt = t_c/200")
        axes[2].set_ylabel("error")
        axes[2].legend(fontsize=6)
        save(fig, "accuracy_timestep")

    # --- system size ---------------------------------------------------------------------------
    sizes = by_scan.get("size", [])
    if sizes:
        print("### System size (strain max(8, 20000/N) at I = 0.1; max(6, 10000/N) at I = 0.025)\n")
        rows = []
        groups = {}
        for p in sorted(sizes, key=lambda p: (arg(p, "inertial-number"), arg(p, "cohesion-number"),
                                              arg(p, "grains"))):
            groups.setdefault((arg(p, "inertial-number"), arg(p, "cohesion-number")), []).append(p)
            c = p.get("correlate", {}).get("correlation_length", {})
            s = p["summary"]
            rows.append([f"{arg(p, 'inertial-number'):g}", f"{arg(p, 'cohesion-number'):g}",
                         f"{int(arg(p, 'grains'))}", f"{arg(p, 'strain'):g}",
                         pm(*value(p, "solid_fraction")), pm(*value(p, "effective_friction"), 3),
                         pm(c.get("scale"), c.get("scale_error"), 2),
                         f"{s['wall_seconds']:.0f}", f"{s['particle_steps_per_second'] / 1e6:.1f}"])
        table(["I", "η", "N", "strain", "ν", "μ*", "L_c / d", "wall s", "10⁶ particle-steps/s"], rows)
        fig, axes = plt.subplots(1, 4, figsize=(11, 2.8))
        for (i, eta), ps in groups.items():
            ns = [arg(p, "grains") for p in ps]
            label = f"I = {i:g}, η = {eta:g}"
            for ax, key in ((axes[0], "solid_fraction"), (axes[1], "effective_friction")):
                ax.errorbar(ns, [value(p, key)[0] for p in ps], yerr=[value(p, key)[1] for p in ps],
                            marker="o", capsize=2, label=label)
            lc = [p.get("correlate", {}).get("correlation_length", {}) for p in ps]
            axes[2].errorbar(ns, [c.get("scale") or math.nan for c in lc],
                             yerr=[c.get("scale_error") or 0 for c in lc], marker="o", capsize=2,
                             label=label)
            axes[3].plot(ns, [p["summary"]["particle_steps_per_second"] / 1e6 for p in ps],
                         marker="o", label=label)
        for ax, label in zip(axes, ("ν", "μ*", "L_c / d", "10⁶ particle-steps / s")):
            ax.set_xscale("log")
            ax.set_xlabel("N")
            ax.set_ylabel(label)
        axes[0].legend(fontsize=6)
        save(fig, "accuracy_size")

    # --- stiffness -----------------------------------------------------------------------------
    stiff = sorted(by_scan.get("stiffness", []),
                   key=lambda p: (arg(p, "cohesion-number"), arg(p, "stiffness")))
    if stiff:
        print("### Stiffness (N = 1000, I = 0.1, strain 16)\n")
        rows = [[f"{arg(p, 'cohesion-number'):g}", f"{arg(p, 'stiffness'):.0e}",
                 f"{float(p['args'].get('pressure-damping', 50)):g}", f"{arg(p, 'strain'):g}",
                 pm(*value(p, "solid_fraction")), pm(*value(p, "effective_friction"), 3),
                 pm(*value(p, "coordination"), 3), pm(*value(p, "sigma_yy"), 3),
                 p["rheology"]["verdict"].split(":")[0]] for p in stiff]
        table(["η", "k_n/P", "g_P", "strain", "ν", "μ*", "z", "⟨σ_yy⟩", "verdict"], rows)
        fig, axes = plt.subplots(1, 3, figsize=(8, 2.6))
        # The g_P scaled with sqrt(k_n) (the default 50 at k_n/P = 1e4).
        scaled = [p for p in stiff if abs(float(p["args"].get("pressure-damping", 50))
                                          - 50 * math.sqrt(arg(p, "stiffness") / 1e4)) < 0.5]
        for eta in sorted({arg(p, "cohesion-number") for p in scaled}):
            ps = [p for p in scaled if arg(p, "cohesion-number") == eta]
            ks = [arg(p, "stiffness") for p in ps]
            for ax, key in zip(axes, ("solid_fraction", "effective_friction", "coordination")):
                ax.errorbar(ks, [value(p, key)[0] for p in ps], yerr=[value(p, key)[1] for p in ps],
                            marker="o", capsize=2, label=f"η = {eta:g}")
        for ax, label in zip(axes, ("ν", "μ*", "z")):
            ax.set_xscale("log")
            ax.set_xlabel("k_n / P  (g_P = 50 sqrt(k_n / 10⁴ P))")
            ax.set_ylabel(label)
        axes[0].legend()
        save(fig, "accuracy_stiffness")

    # --- pressure damping ----------------------------------------------------------------------
    def damping_scan(folder):
        scan = []
        for path in glob.glob(os.path.join(folder, "pressure_damping_*.json")):
            with open(path) as f:
                scan.append((float(path.rsplit("_", 1)[1][:-5]), json.load(f)))
        return sorted(scan, key=lambda entry: entry[0])

    damping = damping_scan(data)
    explicit = damping_scan(os.path.join(data, "explicit_update"))
    loop = []  # tests/bench/pressure_loop's table: scene, update, lambda, ..., spread, ...
    if os.path.exists(os.path.join(data, "pressure_loop.txt")):
        with open(os.path.join(data, "pressure_loop.txt")) as f:
            loop = [line.split() for line in f if line.strip() and not line.startswith("#")]
    if damping:
        fig, axes = plt.subplots(1, 2 if loop else 1, figsize=(7.2 if loop else 3.6, 2.9), squeeze=False)
        ax = axes[0][0]
        for scan, label, marker in ((damping, "default update", "o"), (explicit, "explicit update", "s")):
            if scan:
                ax.errorbar([g for g, _ in scan], [r["sigma_yy"]["mean"] for _, r in scan],
                            yerr=[r["sigma_yy"]["error"] for _, r in scan], marker=marker,
                            capsize=2, label=label, fillstyle="none" if marker == "s" else "full")
        ax.axhline(1.0, color="grey", lw=0.5)
        ax.set_xscale("log")
        ax.set_xlabel("g_P / sqrt(m P)")
        ax.set_ylabel("⟨σ_yy⟩ / P  (rheology)")
        ax.set_ylim(-2, 4.2)
        ax.set_title("(a) η = 0, N = 1000, strain 15", fontsize=8)
        ax.legend(fontsize=7, loc="upper right")
        if loop:
            ax = axes[0][1]
            # Each scene at its own gain, the one the default update measures: the explicit
            # update's own λ sits near 1 once its flip has opened contacts.
            gain = {r[0]: float(r[2]) for r in loop if len(r) >= 6 and r[1] == "default"}
            for update, marker in (("default", "o"), ("explicit", "s")):
                rows = [r for r in loop if len(r) >= 6 and r[1] == update and r[0] in gain]
                ax.scatter([gain[r[0]] for r in rows], [float(r[5]) for r in rows], marker=marker,
                           label=f"{update} update", facecolors="none" if marker == "s" else None,
                           edgecolors=None if marker == "o" else "C1", color="C0" if marker == "o" else None)
            ax.axvline(1.0, color="grey", lw=0.5, ls="--")
            ax.set_yscale("log")
            ax.set_xscale("log")
            ax.set_xlabel("loop gain λ = G L / (g_P H) of the scene")
            ax.set_ylabel("spread of σ_yy / P, per step")
            ax.set_title("(b) every scene of tests/bench/pressure_loop", fontsize=8)
            ax.legend(fontsize=7, loc="upper left")
        fig.tight_layout()
        save(fig, "accuracy_pressure")

    # --- correlation ---------------------------------------------------------------------------
    corr = load_optional("correlation_scan.json")
    if corr:
        print("### Correlation: grid spacing (I = 0.1, last 40 frames, fit from R = 0.5 d)\n")
        rows = []
        for eta, entries in corr["spacing"].items():
            for e in entries:
                rows.append([eta, f"d/{round(1 / e['spacing'])}", pm(e["L_c"], e["L_c_error"], 3),
                             f"{e['F_at_d']:.3f}", f"{e['seconds']:.2f}"])
        table(["η", "spacing", "L_c / d", "F(d)", "wall s"], rows)
        print("### Correlation: frames per estimate (disjoint blocks of the steady state)\n")
        rows = []
        for eta, entries in corr["frames"].items():
            for e in entries:
                rows.append([eta, str(e["frames"]), str(e["blocks"]), f"{e['mean']:.3f}",
                             "—" if e["scatter"] is None else f"{e['scatter']:.3f}",
                             f"{e['fit_error']:.3f}"])
        table(["η", "frames", "blocks", "mean L_c", "scatter between blocks", "mean fit error"], rows)
        if corr["cost_vs_N"]:
            print("### Correlation: FFT against the real-space sum (4 frames, R_max = 10 d)\n")
            table(["N", "FFT s", "direct s", "ratio", "L_c FFT", "L_c direct"],
                  [[str(e["grains"]), f"{e['fft_seconds']:.3f}", f"{e['direct_seconds']:.3f}",
                    f"{e['direct_seconds'] / e['fft_seconds']:.1f}", f"{e['L_c_fft']:.4f}",
                    f"{e['L_c_direct']:.4f}"] for e in corr["cost_vs_N"]])
        if corr["cost_vs_radius"]:
            print("### Correlation: cost against R_max (N = 4000, 4 frames)\n")
            table(["R_max / d", "FFT s", "direct s", "ratio"],
                  [[f"{e['max_radius']:g}", f"{e['fft_seconds']:.3f}", f"{e['direct_seconds']:.3f}",
                    f"{e['direct_seconds'] / e['fft_seconds']:.2f}"] for e in corr["cost_vs_radius"]])
        fig, axes = plt.subplots(1, 3, figsize=(9, 2.8))
        for eta, entries in corr["spacing"].items():
            ref = entries[-1]["L_c"]
            fitted = [e for e in entries[:-1] if e["L_c"] is not None]  # d/2: too few points
            errors = [max(abs(e["L_c"] - ref) / ref, 1e-5) for e in fitted]
            axes[0].loglog([e["seconds"] for e in fitted], errors, marker="o", label=f"η = {eta}")
            for e, err in zip(fitted, errors):
                axes[0].annotate(f"d/{round(1 / e['spacing'])}", (e["seconds"], err), fontsize=5)
        # Labelled ticks at round values only: the automatic minor labels of a short log axis
        # run into each other.
        from matplotlib.ticker import LogLocator, NullFormatter
        axes[0].xaxis.set_minor_formatter(NullFormatter())
        axes[0].xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        axes[0].set_xlabel("wall seconds (40 frames)")
        axes[0].set_ylabel("|L_c − L_c(d/32)| / L_c")
        axes[0].legend()
        for eta, entries in corr["frames"].items():
            xs = [e["frames"] for e in entries if e["scatter"] is not None]
            axes[1].loglog(xs, [e["scatter"] for e in entries if e["scatter"] is not None],
                           marker="o", label=f"scatter, η = {eta}")
            axes[1].loglog(xs, [e["fit_error"] for e in entries if e["scatter"] is not None],
                           ls="--", label=f"fit error, η = {eta}")
        axes[1].set_xlabel("frames per estimate")
        axes[1].set_ylabel("error of L_c / d")
        axes[1].legend(fontsize=6)
        if corr["cost_vs_N"]:
            ns = [e["grains"] for e in corr["cost_vs_N"]]
            axes[2].loglog(ns, [e["fft_seconds"] for e in corr["cost_vs_N"]], "o-", label="FFT")
            axes[2].loglog(ns, [e["direct_seconds"] for e in corr["cost_vs_N"]], "s-",
                           label="real-space sum")
            axes[2].set_xlabel("N")
            axes[2].set_ylabel("wall seconds (4 frames)")
            axes[2].legend()
        save(fig, "accuracy_correlation")

    # --- persistence against the frame interval ------------------------------------------------
    frames = by_scan.get("frames", [])
    if frames:
        print("### Persistence: frame interval (N = 1000, I = 0.1, frames every 0.01 thinned)\n")
        rows = []
        fig, axes = plt.subplots(1, 2, figsize=(8, 3.2))
        # One colour per interval (the same for both η), one line style per η.
        intervals = sorted({e["interval"] for p in frames for e in p.get("frames", [])})
        palette = plt.get_cmap("viridis")
        colour_of = {v: palette(k / max(1, len(intervals) - 1)) for k, v in enumerate(intervals)}
        for n, p in enumerate(sorted(frames, key=lambda p: arg(p, "cohesion-number"))):
            eta = arg(p, "cohesion-number")
            entries = p.get("frames", [])
            for e in entries:
                fit = e["persistence_strain"]
                rows.append([f"{eta:g}", f"{e['interval']:g}", str(e["frames"]),
                             pm(fit["scale"], fit["scale_error"], 2) if fit["scale"] else
                             f"— ({fit['verdict']})", f"{fit.get('amplitude') or math.nan:.2f}",
                             f"{e['bytes'] / 1e6:.1f}", f"{e['seconds']:.2f}"])
                axes[0].plot(e["D"], e["P"], lw=0.8, color=colour_of[e["interval"]], ls=("-", "--")[n % 2],
                             label=f"ΔD = {e['interval']:g}" if n == 0 else None)
            axes[0].plot([], [], color="k", ls=("-", "--")[n % 2], lw=0.8, label=f"η = {eta:g}")
            good = [e for e in entries if e["persistence_strain"]["scale"]]
            axes[1].errorbar([e["interval"] for e in good],
                             [e["persistence_strain"]["scale"] for e in good],
                             yerr=[e["persistence_strain"]["scale_error"] for e in good], marker="o",
                             capsize=2, label=f"η = {eta:g}")
        table(["η", "frame interval", "frames", "D_p", "amplitude", "stream MB", "wall s"], rows)
        axes[0].set_yscale("log")
        axes[0].set_xlabel("D")
        axes[0].set_ylabel("P(D)")
        axes[0].legend(fontsize=6, ncol=2)
        axes[1].set_xscale("log")
        axes[1].set_xlabel("frame interval (strain)")
        axes[1].set_ylabel("D_p")
        axes[1].legend()
        save(fig, "accuracy_persistence")

    # --- tessellation image margin -------------------------------------------------------------
    margins = load_optional("margin_scan.json")
    if margins:
        print("### Tessellation: image margin (40 steady frames, N = 1000)\n")
        table(["run", "--margin / d", "outcome", "wall s (40 frames)"],
              [[e["run"], "automatic" if e["margin"] == 0 else f"{e['margin']:g}",
                (f"verified (margin {e['used_margin']:.2f})" if e["exit_code"] == 0 else
                 "refused: " + e["message"].split(": ", 1)[-1].split(";")[0]),
                f"{e['seconds']:.2f}" if e["exit_code"] == 0 else "—"] for e in margins])


if __name__ == "__main__":
    main()
