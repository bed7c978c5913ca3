"""Failure paths of the workflow (issue 12): what a settings change reruns, a dropped
refinement fragment, one reading of a config, holes and retries, SIGKILL at random moments."""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

from pglsolver.errors import BlowUpError
from pglsolver.io import (
    LABEL_FILE,
    SOLVED_STATUSES,
    STATE_FILE,
    STATUS_FLAGS,
    failure_record,
    read_status,
    write_atomic,
)
from pglsolver.study.jobs import classify_point

from .conftest import (
    SNAKEFILE,
    TINY,
    file_ids,
    job_counts,
    run_snakemake,
    snakemake_cmd,
    stage_jobs,
    write_config,
)

SOLVED_FLAGS = [STATUS_FLAGS[s] for s in SOLVED_STATUSES]


def _runs(work: Path) -> Path:
    return work / "results" / "tiny" / "runs"


def _cube(work: Path) -> Path:
    return work / "results" / "tiny" / "cube.nc"


def pgl_retry(work: Path, cfg: Path, timeout: float = 300) -> subprocess.CompletedProcess:
    """The README's restart line, `pgl retry <config>`, in ``work``."""
    cmd = [sys.executable, "-m", "pglsolver.cli", "retry", str(cfg), "--cores", "2",
           "-s", str(SNAKEFILE), "--snakemake-args=--scheduler greedy --keep-going"]  # fmt: skip
    return subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout)  # fmt: skip


@pytest.mark.parametrize(
    "change",
    [
        {"numerics": {**TINY["numerics"], "t_end": 4.0}},
        {"mesh": {"L": 20.0, "N": 32}},
        {"numerics": {**TINY["numerics"], "stepper": "split"}},
        {"initial": {"noise": 0.02}},
    ],
    ids=["t_end", "N", "stepper", "init"],
)
def test_a_settings_change_reruns_every_solve_it_affects(tiny_copy, change):
    proc = run_snakemake(tiny_copy, write_config(tiny_copy / "c.yaml", {**TINY, **change}), "-n")
    assert stage_jobs(job_counts(proc.stdout), "solve") == 4  # every point uses the setting


def test_cube_never_states_settings_its_fields_lack(tiny_copy):
    cfg = {**TINY, "mesh": {"L": 20.0, "N": 32}, "classifier": {"min_periods": 2.0}}
    proc = run_snakemake(tiny_copy, write_config(tiny_copy / "n32.yaml", cfg))
    assert stage_jobs(job_counts(proc.stdout), "solve") == 4
    with xr.open_dataset(_cube(tiny_copy)) as ds:
        assert ds.attrs["N"] == 32
        assert ds.attrs["Nx"] == 32
        assert ds["psi_re"].shape[-2:] == (32, 32)


def test_a_range_without_num_is_refused_by_snakemake_as_by_pgl(tiny_copy):
    cfg = {**TINY, "grid": {**TINY["grid"], "omega": {"start": 0.5, "stop": 1.0}}}
    path = write_config(tiny_copy / "nonum.yaml", cfg)
    proc = run_snakemake(tiny_copy, path, "-n", check=False)
    assert proc.returncode != 0
    assert "grid.omega.num=None: is required" in proc.stdout
    pgl = subprocess.run([sys.executable, "-m", "pglsolver.cli", "merge", str(path)],
                         cwd=tiny_copy, capture_output=True, text=True)  # fmt: skip
    assert pgl.returncode == 2
    assert "grid.omega.num=None: is required" in pgl.stderr


