#!/usr/bin/env bash
# Remakes the fixture of fuzz_resume (a new checkpoint format or engine): a 24-grain run to
# strain 3 with a checkpoint at 1.5, killed (SIGKILL) 2 ms after that checkpoint appears; its
# checkpoint goes here, its journal to corpus/resume/killed.gs, with the seeds beside it (the
# journal cut before the checkpoint's size, the run's complete stream, another seed's run).
# Usage: tests/fuzz/resume/make_fixture.sh GS_SIM
set -euo pipefail
sim=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
corpus=$here/../corpus/resume
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
/usr/bin/python3 - "$sim" <<'PY'
import os, signal, subprocess, sys, time
run = subprocess.Popen([sys.argv[1], "-N", "24", "--strain", "3", "--checkpoint-every", "1.5",
                        "--frame-every", "0.25", "--seed", "3", "-q", "-o", "run.gs"])
first = None
while run.poll() is None:
    try:
        inode = os.stat("run.gs.checkpoint").st_ino
    except FileNotFoundError:
        continue
    if first is None:
        first = inode           # the checkpoint of the start
    elif inode != first:        # the one at strain 1.5
        time.sleep(0.002)
        os.kill(run.pid, signal.SIGKILL)
        break
run.wait()
sys.exit(0 if run.returncode == -signal.SIGKILL else "the run ended before it could be killed")
PY
mkdir -p "$corpus"
cp run.gs.checkpoint "$here/run.gs.checkpoint"
cp run.gs "$corpus/killed.gs"
head -c 20000 run.gs >"$corpus/cut.gs"
"$sim" --resume -q -o run.gs
cp run.gs "$corpus/complete.gs"
"$sim" -N 24 --strain 3 --frame-every 0.25 --seed 4 -q -o "$corpus/other_seed.gs"
