"""The merge's point reader: a study point's state and label files to one record.

Each point's few attributes and scalars are read with netCDF4 directly
(:func:`~pglsolver.io.nc_read`, decoded as xarray decodes them: a few ms a point where two
xarray opens took ~20); its final fields are kept while the first :data:`FIELD_MEMORY_BYTES`
last, else the record names the state file to read them from again
(:mod:`pglsolver.cube.field_stream`). The cube is :mod:`pglsolver.cube.merge`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import netCDF4
import numpy as np
import pandas as pd

from pglsolver.analysis.patterns import NOT_RUN, pattern_code, registry_code
from pglsolver.errors import ParameterError, RunFileError
from pglsolver.io import (
    DRIFT_FILE,
    LABEL_FILE,
    RECORD_STATUSES,
    STATE_FILE,
    STATUS_FLAGS,
    Status,
    nc_read,
    read_drift,
    run_status,
)
from pglsolver.numerics.params import INIT_KINDS
from pglsolver.study.points import DERIVED_AXES, parse_point_path, point_path, point_paths

# label-file variables that are not features (status covers "converged")
_NOT_FEATURES = ("pattern", "confidence", "converged")


def start_of(init: object) -> str:
    """The start a state file's ``init`` attribute records: an init kind as it is, a run
    file of a study point as ``continued:<point path>`` (:func:`~.points.point_path`), another
    file as ``continued:<path>``; empty when there is none."""
    if init is None:
        return ""
    init = str(init)
    if init in INIT_KINDS:
        return init
    try:
        return f"continued:{point_path(parse_point_path(Path(init).parent))}"
    except ParameterError:  # not a study point's file
        return f"continued:{init}"


#: The state-file attributes a cube takes (run_status, DERIVED_AXES values, init).
_STATE_ATTRS = ("status", "t_reached", "wall_time", "failure_reason", "init",
                *DERIVED_AXES.values())  # fmt: skip
#: Run settings the cube holds per point where they differ between points (numerics_rule).
RUN_NUMERICS = ("Lx", "Ly", "dt", "t_end")
#: The state-file attributes of the label-stability stop's coarsening measures the cube holds
#: (:mod:`pglsolver.analysis.convergence`): the largest projected change over its tolerance,
#: and every ``label_rate_<feature>``, read by this prefix.
CHANGE_RATIO = "label_change_ratio"
RATE_PREFIX = "label_rate_"
#: The final fields a cube holds, in this order.
FIELDS = ("psi_re", "psi_im")
#: Bytes of fields the merge keeps from its first read of the state files; the others it reads
#: again, a block at a time, while it writes (its memory stays bounded on any study).
FIELD_MEMORY_BYTES = 64 * 2**20


@dataclass
class _Seen:
    """What the merge takes from the first point that has it: each feature's attributes,
    the fields' grid (x, y values) and shape; and the bytes of fields it holds."""

    features: set[str] = field(default_factory=set)
    xy: tuple[np.ndarray, np.ndarray] | None = None
    shape: tuple[int, ...] | None = None
    field_bytes: int = 0
    #: the bytes of fields it may hold (default :data:`FIELD_MEMORY_BYTES`)
    budget: int = field(default_factory=lambda: FIELD_MEMORY_BYTES)


def read_fields(nc: netCDF4.Dataset, index: tuple, shape: tuple[int, ...]) -> np.ndarray:
    """``psi_re``, ``psi_im`` at ``index`` of an open file as a float32 (2, Ny, Nx) array."""
    psi = np.empty((2, *shape), dtype=np.float32)
    for i, name in enumerate(FIELDS):
        value = nc_read(nc[name], index, attrs=False)[0]
        if value.shape != shape:
            raise RunFileError(
                f"{nc.filepath()}: {name} has shape {value.shape}, the study's fields {shape}"
            )
        psi[i] = value  # float32, as the cube stores them
    return psi


def label_code(lab: netCDF4.Dataset, path: Path) -> int:
    """The int8 pattern code of an open label file, as the registry codes its class: copied
    through where the file's ``flag_values``/``flag_meanings`` agree with
    :data:`~pglsolver.analysis.patterns.PATTERN_FLAGS`, re-coded by class name where the file
    was written with another table; RunFileError naming the file otherwise."""
    var = lab["pattern"]
    code = int(nc_read(var, attrs=False)[0])
    attrs = {k: var.getncattr(k) for k in ("flag_values", "flag_meanings") if k in var.ncattrs()}
    try:
        return registry_code(code, attrs, str(path))
    except ValueError as e:
        raise RunFileError(str(e)) from None


