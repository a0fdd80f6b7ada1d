# Candidate explanations of where the cohesive transition lies (docs/validation.md): the default law at k_n/P = 10^4, strain 20, beside the variants.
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
cohesion_numbers: [2, 10, 30]
extra: "--initial-solid-fraction 0.5 "
runs: /work/campaign/transition/reference_1e4/runs
reduced: reference_1e4
figures: /work/campaign/transition/reference_1e4/figures
