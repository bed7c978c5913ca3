"""What a study's files were computed with, checked wherever a point is reused or merged.

Every state file carries its provenance: the run parameters (``spec_json``, or a failure
record's parameter attributes), ``numerics_version`` and its kind (its record:
:mod:`pglsolver.study.run_record`, re-exported here). :func:`point_record` is the
record of what a point's state file must hold for a config: **every** field of
:class:`~pglsolver.numerics.params.RunSpec` (model coefficients and the point's coordinates,
box, mesh, numerics, initial state), derived from the dataclasses, so that a key added to them
later is compared without a change here. Fields an older file does not record take their
RunSpec default on reading (:func:`file_record`) and that default is compared too (a file
without ``steady_tol`` was run without it). Only :data:`NOT_SETTINGS` (FFTW threads and
planning, the kernels' implementation: round-off at most) are left out.

:func:`audit_state` compares one state file with its record and says what is wrong (None:
nothing): unreadable, another kind of file (a label or a cube copied as ``state.nc``),
another ``numerics_version``, a differing setting or coordinate (swapped files), non-finite
fields. It is what the merge (:func:`check_states`), the batch's reuse of a kept solve
(:mod:`pglsolver.study.resume`), the workflow's plan (``workflow/rules/common.smk``: a stale
point is solved again, :func:`plan_rechecks`) and ``pgl retry`` (:func:`audit_study`:
quarantined, then solved again)
all call. :func:`unlisted_states` finds state files of points the config does not list;
:func:`check_version` compares a cube's ``numerics_version`` when it is opened.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import logging
import math
import os
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pglsolver import NUMERICS_VERSION
from pglsolver.errors import ParameterError, PglError, VersionError
from pglsolver.io import (
    DRIFT_FILE,
    FILE_KINDS,
    LABEL_FILE,
    RECORD_STATUSES,
    STATE_FILE,
    read_header,
)
from pglsolver.study.layout import AUDIT_CACHE as AUDIT_CACHE
from pglsolver.study.layout import RECHECK_FILE as RECHECK_FILE
from pglsolver.study.layout import StudyLayout
from pglsolver.study.layout import unlisted_states as unlisted_states
from pglsolver.study.points import AXES, point_paths

# What a state file was computed with (its record), re-exported: pglsolver.study.run_record.
from pglsolver.study.run_record import NOT_SETTINGS as NOT_SETTINGS
from pglsolver.study.run_record import differences as differences
from pglsolver.study.run_record import file_params
from pglsolver.study.run_record import file_record as file_record
from pglsolver.study.run_record import params_record as params_record
from pglsolver.study.run_record import point_record as point_record
from pglsolver.study.run_record import record_key as record_key
from pglsolver.study.run_record import spec_record as spec_record

log = logging.getLogger(__name__)

@dataclasses.dataclass(frozen=True)
class Audit:
    """What :func:`audit_state` found: the file's kind, what is wrong (None: nothing) and
    how (``version``, ``setting`` with the first differing ``key``, the file's value as
    stored and the expected one, or ``file``)."""

    kind: str
    reason: str | None = None
    how: str = "file"
    key: str | None = None
    have: Any = None
    want: Any = None


def audit_state(
    path: str | os.PathLike, want: Mapping[str, Any], *, data: bool = True
) -> Audit:
    """The :class:`Audit` of the state file ``path`` against the record ``want``: its
    reason is None when the file is a complete state of exactly that record. ``data``: also
    read the fields (non-finite values)."""
    try:
        kind, attrs, nc_data = read_header(path, data=("psi_re", "psi_im") if data else ())
    except PglError as exc:
        return Audit("unreadable", str(exc).removeprefix(f"{path}: "))
    if kind not in ("run", "failure"):
        return Audit(kind, f"is {FILE_KINDS[kind]}, not a state file")
    found = str(attrs.get("numerics_version", "none"))
    if found != str(NUMERICS_VERSION):
        why = f"was made with numerics_version {found}, this pglsolver has {NUMERICS_VERSION}"
        return Audit(kind, why, "version", "numerics_version", found, str(NUMERICS_VERSION))
    params = file_params(kind, attrs)
    if params is None:
        return Audit(kind, "records no run parameters (spec_json)")
    diff = differences(params_record(params), want)
    if diff:
        k, a, b = diff[0]
        stored = params.get(k, a)
        stored = stored.item() if hasattr(stored, "item") else stored
        b = _like(stored, b)
        more = f" (and {len(diff) - 1} more)" if len(diff) > 1 else ""
        why = f"was solved with {k}={stored!r}, the config gives {b!r}{more}"
        return Audit(kind, why, "setting", k, stored, b)
    if kind == "run" and str(attrs.get("status")) not in RECORD_STATUSES:
        for name, arr in nc_data.items():
            if not np.all(np.isfinite(arr)):
                return Audit(kind, f"{name} holds NaN or infinite values")
    return Audit(kind)


def _like(stored: Any, want: Any) -> Any:
    """The expected value of a record (numbers normalised to floats) written as the file's
    value is: an integer setting (N, seed) as an integer, not 32.0."""
    if isinstance(stored, int) and not isinstance(stored, bool) and isinstance(want, float) \
            and want.is_integer():  # fmt: skip
        return int(want)
    return want


def cube_records_config(cube: str | os.PathLike, config: Mapping[str, Any]) -> bool:
    """Whether the cube ``cube`` was merged from exactly ``config`` (its ``study_config``):
    then Snakemake alone does not merge again, and a point without its files stays so."""
    import yaml

    try:
        _, attrs, _ = read_header(cube)
    except PglError:
        return False
    return attrs.get("study_config") == yaml.safe_dump(dict(config), sort_keys=False)


def audit_label(
    path: str | os.PathLike,
    want: Mapping[str, Any] | None = None,
    state: str | os.PathLike | None = None,
    *,
    state_kind: str | None = None,
) -> str | None:
    """What is wrong with a label file (None: nothing): unreadable, another kind of file, or
    (``want``, the point's record) made from another state than the point's: a label records
    the run parameters and numerics_version of the state it was classified from (a copy of
    another point's label names another ω or γ). ``state``: the point's state file, whose
    kind (a solved run or a failure record) the label's must match; ``state_kind``: that
    kind where the caller has read it already (the file is not opened again)."""
    try:
        kind, attrs, _ = read_header(path)
    except PglError as exc:
        return str(exc).removeprefix(f"{path}: ")
    if kind != "label":
        return f"is {FILE_KINDS[kind]}, not a label file"
    record_label = str(attrs.get("status")) in RECORD_STATUSES  # a failure record's not_run
    if state is not None or state_kind is not None:
        if state_kind is None:
            try:
                state_kind = read_header(state)[0]
            except PglError:
                state_kind = None
        if state_kind in ("run", "failure") and record_label != (state_kind == "failure"):
            made = "a failure record" if record_label else "a solved run"
            return f"is the label of {made}, but the state file is {FILE_KINDS[state_kind]}"
    if want is None:
        return None
    params = file_params("run", attrs)  # the spec_json of the state it was made from
    if params is None:
        # a not_run label of an older pglsolver records no run: only its kind can be checked
        return None if record_label else "records no run parameters (spec_json)"
    found = str(attrs.get("numerics_version", "none"))
    if found != str(NUMERICS_VERSION):
        return (f"was classified from a state of numerics_version {found}, this pglsolver "
                f"has {NUMERICS_VERSION}")  # fmt: skip
    diff = differences(params_record(params), want)
    if diff:
        k, a, b = diff[0]
        stored = params.get(k, a)
        stored = stored.item() if hasattr(stored, "item") else stored
        return (f"was classified from a state solved with {k}={stored!r}, the config gives "
                f"{_like(stored, b)!r}")  # fmt: skip
    return None


def _label_key(state: Path, want: Mapping[str, Any]) -> str:
    """The audit cache's key of a point's label: its record and its state file's identity (a
    label found right is audited again once either changes)."""
    st = state.stat()
    return f"label|{record_key(want)}|{st.st_ino}|{st.st_mtime_ns}|{st.st_ctime_ns}"


def audit_file(path: str | os.PathLike, *kinds: str) -> str | None:
    """What is wrong with a study file that must be one of ``kinds`` (None: nothing)."""
    try:
        kind, _, _ = read_header(path)
    except PglError as exc:
        return str(exc).removeprefix(f"{path}: ")
    if kind in kinds:
        return None
    return f"is {FILE_KINDS[kind]}, expected {' or '.join(FILE_KINDS[k] for k in kinds)}"


@dataclasses.dataclass(frozen=True)
class Problem:
    """A file of a study that cannot be used as it is: where, what it should be, why."""

    path: Path
    role: str  # state, label, drift, cube, points, theory
    reason: str

    def __str__(self) -> str:
        return f"{self.path}: {self.reason}"


#: Which files of a study were audited right, by their stat signature (inode, size, mtime,
#: ctime: a rewrite, a truncation, a rename or an attribute edit changes it) and record: the
#: plan reads only the files that changed since (``<study>/.audit_cache.json``).


class AuditCache:
    """The files audited right before and now (:data:`AUDIT_CACHE`); never trusted for a file
    whose signature or expected record changed."""

    def __init__(self, study: str | os.PathLike | None) -> None:
        self.path = None if study is None else Path(study) / AUDIT_CACHE
        self.old: dict[str, list] = {}
        self.new: dict[str, list] = {}
        if self.path is not None:
            try:
                self.old = dict(json.loads(self.path.read_text()))
            except (OSError, ValueError, TypeError):
                self.old = {}

    @staticmethod
    def _sig(f: Path, key: str) -> list:
        st = f.stat()
        return [st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns, key]

    def check(self, f: Path, key: str, audit: Any) -> str | None:
        """``audit()`` of ``f`` (what is wrong, None: nothing) unless ``f`` was right as it is."""
        sig = self._sig(f, key)
        if self.old.get(str(f)) == sig:
            self.new[str(f)] = sig
            return None
        why = audit()
        if why is None:
            self.new[str(f)] = self._sig(f, key)
        return why

    def save(self) -> None:
        """Keep what was found right (a study that cannot be written keeps none)."""
        from pglsolver.io import write_text_atomic

        if self.path is None or self.new == self.old:
            return
        with contextlib.suppress(OSError):
            write_text_atomic(json.dumps(self.new), self.path)


def audit_points(
    config: Mapping[str, Any], points: pd.DataFrame, runs_dir: str | os.PathLike,
    *, data: bool = True, states: bool = True, cache: AuditCache | None = None,
) -> list[Problem]:  # fmt: skip
    """The state, label and drift files of ``points`` that are wrong (missing ones are not:
    Snakemake makes those). A state file that is wrong makes its label and drift stale too,
    but only the state file is listed (its rerun remakes them). ``states=False``: only the
    label and drift files (of points whose state is right)."""
    out = []
    runs_dir = Path(runs_dir)
    cache = cache or AuditCache(None)
    drift = bool(config["analysis"].get("drift"))
    for path, point in zip(point_paths(points), points.to_dict("records"), strict=True):
        d = runs_dir / path
        state = d / STATE_FILE
        if state.is_file():
            want = point_record(config, point)
            why = cache.check(state, record_key(want),
                              lambda: audit_state(state, want, data=data).reason)  # noqa: B023
            if why is not None:
                if states:
                    out.append(Problem(state, "state", why))
                continue
        label = d / LABEL_FILE
        if label.is_file() and state.is_file():
            why = cache.check(label, _label_key(state, want),
                              lambda: audit_label(label, want, state))  # noqa: B023
        elif label.is_file():  # no state: the label's kind alone
            why = audit_label(label)
        else:
            why = None
        if why is not None:
            out.append(Problem(label, "label", why))
        if drift and (d / DRIFT_FILE).is_file():
            why = audit_file(d / DRIFT_FILE, "netcdf")
            if why is not None:
                out.append(Problem(d / DRIFT_FILE, "drift", why))
    return out


def audit_study(
    config: Mapping[str, Any], *, data: bool = True, states: bool = True, keep: bool = True
) -> list[Problem]:
    """:func:`audit_points` of a study, and its cube, points file and theory files;
    ``keep``: keep what was found right in the audit cache (False: write nothing)."""
    from pglsolver.study.config import grid
    from pglsolver.study.schema import has_eq1_lines

    layout = StudyLayout.of(config)
    cache = AuditCache(layout.root)
    out = audit_points(config, grid(config), layout.runs, data=data, states=states,
                       cache=cache)  # fmt: skip
    if keep:
        cache.save()
    for path, kind in ((layout.cube, "cube"), (layout.points, "points")):
        if path.is_file() and (why := audit_file(path, kind)):
            out.append(Problem(path, kind, why))
    if has_eq1_lines(config["model"]["name"]):
        for f in layout.theory_files():
            why = audit_file(f, "theory")
            if why is None:
                why = _theory_mismatch(f, config)
            if why is not None:
                out.append(Problem(f, "theory", why))
    return out


def _theory_mismatch(path: Path, config: Mapping[str, Any]) -> str | None:
    """Whether a theory file holds the ω samples and b the config asks for."""
    from pglsolver.study.config import theory_omega

    try:
        _, attrs, data = read_header(path, data=("omega",))
    except PglError as exc:
        return str(exc)
    b = float(path.name.removeprefix("b~").removesuffix(".nc"))
    if not math.isclose(float(attrs.get("b", math.nan)), b):
        return f"holds the lines at b={attrs.get('b')!r}, its name says b={b}"
    omega = data.get("omega")
    want = theory_omega(config)
    if omega is None or omega.shape != want.shape or not np.allclose(omega, want):
        return "holds other omega samples than the config's theory.omega_points"
    return None


#: A point's recheck mark: the key in its solve's parameters, and the file the solve keeps it
#: in (``runs/<point>/.recheck``), so that the mark stays the same once the point is right.
RECHECK_KEY = "_recheck"


def plan_rechecks(
    config: Mapping[str, Any], points: pd.DataFrame, runs_dir: str | os.PathLike
) -> tuple[dict[int, str], list[Problem]]:
    """The recheck marks of ``points`` (by row), and the files found wrong; reads only.

    A point whose state file does not match its record (:func:`audit_state`: truncated,
    foreign, swapped, another numerics_version) or whose label file is bad gets a new mark
    (the time and the reason); Snakemake sees its batch's params change and runs it again. A
    point whose solve kept a mark (:data:`RECHECK_FILE`, written by
    :func:`pglsolver.study.jobs.solve_batch`) gets that mark again, so its batch's params stay
    what they were when it ran.
    """
    out: dict[int, str] = {}
    problems = []
    runs_dir = Path(runs_dir)
    cache = AuditCache(runs_dir.parent)
    for i, (path, point) in enumerate(
        zip(point_paths(points), points.to_dict("records"), strict=True)
    ):
        d = runs_dir / path
        state = d / STATE_FILE
        with contextlib.suppress(OSError):
            out[i] = (d / RECHECK_FILE).read_text()
        if not state.is_file():
            continue
        want = point_record(config, point)
        why = cache.check(state, record_key(want),
                          lambda: audit_state(state, want).reason)  # noqa: B023
        problem = None if why is None else Problem(state, "state", why)
        label = d / LABEL_FILE
        if problem is None and label.is_file() and (
            lwhy := cache.check(label, _label_key(state, want),
                                lambda: audit_label(label, want, state))  # noqa: B023
        ):
            problem = Problem(label, "label", lwhy)  # its point is made again, the solve linked
        if problem is not None:
            problems.append(problem)
            out[i] = f"{time.strftime('%Y-%m-%dT%H:%M:%S')} {problem.reason}"
    cache.save()
    return out, problems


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


def _cube_settings(attrs: Mapping[str, Any], want: Mapping[str, Any]) -> dict[str, Any]:
    """The settings a cube states, from one run file's attributes: the run parameters it
    records (not the point's axes, its start or the FFTW settings), and numerics_version."""
    skip = NOT_SETTINGS | set(AXES) | {"init"}
    out = {k: attrs[k] for k in want if k in attrs and k not in skip}
    out["numerics_version"] = attrs.get("numerics_version")
    return {k: (v.item() if hasattr(v, "item") else v) for k, v in out.items()}


def check_states(
    config: Mapping[str, Any],
    points: pd.DataFrame,
    runs_dir: str | os.PathLike,
    workers: int = 1,
) -> dict[str, Any]:
    """Audit every existing state and label file of ``points`` (:func:`audit_state`), in
    ``workers`` processes (:func:`pglsolver.parallel.map_chunks`); the common settings of the
    run files (empty: none yet).

    Refuses the merge on any problem: :class:`~pglsolver.errors.VersionError` when a file has
    another ``numerics_version``, :class:`~pglsolver.errors.ParameterError` naming the first
    differing key (``Nx=16: ...``) or the file otherwise; ``pgl retry`` solves such points again.
    """
    from pglsolver.parallel import map_chunks

    bad: dict[tuple, list] = {}
    settings: dict[str, Any] = {}
    retry = f"`pgl retry <config>` (study {config.get('study')}) solves them again"
    rows = []
    for path, point in zip(point_paths(points), points.to_dict("records"), strict=True):
        state = Path(runs_dir) / path / STATE_FILE
        if state.is_file():
            rows.append((state, point_record(config, point)))
    n_files = len(rows)
    for (state, want), (a, why) in zip(rows, map_chunks(_audit_files, rows, workers), strict=True):
        if a.reason is not None:
            group = (a.how, a.key, a.have, a.want) if a.how != "file" else ("file", a.reason)
            bad.setdefault(group, []).append((state, a))
            continue
        if why is not None:
            label = state.with_name(LABEL_FILE)
            bad.setdefault(("file", why), []).append((label, Audit("label", why)))
        if not settings and a.kind == "run":
            settings = _cube_settings(read_header(state)[1], want)
    if not bad:
        return settings
    versions = [k for k in bad if k[0] == "version"]
    group = versions[0] if versions else next(iter(bad))
    rows = bad[group]
    n, (example, a) = len(rows), rows[0]
    if a.how == "version":
        raise VersionError(
            f"{n} of {n_files} state files (e.g. {example}) {a.reason}: {retry} before merging"
        )
    if a.how == "setting":
        raise ParameterError(
            a.key, a.have, f"in {n} of {n_files} state files (e.g. {example}), but the config "
            f"gives {a.want!r}: those solves are stale; {retry} before merging",
        )  # fmt: skip
    raise PglError(f"{example}: {a.reason} ({n} such files); {retry} before merging")


def _audit_files(rows: list[tuple[Path, dict[str, Any]]]) -> list[tuple[Audit, str | None]]:
    """(:func:`audit_state`, :func:`audit_label` of the label beside it, None where it is
    right or absent) of each (state file, record) of :func:`check_states`; the label is not
    read where the state is wrong."""
    out = []
    for state, want in rows:
        a, why = audit_state(state, want), None
        label = state.with_name(LABEL_FILE)
        if a.reason is None and label.is_file():
            why = audit_label(label, want, state_kind=a.kind)
        out.append((a, why))
    return out


__all__ = [
    "NOT_SETTINGS",
    "RECHECK_FILE",
    "RECHECK_KEY",
    "Audit",
    "Problem",
    "audit_label",
    "audit_points",
    "audit_state",
    "audit_study",
    "check_states",
    "check_version",
    "differences",
    "file_record",
    "params_record",
    "plan_rechecks",
    "point_record",
    "record_key",
    "spec_record",
    "unlisted_states",
]