def _read_point(
    state: Path, label: Path, fields: bool, seen: _Seen | None = None
) -> dict[str, Any]:
    """One point's record: status and times of its state file, class code
    (:func:`label_code`) and features of its label file, and (``fields``) its final psi as
    float32 (``psi``: the array while ``seen`` holds under :data:`FIELD_MEMORY_BYTES`, else the
    state file to read it from; the first point with fields also gives ``xy`` and ``shape``).
    ``feature_attrs`` holds the attributes of the features ``seen`` has not met yet (the cube
    takes the first ones)."""
    seen = _Seen() if seen is None else seen
    rec: dict[str, Any] = {
        **run_status({"status": Status.NOT_RUN.value}),
        "pattern": pattern_code(NOT_RUN),
        "confidence": np.nan,
        "features": {},
        "feature_attrs": {},
        "psi": None,
        "xy": None,
        "start": "",
        "stop_reason": "",
        "label_reason": "",
    }
    if not state.is_file():
        rec["failure_reason"] = (
            f"no {STATE_FILE}: not solved yet, or lost (a killed job); `pgl retry` solves it"
        )
        return rec
    with netCDF4.Dataset(state, "r") as nc:
        names = set(nc.ncattrs())
        attrs = {k: nc.getncattr(k) for k in _STATE_ATTRS if k in names}
        rec.update(run_status(attrs))
        rec["run"] = {n: float(attrs[n]) for n in DERIVED_AXES.values() if n in attrs}
        rec["start"] = start_of(attrs.get("init"))
        rec["stop_reason"] = str(nc.getncattr("stop_reason")) if "stop_reason" in names else ""
        rec["numerics"] = {k: float(nc.getncattr(k)) for k in RUN_NUMERICS if k in names}
        rec["change"] = {k: float(nc.getncattr(k)) for k in sorted(names)
                         if k == CHANGE_RATIO or k.startswith(RATE_PREFIX)}  # fmt: skip
        if fields and "psi_re" in nc.variables and rec["status"] not in RECORD_STATUSES:
            if seen.shape is None:
                seen.xy = tuple(nc_read(nc[n], attrs=False)[0] for n in ("x", "y"))
                seen.shape = nc["psi_re"].shape
                rec["xy"], rec["shape"] = seen.xy, seen.shape
            size = 2 * 4 * int(np.prod(seen.shape))
            if seen.field_bytes + size <= seen.budget:
                rec["psi"] = read_fields(nc, (), seen.shape)
                seen.field_bytes += size
            else:
                rec["psi"] = state
    if rec["status"] not in STATUS_FLAGS:
        rec["failure_reason"] = f"unknown status {rec['status']!r} in {state}"
        rec["status"] = Status.FAILED.value
    if rec["status"] not in RECORD_STATUSES and not label.is_file():
        rec["failure_reason"] = (
            f"no {LABEL_FILE}: not classified yet, or lost (a killed job, a quarantined file); "
            "`pgl retry` classifies it"
        )
    elif rec["status"] not in RECORD_STATUSES:  # a record's label: not_run
        with netCDF4.Dataset(label, "r") as lab:  # a label file has no coordinates
            rec["pattern"] = label_code(lab, label)
            rec["confidence"] = float(nc_read(lab["confidence"], attrs=False)[0])
            if "label_reason" in lab.ncattrs():
                rec["label_reason"] = str(lab.getncattr("label_reason"))
            for name, var in lab.variables.items():
                if name not in _NOT_FEATURES and var.ndim == 0:
                    new = name not in seen.features
                    value, var_attrs = nc_read(var, attrs=new)
                    rec["features"][name] = float(value)
                    if new:
                        rec["feature_attrs"][name] = var_attrs
                        seen.features.add(name)
    return rec


def read_points(
    points: pd.DataFrame,
    runs_dir: str | os.PathLike,
    *,
    fields: bool,
    drift: bool,
    workers: int = 1,
) -> list[dict[str, Any]]:
    """The record of every point of ``points`` from its files in ``runs_dir/<point>/``, read
    by ``workers`` processes (:func:`pglsolver.parallel.map_chunks`: the same records, each
    process holding at most its share of :data:`FIELD_MEMORY_BYTES` of fields)."""
    from pglsolver.parallel import map_chunks

    budget = FIELD_MEMORY_BYTES // max(1, int(workers))
    paths = list(point_paths(points))
    return map_chunks(_read_chunk, paths, workers, str(runs_dir), fields, drift, budget)


def _read_chunk(
    paths: list[str], runs_dir: str, fields: bool, drift: bool, budget: int
) -> list[dict[str, Any]]:
    """:func:`read_points` of the point folders ``paths``, in one process."""
    recs = []
    seen = _Seen(budget=budget)
    for path in paths:
        d = Path(runs_dir) / path
        recs.append(_read_point(d / STATE_FILE, d / LABEL_FILE, fields, seen))
        if drift:
            recs[-1]["drift"] = read_drift(d / DRIFT_FILE)
    return recs
