"""resources.batch_size: several points per job (each solved and labelled), same results."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .conftest import TINY, job_counts, run_snakemake, stage_jobs, write_config


def test_batched_study_equals_unbatched(tiny_study, tmp_path):
    cfg = write_config(tmp_path / "tiny.yaml", {**TINY, "resources": {"batch_size": 3}})
    proc = run_snakemake(tmp_path, cfg)
    jobs = job_counts(proc.stdout)
    # 4 points in batches of about 3: two jobs that solve and label instead of four
    assert {k: v for k, v in jobs.items() if "batch" in k} == {"solve_batch_0": 1,
                                                                "solve_batch_1": 1}
    assert stage_jobs(jobs, "solve") == 2
    name = "results/tiny/cube.nc"
    with xr.open_dataset(tiny_study / name) as a, xr.open_dataset(tmp_path / name) as b:
        for v in ("pattern", "status", "failure_reason", "psi_re", "psi_im", "confidence"):
            np.testing.assert_array_equal(a[v].values, b[v].values)
    # a second run has nothing to do
    again = run_snakemake(tmp_path, cfg, "-n")
    assert "Nothing to be done" in again.stdout


def test_batch_size_one_is_one_rule_solve(tmp_path):
    """At batch size 1 (the default) a study has one rule `solve` (it labels too), one job per
    point, not a generated rule per point."""
    cfg = write_config(tmp_path / "tiny.yaml", TINY)
    jobs = job_counts(run_snakemake(tmp_path, cfg, "-n").stdout)
    n = len(TINY["grid"]["omega"]) * len(TINY["grid"]["gamma"])
    assert jobs["solve"] == n
    assert "classify" not in jobs
    assert not [r for r in jobs if "_batch_" in r]


def test_every_rule_runs_a_job_stage_in_shell():
    """One adapter style: no rule has `script:` or `run:`, and every `shell:` command of the
    rules is `python -m pglsolver.cli.job <stage>` with a stage of cli.job.STAGES, or
    `python -m pglsolver.cli.<module>` for the paper's rules (cli.paper)."""
    import re
    from pathlib import Path

    from pglsolver.cli.job import STAGES

    rules = Path(__file__).resolve().parents[2] / "workflow" / "rules"
    text = "\n".join(p.read_text() for p in sorted(rules.glob("*.smk")))
    code = "\n".join(line.split("#", 1)[0] for line in text.splitlines())
    assert not re.search(r"^\s*(script|run|notebook|wrapper):", code, re.M)
    stages = re.findall(r'python -m pglsolver\.cli\.job ([\w-]+)', code)
    assert {"solve-batch", "merge", "theory", "figure"} <= set(stages)
    assert set(stages) <= set(STAGES)
    commands = re.findall(r'"python -m (\S+)', code)
    assert set(commands) <= {"pglsolver.cli.job", "pglsolver.cli.paper"}
    assert not (rules.parent / "scripts").exists()
