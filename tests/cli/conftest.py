"""A tiny solved study (2 points, N = 16, t = 0.5) made once through the job functions."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml

#: The study of the CLI tests: two flat points, a second of solving in all.
BASE = {
    "study": "clitiny",
    "grid": {"omega": [0.5], "gamma": [2.0, 2.5], "init": ["flat"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 0.5, "steady_tol": None},
}


def build_study(work: Path, cfg: dict) -> dict[str, dict]:
    """Write ``cfg`` to ``work/study.yaml`` and solve, classify and merge every point there
    through the job functions (no Snakemake); each point's solve_point info by its path."""
    from pglsolver.study.config import grid, load_config, run_params, study_dir
    from pglsolver.study.jobs import classify_point, merge_study, solve_point
    from pglsolver.study.points import point_paths

    (work / "study.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    old = Path.cwd()
    os.chdir(work)
    try:
        loaded = load_config("study.yaml")
        pts = grid(loaded)
        infos = {}
        for path, point in zip(point_paths(pts), pts.to_dict("records"), strict=True):
            d = study_dir(loaded) / "runs" / path
            d.mkdir(parents=True)
            infos[path] = solve_point(run_params(loaded, point), d / "state.nc")
            classify_point(d / "state.nc", d / "label.nc")
        merge_study(loaded, study_dir(loaded) / "cube.nc", study_dir(loaded) / "points.nc")
    finally:
        os.chdir(old)
    return infos


@pytest.fixture(scope="session")
def solved_study(tmp_path_factory) -> Path:
    """The folder holding ``study.yaml`` and ``results/clitiny/{runs,cube.nc,points.nc}``."""
    work = tmp_path_factory.mktemp("cli_study")
    build_study(work, BASE)
    return work


def snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """(size, mtime_ns) of every file under ``folder``: unchanged means nothing was written."""
    return {str(p): (p.stat().st_size, p.stat().st_mtime_ns) for p in folder.rglob("*")
            if p.is_file()}  # fmt: skip
