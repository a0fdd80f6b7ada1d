# Candidate explanations of where the cohesive transition lies (docs/validation.md): k_n/P = 10^5 (g_P scaled as sqrt(k_n)), at the reference eta and at the eta of equal W/E.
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
cohesion_numbers: [2, 6.32, 10, 30, 31.6, 94.9]
extra: "--initial-solid-fraction 0.5 --stiffness 100000 --pressure-damping 158"
runs: /work/campaign/transition/stiffness_1e5/runs
reduced: stiffness_1e5
figures: /work/campaign/transition/stiffness_1e5/figures
