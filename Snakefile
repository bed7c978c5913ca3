# pglsolver parameter-study workflow (see docs/workflow.md).
#   snakemake --cores 2                                  the default study, config/config.yaml
#   snakemake --cores 8 --configfile config/<study>.yaml another study
#   snakemake --cores 2 figures                          only the figures, from the cube
from snakemake.utils import min_version

min_version("8.20")


configfile: "config/config.yaml"


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/solve.smk"
include: "workflow/rules/theory.smk"
include: "workflow/rules/cube.smk"
include: "workflow/rules/plot.smk"
include: "workflow/rules/paper.smk"


# The result cube (grid and point-indexed) and the figures of the configured study; with a
# paper: section (config/paper.yaml), the paper's figures and page instead (paper.smk).
rule all:
    input:
        PAPER_TARGETS or [CUBE, POINTS, FIGURES],
    default_target: True
