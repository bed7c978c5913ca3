# Figures of the special studies, drawn from the cube alone:
#   hysteresis.png  (hysteresis.enabled) class of the up- and down-sweep along the swept axis,
#                   one row per combination of the other axes, cells where the branches differ
#                   marked (pglsolver.figures.hysteresis.hysteresis_plot)
#   drift.png       (analysis.drift) v vs q and vs Phi with the theory q alpha sin(Phi - Phi0)
#                   (pglsolver.figures.drift.plot_velocity)
#   atlas_*.png     (several b, eq1) each class boundary by b against its theory line, and the
#                   classes in the theory's variables (omega b, s) (pglsolver.figures.atlas)
rule hysteresis_plot:
    input:
        cube=CUBE,
        theory=THEORY_FILES,
    output:
        report(str(LAYOUT.hysteresis_figure), caption="../report/hysteresis.rst",
               category="Hysteresis"),
    log:
        f"{LOGS}/hysteresis_plot.log",
    params:
        axis=config["hysteresis"]["axis"],
        dpi=config["plot"]["dpi"],
    threads: OTHER_THREADS
    resources:
        **OTHER_RESOURCES,
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.cli.job plot-hysteresis {input.cube:q} {output:q}"
        " --theory {input.theory:q} --axis {params.axis} --dpi {params.dpi} --log {log:q}"


rule drift_plot:
    input:
        CUBE,
    output:
        report(str(LAYOUT.drift_figure), caption="../report/drift.rst", category="Drift"),
    log:
        f"{LOGS}/drift_plot.log",
    params:
        dpi=config["plot"]["dpi"],
    threads: OTHER_THREADS
    resources:
        **OTHER_RESOURCES,
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.cli.job plot-drift {input:q} {output:q}"
        " --dpi {params.dpi} --log {log:q}"


rule atlas_plot:
    input:
        cube=CUBE,
        boundaries=str(LAYOUT.boundaries_csv),
        theory=THEORY_FILES,
    output:
        **ATLAS_FILES,
    log:
        f"{LOGS}/atlas_plot.log",
    params:
        dpi=config["plot"]["dpi"],
    threads: OTHER_THREADS
    resources:
        **OTHER_RESOURCES,
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.cli.job plot-atlas {input.cube:q} --boundaries {input.boundaries:q}"
        " --theory {input.theory:q} --shift-png {output.shift_png:q}"
        " --families-csv {output.families_csv:q} --collapse-png {output.collapse_png:q}"
        " --overlap-csv {output.overlap_csv:q} --dpi {params.dpi} --log {log:q}"
