# Snakemake adapter of rule classify: state.nc -> label.nc.
from pglsolver.pipeline import classify_point, log_to

with log_to(snakemake.log[0]):
    classify_point(snakemake.input[0], snakemake.output[0], snakemake.params.settings)
