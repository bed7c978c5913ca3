# The paper regenerated (docs/paper.md; pglsolver.paper.numbers, pglsolver.study.sequence), only in
# a config with a paper: section (config/paper.yaml):
#   snakemake --cores 2 --configfile config/paper.yaml
# writes into paper.out, each file named by the paper's label:
#   theory figures   one job each (pglsolver.theory): int_num, int_spec, adj, phase_theory,
#                    sup_osc_a + sup_osc_b; <label>.png and <label>.json; interf_speed with its
#                    simulated points (rule paper_drift: results/<study>/paper_drift.nc)
#   sequences        one solve job per sequence (a run with snapshot times and a series of label,
#                    wall length, minority fraction: results/<study>/sequences/<label>.nc, cached
#                    like any solve) and one figure job: <label>.png (the panels),
#                    <label>_series.png, <label>.json
#   phase.png        from paper.phase_cube when that cube exists (the paper_b4 study), else from
#                    this config's own coarse study (its cube, rule merge)
#   paper.page       docs/paper.md, rendered from the <label>.json files (pglsolver.paper.page)
# With a paper: section these are rule all's targets (PAPER_TARGETS; also: snakemake paper).
from pglsolver.figures.style import config_hash as _config_hash
from pglsolver.paper.numbers import paper_settings

PAPER = paper_settings(config)
PAPER_TARGETS = []

