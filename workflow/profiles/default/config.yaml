# Used automatically by `snakemake` in this repository (Snakemake >= 8).
# A failed job must not stop the other points; a killed sweep resumes where it stopped.
keep-going: true
rerun-incomplete: true
printshellcmds: true
