# Snakemake adapter of rule phase_diagram: cube.nc (+ theory files) -> figures, explorer page.
from pglsolver.cli.job import log_to, plot_study, write_explorer_file
from pglsolver.study.boundaries import write_boundary_files

out = snakemake.output
with log_to(snakemake.log[0]):
    plot_study(
        snakemake.input.cube,
        snakemake.input.theory,
        out.png,
        out.svg,
        out.gallery,
        dpi=snakemake.params.dpi,
    )
    write_boundary_files(
        snakemake.input.cube, snakemake.input.theory, out.boundaries_csv, out.boundaries_md
    )
    write_explorer_file(snakemake.input.cube, out.explorer, snakemake.input.theory)
