"""Helpers of the workflow tests: a tiny study, running Snakemake in a temporary directory."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
SNAKEFILE = ROOT / "Snakefile"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))

#: 2 x 2 points from flat initial states, N = 16, t_end = 5: seconds in all. At omega=1,
#: gamma=1.2 there is no flat state (s < 1), so that point's start does not exist: its solve
#: leaves a ``not_applicable`` record (InapplicableStart).
TINY: dict = {
    "study": "tiny",
    "grid": {"omega": [0.5, 1.0], "gamma": [1.2, 2.5], "init": ["flat"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 5.0, "steady_tol": None},
    "theory": {"omega_points": 21, "line7_points": 2},
    "plot": {"dpi": 60},
}
FAILING_POINT = {"omega": 1.0, "gamma": 1.2}


def write_config(path: Path, cfg: dict) -> Path:
    """Write a study config (YAML) and return its path."""
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def snakemake_cmd(workdir: Path, configfile: Path, *args: str) -> list[str]:
    """The command line of a Snakemake run of this repository's workflow in ``workdir``."""
    return [
        *(SNAKEMAKE, "-s", str(SNAKEFILE), "-d", str(workdir), "--configfile", str(configfile)),
        *("--cores", "2", "--keep-going", "--scheduler", "greedy", *args),
    ]


def run_snakemake(workdir: Path, configfile: Path, *args: str, check: bool = True):
    """Run Snakemake to the end; returns the CompletedProcess (stdout and stderr merged)."""
    proc = subprocess.run(
        snakemake_cmd(workdir, configfile, *args),
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=600,
        env={**os.environ, "PYTHONWARNINGS": "ignore"},
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"snakemake failed ({proc.returncode}):\n{proc.stdout[-4000:]}")
    return proc


def job_counts(output: str) -> dict[str, int]:
    """The 'Job stats' table of a Snakemake run: rule -> number of jobs (empty: none ran)."""
    counts: dict[str, int] = {}
    m = re.search(r"Job stats:\n(.*?)\n\s*total\s+\d+", output, re.S)
    if not m:
        return counts
    for line in m.group(1).splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit():
            counts[parts[0]] = int(parts[1])
    return counts


def stage_jobs(counts: dict[str, int], stage: str) -> int:
    """Jobs of a stage in :func:`job_counts`: its one rule ``<stage>`` (solve and classify at
    batch size 1, drift, merge, ...) or its batch rules ``<stage>_batch_<i>``."""
    return sum(n for r, n in counts.items() if r == stage or r.startswith(f"{stage}_batch_"))


def file_ids(paths) -> dict[str, tuple[int, int]]:
    """(inode, mtime_ns) of each file: unchanged means the file was not rewritten."""
    return {str(p): (p.stat().st_ino, p.stat().st_mtime_ns) for p in paths}


def file_hashes(paths) -> dict[str, str]:
    """The SHA-1 of each file's bytes: a state file solved again differs (its wall_time), one
    linked back from its kept copy does not (though Snakemake may give it a new mtime)."""
    import hashlib

    return {str(p): hashlib.sha1(p.read_bytes()).hexdigest() for p in paths}


@pytest.fixture(scope="session")
def tiny_study(tmp_path_factory) -> Path:
    """The tiny study run once to the end (cube and figures); tests copy it before changing it."""
    work = tmp_path_factory.mktemp("tiny_study")
    cfg = write_config(work / "tiny.yaml", TINY)
    run_snakemake(work, cfg)
    return work


@pytest.fixture
def tiny_copy(tiny_study, tmp_path) -> Path:
    """A private copy of the finished tiny study (times and Snakemake metadata preserved)."""
    dst = tmp_path / "study"
    shutil.copytree(tiny_study, dst, symlinks=True)
    return dst
