# Settings for local runs: snakemake --workflow-profile workflow/profiles/default --cores 2
# Snakemake finds a workflow profile by itself only in profiles/default/ of the working directory
# or of the Snakefile's folder; with our Snakefile at the top level that is <repo>/profiles/default,
# not this folder, so name it with --workflow-profile (docs/cluster.md).
# A failed job must not stop the other points; a killed sweep resumes where it stopped; the
# greedy scheduler costs less per job than the ILP one for these many small independent jobs.
keep-going: true
rerun-incomplete: true
scheduler: greedy
