# Solve and label the grid points with pglsolver.study.jobs.solve_batch: each point is solved,
# then classified (pglsolver.analysis.classify) in the same process, imports and FFT wisdom
# paid once per job, and, in a drift study, its interface velocity measured (drift.nc). At
# batch size 1 (the default, and every hysteresis study) one rule `solve` makes
# runs/<point>/state.nc and label.nc, one job per point; with resources.batch_size > 1 one rule
# per batch, `solve_batch_<i>`, the same job for a batch of points of about equal predicted cost
# (common.smk). A blow-up or bad parameters leave a failure record (status="failed" and the
# reason) as the point's state.nc and a not_run label, so the point is marked failed in the
# cube and the others go on. The batch's run parameters are its params (a change reruns that
# batch) and reach the job on stdin (no limit on the command line's length); numerics_version:
# a bump of pglsolver's numerics reruns every solve; the classifier's settings and version: a
# change reruns the batches, which then only classify. Whatever makes a batch run again (a
# new point in it, another batch size or threads, a stale point, other classifier settings),
# its points whose kept solve matches are linked back, not solved, and their kept labels where
# the classifier is the same (pglsolver.study.resume). In a hysteresis study the input is the
# previous point's state.nc, the run's init (chained jobs). (shell: rather than script: spares
# each of these jobs the import of Snakemake.)
from pglsolver.analysis.settings import CLASSIFIER_VERSION
from pglsolver.io import LABEL_FILE

_SOLVE = dict(
    threads=config["resources"]["solve"]["threads"],
    settings=json.dumps(config["classifier"], sort_keys=True),
    shell="python -m pglsolver.cli.job solve-batch --log {log:q} --out {output.states:q}"
    " --labels {output.labels:q} --settings {params.settings:q}"
    + (" --drift {output.drift:q}" if DRIFT_FILE in EXTRA_POINT_FILES else "")
    + " <<'PGL_PARAMS'\n{params.runs}\nPGL_PARAMS",
)


if BATCH_SIZE == 1:

    rule solve:
        input:
            lambda w: [p] if (p := previous_state(point_index(w))) is not None else [],
        output:
            states=f"{RUN}/{STATE_FILE}",
            labels=f"{RUN}/{LABEL_FILE}",
            drift=[f"{RUN}/{DRIFT_FILE}"] if DRIFT_FILE in EXTRA_POINT_FILES else [],
        log:
            f"{LOGS}/solve/{POINT}.log",
        params:
            runs=lambda w: batch_runs([point_index(w)]),
            numerics_version=pglsolver.NUMERICS_VERSION,
            settings=_SOLVE["settings"],
            classifier_version=CLASSIFIER_VERSION,
        threads: _SOLVE["threads"]
        resources:
            # each point's own (a numerics rule gives points different caps and steps)
            mem_mb=lambda w: solve_resources([point_index(w)])["mem_mb"],
            runtime=lambda w: solve_resources([point_index(w)])["runtime"],
        group:
            GROUP
        conda:
            "../envs/pglsolver.yaml"
        shell:
            _SOLVE["shell"]

else:
    for _i, _batch in enumerate(BATCHES):
        _states = batch_files(_batch, STATE_FILE)

        rule:
            name:
                f"solve_batch_{_i}"
            input:
                [p for p in map(previous_state, _batch) if p is not None and p not in _states],
            output:
                states=_states,
                labels=batch_files(_batch, LABEL_FILE),
                drift=batch_files(_batch, DRIFT_FILE) if DRIFT_FILE in EXTRA_POINT_FILES else [],
            log:
                f"{LOGS}/solve/batch_{_i}.log",
            params:
                runs=batch_runs(_batch),
                numerics_version=pglsolver.NUMERICS_VERSION,
                settings=_SOLVE["settings"],
                classifier_version=CLASSIFIER_VERSION,
            threads: _SOLVE["threads"]
            resources:
                **solve_resources(_batch),
            group:
                GROUP
            conda:
                "../envs/pglsolver.yaml"
            shell:
                _SOLVE["shell"]
