"""The cluster jobs that a killed Snakemake left in the queue, cancelled before a retry.

Snakemake cancels its cluster jobs when it is interrupted (Ctrl-C, SIGTERM), not when it is
killed (SIGKILL, a login node lost): its SLURM jobs stay queued or running and would write into
the study while ``pgl retry`` runs it again, two writers of the same points. The SLURM executor
(snakemake-executor-plugin-slurm) names every job of a run after the run's ID and logs it as
``SLURM run ID: <id>``; the study's claim (:mod:`pglsolver.study.owner`) names the run's log
files. :func:`cancel_leftover_jobs` reads the IDs from the logs of a dead claim, cancels the
user's jobs of those names that ``squeue`` still lists, and waits until it lists none: what the
killed Snakemake would have done on Ctrl-C. No finished point is lost: its solve is kept
(:mod:`pglsolver.study.resume`), even where the cancelled job removes its outputs.
"""

from __future__ import annotations

import contextlib
import getpass
import os
import re
import shutil
import subprocess
import time
from collections.abc import Iterable
from pathlib import Path

from pglsolver.errors import PglError

_RUN_ID = re.compile(r"^SLURM run ID: (\S+)$", re.M)


def run_ids(logs: Iterable[str | os.PathLike]) -> list[str]:
    """The SLURM run IDs that Snakemake's log files name (none for a local run)."""
    ids: dict[str, None] = {}
    for log in logs:
        with contextlib.suppress(OSError):
            ids.update(dict.fromkeys(_RUN_ID.findall(Path(log).read_text(errors="replace"))))
    return list(ids)


def queued(ids: list[str]) -> dict[str, str]:
    """Job id -> state (PENDING, RUNNING, COMPLETING, ...) of this user's jobs that ``squeue``
    lists under the run IDs ``ids``."""
    if not ids:
        return {}
    cmd = ["squeue", "-h", "-u", getpass.getuser(), "--name", ",".join(ids), "-o", "%i|%T"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
    if proc.returncode:
        raise PglError(f"`{' '.join(cmd)}` failed: {proc.stderr.strip()}")
    return dict(line.split("|", 1) for line in proc.stdout.split() if "|" in line)


def cancel_leftover_jobs(
    study: str | os.PathLike, *, dry_run: bool = False, wait_s: float = 300.0
) -> dict[str, str]:
    """Cancel the SLURM jobs that the killed run of ``study`` left queued or running and wait
    until they are gone; job id -> the state they had (empty: none). ``dry_run``: only list
    them. :class:`PglError` when SLURM cannot be asked, or jobs still run after ``wait_s``."""
    from pglsolver.study.owner import CLAIM, dead_claim

    ids = run_ids((dead_claim(study) or {}).get("logs", []))
    if not ids:
        return {}
    if shutil.which("squeue") is None:
        raise PglError(
            f"the interrupted run of {study} submitted SLURM jobs (run ID {', '.join(ids)}) "
            "and squeue is not found here: run pgl retry where SLURM's commands are, or "
            f"cancel them (scancel --name {ids[0]}) and remove {Path(study) / CLAIM}"
        )
    jobs = queued(ids)
    if not jobs or dry_run:
        return jobs
    subprocess.run(["scancel", *jobs], capture_output=True, text=True, timeout=60, check=False)
    deadline = time.monotonic() + wait_s
    while (left := queued(ids)) and time.monotonic() < deadline:
        time.sleep(1.0)
    if left:
        raise PglError(
            f"SLURM jobs {', '.join(left)} of the interrupted run of {study} were cancelled "
            f"and are still ending after {wait_s:.0f} s; run pgl retry again once squeue no "
            "longer lists them"
        )
    return jobs
