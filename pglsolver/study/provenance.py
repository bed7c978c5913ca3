"""What a study's files were computed with, checked before a merge states it.

A cube must never claim settings its fields were not computed with. :func:`check_states` reads
the header of every point's state file, compares its settings (mesh, box, numerics, model,
initial state, ``numerics_version``) with what the config asks for that point
(:func:`expected_settings`) and refuses the merge on any difference, naming the key, both
values and how many points differ; the settings it returns (read from the files) are the
ones the cube states. :func:`unlisted_states` finds state files in ``runs/`` of points the
config does not list (a refinement round's fragment left out): the merge refuses to drop them
silently (``cube.drop_points: true`` / ``pgl merge --drop-points`` drops them on purpose).
:func:`check_version` compares a cube's ``numerics_version`` when it is opened.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import netCDF4
import pandas as pd

from pglsolver import NUMERICS_VERSION
from pglsolver.errors import ParameterError, PglError, VersionError
from pglsolver.io import RECORD_STATUSES, STATE_FILE
from pglsolver.study.points import AXES, point_paths

log = logging.getLogger(__name__)

#: Keys never compared: they do not change a result (threads, FFTW planning) or are the point
#: itself (its axes) and the run's outcome.
_NOT_SETTINGS = frozenset({"threads", "planner", *AXES})


def _norm(v: Any) -> Any:
    """A value as comparable between YAML, JSON and netCDF attributes (ints/bools as floats)."""
    if isinstance(v, bool):
        return float(v)
    if isinstance(v, (int, float)):
        return float(v)
    return str(v)


def check_version(attrs: Mapping[str, Any], what: str, *, strict: bool = False) -> None:
    """Compare a file's ``numerics_version`` with this pglsolver's :data:`NUMERICS_VERSION`:
    a warning on a mismatch (``strict``: :class:`~pglsolver.errors.VersionError`)."""
    found = str(attrs.get("numerics_version", "none"))
    if found == str(NUMERICS_VERSION):
        return
    msg = (
        f"{what} was made with numerics_version {found}, this pglsolver has "
        f"{NUMERICS_VERSION}: its results may differ from a rerun (docs/workflow.md)"
    )
    if strict:
        raise VersionError(msg)
    log.warning(msg)


def expected_settings(config: Mapping[str, Any], point: Mapping[str, Any]) -> dict[str, Any]:
    """The settings a point's run file holds when it was solved with ``config``: the run
    parameters normalised through :class:`~pglsolver.numerics.params.RunSpec` (as the run
    file stores them: ``Lx, Nx, ...``), plus ``numerics_version``."""
    from pglsolver.numerics.params import RunSpec
    from pglsolver.study.config import run_params

    raw = run_params(config, point)
    try:
        d = RunSpec.from_dict(raw).to_dict()
    except PglError:  # its solve fails: the failure record holds the raw parameters
        d = raw
    out = {k: (v.item() if hasattr(v, "item") else v) for k, v in d.items()
           if k not in _NOT_SETTINGS}  # fmt: skip
    out["numerics_version"] = str(NUMERICS_VERSION)
    return out


def _differences(attrs: Mapping[str, Any], expected: Mapping[str, Any]) -> list[tuple]:
    """(key, value in the file, value expected) of every setting that differs."""
    out = []
    for k, want in expected.items():
        have = attrs.get(k)
        if hasattr(have, "item"):
            have = have.item()
        if k == "init" and str(have).endswith(".nc"):
            continue  # a chained (hysteresis) point starts from its predecessor's file
        if have is None and k != "numerics_version":
            continue  # a key the file does not record (a failure record of bad parameters)
        if have is None or _norm(have) != _norm(want):
            out.append((k, have, want))
    return out


def check_states(
    config: Mapping[str, Any], points: pd.DataFrame, runs_dir: str | os.PathLike
) -> dict[str, Any]:
    """Compare every existing state file of ``points`` with the config; the common settings.

    Raises :class:`~pglsolver.errors.VersionError` when a file has another
    ``numerics_version``, :class:`~pglsolver.errors.ParameterError` naming the first differing
    key (``Nx=16: ...``) otherwise. Returns the settings of the run files (empty: none yet).
    """
    bad: dict[str, list] = {}
    settings: dict[str, Any] = {}
    n_files = 0
    for path, point in zip(point_paths(points), points.to_dict("records"), strict=True):
        state = Path(runs_dir) / path / STATE_FILE
        if not state.is_file():
            continue
        n_files += 1
        with netCDF4.Dataset(state, "r") as nc:
            attrs = {k: nc.getncattr(k) for k in nc.ncattrs()}
        want = expected_settings(config, point)
        for key, have, exp in _differences(attrs, want):
            bad.setdefault(key, []).append((state, have, exp))
        if not settings and "spec_json" in attrs:  # a run file (not a failure record)
            settings = {k: attrs[k] for k in want if k in attrs and k != "init"}
    if "numerics_version" in bad:
        state, have, exp = bad["numerics_version"][0]
        raise VersionError(
            f"{len(bad['numerics_version'])} of {n_files} state files (e.g. {state}) were made "
            f"with numerics_version {have}, this pglsolver has {exp}: rerun their solves "
            "(snakemake reruns them) before merging"
        )
    if bad:
        key, rows = next(iter(bad.items()))
        state, have, exp = rows[0]
        raise ParameterError(
            key,
            have,
            f"in {len(rows)} of {n_files} state files (e.g. {state}), but the config gives "
            f"{exp!r}: those solves are stale; rerun them (snakemake reruns them) before merging",
        )
    return settings


def unlisted_states(points: pd.DataFrame, runs_dir: str | os.PathLike) -> list[Path]:
    """State files of solved points under ``runs_dir`` that ``points`` does not list."""
    runs_dir = Path(runs_dir)
    if not runs_dir.is_dir():
        return []
    listed = set(point_paths(points))
    out = []
    for state in sorted(runs_dir.rglob(STATE_FILE)):
        rel = state.parent.relative_to(runs_dir).as_posix()
        if rel in listed:
            continue
        try:
            with netCDF4.Dataset(state, "r") as nc:
                failed = "status" in nc.ncattrs() and nc.getncattr("status") in RECORD_STATUSES
        except OSError:
            failed = True  # unreadable: nothing to keep
        if not failed:
            out.append(state)
    return out
