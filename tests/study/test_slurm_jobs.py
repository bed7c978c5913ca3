"""The SLURM jobs of a killed run are found from its claim and log (pglsolver.study.
slurm_jobs); the cluster itself is in tests/cluster/test_slurm.py."""

from __future__ import annotations

import json
import socket
import subprocess
import sys

import pytest

from pglsolver.errors import PglError
from pglsolver.study import owner
from pglsolver.study.slurm_jobs import cancel_leftover_jobs, failed_jobs, run_ids

RUN_ID = "564e2ab2-50fe-4fe4-b253-2235db6ce577"
RUN_LOG = f"""Building DAG of jobs...
SLURM run ID: {RUN_ID}
Job 3 has been submitted with SLURM jobid 12 (log: .snakemake/slurm_logs/rule_merge/12.log).
"""


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def _write_claim(study, logs, host=None):
    study.mkdir(parents=True, exist_ok=True)
    info = {
        "pid": _dead_pid(),
        "host": host or socket.gethostname(),
        "logs": [str(f) for f in logs],
    }
    (study / owner.CLAIM).write_text(json.dumps(info))


def test_run_ids_are_read_from_snakemake_logs(tmp_path):
    slurm, local = tmp_path / "a.snakemake.log", tmp_path / "b.snakemake.log"
    slurm.write_text(RUN_LOG + RUN_LOG)
    local.write_text("Building DAG of jobs...\nJob 3: solve\n")
    assert run_ids([slurm, local, tmp_path / "gone.log"]) == [RUN_ID]
    assert run_ids([local]) == []


def test_the_claim_of_a_dead_run_names_its_logs(tmp_path):
    log = tmp_path / "run.log"
    _write_claim(tmp_path / "study", [log])
    assert owner.dead_claim(tmp_path / "study")["logs"] == [str(log)]
    _write_claim(tmp_path / "other", [log], host="not-" + socket.gethostname())
    assert owner.dead_claim(tmp_path / "other") is None  # another host's: holder() refuses it
    assert owner.dead_claim(tmp_path / "none") is None


def test_a_local_run_leaves_nothing_to_cancel(tmp_path, monkeypatch):
    log = tmp_path / "run.log"
    log.write_text("Building DAG of jobs...\n")
    _write_claim(tmp_path / "study", [log])
    monkeypatch.setenv("PATH", str(tmp_path))  # no squeue: not asked
    assert cancel_leftover_jobs(tmp_path / "study") == {}


def test_slurm_jobs_that_cannot_be_checked_stop_the_retry(tmp_path, monkeypatch):
    log = tmp_path / "run.log"
    log.write_text(RUN_LOG)
    _write_claim(tmp_path / "study", [log])
    monkeypatch.setenv("PATH", str(tmp_path))  # no squeue here
    with pytest.raises(PglError, match=f"scancel --name {RUN_ID}"):
        cancel_leftover_jobs(tmp_path / "study")


def test_failed_jobs_of_a_local_run_or_without_sacct_are_none(tmp_path, monkeypatch):
    local, slurm = tmp_path / "local.log", tmp_path / "slurm.log"
    local.write_text("Job 3 has been submitted with SLURM jobid 12 (log: x)\n")  # no run ID
    slurm.write_text(RUN_LOG)
    assert failed_jobs([local]) == []
    monkeypatch.setenv("PATH", str(tmp_path))  # no sacct: nothing known, nothing said
    assert failed_jobs([slurm]) == []
