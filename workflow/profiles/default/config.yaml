# Settings for local runs: snakemake --workflow-profile workflow/profiles/default --cores 2
# (Snakemake finds a profile by itself only in profiles/default next to the Snakefile.)
# A failed job must not stop the other points; a killed sweep resumes where it stopped; the
# greedy scheduler costs less per job than the ILP one for these many small independent jobs.
keep-going: true
rerun-incomplete: true
scheduler: greedy
