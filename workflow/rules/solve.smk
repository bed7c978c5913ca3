# Solve the grid points with pglsolver.study.jobs.solve_batch: one job per batch of points
# (common.smk: resources.batch_size points in grid order, one process, imports and FFT wisdom
# reused; a batch of 1 is one job per point), the same rule whatever the batch size. A blow-up
# or bad parameters leave a failure record (status="failed" and the reason) as the point's
# state.nc, so it is marked failed in the cube and the other points go on. Each point's
# parameters are its request file, runs/<point>/.request.json, an input (common.smk writes
# it: a changed setting, another numerics_version or a state file that does not match it
# changes it, and Snakemake reruns the batch). FFTW threads are the rule's threads, not a
# run parameter: a resource, changing it reruns nothing. Whatever makes a batch run again (a
# new point in it, another batch size, a stale point), its points whose kept solve matches
# are linked back, not solved (pglsolver.study.resume). In a hysteresis study the input is
# also the previous point's state.nc, the run's init (chained jobs). (shell: rather than
# script: spares each of these many small jobs the import of Snakemake.)
for _i, _batch in enumerate(BATCHES):
    _states = batch_files(_batch, STATE_FILE)

    rule:
        name:
            f"solve_batch_{_i}"
        input:
            requests=batch_files(_batch, REQUEST_FILE),
            previous=[p for p in map(previous_state, _batch) if p and p not in _states],
        output:
            _states,
        log:
            f"{LOGS}/solve/batch_{_i}.log",
        threads: config["resources"]["solve"]["threads"]
        resources:
            **solve_resources(len(_batch)),
        group:
            GROUP
        conda:
            "../envs/pglsolver.yaml"
        shell:
            "python -P -m pglsolver.cli.job solve-batch --threads {threads} --log {log:q}"
            " --requests {input.requests:q} --out {output:q}"
