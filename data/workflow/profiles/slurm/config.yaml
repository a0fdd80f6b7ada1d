# Snakemake 7 profile for a Slurm cluster: one job per rule instance, each with the time and
# memory its rule asks for (resources runtime, in minutes, and mem_mb in the Snakefile).
# Use: snakemake -s data/workflow/Snakefile -d data/workflow --profile data/workflow/profiles/slurm
# Set GS_BIN to the directory holding gs-sim and gs-analyze on the cluster. Snakemake 8: see
# data/workflow/README.md ("On a Slurm cluster") for the executor plugin's profile.
cluster: "sbatch --parsable --job-name=gs-{rule} --cpus-per-task={threads} --time={resources.runtime} --mem={resources.mem_mb} --output=slurm-%j.out"
# Asked every 10 s for each job: a job that Slurm kills (time, memory, node) or that is
# cancelled is failed, and restarted up to restart-times.
cluster-status: "slurm_status.py"
cluster-cancel: "scancel"
max-status-checks-per-second: 1
default-resources: [runtime=60, mem_mb=2000]
jobs: 64
latency-wait: 60
restart-times: 2
rerun-incomplete: true
keep-going: true
