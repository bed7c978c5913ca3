"""Who runs a study now: the Snakemake process that holds it, alive or gone.

Snakemake's lock (``.snakemake/locks``) says that *some* run holds the directory, not which
or whether it still lives: a killed run leaves it behind, and ``snakemake --unlock`` removes
it whoever holds it. The workflow claims the study when its jobs start (``onstart``:
:func:`claim` writes ``<study>/.running.json`` with the pid, host, start time, command line
and Snakemake's log files) and releases it when the run ends (:func:`release_claim`).
:func:`holder` tells ``pgl retry`` whether a live process holds the study: the claim's pid is
alive on this host, or (Linux) a Snakemake process runs in the same working directory (one that
has not reached its jobs yet, or a run of another study there: ``--unlock`` would unlock it
too); :func:`dead_claim` is the claim of a run that is gone (its cluster jobs may be left).
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import socket
import sys
import time
from pathlib import Path

CLAIM = ".running.json"


def claim(study: str | os.PathLike, logs: list[str] | None = None) -> Path:
    """Write the claim of this process on ``study`` (the workflow's ``onstart``); ``logs``:
    Snakemake's log files of the run (where a cluster executor names the run's jobs:
    :mod:`pglsolver.study.slurm_jobs`)."""
    from pglsolver.io import write_text_atomic

    path = Path(study) / CLAIM
    path.parent.mkdir(parents=True, exist_ok=True)
    info = {"pid": os.getpid(), "host": socket.gethostname(), "cwd": os.getcwd(),
            "started": time.strftime("%Y-%m-%d %H:%M:%S"), "argv": sys.argv,
            "logs": [str(Path(f).resolve()) for f in logs or []]}  # fmt: skip
    return write_text_atomic(json.dumps(info), path)


def release_claim(study: str | os.PathLike) -> None:
    """Remove the claim of this process (a claim of another process stays)."""
    path = Path(study) / CLAIM
    with contextlib.suppress(OSError, ValueError):
        if json.loads(path.read_text()).get("pid") == os.getpid():
            path.unlink()


def dead_claim(study: str | os.PathLike) -> dict | None:
    """The claim on ``study`` of a run on this host that is gone; None without a claim, or
    while its holder lives, or for a holder on another host (:func:`holder` names those)."""
    try:
        info = json.loads((Path(study) / CLAIM).read_text())
        pid, host = int(info["pid"]), info.get("host")
    except (OSError, ValueError, KeyError, TypeError):
        return None
    if host != socket.gethostname() or _alive(pid):
        return None
    return info


def _alive(pid: int) -> bool:
    """Whether ``pid`` runs (on Linux: and is a Snakemake, not a process that reused it)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        pass
    cmdline = Path(f"/proc/{pid}/cmdline")
    if cmdline.parent.is_dir():
        with contextlib.suppress(OSError):
            return b"snakemake" in cmdline.read_bytes()
    return True


def _snakemakes_in(workdir: Path) -> list[tuple[int, str]]:
    """(pid, command line) of the live Snakemake processes whose working directory is
    ``workdir`` (Linux /proc; elsewhere none are found). A cluster job's own Snakemake
    (``--mode remote``, seen here where this machine is a node) is not one: it holds nothing,
    its run does (the claim), and those a killed run left are cancelled by ``pgl retry``
    (:mod:`pglsolver.study.slurm_jobs`)."""
    out = []
    proc = Path("/proc")
    if not proc.is_dir():
        return out
    me = os.getpid()
    for d in proc.iterdir():
        if not d.name.isdigit() or int(d.name) == me:
            continue
        try:
            argv = (d / "cmdline").read_bytes().split(b"\0")
            cwd = Path(os.readlink(d / "cwd"))
        except OSError:
            continue
        words = [a.decode(errors="replace") for a in argv if a]
        if not any(Path(w).name == "snakemake" or w == "snakemake" for w in words[:3]):
            continue
        if any(pair == ("--mode", "remote") for pair in itertools.pairwise(words)):
            continue
        if cwd == workdir:
            out.append((int(d.name), " ".join(words)))
    return out


def holder(study: str | os.PathLike, workdir: str | os.PathLike = ".") -> str | None:
    """Who holds ``study`` now (a sentence), None when no live process does."""
    workdir = Path(workdir).resolve()
    path = Path(study) / CLAIM
    with contextlib.suppress(OSError, ValueError):
        info = json.loads(path.read_text())
        pid, host = int(info["pid"]), str(info.get("host"))
        cmd = " ".join(info.get("argv", []))
        if host != socket.gethostname():
            return f"a Snakemake on host {host} (pid {pid}, since {info.get('started')}: {cmd})"
        if _alive(pid):
            return f"Snakemake pid {pid} (since {info.get('started')}: {cmd})"
    found = _snakemakes_in(workdir)
    if found:
        pid, cmd = found[0]
        return f"Snakemake pid {pid} ({cmd})"
    return None
