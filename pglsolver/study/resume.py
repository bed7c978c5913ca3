"""Finished points of an interrupted batch are kept, not recomputed.

Snakemake deletes every output of a job before it (re)runs it, so a batch job killed after
some of its points were written would otherwise solve them all again. Each point the batch
finishes is hard-linked as ``runs/<point>/.solved.<key>.nc`` (:func:`keep`), ``key`` the hash
of the point's run parameters and ``numerics_version``; a rerun of the batch with the same
parameters links that file back as ``state.nc`` (:func:`reuse`: same file, same inode and
mtime, nothing recomputed); the batch removes its links once every point is written
(:func:`release`), so ``--forcerun`` of a finished batch does recompute. A link costs no disk
space while ``state.nc`` exists. Failure records are not kept (a rerun retries them).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pglsolver import NUMERICS_VERSION

log = logging.getLogger(__name__)

_PREFIX = ".solved."


def solved_path(out: str | os.PathLike, params: Mapping[str, Any]) -> Path:
    """``.solved.<key>.nc`` next to ``out``: the kept copy of a solve with these parameters."""
    text = json.dumps(dict(params), sort_keys=True, default=str) + f"|{NUMERICS_VERSION}"
    key = hashlib.sha1(text.encode()).hexdigest()[:16]
    out = Path(out)
    return out.with_name(f"{_PREFIX}{key}{out.suffix}")


def _complete_solve(path: Path) -> bool:
    """Whether ``path`` is a readable run file of a finished (not failed) solve, or the record
    of a point whose start does not exist (``not_applicable``: solving it again gives the same)."""
    import netCDF4

    try:
        with netCDF4.Dataset(path, "r") as nc:
            status = nc.getncattr("status")
            return status == "not_applicable" or ("psi_re" in nc.variables and status != "failed")
    except (OSError, RuntimeError, AttributeError):
        return False


def reuse(out: str | os.PathLike, params: Mapping[str, Any]) -> bool:
    """Link the kept solve of ``params`` back as ``out``; False when there is none."""
    kept, out = solved_path(out, params), Path(out)
    if not kept.is_file() or not _complete_solve(kept):
        return False
    if out.exists():
        if out.samefile(kept):
            return True
        out.unlink()
    os.link(kept, out)
    log.info("reused the finished solve %s (not recomputed)", kept)
    return True


def keep(out: str | os.PathLike, params: Mapping[str, Any]) -> None:
    """Hard-link a finished solve ``out`` as its kept copy (older kept copies removed)."""
    out = Path(out)
    kept = solved_path(out, params)
    for old in out.parent.glob(f"{_PREFIX}*{out.suffix}"):
        if old != kept:
            with contextlib.suppress(FileNotFoundError):
                old.unlink()
    if not _complete_solve(out):
        return
    with contextlib.suppress(FileExistsError):
        try:
            os.link(out, kept)
        except OSError as exc:  # a file system without hard links: no resume, no harm
            if not isinstance(exc, FileExistsError):
                log.debug("cannot keep %s: %s", out, exc)


def release(out: str | os.PathLike, params: Mapping[str, Any]) -> None:
    """Remove the kept copy of ``out`` (its batch is complete)."""
    with contextlib.suppress(FileNotFoundError):
        solved_path(out, params).unlink()
