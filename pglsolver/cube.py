"""The result cube: merge of a study's point files, lazy opening, selection and queries.

A cube has dims ``omega, gamma, b, q, Phi, init, seed`` (plus ``y, x`` for the final fields) and
holds, per point: ``pattern`` (int8 CF flag, :mod:`pglsolver.patterns`), ``confidence``, one
variable per classifier feature, ``status`` (int8 CF flag :data:`STATUS_FLAGS`),
``failure_reason``, ``t_reached``, ``wall_time`` and optionally ``psi_re``, ``psi_im``.
Every grid point is present: points without a state file are ``not_run``, failed solves are
``failed`` with their reason.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from pglsolver import NUMERICS_VERSION, __version__
from pglsolver.errors import PglError
from pglsolver.io import clean_attrs, history_line, write_atomic
from pglsolver.patterns import PATTERN_FLAGS, flag_attrs, pattern_code, pattern_name
from pglsolver.studyconfig import AXES, FLOAT_AXES, point_path

#: Solve status -> int8 flag value; ``not_run``: no state file (yet).
STATUS_FLAGS: dict[str, int] = {"not_run": -1, "ok": 0, "not_converged": 1, "failed": 2}

#: Conventions of the cube (compliance-checked against CF-1.8 in the tests).
CUBE_CONVENTIONS = "CF-1.8"

AXIS_ATTRS: dict[str, dict[str, str]] = {
    "omega": {"long_name": "detuning omega of eq1", "units": "1"},
    "gamma": {"long_name": "forcing amplitude gamma of eq1", "units": "1"},
    "b": {"long_name": "dispersion coefficient b of eq1", "units": "1"},
    "q": {"long_name": "subharmonic forcing amplitude q (eq_11)", "units": "1"},
    "Phi": {"long_name": "subharmonic forcing phase Phi", "units": "radian"},
    "init": {"long_name": "initial condition"},
    "seed": {"long_name": "random seed of the initial condition"},
}
_SCALAR_ATTRS: dict[str, dict[str, Any]] = {
    "confidence": {"long_name": "classifier confidence", "units": "1"},
    "t_reached": {"long_name": "time reached by the solve", "units": "1"},
    "wall_time": {"long_name": "wall-clock time of the solve", "units": "s"},
    "failure_reason": {"long_name": "why the solve failed (empty when it did not)"},
}


# label-file variables that are not features (status covers "converged")
_NOT_FEATURES = ("pattern", "confidence", "converged")


def _cf_units(units: str) -> str:
    """UDUNITS-valid units: lengths and wavenumbers in model units are dimensionless, "1"."""
    return "1" if "length" in units or "area" in units else units


class QueryError(PglError, ValueError):
    """A query that names no point of the cube (unknown axis, value out of range, ...)."""


def status_attrs() -> dict[str, Any]:
    """CF flag attributes of the int8 ``status`` variable."""
    return {
        "long_name": "status of the solve",
        "flag_values": np.array(list(STATUS_FLAGS.values()), dtype=np.int8),
        "flag_meanings": " ".join(STATUS_FLAGS),
    }


def _read_point(state: Path, label: Path, fields: bool) -> dict[str, Any]:
    rec: dict[str, Any] = {
        "status": "not_run",
        "failure_reason": "",
        "t_reached": np.nan,
        "wall_time": np.nan,
        "pattern": "not_run",
        "confidence": np.nan,
        "features": {},
        "feature_attrs": {},
        "psi": None,
        "xy": None,
    }
    if not state.is_file():
        return rec
    with xr.open_dataset(state, engine="netcdf4") as ds:
        a = ds.attrs
        rec["status"] = str(a.get("status", "ok"))
        rec["failure_reason"] = str(a.get("failure_reason", ""))
        rec["t_reached"] = float(a.get("t_reached", np.nan))
        rec["wall_time"] = float(a.get("wall_time", np.nan))
        if fields and "psi_re" in ds and rec["status"] != "failed":
            rec["psi"] = (
                ds["psi_re"].values.astype(np.float32),
                ds["psi_im"].values.astype(np.float32),
            )
            rec["xy"] = (ds["x"].values, ds["y"].values)
    if rec["status"] not in STATUS_FLAGS:
        rec["status"] = "failed"
        rec["failure_reason"] = f"unknown status {a.get('status')!r} in {state}"
    if rec["status"] != "failed" and label.is_file():
        with xr.open_dataset(label, engine="netcdf4") as lab:
            rec["pattern"] = pattern_name(int(lab["pattern"].values))
            rec["confidence"] = float(lab["confidence"].values)
            for name, var in lab.data_vars.items():
                if name not in _NOT_FEATURES and var.ndim == 0:
                    rec["features"][name] = float(var.values)
                    rec["feature_attrs"][name] = dict(var.attrs)
    return rec


def merge(
    points: pd.DataFrame,
    runs_dir: str | os.PathLike,
    out: str | os.PathLike | None = None,
    *,
    fields: bool = True,
    attrs: Mapping[str, Any] | None = None,
) -> xr.Dataset:
    """Build the cube of ``points`` (columns :data:`AXES`) from ``runs_dir/<point>/``.

    Per point the state file gives status, times and fields, the label file the class and
    features. The records are stacked along ``point``, indexed by the axes and unstacked into
    the grid. Written atomically to ``out`` when given.
    """
    runs_dir = Path(runs_dir)
    recs = []
    for row in points.to_dict("records"):
        d = runs_dir / point_path(row)
        recs.append(_read_point(d / "state.nc", d / "label.nc", fields))
    n = len(recs)
    feature_names = sorted({k for r in recs for k in r["features"]})
    feature_attrs: dict[str, dict] = {}
    for r in recs:
        for k, v in r["feature_attrs"].items():
            feature_attrs.setdefault(k, v)
    data: dict[str, Any] = {
        "pattern": (
            "point",
            np.array([pattern_code(r["pattern"]) for r in recs], np.int8),
            flag_attrs(),
        ),
        "confidence": (
            "point",
            np.array([r["confidence"] for r in recs]),
            _SCALAR_ATTRS["confidence"],
        ),
        "status": (
            "point",
            np.array([STATUS_FLAGS[r["status"]] for r in recs], np.int8),
            status_attrs(),
        ),
        "failure_reason": (
            "point",
            np.array([r["failure_reason"] for r in recs], dtype=object),
            _SCALAR_ATTRS["failure_reason"],
        ),
        "t_reached": (
            "point",
            np.array([r["t_reached"] for r in recs]),
            _SCALAR_ATTRS["t_reached"],
        ),
        "wall_time": (
            "point",
            np.array([r["wall_time"] for r in recs]),
            _SCALAR_ATTRS["wall_time"],
        ),
    }
    for name in feature_names:
        fa = {"units": "1", **feature_attrs.get(name, {})}
        if _cf_units(str(fa["units"])) != fa["units"]:
            fa["comment"] = f"in the model's units ({fa['units']})"
            fa["units"] = _cf_units(str(fa["units"]))
        fa.setdefault("long_name", f"classifier feature {name}")
        vals = np.array([r["features"].get(name, np.nan) for r in recs], dtype=float)
        data[name] = ("point", vals, fa)
    coords: dict[str, Any] = {a: ("point", points[a].to_numpy()) for a in AXES}
    coords["seed"] = ("point", points["seed"].to_numpy().astype(np.int32))
    with_psi = [r for r in recs if r["psi"] is not None]
    if fields and with_psi:
        x, y = with_psi[0]["xy"]
        shape = with_psi[0]["psi"][0].shape
        for i, name in enumerate(("psi_re", "psi_im")):
            arr = np.full((n, *shape), np.nan, dtype=np.float32)
            for j, r in enumerate(recs):
                if r["psi"] is not None:
                    arr[j] = r["psi"][i]
            part = "real" if i == 0 else "imaginary"
            data[name] = (
                ("point", "y", "x"),
                arr,
                {"long_name": f"{part} part of the final order parameter psi", "units": "1"},
            )
        coords["x"] = (
            "x",
            x,
            {"long_name": "x position (cell centres, periodic)", "units": "1"},
        )
        coords["y"] = (
            "y",
            y,
            {"long_name": "y position (cell centres, periodic)", "units": "1"},
        )
    ds = xr.Dataset(data, coords=coords)
    ds = ds.set_index(point=list(AXES)).unstack(
        "point", fill_value={"pattern": pattern_code("not_run"), "status": STATUS_FLAGS["not_run"]}
    )
    ds = ds.transpose(*AXES, ...)
    for a in AXES:
        ds[a].attrs = AXIS_ATTRS[a]
    counts = {k: int((ds["status"] == v).sum()) for k, v in STATUS_FLAGS.items()}
    ds.attrs = clean_attrs(
        {
            "Conventions": CUBE_CONVENTIONS,
            "title": "pglsolver result cube: pattern classes over a parameter grid of the PGLE",
            "institution": "pglsolver",
            "source": f"pglsolver {__version__} (numerics_version {NUMERICS_VERSION})",
            "references": "Blair, Aranson, Crabtree, Vinokur, Tsimring & Josserand, "
            "High-acceleration patterns in thin vibrated granular layers, Phys. Rev. E 61 (2000)",
            "comment": "status counts: " + json.dumps(counts),
            "numerics_version": NUMERICS_VERSION,
            "pglsolver_version": __version__,
            **dict(attrs or {}),
            "history": history_line("pglsolver.cube.merge"),
        }
    )
    if out is not None:
        write_atomic(ds, out, encoding=cube_encoding(ds))
    return ds


def cube_encoding(ds: xr.Dataset) -> dict[str, dict[str, Any]]:
    """netCDF encodings: zlib, no _FillValue on flags and coordinates, one chunk per field."""
    enc: dict[str, dict[str, Any]] = {}
    grid_shape = tuple(ds.sizes[a] for a in AXES)
    for name, var in ds.variables.items():
        e: dict[str, Any] = {}
        if name in ds.coords:
            if var.dtype.kind != "O":
                e["_FillValue"] = None
        elif name in ("pattern", "status"):
            e.update(dtype="int8", _FillValue=None, zlib=True, chunksizes=grid_shape)
        elif var.dtype.kind == "f":
            e.update(zlib=True, complevel=4)
            if var.dims[-2:] == ("y", "x"):
                e["chunksizes"] = (1,) * len(AXES) + tuple(var.shape[-2:])
            else:
                e["chunksizes"] = grid_shape
        enc[name] = e
    return enc


def open_cube(path: str | os.PathLike) -> xr.Dataset:
    """Open a cube lazily: every data variable is a dask array chunked as on disk."""
    path = Path(path)
    if not path.is_file():
        raise QueryError(f"{path}: no such cube file")
    return xr.open_dataset(path, engine="netcdf4", chunks={})


def _match(ds: xr.Dataset, name: str, value: Any, nearest: bool) -> Any:
    """The coordinate value of axis ``name`` that ``value`` selects (QueryError otherwise)."""
    if name not in ds.dims:
        raise QueryError(
            f"{name}={value!r}: the cube has no axis {name!r} (axes: "
            f"{', '.join(a for a in AXES if a in ds.dims)})"
        )
    coord = ds[name].values
    if name not in FLOAT_AXES and name != "seed":
        if str(value) not in [str(c) for c in coord]:
            raise QueryError(
                f"{name}={value!r}: not in the cube (values: {', '.join(map(str, coord))})"
            )
        return str(value)
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise QueryError(f"{name}={value!r}: not a number") from None
    c = coord.astype(float)
    lo, hi = float(c.min()), float(c.max())
    tol = 1e-9 * max(1.0, abs(v))
    if v < lo - tol or v > hi + tol:
        raise QueryError(f"{name}={value!r}: outside the cube's range [{lo:g}, {hi:g}]")
    i = int(np.argmin(np.abs(c - v)))
    if abs(c[i] - v) > tol and not nearest:
        raise QueryError(
            f"{name}={value!r}: not a grid value (nearest: {c[i]:g}); "
            "use --nearest (nearest=True) to take the nearest point"
        )
    return coord[i]


def select(ds: xr.Dataset, sel: Mapping[str, Any], *, nearest: bool = False) -> xr.Dataset:
    """The sub-cube at the given axis values (exact grid values, or the nearest ones)."""
    idx = {
        name: _match(ds, name, value, nearest) for name, value in sel.items() if value is not None
    }
    return ds.sel({k: [v] for k, v in idx.items()})


def query(
    ds: xr.Dataset,
    sel: Mapping[str, Any] | None = None,
    *,
    pattern: str | None = None,
    status: str | None = None,
    nearest: bool = False,
) -> pd.DataFrame:
    """The matching points as a table: axes, pattern and status names, scalar variables.

    ``sel`` picks axis values (see :func:`select`); ``pattern``/``status`` keep the points of
    one class/status.
    """
    sub = select(ds, sel or {}, nearest=nearest)
    scalars = [n for n, v in sub.data_vars.items() if set(v.dims) <= set(AXES)]
    df = sub[scalars].to_dataframe().reset_index()
    df["pattern"] = [pattern_name(c) for c in df["pattern"]]
    inv = {v: k for k, v in STATUS_FLAGS.items()}
    df["status"] = [inv[int(c)] for c in df["status"]]
    if pattern is not None:
        if pattern not in PATTERN_FLAGS:
            raise QueryError(
                f"pattern={pattern!r}: unknown class; one of {', '.join(PATTERN_FLAGS)}"
            )
        df = df[df["pattern"] == pattern]
    if status is not None:
        if status not in STATUS_FLAGS:
            raise QueryError(f"status={status!r}: unknown; one of {', '.join(STATUS_FLAGS)}")
        df = df[df["status"] == status]
    lead = [*AXES, "pattern", "confidence", "status"]
    return df[lead + [c for c in df.columns if c not in lead]].reset_index(drop=True)
