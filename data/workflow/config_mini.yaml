# A miniature campaign for CI: the whole workflow in about a minute.
inertial_numbers: [0.1, 0.2, 0.3]
cohesion_numbers: [0, 2]
grains: 200
strain: 12
frame_every: 0.1
seed: 1
threads: 1
extra: "--initial-solid-fraction 0.5"   # passed to gs-sim as is
runs: mini/runs
reduced: mini/campaign
figures: mini/figures
persistence_max_lag: 40   # frames: P(D) up to D = 4 at frame_every 0.1; longer lags reach the noise
snapshots: ["0.1:0", "0.1:2"]
# Clusters: grains bonded by contacts that lasted this strain (the shear time); voids: power
# cells with nu_i below void_threshold (docs/structure.md).
cluster_duration: 1.0
void_threshold: 0.5
# Motion (docs/motion.md) over the mini runs' few strains of steady state: a shorter fit range.
motion_options: "--max-lag 2 --fit-from 0.5 --fit-to 2"
