# Snakemake 7 profile for a Slurm cluster: one job per rule instance.
# Use: snakemake -s data/workflow/Snakefile -d data/workflow --profile data/workflow/profiles/slurm
# Set GS_BIN to the directory holding gs-sim and gs-analyze on the cluster.
cluster: "sbatch --job-name=gs-{rule} --cpus-per-task={threads} --time=04:00:00 --mem=4G --output=slurm-%j.out"
jobs: 64
latency-wait: 60
restart-times: 2
rerun-incomplete: true
keep-going: true
