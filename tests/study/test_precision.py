"""``numerics.precision`` through a study: schema default, run parameters, state files, the
provenance check (a float32 solve is stale for a float64 config), and the kernels switch
``numerics.kernels``, on a tiny study made through the job functions."""

from __future__ import annotations

import copy
import os
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from pglsolver.errors import ParameterError
from pglsolver.io import STATE_FILE
from pglsolver.study.config import grid, load_config, run_params
from pglsolver.study.points import point_paths
from pglsolver.study.provenance import check_states, point_record
from tests.cli.conftest import build_study

#: 1 × 2 (omega, gamma), N = 16, t = 1, in float32 with the numpy kernels forced
TINY = {
    "study": "f32tiny",
    "grid": {"omega": [1.0], "gamma": [2.0, 2.5], "init": ["noise"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "split", "dt": 0.1, "t_end": 1.0, "steady_tol": None,
                 "precision": "float32", "kernels": "numpy"},
}  # fmt: skip


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    work = tmp_path_factory.mktemp("f32_study")
    build_study(work, TINY)
    return work


def _load(cfg: dict, work: Path) -> dict:
    (work / "other.yaml").write_text(__import__("yaml").safe_dump(cfg))
    old = Path.cwd()
    os.chdir(work)
    try:
        return load_config("other.yaml")
    finally:
        os.chdir(old)


def test_default_is_float64_and_auto(tmp_path):
    cfg = copy.deepcopy(TINY)
    del cfg["numerics"]["precision"], cfg["numerics"]["kernels"]
    loaded = _load(cfg, tmp_path)
    assert loaded["numerics"]["precision"] == "float64"
    assert loaded["numerics"]["kernels"] == "auto"
    point = grid(loaded).to_dict("records")[0]
    assert run_params(loaded, point)["precision"] == "float64"


def test_bad_precision_is_refused_naming_the_key(tmp_path):
    cfg = copy.deepcopy(TINY)
    cfg["numerics"]["precision"] = "float16"
    with pytest.raises(ParameterError, match=r"numerics\.precision"):
        _load(cfg, tmp_path)


def test_state_files_record_float32_and_numpy_kernels(study):
    states = sorted((study / "results/f32tiny/runs").rglob(STATE_FILE))
    assert len(states) == 2
    for path in states:
        with xr.open_dataset(path) as ds:
            assert ds.attrs["precision"] == "float32"
            assert ds.attrs["kernels"] == "numpy"
            assert ds.attrs["kernels_used"] == "numpy"
            assert ds.attrs["status"] == "ok"
            assert np.isfinite(ds["psi_re"].values).all()


def test_precision_identifies_the_solve(study):
    """The float32 state files match their own config, and are stale for a float64 one."""
    loaded = _load(TINY, study)
    pts = grid(loaded)
    assert point_record(loaded, pts.to_dict("records")[0])["precision"] == "float32"
    runs = study / "results/f32tiny/runs"
    assert check_states(loaded, pts, runs)["precision"] == "float32"
    cfg = copy.deepcopy(TINY)
    cfg["numerics"]["precision"] = "float64"
    other = _load(cfg, study)
    with pytest.raises(ParameterError, match=r"precision=.float32.: in 2 of 2 state files"):
        check_states(other, grid(other), runs)
    assert len(point_paths(pts)) == 2
