"""Reduces one scan point of data/accuracy/Snakefile to one JSON object on stdout: its spec,
gs-sim's exit code, last message and --summary, and the analyses the spec asks for
(rheology; correlate over the tessellated steady state; frames: persistence of the run thinned
to longer frame intervals, with the cost and storage of each)."""
import argparse
import json
import os
import subprocess
import time


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear scan-point", description=__doc__)
    parser.add_argument("--analyze", required=True, help="gs-analyze binary")
    parser.add_argument("--name", required=True)
    parser.add_argument("--spec", required=True, help="JSON: scan, args, analyses")
    parser.add_argument("--runs", required=True, help="directory of the raw runs")
    options = parser.parse_args(argv)

    spec = json.loads(options.spec)
    base = os.path.join(options.runs, options.name)
    run = base + ".h5"
    with open(base + ".exit") as f:
        exit_code = int(f.read().strip())
    with open(base + ".summary.json") as f:
        summary = json.load(f)
    with open(base + ".sim.log") as f:
        lines = [line.strip() for line in f.read().replace("\r", "\n").splitlines() if line.strip()]
    result = {"name": options.name, **spec, "exit_code": exit_code,
              "message": lines[-1] if exit_code != 0 and lines else "", "summary": summary}


    def analyze(*args, stdin=None):
        """Runs gs-analyze, returning its JSON output and its wall time in seconds."""
        start = time.perf_counter()
        out = subprocess.run([options.analyze, *args, "--json"], check=True, stdout=subprocess.PIPE,
                             stdin=stdin).stdout
        return json.loads(out), time.perf_counter() - start


    if exit_code == 0 and os.path.getsize(run) > 0:
        rheology, _ = analyze("rheology", run)
        result["rheology"] = rheology
        start = str(rheology["steady_from_strain"])
        if "correlate" in spec["analyses"]:
            tess = base + ".tess.h5"
            result["tessellate"], result["tessellate_seconds"] = analyze(
                "tessellate", run, "-o", tess)
            correlate, seconds = analyze("correlate", tess, "--from-strain", start)
            result["correlate"] = {k: correlate[k] for k in ("frames", "spacing", "anisotropy",
                                                              "correlation_length", "R", "F")}
            result["correlate_seconds"] = seconds
        if "frames" in spec["analyses"]:
            interval = float(spec["args"]["frame-every"])
            frames = []
            for stride in (1, 2, 5, 10, 20, 50):
                thinned = f"{base}.every{stride}.gs"
                subprocess.run([options.analyze, "cat", run, "--frames", f"::{stride}", "-o", thinned],
                               check=True)
                lag = max(2, round(4.0 / (interval * stride)))  # P(D) up to D = 4
                persistence, seconds = analyze("persistence", thinned, "--from-strain", start,
                                               "--max-lag", str(lag))
                curve = persistence["runs"][0]
                frames.append({"interval": interval * stride, "stride": stride,
                               "frames": curve["frames"], "bytes": os.path.getsize(thinned),
                               "seconds": seconds, "D": curve["D"], "P": curve["P"],
                               "persistence_strain": curve["persistence_strain"]})
                os.remove(thinned)
            result["frames"] = frames
    json.dump(result, __import__("sys").stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
