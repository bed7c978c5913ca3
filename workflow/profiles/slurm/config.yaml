# Cluster runs through snakemake-executor-plugin-slurm:
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/<study>.yaml \
#       --default-resources slurm_account=<account> slurm_partition=<partition>
# Each job asks for the threads, mem_mb and runtime (minutes) of its rule, taken from the
# study config's resources: section.
executor: slurm
jobs: 200
keep-going: true
rerun-incomplete: true
latency-wait: 60
