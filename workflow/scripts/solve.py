# Snakemake adapter of rule solve: one grid point -> state.nc (or a failure record).
from pglsolver.pipeline import log_to, solve_point

with log_to(snakemake.log[0]):
    solve_point(snakemake.params.run, snakemake.output[0])
