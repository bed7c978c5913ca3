# Cluster runs through snakemake-executor-plugin-slurm (docs/cluster.md):
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/<study>.yaml
# Site settings (account, partition, QoS) belong in your own global profile, e.g.
# ~/.config/snakemake/<site>/config.yaml with
#   default-resources: {slurm_account: <account>, slurm_partition: <partition>}
# and `--profile <site>`. This workflow profile sets no default-resources, so the global
# profile's pass through (a default-resources key here would replace them all).
# Each job asks SLURM for the threads (--cpus-per-task), mem_mb (--mem) and runtime (--time,
# minutes) its rule declares; the solve rule's come from pglsolver.study.resources (N, t_end, dt,
# stepper); override them in the study config (resources.solve.runtime, mem_mb), and another
# rule with --set-resources merge:runtime=120 or set-resources below.
executor: slurm
jobs: 200
keep-going: true
rerun-incomplete: true
scheduler: greedy
latency-wait: 60
retries: 1
max-jobs-per-second: 5
max-status-checks-per-second: 1
# A study's jobs of its batches of points (resources.batch_size, default 1; each solves and
# labels its points) form the group "points" (workflow/rules): bundle 8 batches into one SLURM
# job, so a 1000-point study makes 125 submissions of seconds-long jobs rather than 1000.
# Snakemake runs a bundle's batches side by side: the job asks for the sum of their threads
# (8 CPUs) and mem_mb and the longest batch's runtime (docs/cluster.md). A bundle must fit a node (one asking for more CPUs
# than a node has waits in the queue for ever): --group-components points=<n> on the command line.
group-components:
  points: 8
# Per-rule overrides, e.g. a larger merge for a study with many fields:
# set-resources:
#   merge:
#     mem_mb: 16000
#     runtime: 60
# set-threads:
#   merge: 1
