# Candidate explanations of where the cohesive transition lies (docs/validation.md): the visco-elastic force clipped at 0: no dashpot pull at separation.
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
extra: "--initial-solid-fraction 0.5 --dashpot-pull false"
runs: /work/campaign/transition/no_dashpot_pull/runs
reduced: no_dashpot_pull
figures: /work/campaign/transition/no_dashpot_pull/figures
