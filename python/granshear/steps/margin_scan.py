"""Image-margin width of `gs-analyze tessellate` against verification failures and cost, on the
steady frames of tessellated runs (docs/accuracy.md). Usage:
margin_scan.py --analyze gs-analyze -o OUT.json RUN.h5 ..."""
import argparse
import json
import os
import subprocess
import tempfile
import time


def main(argv=None):
    parser = argparse.ArgumentParser(prog="granshear margin-scan", description=__doc__)
    parser.add_argument("--analyze", required=True)
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("runs", nargs="+")
    options = parser.parse_args(argv)
    work = tempfile.mkdtemp(prefix="gs-margin-")
    report = []
    for run in options.runs:
        frames = os.path.join(work, "frames.gs")
        subprocess.run([options.analyze, "cat", run, "--frames", "-40:", "-o", frames], check=True)
        for margin in (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 0.0):
            start = time.perf_counter()
            done = subprocess.run([options.analyze, "tessellate", frames, "--margin", str(margin),
                                   "-o", os.path.join(work, "out.gs"), "--json"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            seconds = time.perf_counter() - start
            entry = {"run": os.path.basename(run), "margin": margin, "seconds": seconds,
                     "exit_code": done.returncode}
            if done.returncode == 0:
                entry["used_margin"] = json.loads(done.stdout)["margin"]
            else:
                entry["message"] = done.stderr.strip().splitlines()[-1]
            report.append(entry)
    with open(options.output, "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
