# Solve the grid points with pglsolver.study.jobs.solve_batch: one job per batch of points
# (common.smk: resources.batch_size points in grid order, one process, imports and FFT wisdom
# reused; a batch of 1 is one job per point), the same rule whatever the batch size. A blow-up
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
        threads: config["resources"]["solve"]["threads"]
        resources:
            **solve_resources(len(_batch)),
        group:
            GROUP
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -m pglsolver.cli.job solve-batch --log {log:q} --out {output:q}"
            " <<'PGL_PARAMS'\n{params.runs}\nPGL_PARAMS"
