# Phase diagram (classes on the omega-gamma plane with theory lines 1-7), gallery of the final
# Re psi, and the boundary table (each class change along gamma against the nearest theory
# line, pglsolver.cube.boundaries: boundaries.csv, boundaries.md), drawn from the cube alone
# (pglsolver.figures.diagram), and explorer.html, the self-contained page that shows every
# point's field, label, status and `pgl run` line (pglsolver.figures.explorer, `pgl explore`):
# `snakemake phase_diagram`. A density study: classes over its
# (K, epsilon) plane with the density theory's lines, no lines 1-7 and an empty boundary table.
rule phase_diagram:
    input:
        cube=CUBE,
        theory=THEORY_FILES,
    output:
        phase_png=report(FIGURES[0], caption="../report/phase_diagram.rst", category="Phase diagram"),
        phase_svg=FIGURES[1],
        gallery=report(FIGURES[2], caption="../report/gallery.rst", category="Gallery"),
        boundaries_csv=str(LAYOUT.boundaries_csv),
        boundaries_md=str(LAYOUT.boundaries_md),
        explorer=str(LAYOUT.explorer),
    log:
        f"{LOGS}/phase_diagram.log",
    params:
        dpi=config["plot"]["dpi"],
    threads: OTHER_THREADS
    resources:
        **OTHER_RESOURCES,
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.cli.job plot-study {input.cube:q} --theory {input.theory:q}"
        " --png {output.phase_png:q} --svg {output.phase_svg:q} --gallery {output.gallery:q}"
        " --boundaries-csv {output.boundaries_csv:q} --boundaries-md {output.boundaries_md:q}"
        " --explorer {output.explorer:q} --dpi {params.dpi} --log {log:q}"
