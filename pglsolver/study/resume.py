"""Finished points are kept, not recomputed, whenever their batch runs again.

Snakemake deletes every output of a job before it (re)runs it, so a batch job killed after
some of its points were written, or a batch that runs again because it gained a point (a new
grid value, another ``resources.batch_size``) or because one of its points is stale, would
otherwise solve them all again. Each point a batch finishes is hard-linked as
``runs/<point>/.solved.<key>.nc`` (:func:`keep`), ``key`` the hash of the point's provenance
record (:func:`pglsolver.study.provenance.point_record`: every setting that changes the
fields, the point's coordinates, ``numerics_version``; not FFTW threads or planning); a rerun
links that file back as ``state.nc`` (:func:`reuse`: the same file, inode and bytes, nothing
recomputed) after checking that what the file records is that record (a swapped or stale file
is never linked back). A link costs no disk space while ``state.nc`` is the same file; the
kept copy of older settings is removed once the point is solved again. Failure records are
not kept (a rerun retries them); ``not_applicable`` records are (solving again gives the same).
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pglsolver.io import Status

log = logging.getLogger(__name__)

_PREFIX = ".solved."


def solved_path(out: str | os.PathLike, params: Mapping[str, Any]) -> Path:
    """``.solved.<key>.nc`` next to ``out``: the kept copy of a solve with these parameters."""
    from pglsolver.study.provenance import params_record, record_key

    out = Path(out)
    return out.with_name(f"{_PREFIX}{record_key(params_record(params))}{out.suffix}")


def _complete_solve(path: Path, params: Mapping[str, Any]) -> bool:
    """Whether ``path`` is a complete run file (or ``not_applicable`` record) of exactly
    ``params`` (:func:`pglsolver.study.provenance.audit_state`)."""
    from pglsolver.study.provenance import audit_state, params_record

    if not path.is_file():
        return False
    a = audit_state(path, params_record(params))
    if a.reason is not None:
        log.info("not reused: %s %s", path, a.reason)
        return False
    if a.kind == "run":
        return True
    from pglsolver.io import read_status

    return read_status(path)["status"] == Status.NOT_APPLICABLE


def reuse(out: str | os.PathLike, params: Mapping[str, Any]) -> bool:
    """Link the kept solve of ``params`` back as ``out``; False when there is none."""
    kept = solved_path(out, params)
    if not kept.is_file() or not _complete_solve(kept, params):
        return False
    _link_back(kept, Path(out))
    log.info("reused the finished solve %s (not recomputed)", kept)
    return True


def _link_back(kept: Path, out: Path) -> None:
    """``out`` becomes a hard link of the kept copy ``kept`` (whatever ``out`` was)."""
    if out.exists():
        if out.samefile(kept):
            return
        out.unlink()
    os.link(kept, out)


def keep(out: str | os.PathLike, params: Mapping[str, Any]) -> bool:
    """Hard-link a finished solve ``out`` of ``params`` as its kept copy (kept copies of
    other parameters removed); False when ``out`` is not such a solve."""
    out = Path(out)
    kept = solved_path(out, params)
    for old in out.parent.glob(f"{_PREFIX}*{out.suffix}"):
        if old != kept:
            with contextlib.suppress(OSError):  # gone, or a read-only study: nothing kept
                old.unlink()
    if not _complete_solve(out, params):
        return False
    if kept.exists() and kept.samefile(out):
        return True
    try:
        kept.unlink(missing_ok=True)
        os.link(out, kept)
    except OSError as exc:  # a file system without hard links: no resume, no harm
        log.debug("cannot keep %s: %s", out, exc)
        return False
    return True


def release(out: str | os.PathLike) -> None:
    """Remove every kept copy next to ``out`` (the point is solved again from scratch)."""
    out = Path(out)
    for old in out.parent.glob(f"{_PREFIX}*{out.suffix}"):
        with contextlib.suppress(FileNotFoundError):
            old.unlink()


_LABEL_PREFIX = ".labelled."


def labelled_path(
    out: str | os.PathLike, params: Mapping[str, Any], settings: Mapping[str, Any]
) -> Path:
    """``.labelled.<key>.nc`` next to the label file ``out``: the kept label of the solve of
    ``params`` decided with the classifier ``settings`` (all of them, defaults included) and
    this :data:`~pglsolver.analysis.settings.CLASSIFIER_VERSION`."""
    import hashlib
    import json

    from pglsolver.analysis.settings import CLASSIFIER_VERSION
    from pglsolver.study.provenance import params_record, record_key

    text = json.dumps(dict(settings), sort_keys=True) + f"|{CLASSIFIER_VERSION}"
    which = hashlib.sha1(text.encode()).hexdigest()[:8]
    out = Path(out)
    return out.with_name(f"{_LABEL_PREFIX}{record_key(params_record(params))}.{which}{out.suffix}")


def _label_of(path: Path, settings: Mapping[str, Any]) -> bool:
    """Whether ``path`` is a readable label file decided with ``settings`` and this classifier."""
    import json

    from pglsolver.analysis.settings import CLASSIFIER_VERSION
    from pglsolver.io import read_header
    from pglsolver.study.provenance import audit_label

    if not path.is_file() or audit_label(path) is not None:
        return False
    _, attrs, _ = read_header(path)
    try:
        same = json.loads(str(attrs.get("classifier_settings", "null"))) == dict(settings)
    except ValueError:
        return False
    return same and str(attrs.get("classifier_version")) == CLASSIFIER_VERSION


def reuse_label(
    out: str | os.PathLike, params: Mapping[str, Any], settings: Mapping[str, Any]
) -> bool:
    """Link the kept label of the solve of ``params`` with ``settings`` back as ``out``;
    False when there is none (the point is classified again)."""
    kept = labelled_path(out, params, settings)
    if not _label_of(kept, settings):
        return False
    _link_back(kept, Path(out))
    log.info("reused the finished label %s (not classified again)", kept)
    return True


def keep_label(
    out: str | os.PathLike, params: Mapping[str, Any], settings: Mapping[str, Any]
) -> bool:
    """Hard-link a finished label file ``out`` as its kept copy (kept labels of other solves
    or settings removed); False when it cannot be kept."""
    out = Path(out)
    kept = labelled_path(out, params, settings)
    for old in out.parent.glob(f"{_LABEL_PREFIX}*{out.suffix}"):
        if old != kept:
            with contextlib.suppress(OSError):
                old.unlink()
    if not _label_of(out, settings):
        return False
    if kept.exists() and kept.samefile(out):
        return True
    try:
        kept.unlink(missing_ok=True)
        os.link(out, kept)
    except OSError as exc:
        log.debug("cannot keep %s: %s", out, exc)
        return False
    return True
