# Snakemake 8 profile for a Slurm cluster, through the executor plugin
# (pip install snakemake-executor-plugin-slurm), which submits, watches (sacct) and cancels the
# jobs itself; the rules' runtime and mem_mb become each job's --time and --mem.
# Use: snakemake -s data/workflow/Snakefile -d data/workflow --profile data/workflow/profiles/slurm-executor
executor: slurm
default-resources:
  runtime: 60
  mem_mb: 2000
jobs: 64
latency-wait: 60
retries: 2
rerun-incomplete: true
keep-going: true
