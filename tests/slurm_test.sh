#!/usr/bin/env bash
# The campaign's Slurm path for real (data/workflow/profiles/slurm): a single-node Slurm on this
# machine (Debian's slurm-wlm and munge; every file in a temporary directory, ports 16817-16818;
# the daemons stopped by their pids at the end), the miniature campaign through the profile, and
# one simulation cancelled with scancel while it runs, which the workflow must notice (its
# cluster-status says failed) and run again (restart-times). Skipped (exit 77) without Slurm.
# Usage: slurm_test.sh BUILD_DIR   (as root: the daemons run as the user who starts them)
set -u
for tool in slurmctld slurmd munged sbatch scancel squeue sinfo snakemake; do
  command -v "$tool" >/dev/null || { echo "slurm_test: $tool not installed (apt-get install slurm-wlm munge)"; exit 77; }
done
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
tmp=$(mktemp -d /tmp/gs-slurm.XXXXXX)
chmod 755 "$tmp"
node=$(hostname -s)
pids=()
stop() {
  for f in "$tmp/slurmd.pid" "$tmp/slurmctld.pid" "$tmp/munge/pid"; do
    [ -s "$f" ] && kill "$(cat "$f")" 2>/dev/null
  done
  [ -n "${watcher:-}" ] && kill "$watcher" 2>/dev/null
  sleep 1
  rm -rf "$tmp"
}
trap stop EXIT

mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/work"
chmod 700 "$tmp/munge"
head -c 1024 /dev/urandom >"$tmp/munge/munge.key"
chmod 400 "$tmp/munge/munge.key"
munged --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/socket" \
  --pid-file="$tmp/munge/pid" --log-file="$tmp/munge/log" --seed-file="$tmp/munge/seed" ||
  { echo "slurm_test: munged did not start"; exit 1; }
cat >"$tmp/slurm.conf" <<CONF
ClusterName=gstest
SlurmctldHost=$node
SlurmUser=$(id -un)
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/socket
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MinJobAge=600
NodeName=$node CPUs=$(nproc) RealMemory=4000 State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -f "$SLURM_CONF" || { echo "slurm_test: slurmctld did not start"; exit 1; }
slurmd -f "$SLURM_CONF" || { echo "slurm_test: slurmd did not start"; cat "$tmp/slurmd.log"; exit 1; }
for _ in $(seq 60); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T | grep -q idle || { echo "slurm_test: the node did not come up"; tail "$tmp"/*.log; exit 1; }

# The campaign through the profile; the first simulation seen running is cancelled.
cd "$tmp/work"
cp "$root/data/workflow/config_mini.yaml" .
(
  while :; do
    job=$(squeue -h -n gs-simulate -t R -o %i 2>/dev/null | head -1)
    if [ -n "$job" ]; then
      sleep 1
      scancel "$job" && echo "$job" >cancelled.txt
      exit 0
    fi
    sleep 0.2
  done
) &
watcher=$!
start=$(date +%s)
GS_BIN=$build snakemake -s "$root/data/workflow/Snakefile" -d "$tmp/work" --configfile config_mini.yaml \
  --profile "$root/data/workflow/profiles/slurm" >snakemake.log 2>&1
status=$?
[ -n "${KEEP_LOG:-}" ] && cp snakemake.log "$KEEP_LOG"
echo "slurm_test: the miniature campaign took $(( $(date +%s) - start )) s through Slurm"
failed=0
if [ $status -ne 0 ]; then echo "FAIL campaign: snakemake exit $status"; tail -30 snakemake.log; failed=1; fi
if [ ! -s cancelled.txt ]; then
  echo "FAIL cancel: no simulation was seen running"; failed=1
else
  job=$(cat cancelled.txt)
  # Snakemake 7 says "Error executing rule simulate on cluster (jobid: J, external: ID, ...)"
  # and then "Trying to restart job J." for the same J.
  local_id=$(sed -n "s/^Error executing rule simulate on cluster (jobid: \([0-9]*\), external: $job,.*/\1/p" snakemake.log)
  [ -n "$local_id" ] && grep -q "^Trying to restart job $local_id\.$" snakemake.log ||
    { echo "FAIL cancel: job $job cancelled, but the workflow did not report and retry it"; failed=1; }
fi
for n in 1 2 3 4 5 6; do
  [ -s mini/figures/fig$n.pdf ] || { echo "FAIL figures: fig$n.pdf missing"; failed=1; }
done
jobs=$(ls slurm-*.out 2>/dev/null | wc -l)
echo "slurm_test: $jobs Slurm jobs; cancelled job ${job:-none}"
[ $failed -eq 0 ] && echo "slurm: passed"
exit $failed
