#!/usr/bin/env python3
"""Snakemake's cluster-status for Slurm: prints running, success or failed for one job id.
Asks scontrol first (the controller remembers a job for MinJobAge after it ends), then sacct
(when accounting is on). A job neither knows has ended long ago: `success` lets Snakemake check
its outputs, which it does for every finished job."""
import subprocess
import sys

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "RESIZING",
           "STAGE_OUT", "SIGNALING", "RESV_DEL_HOLD", "REQUEUE_FED", "REQUEUE_HOLD"}
FAILED = {"FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "PREEMPTED", "OUT_OF_MEMORY",
          "BOOT_FAIL", "DEADLINE", "REVOKED", "SPECIAL_EXIT"}


def state(job):
    out = subprocess.run(["scontrol", "show", "job", "-o", job], capture_output=True, text=True)
    if out.returncode == 0:
        for field in out.stdout.split():
            if field.startswith("JobState="):
                return field.split("=", 1)[1]
    out = subprocess.run(["sacct", "-n", "-X", "-P", "-j", job, "-o", "State"], capture_output=True, text=True)
    if out.returncode == 0 and out.stdout.strip():
        return out.stdout.split()[0].split(" ")[0]  # "CANCELLED by 0" -> CANCELLED
    return None


def main():
    s = state(sys.argv[1])
    if s is None or s == "COMPLETED":
        print("success")
    elif s in FAILED:
        print("failed")
    elif s in RUNNING:
        print("running")
    else:
        print("running")  # a state of a newer Slurm: ask again


if __name__ == "__main__":
    main()
