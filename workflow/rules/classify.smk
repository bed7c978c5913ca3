# Classify the solved points (pglsolver.study.jobs.classify_batch, pglsolver.analysis.classify),
# like the solves: rule `classify` per point at batch size 1, else `classify_batch_<i>`; a
# failure record gets the not_run label.
# Changing classifier settings or pglsolver.analysis.settings.CLASSIFIER_VERSION (a param: a
# classifier change reruns classify) reruns only this, the merge and the plots. The settings
# module is light: building the DAG does not import the classifier (scipy).
from pglsolver.analysis.settings import CLASSIFIER_VERSION


_CLASSIFY = dict(
    settings=json.dumps(config["classifier"], sort_keys=True),
    shell="python -m pglsolver.cli.job classify-batch --settings {params.settings:q}"
    " --log {log:q} --states {input:q} --out {output:q}",
)

if BATCH_SIZE == 1:

    rule classify:
        input:
            f"{RUN}/{STATE_FILE}",
        output:
            f"{RUN}/{LABEL_FILE}",
        log:
            f"{LOGS}/classify/{POINT}.log",
        params:
            settings=_CLASSIFY["settings"],
            classifier_version=CLASSIFIER_VERSION,
        threads: OTHER_THREADS
        resources:
            **OTHER_RESOURCES,
        group:
            GROUP
        conda:
            "../envs/pglsolver.yaml"
        shell:
            _CLASSIFY["shell"]

else:
    for _i, _batch in enumerate(BATCHES):

        rule:
            name:
                f"classify_batch_{_i}"
            input:
                batch_files(_batch, STATE_FILE),
            output:
                batch_files(_batch, LABEL_FILE),
            log:
                f"{LOGS}/classify/batch_{_i}.log",
            params:
                settings=_CLASSIFY["settings"],
                classifier_version=CLASSIFIER_VERSION,
            threads: OTHER_THREADS
            resources:
                **OTHER_RESOURCES,
            group:
                GROUP
            conda:
                "../envs/pglsolver.yaml"
            shell:
                _CLASSIFY["shell"]


# Interface velocity of one run (pglsolver.study.jobs.drift_point -> pglsolver.analysis.drift),
# only in studies with analysis.drift: runs/<point>/drift.nc holds v, v_stderr (NaN and the
# reason when the run is not two straight interfaces).
rule drift:
    input:
        f"{RUN}/{STATE_FILE}",
    output:
        f"{RUN}/{DRIFT_FILE}",
    log:
        f"{LOGS}/drift/{POINT}.log",
    threads: OTHER_THREADS
    resources:
        **OTHER_RESOURCES,
    group:
        GROUP
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.cli.job drift {input:q} {output:q} --log {log:q}"
