# Theory lines 1-7 of the phase diagram (pglsolver.theory.phase_lines), once per value of b,
# over the study's omega range. They are eq1's: a study of another model (density) asks for
# none (THEORY_FILES empty); its phase diagram draws that model's lines from the cube. Run
# first (priority): they are ready while the points are solved, not after the last one.
from pglsolver.study.schema import has_eq1_lines

THEORY_FILES = THEORY if has_eq1_lines(config["model"]["name"]) else []


rule theory:
    output:
        THEORY_PATTERN,
    log:
        f"{LOGS}/theory/b~{{b}}.log",
    params:
        omega=theory_omega(config).tolist(),
        line7_points=config["theory"]["line7_points"],
    threads: OTHER_THREADS
    priority: 10
    resources:
        **OTHER_RESOURCES,
    conda:
        "../envs/pglsolver.yaml"
    shell:
        "python -m pglsolver.cli.job theory --b {wildcards.b} --omega {params.omega}"
        " --line7-points {params.line7_points} --out {output:q} --log {log:q}"
