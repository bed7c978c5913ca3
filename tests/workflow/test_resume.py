"""A sweep killed with SIGKILL mid-way resumes without corrupt files or repeated solves."""

from __future__ import annotations

import os
import signal
import subprocess
import time

import xarray as xr

import pglsolver
from pglsolver.io import LABEL_FILE, STATE_FILE, STATUS_FLAGS

from .conftest import (
    TINY,
    file_hashes,
    job_counts,
    run_snakemake,
    snakemake_cmd,
    stage_jobs,
    write_config,
)

#: 8 points, each solve a little longer than the tiny study's.
SWEEP = {
    **TINY,
    "study": "sweep",
    "grid": {"omega": [0.5, 0.75, 1.0, 1.25], "gamma": [2.0, 2.5], "init": ["noise"],
             "seed": [1]},
    "mesh": {"L": 20.0, "N": 32},
    "numerics": {"stepper": "etdrk4", "dt": 0.1, "t_end": 30.0, "steady_tol": None},
}  # fmt: skip


def test_killed_sweep_resumes(tmp_path):
    cfg = write_config(tmp_path / "sweep.yaml", SWEEP)
    runs = tmp_path / "results" / "sweep" / "runs"
    with open(tmp_path / "first.log", "w") as log:
        proc = subprocess.Popen(snakemake_cmd(tmp_path, cfg), stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)  # fmt: skip
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and len(list(runs.glob(f"**/{LABEL_FILE}"))) < 2:
            time.sleep(0.05)
        # a label exists only once its point's solve has finished and been recorded
        finished = [p.with_name(STATE_FILE) for p in runs.glob(f"**/{LABEL_FILE}")]
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    assert 2 <= len(finished) < 8, "the sweep was not caught mid-way"
    assert not (tmp_path / "results" / "sweep" / "cube.nc").exists()
    before = file_hashes(finished)

    run_snakemake(tmp_path, cfg, "--unlock")
    proc = run_snakemake(tmp_path, cfg, "--rerun-incomplete")
    counts = job_counts(proc.stdout)
    # the last labelled point's job may have been killed before Snakemake recorded it: it runs
    # again and links its kept solve and label back
    assert stage_jobs(counts, "solve") <= 8 - len(finished) + 1
    assert file_hashes(finished) == before  # finished points were not recomputed
    states = sorted(runs.glob(f"**/{STATE_FILE}"))
    assert len(states) == 8
    for p in states:  # every file complete and readable
        with xr.open_dataset(p) as ds:
            assert ds.attrs["status"] in ("ok", "not_converged")
            assert ds["psi_re"].shape == (32, 32)
    assert not list(runs.rglob("*.tmp"))  # no half-written leftovers of the killed jobs
    with pglsolver.open_cube(tmp_path / "results" / "sweep" / "cube.nc") as ds:
        assert int((ds["status"] == STATUS_FLAGS["ok"]).sum()) == 8
    assert (tmp_path / "results" / "sweep" / "phase_diagram.png").stat().st_size > 1000
