# A cluster on this machine, for testing cluster set-ups without a cluster:
#   snakemake --workflow-profile workflow/profiles/local-cluster --configfile config/tiny.yaml
# Jobs go through Snakemake's generic cluster executor (snakemake-executor-plugin-cluster-generic)
# exactly as on a batch system: each job is written to a job script, handed to a submit command
# (submit.sh here, sbatch/qsub there), polled with a status command (status.sh) and cancelled
# with a cancel command (cancel.sh) on Ctrl-C. submit.sh merely starts the job script in the
# background; its files (output, resources, exit status) are in .snakemake/local-cluster/.
# Copy this profile and replace the three commands to drive another scheduler (docs/cluster.md).
executor: cluster-generic
cluster-generic-submit-cmd: submit.sh
cluster-generic-status-cmd: status.sh
cluster-generic-cancel-cmd: cancel.sh
jobs: 2
keep-going: true
rerun-incomplete: true
scheduler: greedy
latency-wait: 5
max-status-checks-per-second: 10
