# Solve the grid points with pglsolver.study.jobs.solve_batch. At batch size 1 (the default, and
# every hysteresis study) one rule `solve` makes runs/<point>/state.nc, one job per point; with
# resources.batch_size > 1 (common.smk: that many points in grid order per job, one process,
# imports and FFT wisdom reused) one rule per batch, `solve_batch_<i>`, the same job. A blow-up
# or bad parameters leave a failure record (status="failed" and the reason) as the point's
# state.nc, so it is marked failed in the cube and the other points go on. The batch's run
# parameters are its params (a change reruns that batch) and reach the job on stdin (no limit
# on the command line's length); numerics_version: a bump of pglsolver's numerics reruns every
# solve. A point whose state file does not match its parameters gets a recheck mark in them
# (common.smk), so its batch runs again. Whatever makes a batch run again (a new point in it,
# another batch size or threads, a stale point), its points whose kept solve matches are
# linked back, not solved (pglsolver.study.resume). In a hysteresis study the input is the
# previous point's state.nc, the run's init (chained jobs). (shell: rather than script: spares
# each of these many small jobs the import of Snakemake.)
_SOLVE = dict(
    threads=config["resources"]["solve"]["threads"],
    shell="python -m pglsolver.cli.job solve-batch --log {log:q} --out {output:q}"
    " <<'PGL_PARAMS'\n{params.runs}\nPGL_PARAMS",
)

if BATCH_SIZE == 1:

    rule solve:
        input:
            lambda w: [p] if (p := previous_state(point_index(w))) is not None else [],
        output:
            f"{RUN}/{STATE_FILE}",
        log:
            f"{LOGS}/solve/{POINT}.log",
        params:
            runs=lambda w: batch_runs([point_index(w)]),
            numerics_version=pglsolver.NUMERICS_VERSION,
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
                _states,
            log:
                f"{LOGS}/solve/batch_{_i}.log",
            params:
                runs=batch_runs(_batch),
                numerics_version=pglsolver.NUMERICS_VERSION,
            threads: _SOLVE["threads"]
            resources:
                **solve_resources(_batch),
            group:
                GROUP
            conda:
                "../envs/pglsolver.yaml"
            shell:
                _SOLVE["shell"]
