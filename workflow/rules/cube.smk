# Merge every point's state and label file (and drift file) into the result cube
# (pglsolver.cube.merge.merge): dims omega, gamma, b, q, Phi, init, seed (and sweep in a hysteresis
# study); failed points stay in it, marked failed. points.nc: the same data indexed by point
# (dim `point`, the axes as coordinates), the form for irregular (refined) grids. The job gets
# the validated study config as JSON on stdin (params.config): the cube records it
# (study_config), so any change of the config makes the cube again.
rule merge:
    input:
        states=point_files(STATE_FILE),
        labels=point_files(LABEL_FILE),
        drift=point_files(DRIFT_FILE) if DRIFT_FILE in EXTRA_POINT_FILES else [],
    output:
        cube=CUBE,
        points=POINTS,
    log:
        f"{LOGS}/merge.log",
    params:
        # the whole config, in its order (the cube's study_config): changing it remakes the cube
        config=STUDY_CONFIG_JSON,
    # its point files read by as many processes (nothing else runs while it does)
    threads: MERGE_THREADS
    resources:
        **OTHER_RESOURCES,
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.cli.job merge --cube {output.cube:q} --points {output.points:q}"
        " --workers {threads} --log {log:q} <<'PGL_CONFIG'\n{params.config}\nPGL_CONFIG"
