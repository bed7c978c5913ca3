"""The in-process side of the workflow benchmarks: the same per-point work as the rules, in one
Python, started in a fresh interpreter (``<script> --loop DIR``) so both sides pay the imports."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import yaml


def solve_and_classify(c: dict, runs: Path) -> None:
    """solve_point + classify_point of every point of the validated config ``c`` under ``runs``."""
    from pglsolver.io import LABEL_FILE, STATE_FILE
    from pglsolver.study.config import grid, run_params
    from pglsolver.study.jobs import classify_point, solve_point
    from pglsolver.study.points import point_paths

    points = grid(c)
    for row, path in zip(points.to_dict("records"), point_paths(points), strict=True):
        solve_point(run_params(c, row), runs / path / STATE_FILE)
        classify_point(runs / path / STATE_FILE, runs / path / LABEL_FILE, c["classifier"])


def loop_seconds(script: str, workdir: Path, cfg: dict, args: Sequence[str] = ()) -> float:
    """Wall time of ``script --loop workdir [args]`` (its plain loop over ``cfg``) in a fresh
    Python."""
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "bench.yaml").write_text(yaml.safe_dump(cfg))
    out = subprocess.run([sys.executable, script, "--loop", str(workdir), *args],
                         capture_output=True, text=True)  # fmt: skip
    if out.returncode:
        raise RuntimeError(f"the plain loop in {workdir} failed:\n{out.stderr[-3000:]}")
    return float(out.stdout.strip().splitlines()[-1])


def run_loop_mode(workdir: str, plain_loop: Callable[[dict, Path], float]) -> int:
    """The ``--loop DIR`` mode of a benchmark: print the time of ``plain_loop`` on DIR."""
    d = Path(workdir)
    print(plain_loop(yaml.safe_load((d / "bench.yaml").read_text()), d))
    return 0
