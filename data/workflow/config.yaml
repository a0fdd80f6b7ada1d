# The paper's grid (Rognon et al., Figs. 2-4) extended to strong cohesion, where our model's
# cohesive transition lies (docs/validation.md). N and strain: see data/workflow/README.md.
inertial_numbers: [0.025, 0.05, 0.1, 0.2, 0.3]
cohesion_numbers: [0, 0.2, 0.5, 1, 1.5, 2, 3, 5, 7, 10, 15, 20, 30, 50, 100]
grains: 2000
strain: 40
# Runs at eta >= long_strain_from and I >= long_strain_min_inertial_number go to long_strain,
# for more independent cluster lifetimes (up to about 2 in strain) where a unit of strain is
# cheap; below I = 0.1 a unit of strain costs 2-4 times more steps, and strain 40 leaves >= 35
# of steady state there too (data/workflow/README.md).
long_strain_from: 5
long_strain_min_inertial_number: 0.1
long_strain: 80
frame_every: 0.1
seed: 1
threads: 1
extra: "--initial-solid-fraction 0.5"   # passed to gs-sim as is
runs: runs            # raw trajectories (not committed)
reduced: ../campaign  # the reduced archive, committed under data/campaign
figures: ../../docs/figures
persistence_max_lag: 40   # frames: P(D) up to D = 4 at frame_every 0.1; longer lags reach the noise
snapshots: ["0.1:0", "0.1:2", "0.1:20", "0.1:100"]   # Fig. 1: none, the paper's eta = 2, our transition, the largest
# Clusters: grains bonded by contacts that lasted this strain (the shear time); voids: power
# cells with nu_i below void_threshold (docs/structure.md).
cluster_duration: 1.0
void_threshold: 0.5
# Coarse-grained maps (gs-analyze fields) of the runs at these eta, every I: the localised and
# fractured flows.
fields_cohesion_numbers: [100]
motion_options: ""   # gs-analyze motion's defaults: D_yy over strain lags 1 to 5 (docs/motion.md)
