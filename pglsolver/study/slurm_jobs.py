"""The SLURM jobs of a Snakemake run: those a killed run left are cancelled before a retry,
those that SLURM ended are named with their reason.

Snakemake cancels its cluster jobs when it is interrupted (Ctrl-C), not when it is killed
(SIGKILL, a login node lost): its SLURM jobs stay queued or running and would write into the
study while ``pgl retry`` runs it again, two writers of the same points. The SLURM executor
(snakemake-executor-plugin-slurm) names every job of a run after the run's ID and logs it as
``SLURM run ID: <id>``; the study's claim (:mod:`pglsolver.study.owner`) names the run's log
files. :func:`cancel_leftover_jobs` reads the IDs from the logs of a dead claim, cancels the
user's jobs of those names that ``squeue`` still lists, and waits until it lists none: what the
killed Snakemake would have done on Ctrl-C. No finished point is lost: its solve is kept
(:mod:`pglsolver.study.resume`), even where the cancelled job removes its outputs.

Snakemake reports a failed group job (the solve and classify jobs of a batch) without the
plugin's reason; :func:`failed_jobs` asks ``sacct`` which of a run's jobs SLURM ended and how
(``TIMEOUT``, ``OUT_OF_MEMORY``, ...), for the workflow's ``onerror`` to say.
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
_SUBMITTED = re.compile(r"has been submitted with SLURM jobid (\d+)")
#: what each state SLURM ends a job with asks of the user
_ADVICE = {
    "TIMEOUT": "it ran past its time limit: raise runtime",
    "OUT_OF_MEMORY": "it ran out of memory: raise mem_mb",
    "NODE_FAIL": "its node failed",
    "PREEMPTED": "it was preempted",
    "BOOT_FAIL": "its node did not boot",
    "DEADLINE": "it missed its deadline",
}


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


def failed_jobs(logs: Iterable[str | os.PathLike]) -> list[dict[str, str]]:
    """The jobs of the SLURM runs that ``logs`` name which SLURM ended other than COMPLETED or
    by a failing command: ``JobIDRaw``, ``State``, ``TimelimitRaw`` (minutes), ``Comment`` (the
    rules). Empty for a local run, or when ``sacct`` cannot tell."""
    ids: dict[str, None] = {}
    for log in logs:
        with contextlib.suppress(OSError):
            text = Path(log).read_text(errors="replace")
            if _RUN_ID.search(text):
                ids.update(dict.fromkeys(_SUBMITTED.findall(text)))
    if not ids or shutil.which("sacct") is None:
        return []
    fields = ["JobIDRaw", "State", "TimelimitRaw", "Comment"]
    cmd = ["sacct", "-X", "-P", "-n", "-j", ",".join(ids), "-o", ",".join(fields)]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=False)
    except subprocess.TimeoutExpired:
        return []
    rows = [dict(zip(fields, ln.split("|", 3), strict=True)) for ln in proc.stdout.splitlines()
            if ln.count("|") >= 3]  # fmt: skip
    return [r for r in rows if r["State"].split()[0] in _ADVICE]


def report_failed_jobs(logs: Iterable[str | os.PathLike]) -> list[str]:
    """Print (stderr) a line for each job of :func:`failed_jobs`: its id, rules, SLURM's state
    and what to do; the lines."""
    import sys

    lines = []
    for r in failed_jobs(logs):
        state = r["State"].split()[0]
        rules = r["Comment"].removeprefix("rule_") or "?"
        lines.append(
            f"pglsolver: SLURM job {r['JobIDRaw']} ({rules}) ended {state}, limit "
            f"{r['TimelimitRaw']} min: {_ADVICE[state]} (resources in the study config or "
            "--set-resources) and run `pgl retry <config>` (docs/cluster.md)"
        )
    for line in lines:
        print(line, file=sys.stderr)
    return lines
