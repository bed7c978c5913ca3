# Classify one solved point (pglsolver.pipeline.classify_point -> pglsolver.classify); a
# failure record gets the not_run label. Changing classifier settings reruns only this, the
# merge and the plots.
rule classify:
    input:
        f"{RUN}/state.nc",
    output:
        f"{RUN}/label.nc",
    log:
        f"{LOGS}/classify/{POINT}.log",
    params:
        settings=json.dumps(config["classifier"], sort_keys=True),
    threads: RESOURCES["other"]["threads"]
    resources:
        mem_mb=RESOURCES["other"]["mem_mb"],
        runtime=RESOURCES["other"]["runtime"],
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.pipeline classify {input:q} {output:q}"
        " --settings {params.settings:q} --log {log:q}"
