#!/usr/bin/env bash
# A stand-in for a cluster's job-status query: `status.sh JOBID` prints running, success or
# failed for a job started by submit.sh (from the .rc file it leaves when the job ends).
set -euo pipefail
rc_file=".snakemake/local-cluster/$1.rc"
if [[ ! -f "$rc_file" ]]; then
    echo running
elif [[ "$(cat "$rc_file")" == 0 ]]; then
    echo success
else
    echo failed
fi
