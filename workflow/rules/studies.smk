# Figures of the special studies, drawn from the cube alone:
#   hysteresis.png  (hysteresis.enabled) class of the up- and down-sweep along the swept axis,
#                   one row per combination of the other axes, cells where the branches differ
#                   marked (pglsolver.figures.hysteresis.hysteresis_plot)
#   drift.png       (analysis.drift) v vs q and vs Phi with the theory q alpha sin(Phi - Phi0)
#                   (pglsolver.figures.drift.plot_velocity)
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
