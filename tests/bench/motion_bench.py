#!/usr/bin/python3
"""gs-analyze motion and fields on a run of 16000 grains and 200 frames, against the archive read of the same
frames (gs-analyze info, which decodes every frame) and against gs-analyze tessellate, with 1 and
2 threads, interleaved, best of REPEAT rounds. Prints each wall time and the ratios to the read
measured in the same round.

Usage: tests/bench/motion_bench.py BUILD [RUN.h5]
Without a run it makes one (I = 0.1, eta = 0, 16000 grains, frames every 0.1 from strain 0 to 20)
in $WORK (default /tmp/gs_motion_bench), once.
"""
import json
import os
import subprocess
import sys
import time

REPEAT = int(os.environ.get("REPEAT", "3"))


def seconds(argv):
    start = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main(argv):
    build = argv[1]
    sim, analyze = os.path.join(build, "gs-sim"), os.path.join(build, "gs-analyze")
    if len(argv) > 2:
        run = argv[2]
    else:
        work = os.environ.get("WORK", "/tmp/gs_motion_bench")
        os.makedirs(work, exist_ok=True)
        run = os.path.join(work, "run16000.h5")
        if not os.path.exists(run):
            subprocess.run([sim, "--grains", "16000", "--strain", "20", "--frame-every", "0.1", "-q",
                            "--output", run], check=True)
    frames = ["--from-strain", "0"]
    cases = {"read (info)": [analyze, "info", run]}
    for threads in ("1", "2"):
        cases[f"motion, {threads} thread(s)"] = [analyze, "motion", run, *frames, "--threads", threads, "--json"]
        cases[f"fields, {threads} thread(s)"] = [analyze, "fields", run, *frames, "--threads", threads,
                                                 "-o", os.path.join(os.path.dirname(run), "fields.h5")]
        cases[f"tessellate, {threads} thread(s)"] = [analyze, "tessellate", run, "--threads", threads, "--json"]
    best = {name: float("inf") for name in cases}
    for _ in range(REPEAT):
        for name, command in cases.items():
            best[name] = min(best[name], seconds(command))
    info = json.loads(subprocess.run([analyze, "info", run, "--json"], check=True, capture_output=True, text=True).stdout)
    print(f"run: {run}: {info['frames']} frames of {info['grains']} grains; best of {REPEAT} rounds, interleaved")
    read = best["read (info)"]
    for name, t in best.items():
        print(f"{name:28s} {t:8.2f} s   {t / read:6.2f} x the read")
    print(f"motion 2 threads / 1 thread: {best['motion, 2 thread(s)'] / best['motion, 1 thread(s)']:.2f}")
    print(f"fields 2 threads / 1 thread: {best['fields, 2 thread(s)'] / best['fields, 1 thread(s)']:.2f}")
    print(f"motion / tessellate (1 thread): {best['motion, 1 thread(s)'] / best['tessellate, 1 thread(s)']:.2f}")
    print(f"fields / tessellate (1 thread): {best['fields, 1 thread(s)'] / best['tessellate, 1 thread(s)']:.2f}")


if __name__ == "__main__":
    main(sys.argv)
