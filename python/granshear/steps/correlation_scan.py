"""Cost against accuracy of `gs-analyze correlate` (docs/accuracy.md), written as one JSON:
* spacing: grid spacing d/2 ... d/32 on the steady frames of a tessellated run: L_c, F(1 d)
  and wall time, the fit range held fixed (R >= 0.5 d) so that only the grid changes;
* frames: L_c from disjoint blocks of n consecutive frames, n = 1 ... all: the scatter between
  blocks (the statistical error of L_c from n frames) against the fit's own error bar;
* cost: FFT against the real-space sum on the same frames, against N (tessellated runs of
  several sizes) and against the largest lag R_max at one N (where the crossover is).
Usage: granshear correlation-scan --analyze gs-analyze --runs DIR --size-runs DIR -o OUT.json"""
import argparse
import glob
import json
import os
import re
import statistics
import subprocess
import tempfile
import time


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear correlation-scan", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--analyze", required=True)
    parser.add_argument("--runs", required=True, help="campaign runs (I0.1_eta0.tess.h5 ...)")
    parser.add_argument("--size-runs", required=True, help="size-scan runs (size_N*_eta0.tess.h5)")
    parser.add_argument("-o", "--output", required=True)
    options = parser.parse_args(argv)
    work = tempfile.mkdtemp(prefix="gs-corr-")


    def run(*args):
        start = time.perf_counter()
        out = subprocess.run([options.analyze, *args], check=True, stdout=subprocess.PIPE).stdout
        return out, time.perf_counter() - start


    def correlate(source, *args):
        # The frames are chosen here (cat --frames): all of them, not correlate's own
        # steady-state start, which a block's few observables would move.
        out, seconds = run("correlate", source, "--json", "--from-strain", "0", *args)
        result = json.loads(out)
        fit = result["correlation_length"]
        f1 = result["F"][min(range(len(result["R"])), key=lambda k: abs(result["R"][k] - 1.0))]
        return {"L_c": fit["scale"], "L_c_error": fit["scale_error"], "verdict": fit["verdict"],
                "F_at_d": f1, "frames": result["frames"], "seconds": seconds}


    def frames_of(source, selection):
        path = os.path.join(work, os.path.basename(source) + selection.replace(":", "_") + ".gs")
        run("cat", source, "--frames", selection, "-o", path)
        return path


    report = {"spacing": {}, "frames": {}, "cost_vs_N": [], "cost_vs_radius": []}
    for eta in (0, 2):
        source = os.path.join(options.runs, f"I0.1_eta{eta}.tess.h5")  # N = 1000, strain 20
        last = frames_of(source, "-40:")  # steady state: the last 40 frames (strain 16 to 20)
        report["spacing"][str(eta)] = [
            dict(spacing=s, **correlate(last, "--spacing", str(s), "--fit-min", "0.5"))
            for s in (0.5, 0.25, 0.125, 0.0625, 0.03125)]
        steady = frames_of(source, "-160:")  # strain 4 to 20
        blocks = []
        for n in (1, 2, 5, 10, 20, 40, 80, 160):
            values, errors = [], []
            for start in range(0, 160 - n + 1, n):
                block = frames_of(steady, f"{start}:{start + n}")
                c = correlate(block)
                os.remove(block)
                if c["L_c"] is not None:
                    values.append(c["L_c"])
                    errors.append(c["L_c_error"])
            blocks.append({"frames": n, "blocks": len(values), "mean": statistics.fmean(values),
                           "scatter": statistics.stdev(values) if len(values) > 1 else None,
                           "fit_error": statistics.fmean(errors)})
        report["frames"][str(eta)] = blocks

    sizes = sorted(glob.glob(os.path.join(options.size_runs, "size_N*_eta0.tess.h5")),
                   key=lambda p: int(re.search(r"_N(\d+)_", p).group(1)))
    for source in sizes:
        n = int(re.search(r"_N(\d+)_", source).group(1))
        last = frames_of(source, "-4:")
        fft, direct = correlate(last), correlate(last, "--method", "direct")
        report["cost_vs_N"].append({"grains": n, "frames": fft["frames"], "fft_seconds": fft["seconds"],
                                    "direct_seconds": direct["seconds"],
                                    "L_c_fft": fft["L_c"], "L_c_direct": direct["L_c"]})
    if sizes:
        middle = next((s for s in sizes if "_N4000_" in s), sizes[-1])
        last = frames_of(middle, "-4:")
        for radius in (1, 2, 3, 5, 10, 20):
            fft = correlate(last, "--max-radius", str(radius))
            direct = correlate(last, "--max-radius", str(radius), "--method", "direct")
            report["cost_vs_radius"].append({"max_radius": radius, "fft_seconds": fft["seconds"],
                                             "direct_seconds": direct["seconds"]})
    with open(options.output, "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