def test_a_dropped_refinement_fragment_is_refused(tiny_copy):
    extra = {"omega": 0.5, "gamma": 2.0, "b": 4.0, "q": 0.0, "Phi": 0.0, "init": "flat",
             "seed": 1}  # fmt: skip
    refined = write_config(tiny_copy / "refined.yaml", {**TINY, "points": [extra]})
    run_snakemake(tiny_copy, refined)
    cube = file_ids([_cube(tiny_copy)])
    plain = write_config(tiny_copy / "plain.yaml", TINY)
    proc = run_snakemake(tiny_copy, plain, check=False)
    assert proc.returncode != 0
    assert "1 solved points" in proc.stdout
    assert job_counts(proc.stdout) == {}
    assert file_ids([_cube(tiny_copy)]) == cube
    dropping = write_config(tiny_copy / "drop.yaml", {**TINY, "cube": {"drop_points": True}})
    run_snakemake(tiny_copy, dropping)
    with xr.open_dataset(_cube(tiny_copy)) as ds:
        assert ds.sizes["gamma"] == 2  # dropped on purpose


def test_retry_fills_holes_and_retries_failed_points(tiny_copy):
    cfg = write_config(tiny_copy / "tiny.yaml", TINY)
    states = sorted(_runs(tiny_copy).glob(f"**/{STATE_FILE}"))
    inapplicable = [p for p in states if "omega~1.0/gamma~1.2" in str(p)]
    solved = [p for p in states if p not in inapplicable]
    failed, hole = solved[:1], solved[1]
    with xr.open_dataset(failed[0]) as ds:  # as a blow-up would leave it
        params = json.loads(ds.attrs["spec_json"])
    when = failed[0].stat().st_mtime_ns  # the record is as old as the solve that left it
    write_atomic(failure_record(params, BlowUpError("blew up (test)"), 0.0), failed[0])
    label = failed[0].with_name(LABEL_FILE)  # and its not_run label, as classify makes it
    classify_point(failed[0], label)
    os.utime(failed[0], ns=(when, when))
    os.utime(label, ns=(when + 1, when + 1))
    hole.unlink()
    others = [p for p in states if p not in failed and p != hole]  # incl. the not_applicable
    kept = file_ids(others)
    proc = run_snakemake(tiny_copy, cfg, "-n")  # Snakemake alone does nothing, but says so
    assert "Nothing to be done" in proc.stdout
    assert "pgl retry" in proc.stdout
    record = file_ids(failed)
    proc = pgl_retry(tiny_copy, cfg)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert "1 failed (retried), 1 without a state file" in proc.stdout, proc.stdout[-3000:]
    assert "1 not applicable" in proc.stdout, proc.stdout[-3000:]
    assert hole.is_file()
    assert file_ids(failed) != record
    assert file_ids(others) == kept  # finished points untouched
    with xr.open_dataset(_cube(tiny_copy)) as ds:
        assert int((ds["status"] == STATUS_FLAGS["not_run"]).sum()) == 0
    assert "Nothing to be done" in run_snakemake(tiny_copy, cfg, "-n").stdout


def _content_ids(paths) -> dict[str, tuple[int, str]]:
    return {str(p): (p.stat().st_ino, hashlib.sha256(p.read_bytes()).hexdigest()) for p in paths}


def _start(work: Path, cfg: Path, *args: str) -> subprocess.Popen:
    log = open(work / "killed.log", "a")  # noqa: SIM115 (closed with the process)
    return subprocess.Popen(snakemake_cmd(work, cfg, *args), stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)  # fmt: skip


def _kill_when(proc: subprocess.Popen, ready, deadline: float) -> bool:
    """SIGKILL the whole process group once ``ready()``; False if it ended first."""
    end = time.monotonic() + deadline
    while time.monotonic() < end and proc.poll() is None and not ready():
        time.sleep(0.01)
    alive = proc.poll() is None
    with contextlib.suppress(ProcessLookupError):  # it may have ended by itself
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    return alive


