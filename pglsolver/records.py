"""The per-point files of a study besides the run file: status, failure record, label, drift.

A study's point ``runs/<point>/`` holds the state file (the run file, or the
:func:`failure_record` of a failed or not applicable solve; :func:`run_status` /
:func:`read_status` read its status), the label file (the classifier's, or
:func:`not_run_label`) and the drift file (:func:`drift_record`, :func:`read_drift`). Part of
:mod:`pglsolver.io` (which re-exports every name here).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pglsolver import NUMERICS_VERSION, __version__
from pglsolver._lazy import lazy_import
from pglsolver.cf import CONVENTIONS, clean_attrs, history_line
from pglsolver.status import RECORD_STATUSES, Status

xr = lazy_import("xarray")  # imported on first use: runs step before it loads


def run_status(attrs: Mapping[str, Any]) -> dict[str, Any]:
    """``status``, ``t_reached``, ``wall_time``, ``failure_reason`` of a run file's attributes
    (a run file without ``status`` is ``ok``)."""
    return {
        "status": str(attrs.get("status", Status.OK.value)),
        "t_reached": float(attrs.get("t_reached", np.nan)),
        "wall_time": float(attrs.get("wall_time", np.nan)),
        "failure_reason": str(attrs.get("failure_reason", "")),
    }


def read_status(path: str | os.PathLike) -> dict[str, Any]:
    """:func:`run_status` of a state file (or failure record) without loading its fields."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return run_status(ds.attrs)


def failure_record(
    params: Mapping[str, Any], exc: BaseException, wall_time: float, status: str = Status.FAILED
) -> xr.Dataset:
    """The small file a solve that made no state leaves in its place: no fields, the reason.

    ``status``: ``failed``, or ``not_applicable`` (:class:`~pglsolver.errors.InapplicableStart`:
    the point's initial state does not exist there).
    """
    if status not in RECORD_STATUSES:
        raise ValueError(f"status={status!r}: a failure record is one of {RECORD_STATUSES}")
    status = Status(status).value
    title = (
        "pglsolver failure record (the solve of this point failed)"
        if status == Status.FAILED
        else "pglsolver record of a point not solved: its initial state does not exist there"
    )
    ds = xr.Dataset()
    ds.attrs = clean_attrs(
        {
            "Conventions": CONVENTIONS,
            "title": title,
            **dict(params),
            "status": status,
            "failure_type": type(exc).__name__,
            "failure_reason": str(exc),
            "t_reached": float("nan"),
            "wall_time": wall_time,
            "numerics_version": NUMERICS_VERSION,
            "pglsolver_version": __version__,
            "history": history_line(f"pglsolver.study.jobs.solve_point ({status})"),
        }
    )
    return ds


#: Encoding of a label file: the int8 flag has no _FillValue (not_run is explicit).
LABEL_ENCODING: dict[str, dict[str, Any]] = {"pattern": {"_FillValue": None}}


def not_run_label(
    reason: str,
    code: int,
    pattern_attrs: Mapping[str, Any],
    status: str = Status.FAILED,
    params: Mapping[str, Any] | None = None,
) -> xr.Dataset:
    """Label file of a point without a successful solve: pattern flag ``code`` (``not_run``,
    attributes ``pattern_attrs`` of :mod:`pglsolver.analysis.patterns`), NaN confidence.
    ``params``: the failure record's run parameters, kept as ``spec_json`` (with this
    ``numerics_version``), as a classified label keeps its run's, so that the label can be
    told from another point's (:func:`pglsolver.study.provenance.audit_label`)."""
    import json

    ds = xr.Dataset(
        {
            "pattern": xr.DataArray(np.int8(code), attrs=dict(pattern_attrs)),
            "confidence": xr.DataArray(
                np.float64(np.nan), attrs={"long_name": "classifier confidence", "units": "1"}
            ),
        }
    )
    ds.attrs = clean_attrs(
        {
            "Conventions": CONVENTIONS,
            "title": "pglsolver pattern label (not classified: no successful solve)",
            "status": Status(status).value,
            "failure_reason": reason,
            **({} if params is None else {
                "spec_json": json.dumps({k: np.asarray(v).tolist() for k, v in params.items()},
                                        sort_keys=True, default=str),
                "numerics_version": NUMERICS_VERSION}),
            "pglsolver_version": __version__,
            "history": history_line("pglsolver.study.jobs.classify_point"),
        }
    )
    return ds


DRIFT_ATTRS: dict[str, dict[str, str]] = {
    "v": {
        "long_name": "velocity along +x of the interface rising from -sqrt(s-1) to +sqrt(s-1)",
        "units": "1",
    },
    "v_stderr": {
        "long_name": "least-squares standard error of the interface velocity v",
        "units": "1",
    },
}


def drift_record(v: float, v_stderr: float, reason: str) -> xr.Dataset:
    """The drift file of a run: scalars ``v``, ``v_stderr`` (NaN and ``drift_reason`` when
    the run gives no velocity)."""
    ds = xr.Dataset(
        {name: xr.DataArray(np.float64(x), attrs=DRIFT_ATTRS[name])
         for name, x in (("v", v), ("v_stderr", v_stderr))}
    )  # fmt: skip
    ds.attrs = clean_attrs(
        {
            "Conventions": CONVENTIONS,
            "title": "pglsolver interface drift velocity of one run",
            "drift_reason": reason,
            "pglsolver_version": __version__,
            "history": history_line("pglsolver.study.jobs.drift_point"),
        }
    )
    return ds


def read_drift(path: str | os.PathLike) -> tuple[float, float, str]:
    """``(v, v_stderr, drift_reason)`` of a drift file; NaN and the reason when it is absent."""
    path = Path(path)
    if not path.is_file():
        return np.nan, np.nan, "not measured (no drift file)"
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return (
            float(ds["v"].values),
            float(ds["v_stderr"].values),
            str(ds.attrs.get("drift_reason", "")),
        )
