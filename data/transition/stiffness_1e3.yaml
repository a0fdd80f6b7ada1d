# Candidate explanations of where the cohesive transition lies (docs/validation.md): k_n/P = 10^3 (g_P scaled as sqrt(k_n), docs/accuracy.md), at the reference eta and at the eta of equal W/E = (16/3) eta^2 (P/k_n)/I^2.
inertial_numbers: [0.1]
grains: 2000
strain: 20
frame_every: 0.1
seed: 1
threads: 1
persistence_max_lag: 40
snapshots: []
cluster_duration: 1.0
void_threshold: 0.5
# eta = 30 is left out: at k_n/P = 10^3 its resting overlap h_0 = 4 eta P d / k_n is 0.12 d, and
# the run diverged (an overlap of 0.24 d at step 8375).
cohesion_numbers: [0.632, 2, 3.16, 9.49, 10]
extra: "--initial-solid-fraction 0.5 --stiffness 1000 --pressure-damping 15.8"
runs: /work/campaign/transition/stiffness_1e3/runs
reduced: stiffness_1e3
figures: /work/campaign/transition/stiffness_1e3/figures