def test_sigkill_at_random_moments_then_one_restart(tmp_path):
    seed = int(os.environ.get("PGL_FAULT_SEED", time.time_ns() % 2**32))
    rng = random.Random(seed)
    cfg_d = {**TINY, "grid": {**TINY["grid"], "omega": [0.5, 0.75, 1.0]}}
    cfg = write_config(tmp_path / "tiny.yaml", cfg_d)
    runs, study = _runs(tmp_path), tmp_path / "results" / "tiny"
    # 1. a first run killed at a random moment
    t_kill = time.monotonic() + rng.uniform(2.0, 8.0)
    _kill_when(_start(tmp_path, cfg), lambda: time.monotonic() > t_kill, 60)
    # 2. the restart killed during the merge (its log appears when the merge job starts)
    run_snakemake(tmp_path, cfg, "--unlock")
    merge_log = study / "logs" / "merge.log"
    merge_log.unlink(missing_ok=True)
    t_extra = rng.uniform(0.0, 0.6)
    started: list[float] = []

    def in_merge() -> bool:
        if merge_log.exists() and not started:
            started.append(time.monotonic())
        return bool(started) and time.monotonic() > started[0] + t_extra

    _kill_when(_start(tmp_path, cfg, "--rerun-incomplete"), in_merge, 120)
    # 3. a forced rerun of every solve killed at a random moment
    run_snakemake(tmp_path, cfg, "--unlock")
    t_kill = time.monotonic() + rng.uniform(1.0, 6.0)
    _kill_when(_start(tmp_path, cfg, "--forcerun", "solve"), lambda: time.monotonic() > t_kill,
               60)  # fmt: skip
    # solved points finished and recorded (their label is as new as their state) must not be
    # rewritten (failure records are: `pgl retry` retries failed points)
    finished = [
        s
        for s in runs.glob(f"**/{STATE_FILE}")
        if s.with_name(LABEL_FILE).is_file()
        and read_status(s)["status"] != "failed"
        and s.with_name(LABEL_FILE).stat().st_mtime_ns >= s.stat().st_mtime_ns
    ]
    before = _content_ids(finished)
    # 4. the one restart the README gives
    proc = pgl_retry(tmp_path, cfg)
    (tmp_path / "retry.log").write_text(proc.stdout)
    msg = f"seed {seed}: {proc.stdout[-3000:]}"
    assert proc.returncode == 0, msg
    states = sorted(runs.glob(f"**/{STATE_FILE}"))
    assert len(states) == 6, msg
    assert all(s.with_name(LABEL_FILE).is_file() for s in states), msg
    after = _content_ids(finished)
    changed = [k for k in before if after[k] != before[k]]
    assert not changed, f"{changed} rewritten; {msg}"  # no rewrite of a finished point
    with xr.open_dataset(_cube(tmp_path)) as ds:
        status = ds["status"].squeeze()
        assert status.size == 6, msg
        assert int((status == STATUS_FLAGS["not_run"]).sum()) == 0, msg
        # gamma = 2.5 has a flat state everywhere (s > 1): solved; gamma = 1.2 may fail
        assert all(int(v) in SOLVED_FLAGS for v in status.sel(gamma=2.5).values), msg
    leftovers = [p for p in study.rglob("*") if p.name.endswith(".tmp")]
    assert leftovers == [], msg
    assert not (study / ".running.json").exists(), msg  # the run's claim, released
    for kept in study.rglob(".solved.*"):  # each kept solve is its point's state: no disk
        assert kept.samefile(kept.with_name(STATE_FILE)), msg
    assert "Nothing to be done" in run_snakemake(tmp_path, cfg, "-n").stdout, msg


def test_a_study_solving_its_new_points_does_not_send_the_user_to_retry(tiny_copy):
    """Issue 36:11: a grid value added (its points have no state file yet, the cube exists):
    this run solves them, and says nothing of `pgl retry`; a real hole still gets the hint."""
    more = {**TINY, "grid": {**TINY["grid"], "gamma": [1.2, 2.0, 2.5]}}
    proc = run_snakemake(tiny_copy, write_config(tiny_copy / "more.yaml", more), "-n")
    assert stage_jobs(job_counts(proc.stdout), "solve") == 2
    assert "pgl retry" not in proc.stdout, proc.stdout[-2000:]
    next(_runs(tiny_copy).glob(f"**/{STATE_FILE}")).unlink()
    proc = run_snakemake(tiny_copy, write_config(tiny_copy / "tiny.yaml", TINY), "-n")
    assert "Nothing to be done" in proc.stdout
    assert "`pgl retry <config>` solves them" in proc.stdout
