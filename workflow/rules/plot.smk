# The figures, one job each, drawn from the cube alone (and the theory files), side by side once
# the cube is there: one rule per figure job of the study's kinds (pglsolver.study.kinds,
# FIGURE_JOBS in common.smk), each running `python -m pglsolver.cli.job figure <name>`, which
# calls the job's function in pglsolver.figures.jobs. Every study: phase_diagram (the classes on
# the omega-gamma plane with theory lines 1-7, PNG and SVG), gallery (the final Re psi),
# boundaries (each class change along gamma against the nearest theory line, csv and md) and
# explorer (the self-contained page of every point's field, label, status and `pgl run` line);
# a hysteresis study hysteresis_plot, a drift study drift_plot, a study over b atlas_plot (its
# boundaries by b, the (omega b, s) collapse). A density study: classes over its (K, epsilon)
# plane with the density theory's lines, no lines 1-7 and an empty boundary table.
# `snakemake figures` draws them all again; `snakemake <name>` one of them.
_REPORT = "../report/"


for _fig in FIGURE_JOBS:
    _outs = FIGURE_FILES[_fig.name]
    if _fig.report is not None:  # the first output goes to Snakemake's report
        _first = next(iter(_outs))
        _outs = {**_outs, _first: report(_outs[_first], caption=_REPORT + _fig.report[0],
                                         category=_fig.report[1])}
    _needs = {n: str(LAYOUT.root / n) for n in _fig.needs}

    rule:
        name:
            _fig.name
        input:
            cube=CUBE,
            theory=THEORY_FILES,
            needs=list(_needs.values()),
        output:
            **_outs,
        log:
            f"{LOGS}/{_fig.name}.log",
        params:
            # (the shell command is formatted when the job runs, after this loop: all it needs
            # is in params)
            name=_fig.name,
            dpi=config["plot"]["dpi"],
            outs=" ".join(f"--out {k}={shlex.quote(v)}" for k, v in FIGURE_FILES[_fig.name].items()),
            needs=" ".join(f"--in {k}={shlex.quote(v)}" for k, v in _needs.items()),
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.job figure {params.name} {input.cube:q}"
            " --theory {input.theory:q} {params.outs} {params.needs} --dpi {params.dpi}"
            " --log {log:q}"


# Every figure of the study again, from the cube.
rule figures:
    input:
        FIGURES,
