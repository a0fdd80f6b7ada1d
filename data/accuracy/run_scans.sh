#!/bin/sh
# Runs the scans in a useful order (finite size first); resumable: run it again after a kill.
cd "$(dirname "$0")"
snakemake -s Snakefile -j 2 --rerun-incomplete --rerun-triggers mtime $(snakemake -s Snakefile -n -j2 2>/dev/null | grep -o 'scan/size[A-Za-z_0-9.]*json' | sort -u)
snakemake -s Snakefile -j 2 --rerun-incomplete --rerun-triggers mtime
