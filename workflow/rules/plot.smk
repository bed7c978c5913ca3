# Phase diagram (classes on the omega-gamma plane with theory lines 1-7) and gallery of the
# final Re psi, drawn from the cube alone (pglsolver.plotting): `snakemake phase_diagram`.
rule phase_diagram:
    input:
        cube=CUBE,
        theory=THEORY,
    output:
        png=FIGURES[0],
        svg=FIGURES[1],
        gallery=FIGURES[2],
    log:
        f"{LOGS}/phase_diagram.log",
    params:
        dpi=config["plot"]["dpi"],
    threads: RESOURCES["other"]["threads"]
    resources:
        mem_mb=RESOURCES["other"]["mem_mb"],
        runtime=RESOURCES["other"]["runtime"],
    conda:
        "../envs/pglsolver.yaml"
    script:
        "../scripts/plot.py"
