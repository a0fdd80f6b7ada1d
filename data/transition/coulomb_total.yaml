# Candidate explanations of where the cohesive transition lies (docs/validation.md): friction limited by the total normal force instead of k_n h.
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
extra: "--initial-solid-fraction 0.5 --coulomb-limit total"
runs: /work/campaign/transition/coulomb_total/runs
reduced: coulomb_total
figures: /work/campaign/transition/coulomb_total/figures
