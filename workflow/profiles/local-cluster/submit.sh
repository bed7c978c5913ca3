#!/usr/bin/env bash
# A stand-in for sbatch: `submit.sh JOBSCRIPT` starts the job script in the background on this
# machine and prints a job id, as a cluster's submit command does. Used by the local-cluster
# profile (config.yaml) to exercise Snakemake's cluster code path without a cluster.
# Each job leaves, in .snakemake/local-cluster/ of the working directory:
#   <id>.out         the job's stdout and stderr
#   <id>.properties  the job's rule, wildcards, threads and resources (as the job script has them)
#   <id>.pid         the process id (and process group) of the job
#   <id>.rc          the job's exit status, written when it ends (status.sh reads it)
set -euo pipefail
jobscript="$1"
dir=".snakemake/local-cluster"
mkdir -p "$dir"
id="local-$(date +%s%N)-$$"
grep -m1 '^# properties' "$jobscript" | sed 's/^# properties = //' > "$dir/$id.properties" || true
# In a session of its own (cancel.sh kills its process group), detached from Snakemake's pipes
# (no fd left open); the exit status is recorded when the job script ends.
setsid nohup bash -c 'bash "$1"; echo $? > "$2.rc.tmp"; mv "$2.rc.tmp" "$2.rc"' _ "$jobscript" "$dir/$id" \
    < /dev/null > "$dir/$id.out" 2>&1 &
echo $! > "$dir/$id.pid"
echo "$id"
