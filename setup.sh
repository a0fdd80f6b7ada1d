#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a working granshear: installs the Debian
# packages, builds (Release) into build/, and runs the demo on an embedded default scene.
set -euo pipefail
cd "$(dirname "$0")"

packages=(build-essential cmake pkg-config libhdf5-dev zlib1g-dev hdf5-tools libcgal-dev libfftw3-dev
          libboost-program-options-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
          python3-h5py python3-matplotlib python3-numpy snakemake lammps python3-ase universal-ctags
          pybind11-dev python3-dev python3-pytest)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

echo "== demo: 1000 grains sheared at I = 0.1, eta = 1, to strain 8 =="
mkdir -p demo
./build/gs-sim --grains 1000 --inertial-number 0.1 --cohesion-number 1 --strain 8 \
  --frame-every 0.1 --seed 1 --output demo/run.h5 --summary demo/summary.json
./build/gs-analyze info demo/run.h5
cat demo/summary.json
echo "== steady-state rheology =="
./build/gs-analyze rheology demo/run.h5
echo "== radical tessellation of every frame =="
./build/gs-analyze tessellate demo/run.h5 -o demo/tessellated.h5
echo "== correlation of the local solid fraction over the steady state rheology detects =="
./build/gs-analyze correlate demo/tessellated.h5 | head -2
echo "== contact persistence over the same steady state =="
./build/gs-analyze persistence demo/run.h5 | head -1
