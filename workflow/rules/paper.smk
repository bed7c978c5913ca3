# The paper regenerated (docs/paper.md), only in a config with a paper: section
# (config/paper.yaml):
#   snakemake --cores 2 --configfile config/paper.yaml
# One rule per figure of pglsolver.paper.registry that the config makes (pglsolver.paper.jobs):
# its pictures and numbers into paper.out, each named by the paper's label. Its inputs, by the
# figure's kind:
#   theory     none (the figure's declared parameters), or the simulation it declares (rule
#              paper_simulation_<label>)
#   sequence   a run with snapshot times (rule paper_sequence; paper.sequences.<label> chooses
#              it): solved once, cached like any solve
#   study      paper.phase_cube when that cube exists (the paper_b4 study), else this config's
#              own coarse study (its cube, rule merge)
# paper.page (docs/paper.md) is rendered from the numbers (pglsolver.paper.page). Every path is
# pglsolver.paper.layout.PaperLayout's. With a paper: section these are rule all's targets
# (PAPER_TARGETS; also: snakemake paper).
from pglsolver.figures.style import config_hash as _config_hash
from pglsolver.paper.jobs import figure_jobs, sequence_inputs
from pglsolver.paper.layout import PaperLayout
from pglsolver.paper.numbers import paper_settings

PAPER = paper_settings(config)
PAPER_TARGETS = []

if PAPER:
    PAPER_LAYOUT = PaperLayout.of(config, PAPER)
    PAPER_HASH = _config_hash(config)
    PAPER_SEQ = PAPER["sequences"]
    PAPER_JOBS = figure_jobs(PAPER, PAPER_LAYOUT, CUBE, THEORY_FILES)
    PAPER_TARGETS = [*(p for job in PAPER_JOBS for p in job.pictures), str(PAPER_LAYOUT.page)]

    wildcard_constraints:
        seq="|".join(PAPER_SEQ) or "no-sequence",

    # A figure: its pictures and numbers (pglsolver.paper.jobs.make_figure). Its spec (the
    # parameters and inputs its compute step is given) is a param: a change remakes it.
    for _job in PAPER_JOBS:

        rule:
            name:
                f"paper_figure_{_job.label}"
            input:
                **_job.inputs,
            output:
                *_job.pictures,
                numbers=_job.numbers,
            log:
                _job.log,
            params:
                label=_job.label,
                out=str(PAPER_LAYOUT.out),
                spec=_job.spec(),
                dpi=PAPER["dpi"],
                config_hash=PAPER_HASH,
            threads: OTHER_THREADS
            resources:
                **OTHER_RESOURCES,
            conda:
                "../envs/pglsolver.yaml"
            shell:
                "python -m pglsolver.cli.paper figure {params.label} --out-dir {params.out:q}"
                " --spec {params.spec:q} --dpi {params.dpi} --config-hash {params.config_hash}"
                " --log {log:q}"

        # The simulation the figure is computed from (PaperFigure.simulate), where it has one.
        if "simulation" in _job.inputs:

            rule:
                name:
                    f"paper_simulation_{_job.label}"
                output:
                    _job.inputs["simulation"],
                log:
                    str(PAPER_LAYOUT.simulation_log(_job.label)),
                params:
                    label=_job.label,
                    numerics_version=pglsolver.NUMERICS_VERSION,
                threads: OTHER_THREADS
                resources:
                    **OTHER_RESOURCES,
                conda:
                    "../envs/pglsolver.yaml"
                shell:
                    "python -m pglsolver.cli.paper simulate {params.label} --out {output:q}"
                    " --log {log:q}"

    # One sequence: a run with snapshot times (pglsolver.study.sequence.run_sequence); its spec
    # is a param (a change reruns it), numerics_version too, as for the study's solves. A run
    # continued from another sequence's file (init: PATH) waits for it.
    rule paper_sequence:
        input:
            lambda w: sequence_inputs(PAPER_SEQ[w.seq]),
        output:
            str(PAPER_LAYOUT.sequence_run("{seq}")),
        log:
            str(PAPER_LAYOUT.sequence_log("{seq}")),
        params:
            spec=lambda w: json.dumps(
                {k: PAPER_SEQ[w.seq][k] for k in ("run", "times", "series_every")},
                sort_keys=True,
            ),
            numerics_version=pglsolver.NUMERICS_VERSION,
        threads: config["resources"]["solve"]["threads"]
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper sequence --out {output:q} --log {log:q}"
            " <<'PGL_PARAMS'\n{params.spec}\nPGL_PARAMS"

    # docs/paper.md from the numbers of every figure, the checks of the claims no figure draws
    # (paper.out/claims.json, where scripts/paper_claims.py wrote it) and the notes file
    # paper.notes (what each picture shows, written after looking at it; pglsolver.paper.page).
    rule paper_page:
        input:
            numbers=[job.numbers for job in PAPER_JOBS],
            claims=[str(PAPER_LAYOUT.claims)] if PAPER_LAYOUT.claims.exists() else [],
            notes=[PAPER["notes"]] if PAPER["notes"] else [],
        output:
            str(PAPER_LAYOUT.page),
        log:
            str(PAPER_LAYOUT.page_log),
        params:
            out=str(PAPER_LAYOUT.out),
            notes=lambda w, input: f"--notes {input.notes[0]}" if input.notes else "",
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper page --numbers-dir {params.out:q} --out {output:q}"
            " {params.notes} --log {log:q}"

    # Every figure of the paper and its page.
    rule paper:
        input:
            PAPER_TARGETS,
