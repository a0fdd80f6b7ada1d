#!/usr/bin/python3
"""One read per run: the campaign's per-run analyses as eight commands (the workflow's analyse
rule before `gs-analyze all`) against `gs-analyze all`, on the same runs, interleaved, best of
REPEAT rounds. Prints each one's wall time and the bytes it read (the processes' rchar, read
whether the page cache held the file or not: on an archive larger than memory every one of them
comes from the disk), their ratios, and whether the eight reports are the same bytes.

Usage: tests/bench/one_read.py BUILD [RUN.h5 ...]
Without runs it makes the campaign's point I = 0.1, eta = 20 with 2000 grains, 400 frames
(strain 40, frames every 0.1) in $WORK (default /tmp/gs_one_read), once.
"""
import filecmp
import os
import subprocess
import sys
import tempfile
import time

PARTS = ("rheology", "tessellate", "correlate", "persistence", "profile", "clusters", "tensile", "network")


def measured(argv, stdout):
    """Runs argv; returns (seconds, bytes read by the process)."""
    start = time.perf_counter()
    with open(stdout, "w") if stdout else open(os.devnull, "w") as out:
        p = subprocess.Popen(argv, stdout=out, stderr=subprocess.DEVNULL)
        os.waitid(os.P_PID, p.pid, os.WEXITED | os.WNOWAIT)  # exited, not yet reaped: its io is still there
        with open(f"/proc/{p.pid}/io") as io:
            rchar = int(next(line for line in io if line.startswith("rchar:")).split()[1])
        if p.wait() != 0:
            sys.exit(f"failed: {' '.join(argv)}")
    return time.perf_counter() - start, rchar


def separate(analyze, run, base):
    """The eight commands as the workflow ran them, with the start rheology detects."""
    total_time, total_bytes = 0.0, 0
    for argv, part in (
            ([analyze, "rheology", run, "--json"], "rheology"),
            ([analyze, "tessellate", run, "-o", base + ".tess.h5", "--json"], "tessellate"),
            ([analyze, "correlate", base + ".tess.h5", "--json"], "correlate"),
            ([analyze, "persistence", run, "--max-lag", "200", "--json"], "persistence"),
            ([analyze, "profile", run, "--json"], "profile"),
            ([analyze, "clusters", run, "--bond", "lasting", "--duration", "1", "--labels", "--json"], "clusters"),
            ([analyze, "clusters", run, "--bond", "tensile", "--no-voids", "--json"], "tensile"),
            ([analyze, "network", run, "--json"], "network")):
        seconds, read = measured(argv, f"{base}.{part}.json")
        total_time += seconds
        total_bytes += read
    os.remove(base + ".tess.h5")
    return total_time, total_bytes


def together(analyze, run, base):
    result = measured([analyze, "all", run, "--reports", base, "--max-lag", "200", "--duration", "1",
                       "-o", base + ".tess.h5"], None)
    os.remove(base + ".tess.h5")
    return result


def main(argv):
    if len(argv) < 1:
        sys.exit(__doc__)
    build = argv[0]
    analyze = os.path.join(build, "gs-analyze")
    runs = argv[1:]
    if not runs:
        work = os.environ.get("WORK", "/tmp/gs_one_read")
        os.makedirs(work, exist_ok=True)
        run = os.path.join(work, "I0.1_eta20_N2000.h5")
        if not os.path.exists(run):
            subprocess.run([os.path.join(build, "gs-sim"), "--grains", "2000", "--inertial-number", "0.1",
                            "--cohesion-number", "20", "--strain", "40", "--frame-every", "0.1", "--seed", "1",
                            "-q", "--output", run], check=True)
        runs = [run]
    repeat = int(os.environ.get("REPEAT", "3"))
    print(f"{'run':32s} {'8 commands':>11s} {'all':>8s} {'ratio':>6s}   {'read 8 (MB)':>11s} {'read all':>9s} "
          f"{'ratio':>6s}  reports")
    for run in runs:
        with tempfile.TemporaryDirectory() as tmp:
            a, b = os.path.join(tmp, "one"), os.path.join(tmp, "all")
            best_a, best_b = (float("inf"), 0), (float("inf"), 0)
            for r in range(repeat):
                order = (0, 1) if r % 2 == 0 else (1, 0)
                for which in order:
                    if which == 0:
                        best_a = min(best_a, separate(analyze, run, a))
                    else:
                        best_b = min(best_b, together(analyze, run, b))
            same = all(filecmp.cmp(f"{a}.{p}.json", f"{b}.{p}.json", shallow=False) for p in PARTS)
        print(f"{os.path.basename(run):32s} {best_a[0]:10.2f}s {best_b[0]:7.2f}s {best_a[0] / best_b[0]:6.2f}   "
              f"{best_a[1] / 1e6:11.1f} {best_b[1] / 1e6:9.1f} {best_a[1] / best_b[1]:6.2f}  "
              f"{'the same bytes' if same else 'DIFFER'}")


if __name__ == "__main__":
    main(sys.argv[1:])