if PAPER:
    PAPER_OUT = PAPER["out"]
    PAPER_DPI = PAPER["dpi"]
    PAPER_HASH = _config_hash(config)
    PAPER_SEQ = PAPER["sequences"]
    PAPER_RUNS = f"{STUDY}/sequences"
    PAPER_THEORY = ["int_num", "int_spec", "adj", "phase_theory"]
    _b4 = PAPER["phase_cube"]
    PHASE_FROM_B4 = bool(_b4) and os.path.exists(_b4)
    PHASE_CUBE = _b4 if PHASE_FROM_B4 else CUBE
    PHASE_THEORY = (
        [p for p in PAPER["phase_theory"] if os.path.exists(p)] if PHASE_FROM_B4 else THEORY_FILES
    )
    PAPER_FIGURES = (
        [f"{PAPER_OUT}/{n}.png" for n in PAPER_THEORY]
        + [f"{PAPER_OUT}/{n}.png" for n in ("sup_osc_a", "sup_osc_b", "phase", "interf_speed")]
        + [f"{PAPER_OUT}/{n}{s}.png" for n in PAPER_SEQ for s in ("", "_series")]
    )
    PAPER_TARGETS = [*PAPER_FIGURES, PAPER["page"]]
    PAPER_NUMBERS = [
        f"{PAPER_OUT}/{n}.json"
        for n in [*PAPER_THEORY, "sup_osc", "phase", "interf_speed", *PAPER_SEQ]
    ]

    wildcard_constraints:
        fig="|".join(PAPER_THEORY),
        seq="|".join(PAPER_SEQ) or "no-sequence",

    # A theory figure of the paper and its numbers (pglsolver.figures.paper_theory.theory_figure).
    rule paper_theory:
        output:
            png=f"{PAPER_OUT}/{{fig}}.png",
            numbers=f"{PAPER_OUT}/{{fig}}.json",
        log:
            f"{LOGS}/paper/{{fig}}.log",
        params:
            out=lambda w, output: os.path.dirname(output.numbers),
            dpi=PAPER_DPI,
            config_hash=PAPER_HASH,
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper theory {wildcards.fig} --out-dir {params.out:q}"
            " --dpi {params.dpi} --config-hash {params.config_hash} --log {log:q}"

    # Fig. sup_osc: both stable super-oscillons at gamma = 1.8, (a) profiles, (b) eigenfunctions.
    rule paper_sup_osc:
        output:
            a=f"{PAPER_OUT}/sup_osc_a.png",
            b=f"{PAPER_OUT}/sup_osc_b.png",
            numbers=f"{PAPER_OUT}/sup_osc.json",
        log:
            f"{LOGS}/paper/sup_osc.log",
        params:
            out=lambda w, output: os.path.dirname(output.numbers),
            dpi=PAPER_DPI,
            config_hash=PAPER_HASH,
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper theory sup_osc --out-dir {params.out:q}"
            " --dpi {params.dpi} --config-hash {params.config_hash} --log {log:q}"

    # Fig. interf_speed's numerical points: straight interfaces under q exp(i Phi), their
    # velocities (pglsolver.paper.numbers.drift_points), and the figure with the theory line.
    rule paper_drift:
        output:
            f"{STUDY}/paper_drift.nc",
        log:
            f"{LOGS}/paper/drift.log",
        params:
            numerics_version=pglsolver.NUMERICS_VERSION,
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper drift --out {output:q} --log {log:q}"

    rule paper_interf_speed:
        input:
            f"{STUDY}/paper_drift.nc",
        output:
            png=f"{PAPER_OUT}/interf_speed.png",
            numbers=f"{PAPER_OUT}/interf_speed.json",
        log:
            f"{LOGS}/paper/interf_speed.log",
        params:
            out=lambda w, output: os.path.dirname(output.numbers),
            dpi=PAPER_DPI,
            config_hash=PAPER_HASH,
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper theory interf_speed --drift {input:q}"
            " --out-dir {params.out:q} --dpi {params.dpi} --config-hash {params.config_hash}"
            " --log {log:q}"

    # One sequence: a run with snapshot times (pglsolver.study.sequence.run_sequence); its spec
    # is a param (a change reruns it), numerics_version too, as for the study's solves. A run
    # continued from another sequence's file (init: PATH) waits for it.
    rule paper_sequence:
        input:
            # a sequence continued from another's run file (init: PATH) runs after it
            lambda w: [
                i
                for i in [PAPER_SEQ[w.seq]["run"].get("init", "noise")]
                if i.endswith(".nc")
            ],
        output:
            f"{PAPER_RUNS}/{{seq}}.nc",
        log:
            f"{LOGS}/paper/sequence_{{seq}}.log",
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

    # The panels of a sequence, its series figure and numbers (pglsolver.figures.sequence).
    rule paper_sequence_figures:
        input:
            f"{PAPER_RUNS}/{{seq}}.nc",
        output:
            panels=f"{PAPER_OUT}/{{seq}}.png",
            series=f"{PAPER_OUT}/{{seq}}_series.png",
            numbers=f"{PAPER_OUT}/{{seq}}.json",
        log:
            f"{LOGS}/paper/figures_{{seq}}.log",
        params:
            out=lambda w, output: os.path.dirname(output.numbers),
            dpi=PAPER_DPI,
            config_hash=PAPER_HASH,
            title=lambda w: PAPER_SEQ[w.seq]["title"],
            start=lambda w: PAPER_SEQ[w.seq]["start"],
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper sequence-figures {input:q} --name {wildcards.seq}"
            " --out-dir {params.out:q} --title {params.title:q} --start {params.start:q}"
            " --dpi {params.dpi} --config-hash {params.config_hash}"
            " --log {log:q}"

    # Fig. phase from the paper_b4 cube when it exists, else from this config's coarse study.
    rule paper_phase:
        input:
            cube=PHASE_CUBE,
            theory=PHASE_THEORY,
        output:
            png=f"{PAPER_OUT}/phase.png",
            numbers=f"{PAPER_OUT}/phase.json",
        log:
            f"{LOGS}/paper/phase.log",
        params:
            out=lambda w, output: os.path.dirname(output.numbers),
            dpi=PAPER_DPI,
            source="the paper_b4 study" if PHASE_FROM_B4 else "the coarse noise study of config/paper.yaml",
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.paper phase {input.cube:q} --theory {input.theory:q}"
            " --source {params.source:q} --out-dir {params.out:q} --dpi {params.dpi}"
            " --log {log:q}"

    # docs/paper.md from the numbers of every figure and the notes file paper.notes (what each
    # picture shows, written after looking at it; pglsolver.paper.page).
    rule paper_page:
        input:
            numbers=PAPER_NUMBERS,
            notes=[PAPER["notes"]] if PAPER["notes"] else [],
        output:
            PAPER["page"],
        log:
            f"{LOGS}/paper/page.log",
        params:
            out=lambda w, input: os.path.dirname(input.numbers[0]),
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
