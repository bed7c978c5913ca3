"""Cluster execution as far as a machine without SLURM allows (docs/cluster.md); the runs on a
real SLURM are tests/cluster/test_slurm.py.

- the resource model of pglsolver.study.resources;
- a dry run of the SLURM profile (snakemake-executor-plugin-slurm needs no sbatch for -n).
"""

from __future__ import annotations

import re

import pytest

from pglsolver.study.config import load_config
from pglsolver.study.resources import (
    COSTS,
    MIN_MEM_MB,
    MIN_RUNTIME_MIN,
    solve_resources,
    study_solve_resources,
)

from .conftest import ROOT, TINY, run_snakemake, write_config

PROFILES = ROOT / "workflow" / "profiles"
#: the data variables a rerun must reproduce bit for bit (not wall_time, not history)
DETERMINISTIC = ("pattern", "confidence", "status", "converged", "t_reached", "psi_re", "psi_im")


# --- resource model ---------------------------------------------------------------------------


@pytest.mark.parametrize("stepper", sorted(COSTS))
def test_resources_grow_with_mesh_and_time(stepper):
    small = solve_resources(64, 400.0, 0.1, stepper)
    assert small == {"runtime": MIN_RUNTIME_MIN, "mem_mb": MIN_MEM_MB}
    assert all(isinstance(v, int) for v in small.values())
    runtimes = [solve_resources(N, 4000.0, 0.05, stepper)["runtime"] for N in (128, 256, 512)]
    assert runtimes == sorted(runtimes)
    assert runtimes[0] < runtimes[-1]
    assert solve_resources(2048, 10.0, 0.1, stepper)["mem_mb"] > MIN_MEM_MB
    # twice the steps (t_end or 1/dt), about twice the time; a batch of k points, k times the steps
    one = solve_resources(512, 4000.0, 0.05, stepper)["runtime"]
    assert solve_resources(512, 8000.0, 0.05, stepper)["runtime"] == pytest.approx(
        2 * one, rel=0.05
    )
    assert solve_resources(512, 4000.0, 0.025, stepper)["runtime"] == pytest.approx(
        2 * one, rel=0.05
    )
    assert solve_resources(512, 4000.0, 0.05, stepper, points=4)["runtime"] == pytest.approx(
        4 * one, rel=0.05
    )


def test_resources_cover_the_measured_cost():
    """Without safety factors the model still covers the measurements of the module docstring
    (N = 512: etdrk4 71.8 ms and split 17.0 ms a step, 2.8-3.0 s start-up, 220/162 MB)."""
    for stepper, step_s, startup_s, peak_mb in (
        ("etdrk4", 0.0718, 2.8, 220),
        ("split", 0.017, 3.0, 162),
    ):
        r = solve_resources(512, 10_000 * 0.05, 0.05, stepper, time_safety=1.0, mem_safety=1.0)
        assert r["runtime"] * 60 >= 10_000 * step_s + startup_s
        assert max(r["mem_mb"], MIN_MEM_MB) >= peak_mb


def test_resources_refuse_bad_input():
    with pytest.raises(ValueError, match="stepper='rk4': unknown"):
        solve_resources(64, 10.0, 0.1, "rk4")
    with pytest.raises(ValueError, match="dt > 0"):
        solve_resources(64, 10.0, 0.0, "etdrk4")


def test_study_resources_read_the_config():
    cfg = load_config({**TINY, "mesh": {"L": 50.0, "N": 512}, "numerics": {"t_end": 5000.0}})
    num = cfg["numerics"]
    assert study_solve_resources(cfg) == solve_resources(512, 5000.0, num["dt"], num["stepper"])


# --- SLURM profile, dry run ---------------------------------------------------------------------


def _job_resources(output: str) -> dict[str, list[dict[str, str]]]:
    """rule -> the resources line of each job in a dry run's output, as dicts."""
    jobs: dict[str, list[dict[str, str]]] = {}
    for m in re.finditer(r"rule (\w+):\n(?:.*\n)*?\s*resources: (.*)", output):
        res = dict(kv.split("=", 1) for kv in m.group(2).split(", ") if "=" in kv)
        jobs.setdefault(m.group(1), []).append(res)
    return jobs


def test_slurm_profile_dry_run_shows_jobs_and_resources(tmp_path):
    """`snakemake -n --workflow-profile workflow/profiles/slurm`: the SLURM executor is chosen
    and every job is listed with its runtime and mem_mb; no sbatch is needed for a dry run."""
    cfg = write_config(tmp_path / "tiny.yaml", TINY)
    proc = run_snakemake(tmp_path, cfg, "-n", "--workflow-profile", str(PROFILES / "slurm"))
    out = proc.stdout
    assert f"workflow specific profile {PROFILES / 'slurm'}" in out
    assert "Group job points" in out  # the points' jobs bundled (group-components)
    jobs = _job_resources(out)
    n_points = len(TINY["grid"]["omega"]) * len(TINY["grid"]["gamma"])

    def stage(name):  # the jobs of a stage: its batch rules <name>_batch_<i> or its one rule
        return [r for k, v in jobs.items() if k == name or k.startswith(f"{name}_batch_")
                for r in v]  # fmt: skip

    solves = stage("solve")
    for name in ("solve", "theory", "merge", "phase_diagram", "gallery", "explorer"):
        assert stage(name), name
        for res in stage(name):
            assert int(res["runtime"]) >= 1, (name, res)
            assert int(res["mem_mb"]) >= 1, (name, res)
    assert len(solves) == n_points  # batch_size 1: one solve job per point
    solve_smk = (ROOT / "workflow" / "rules" / "solve.smk").read_text()
    if "solve_resources" in solve_smk:  # the rule takes its request from pglsolver.study.resources
        want = study_solve_resources(load_config(TINY))
        for res in solves:
            assert int(res["runtime"]) == want["runtime"]
            assert int(res["mem_mb"]) == want["mem_mb"]
    assert not (tmp_path / "results").exists()


def test_a_given_solve_runtime_is_each_batch_jobs_limit(tmp_path):
    """resources.solve.runtime and mem_mb are each solve job's request (the config schema:
    "wall-time limit of each solve job"), whatever the batch holds, not a per-point figure
    multiplied by the batch's size."""
    given = {"threads": 1, "mem_mb": 700, "runtime": 7}
    cfg = write_config(tmp_path / "tiny.yaml",
                       {**TINY, "resources": {"batch_size": 3, "solve": given}})  # fmt: skip
    jobs = _job_resources(run_snakemake(tmp_path, cfg, "-n").stdout)
    solves = [r for name, v in jobs.items() if name.startswith("solve_batch_") for r in v]
    assert len(solves) == 2  # 4 points in batches of about 3
    assert {(int(r["runtime"]), int(r["mem_mb"])) for r in solves} == {(7, 700)}
