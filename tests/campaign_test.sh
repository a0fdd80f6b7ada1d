#!/usr/bin/env bash
# The whole campaign workflow on a miniature grid (config_mini.yaml): simulate, analyse, reduce,
# draw Figs. 1-6 from the reduced archive alone. Usage: campaign_test.sh BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp "$root/data/workflow/config_mini.yaml" "$work/"
GS_BIN=$1 snakemake -s "$root/data/workflow/Snakefile" -d "$work" --configfile "$work/config_mini.yaml" \
  -j 2 -q >"$work/log.txt" 2>&1 || { cat "$work/log.txt"; exit 1; }
for n in 1 2 3 4 5 6; do
  for ext in png pdf; do
    test -s "$work/mini/figures/fig$n.$ext" || { echo "missing fig$n.$ext"; exit 1; }
  done
done
# The reduced archive stands for its grid: with the raw runs and Snakemake's metadata gone (a
# fresh clone), the same config rebuilds nothing, and a new grid rebuilds the archive.
for n in diffusion d2min; do
  test -s "$work/mini/figures/motion_$n.png" || { echo "missing motion_$n.png"; exit 1; }
done
/usr/bin/python3 -c "
import h5py, sys
with h5py.File('$work/mini/campaign/reduced.h5') as f:
    d = [g['motion'].attrs['D_yy'][0] for g in f['runs'].values()]
sys.exit(0 if len(d) == 6 and all(x > 0 for x in d) else 1)" || { echo "D_yy missing from the reduced archive"; exit 1; }
mv "$work/mini/runs" "$work/runs.kept"
rm -rf "$work/.snakemake"
dry() { GS_BIN=$1 snakemake -s "$root/data/workflow/Snakefile" -d "$work" --configfile "$work/config_mini.yaml" -n "${@:2}" 2>&1 || true; }
plan=$(dry "$1")
grep -q "Nothing to be done" <<<"$plan" || { echo "the unchanged grid reruns: $plan"; exit 1; }
plan=$(dry "$1" --config 'cohesion_numbers=[0, 2, 5]')
grep -q "^rule reduce:" <<<"$plan" || { echo "a new grid does not rebuild the reduced archive"; exit 1; }
plan=$(dry "$1" --config 'grains=300')
grep -q "^rule reduce:" <<<"$plan" || { echo "a new N does not rebuild the reduced archive"; exit 1; }
plan=$(dry "$1")
grep -q "Nothing to be done" <<<"$plan" || { echo "back to the archive's grid, it still reruns"; exit 1; }
mv "$work/runs.kept" "$work/mini/runs"
# The figures come from the reduced archive alone: redraw them without the raw runs.
rm -rf "$work/mini/runs" "$work/mini/figures"
/usr/bin/python3 "$root/python/granshear" paper "$work/mini/campaign/reduced.h5" "$work/mini/figures"
test -s "$work/mini/figures/fig4.pdf"
# The transition's table and Fig. 7 come from the reduced archive too.
/usr/bin/python3 "$root/python/granshear" transition --campaign "$work/mini/campaign/reduced.h5" \
  --figure "$work/mini/figures" >"$work/transition.md"
grep -q "^| 0.1 |" "$work/transition.md" && test -s "$work/mini/figures/fig7.png"
/usr/bin/python3 - "$work/mini/campaign/reduced.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1]) as f:
    runs = list(f["runs"])
    assert len(runs) == 6, runs
    for name in runs:
        g = f["runs"][name]
        # F(0) and P(0) are 1 by their normalisation (to round-off of the FFT's sums).
        assert abs(g["correlation/F"][0] - 1.0) < 1e-12, (name, g["correlation/F"][0])
        assert g["persistence/P"][0] == 1.0, name
        # Every run carries its flow state and its structure, and the profile averages to the
        # run's own solid fraction.
        assert g["profile"].attrs["state"] in ("homogeneous", "localised", "fractured"), name
        assert 0 < g["clusters"].attrs["mass_weighted_size"][0] <= g.attrs["grains"], name
        assert 0 <= g["voids"].attrs["void_fraction"][0] < 1, name
        nu = g["profile/solid_fraction"][:].mean()
        assert abs(nu - g.attrs["solid_fraction"][0]) < 0.01, (name, nu, g.attrs["solid_fraction"])
        # The contact network: the kinetic part and each split of the contact part add up to P
        # and to mu* (of the same frames), and P(theta) is a density over [0, pi).
        n = g["network"]
        parts = n["stress_parts"]
        for q, whole in (("share_of_p", 1.0), ("share_of_mu", n.attrs["mu"][0])):
            for a, b in (("normal", "tangential"), ("compressive", "tensile"), ("strong", "weak")):
                total = parts["kinetic"].attrs[q][0] + parts[a].attrs[q][0] + parts[b].attrs[q][0]
                assert abs(total - whole) < 1e-9, (name, q, a, b, total, whole)
        density = n["angular/density"][:]
        assert abs(density.sum() * 3.141592653589793 / len(density) - 1) < 1e-9, name
        assert 0 <= n.attrs["a_c"][0] < 1 and 0 < n.attrs["a_c"][2] < 180, name
    assert len(f["snapshots"]) == 2
    for s in f["snapshots"].values():
        assert len(s["cluster"]) == len(s["radius"]), "snapshot without cluster labels"
print("campaign: 1 passed, 0 failed")
PY
