#!/usr/bin/env bash
# A stand-in for scancel: `cancel.sh JOBID...` kills the jobs that submit.sh started. The job id
# names the job's files; its process group is found from the .pid file submit.sh writes.
for id in "$@"; do
    pid_file=".snakemake/local-cluster/$id.pid"
    [[ -f "$pid_file" ]] && kill -TERM -- "-$(cat "$pid_file")" 2>/dev/null
done
exit 0
