"""Tiny copies of the shipped default and hysteresis studies for the documentation tests.

Each is the shipped config (its grid, sweep and init as shipped) on a 20 x 20 box with N = 16,
run to t = 1 without the steady or label stop: the grid values, axis ranges and file layout the
docs quote are the shipped ones, the solves take milliseconds. The points are solved in-process
through the workflow's job functions (as tests/cli/conftest.py does), not through Snakemake,
which would cost a Python start-up per job.
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]

#: What every doc study gets instead of its shipped mesh and numerics.
TINY = {
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.2, "t_end": 1.0, "steady_tol": None},
    "convergence": {"enabled": False},
    "theory": {"omega_points": 21, "line7_points": 2},
    "plot": {"dpi": 40},
    "resources": {},
}
#: shipped config -> its name in the doc study's config/ folder
STUDIES = {"config.yaml": "config.yaml", "hysteresis.yaml": "hysteresis.yaml"}


def tiny_config(shipped: Path) -> dict:
    """The shipped study config with :data:`TINY` in place of its mesh and numerics."""
    cfg = yaml.safe_load(shipped.read_text())
    cfg.update(TINY)
    return cfg


def solve_study(cfg_path: Path) -> None:
    """Solve, classify and merge every point of a study (cwd: the study's working directory);
    a hysteresis sweep in its chain order, up then down."""
    from pglsolver.io import LABEL_FILE, STATE_FILE
    from pglsolver.study.config import grid, load_config, solve_params, study_dir, theory_omega
    from pglsolver.study.jobs import classify_point, merge_study, solve_point, theory_file
    from pglsolver.study.points import SWEEP, point_path

    cfg = load_config(str(cfg_path))
    pts = grid(cfg)
    if cfg["hysteresis"]["enabled"]:
        axis = cfg["hysteresis"]["axis"]
        up = pts[pts[SWEEP] == "up"].sort_values(axis)
        down = pts[pts[SWEEP] == "down"].sort_values(axis, ascending=False)
        pts = pd.concat([up, down])
    for point in pts.to_dict("records"):
        d = study_dir(cfg) / "runs" / point_path(point)
        d.mkdir(parents=True)
        solve_point(solve_params(cfg, point), d / STATE_FILE)
        classify_point(d / STATE_FILE, d / LABEL_FILE)
    merge_study(cfg, study_dir(cfg) / "cube.nc", study_dir(cfg) / "points.nc")
    for b in sorted(set(pts["b"])):
        theory_file(theory_omega(cfg), b, study_dir(cfg) / "theory" / f"b~{b}.nc",
                    line7_points=cfg["theory"]["line7_points"])  # fmt: skip


@pytest.fixture(scope="session")
def doc_study(tmp_path_factory) -> Path:
    """A folder with ``config/config.yaml`` and ``config/hysteresis.yaml`` (tiny versions of
    the shipped ones) and their finished ``results/default`` and ``results/hysteresis``."""
    work = tmp_path_factory.mktemp("doc_study")
    (work / "config").mkdir()
    old = Path.cwd()
    os.chdir(work)
    try:
        for shipped, name in STUDIES.items():
            path = work / "config" / name
            path.write_text(yaml.safe_dump(tiny_config(ROOT / "config" / shipped)))
            solve_study(path)
    finally:
        os.chdir(old)
    return work


@pytest.fixture
def doc_dir(doc_study, tmp_path) -> Path:
    """A fresh working directory for one snippet: ``results`` and ``config`` link to the doc
    study, so a snippet reads the study and writes its own files here."""
    for name in ("results", "config"):
        (tmp_path / name).symlink_to(doc_study / name, target_is_directory=True)
    return tmp_path
