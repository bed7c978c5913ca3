# Merge every point's state and label file into the result cube (pglsolver.cube.merge):
# dims omega, gamma, b, q, Phi, init, seed; failed points stay in it, marked failed.
rule merge:
    input:
        states=point_files("state.nc"),
        labels=point_files("label.nc"),
    output:
        CUBE,
    log:
        f"{LOGS}/merge.log",
    threads: RESOURCES["other"]["threads"]
    resources:
        mem_mb=RESOURCES["other"]["mem_mb"],
        runtime=RESOURCES["other"]["runtime"],
    conda:
        "../envs/pglsolver.yaml"
    script:
        "../scripts/merge.py"
