"""The merge's audit of label files against their state files: a solved run's label beside a
failure record is refused, whether the state's kind is read from its file or handed over by
the state audit that read it already (the merge opens each state file once for its audit)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from pglsolver import NUMERICS_VERSION
from pglsolver.errors import PglError
from pglsolver.io import LABEL_FILE, STATE_FILE, write_atomic
from pglsolver.records import failure_record
from pglsolver.study.config import grid, load_config, run_params, study_dir
from pglsolver.study.points import point_paths
from pglsolver.study.provenance import audit_label, check_states, point_record
from tests.cli.conftest import build_study

TINY = {
    "study": "audit_tiny",
    "grid": {"omega": [1.0], "gamma": [2.0, 2.5], "init": ["noise"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "split", "dt": 0.1, "t_end": 1.0, "steady_tol": None},
}  # fmt: skip


@pytest.fixture
def study(tmp_path) -> tuple[dict, Path, list]:
    build_study(tmp_path, TINY)
    old = Path.cwd()
    os.chdir(tmp_path)
    try:
        cfg = load_config("study.yaml")
        runs = (study_dir(cfg) / "runs").resolve()
    finally:
        os.chdir(old)
    pts = grid(cfg)
    return cfg, runs, list(zip(point_paths(pts), pts.to_dict("records"), strict=True))


def test_a_runs_label_beside_a_failure_record_is_refused_by_the_merge(study):
    cfg, runs, points = study
    path, point = points[0]
    state, label = runs / path / STATE_FILE, runs / path / LABEL_FILE
    want = point_record(cfg, point)
    assert audit_label(label, want, state) is None
    assert audit_label(label, want, state_kind="run") is None
    write_atomic(failure_record(run_params(cfg, point), RuntimeError("planted"), 0.1), state)
    why = "is the label of a solved run, but the state file is a failure record"
    assert audit_label(label, want, state).startswith(why)
    assert audit_label(label, want, state_kind="failure").startswith(why)
    with pytest.raises(PglError, match=f"{LABEL_FILE}: {why}"):
        check_states(cfg, grid(cfg), runs)


def test_the_merge_audit_passes_a_study_whose_labels_match(study):
    """Every label right: the settings come back, those of the state files."""
    cfg, runs, _ = study
    settings = check_states(cfg, grid(cfg), runs)
    assert (settings["Nx"], settings["dt"], settings["numerics_version"]) == (
        16, 0.1, str(NUMERICS_VERSION))  # fmt: skip
