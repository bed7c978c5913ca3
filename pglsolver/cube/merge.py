"""The result cube: merge of a study's point files, its netCDF form, lazy opening.

A cube has its study's axes as dims (:func:`~pglsolver.study.axes.model_axes`: ``omega, gamma,
b, q, Phi, init, seed`` for pgle; plus ``y, x`` for the final fields), each with the attributes
of its declaration (:func:`axis_attrs`), and
holds, per point: ``pattern`` (int8 CF flag, :mod:`pglsolver.analysis.patterns`),
``confidence``, one variable per classifier feature, ``status`` (int8 CF flag
:data:`~pglsolver.io.STATUS_FLAGS`), ``failure_reason``, ``t_reached``, ``wall_time``,
``stop_reason`` and ``label_reason`` (the run and label files' reasons) and optionally
``psi_re``, ``psi_im``. Every grid point is present: points without a state file are
``not_run``, failed solves are ``failed`` with their reason. A hysteresis cube (dim ``sweep``)
also holds ``start``, the state each solve started from as its state file records it
(:func:`start_of`): its ``init`` coordinate is the grid's init, not the chained start.
Queries: :mod:`.query`.

The merge reads each point's few attributes and scalars with netCDF4 directly
(:func:`~pglsolver.io.nc_read`, decoded as xarray decodes them: a few ms a point where two
xarray opens took ~20). ``psi_re``, ``psi_im`` are dask arrays written a block at a time: the
first ``FIELD_MEMORY_BYTES`` of fields are kept from that read, the others are read again from
their state files while the cube is written (``points.nc`` then takes them from the cube), so
the merge's memory stays bounded on a study of any size.

Its parts: the point reader (:mod:`pglsolver.cube.point_reader`), the fields' block-wise
dask streaming (:mod:`pglsolver.cube.field_stream`); here the cube's format (its variables,
CF encoding, point form) and opening. The provenance checks and the queries live apart.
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
from pglsolver.analysis.patterns import NOT_RUN, flag_attrs, pattern_code
from pglsolver.cube.field_stream import field_sources, field_vars, first_fields
from pglsolver.cube.point_reader import (
    CHANGE_RATIO,
    FIELDS,
    RATE_PREFIX,
    RUN_NUMERICS,
    read_points,
)
from pglsolver.cube.point_reader import start_of as start_of
from pglsolver.cube.shape import cube_axes
from pglsolver.io import (
    CONVENTIONS,
    DRIFT_ATTRS,
    STATUS_FLAGS,
    Status,
    clean_attrs,
    flag_variable_attrs,
    history_line,
    write_atomic,
)
from pglsolver.study.points import (
    DERIVED_AXES,
    SWEEP,
    SWEEPS,
    axis_param,
)


def axis_attrs(axis: str, model: str | None) -> dict[str, str]:
    """The CF attributes of a cube's axis: its declaration's
    (:func:`~pglsolver.study.axes.axis_param`: the parameter of the cube's ``model``, or an
    axis of every study)."""
    return axis_param(axis, model).attrs()


#: The coordinate a derived axis (DERIVED_AXES) adds: the run parameter it set, per point, as
#: the point's state file records it (NaN where not run).
RUN_COORD_ATTRS: dict[str, dict[str, str]] = {
    "gamma": {"long_name": "forcing amplitude gamma of each solve (from epsilon)", "units": "1"},
    "zeta": {"long_name": "coupling zeta of each solve (from K)", "units": "1"},
}


def _run_coord_attrs(axis: str, name: str) -> dict[str, str]:
    """The attributes of the coordinate ``name`` that derived axis ``axis`` sets."""
    if name in RUN_COORD_ATTRS:
        return RUN_COORD_ATTRS[name]
    p = axis_param(name)
    return {**p.attrs(), "long_name": f"{p.long_name}, of each solve (from {axis})"}


_SCALAR_ATTRS: dict[str, dict[str, Any]] = {
    "confidence": {"long_name": "classifier confidence", "units": "1"},
    "t_reached": {"long_name": "time reached by the solve", "units": "1"},
    "wall_time": {"long_name": "wall-clock time of the solve", "units": "s"},
    "failure_reason": {"long_name": "why the solve failed (empty when it did not)"},
    "stop_reason": {
        "long_name": "why the solve stopped where it did (its run file's "
        "stop_reason: t_end, label_settled, steady; empty without a run)"
    },
    "label_reason": {
        "long_name": "the decision rule's reason for the label (its label "
        "file's label_reason; empty without a label)"
    },
    "v": {
        **DRIFT_ATTRS["v"],
        "comment": "pglsolver.analysis.drift.interface_velocity; NaN where not measured",
    },
    "v_stderr": DRIFT_ATTRS["v_stderr"],
    "drift_reason": {"long_name": "why no interface velocity was measured (empty when it was)"},
    # per point only where they differ between points (a numerics rule)
    "Lx": {"long_name": "box length along x of the solve", "units": "1"},
    "Ly": {"long_name": "box length along y of the solve", "units": "1"},
    "dt": {"long_name": "time step of the solve", "units": "1"},
    "t_end": {"long_name": "end time (the cap) of the solve", "units": "1"},
    "start": {
        "long_name": "initial state the solve started from (its state file's init)",
        "comment": "an init kind, or continued:<point path> of the point whose final state, "
        "plus the point's seeded noise of amplitude perturb (a state-file attribute), started "
        "it; empty where not run",
    },
}


def change_attrs(name: str) -> dict[str, str]:
    """CF attributes of a cube variable of the label stop's coarsening measures: the largest
    projected change over its tolerance, or the rate of one feature (its state files'
    ``label_change_ratio`` and ``label_rate_<feature>``)."""
    where = ("pglsolver.analysis.convergence (docs/numerics.md, Stationary states); at the "
             "stop or the cap; NaN where the solve had no label stop")  # fmt: skip
    if name == CHANGE_RATIO:
        return {"long_name": "largest projected change of the coarsening measures by the cap, "
                             "in units of its tolerance (<= 1: stationary)",
                "units": "1", "comment": where}  # fmt: skip
    feature = name.removeprefix(RATE_PREFIX)
    return {"long_name": f"rate of change of the feature {feature} over the stop's last window",
            "units": "1", "comment": f"per unit time, in the model's units; {where}"}  # fmt: skip


def _cf_units(units: str) -> str:
    """UDUNITS-valid units: lengths and wavenumbers in model units are dimensionless, "1"."""
    return "1" if "length" in units or "area" in units else units


def status_attrs() -> dict[str, Any]:
    """CF flag attributes of the int8 ``status`` variable."""
    return flag_variable_attrs(STATUS_FLAGS, "status of the solve")


#: A temporary variable of the merge: the record (point) each grid cell holds, -1 for none.
_RECORD = "_record"


def _scalar_vars(recs: list[dict[str, Any]], drift: bool) -> dict[str, Any]:
    """The per-point variables of the cube other than features and fields."""

    def col(key: str, dtype: Any = None) -> np.ndarray:
        return np.array([r[key] for r in recs], dtype=dtype)

    pattern = np.array([r["pattern"] for r in recs], np.int8)  # the label files' codes
    status = np.array([STATUS_FLAGS[r["status"]] for r in recs], np.int8)
    data: dict[str, Any] = {
        "pattern": ("point", pattern, flag_attrs()),
        "confidence": ("point", col("confidence"), _SCALAR_ATTRS["confidence"]),
        "status": ("point", status, status_attrs()),
        "failure_reason": ("point", col("failure_reason", object), _SCALAR_ATTRS["failure_reason"]),
        "t_reached": ("point", col("t_reached"), _SCALAR_ATTRS["t_reached"]),
        "wall_time": ("point", col("wall_time"), _SCALAR_ATTRS["wall_time"]),
        **{k: ("point", col(k, object), _SCALAR_ATTRS[k]) for k in ("stop_reason", "label_reason")},
    }
    for name in varying_numerics(recs):
        vals = np.array([r.get("numerics", {}).get(name, np.nan) for r in recs], dtype=float)
        data[name] = ("point", vals, _SCALAR_ATTRS[name])
    for name in sorted({k for r in recs for k in r.get("change", {})}):
        vals = np.array([r.get("change", {}).get(name, np.nan) for r in recs], dtype=float)
        data[name] = ("point", vals, change_attrs(name))
    if drift:
        for k, name in enumerate(("v", "v_stderr", "drift_reason")):
            arr = np.array([r["drift"][k] for r in recs], dtype=object if k == 2 else float)
            data[name] = ("point", arr, _SCALAR_ATTRS[name])
    return data


def varying_numerics(recs: list[dict[str, Any]]) -> list[str]:
    """The run settings (:data:`~.point_reader.RUN_NUMERICS`) that differ between the solved
    points: the cube holds them per point (a numerics rule; elsewhere they are the study's)."""
    out = []
    for name in RUN_NUMERICS:
        vals = {r["numerics"][name] for r in recs if name in r.get("numerics", {})}
        if len(vals) > 1:
            out.append(name)
    return out


def _field_grid(recs: list[dict[str, Any]], first: dict[str, Any]) -> dict[str, Any]:
    """The x, y of the cube's fields (:func:`field_vars`' ``xy``, ``box_units``): the first
    point's, or where the boxes differ from point to point, the cell centres in units of each
    point's box side (x/Lx, y/Ly)."""
    if not {"Lx", "Ly"} & set(varying_numerics(recs)):
        return {"xy": first["xy"]}
    ny, nx = first["shape"]
    return {"xy": (np.arange(nx) / nx, np.arange(ny) / ny), "box_units": True}


def _feature_vars(recs: list[dict[str, Any]]) -> dict[str, Any]:
    """One variable per classifier feature (units made UDUNITS-valid), NaN where absent."""
    feature_attrs: dict[str, dict] = {}
    for r in recs:
        for k, v in r["feature_attrs"].items():
            feature_attrs.setdefault(k, v)
    data: dict[str, Any] = {}
    for name in sorted({k for r in recs for k in r["features"]}):
        fa = {"units": "1", **feature_attrs.get(name, {})}
        if _cf_units(str(fa["units"])) != fa["units"]:
            fa["comment"] = f"in the model's units ({fa['units']})"
            fa["units"] = _cf_units(str(fa["units"]))
        fa.setdefault("long_name", f"classifier feature {name}")
        vals = np.array([r["features"].get(name, np.nan) for r in recs], dtype=float)
        data[name] = ("point", vals, fa)
    return data


def point_dataset(
    points: pd.DataFrame, recs: list[dict[str, Any]], *, fields: bool, drift: bool
) -> xr.Dataset:
    """The records stacked along dim ``point``, the axes as coordinates (seed int32); the
    fields (lazy, :func:`field_vars`) last."""
    data = {**_scalar_vars(recs, drift), **_feature_vars(recs)}
    if SWEEP in points:
        start = np.array([r["start"] for r in recs], dtype=object)
        data["start"] = ("point", start, _SCALAR_ATTRS["start"])
    coords: dict[str, Any] = {a: ("point", points[a].to_numpy()) for a in cube_axes(points)}
    coords["seed"] = ("point", points["seed"].to_numpy().astype(np.int32))
    for axis, name in DERIVED_AXES.items():  # e.g. epsilon: the gamma each solve used
        if axis in points and name not in points:
            run = np.array([r.get("run", {}).get(name, np.nan) for r in recs], dtype=float)
            coords[name] = ("point", run, _run_coord_attrs(axis, name))
    first = first_fields(recs) if fields else None
    if first is not None:
        states = {(j,): r["psi"] for j, r in enumerate(recs) if r["psi"] is not None}
        field_data, field_coords = field_vars(
            field_sources((len(recs),), states),
            ("point",),
            shape=first["shape"],
            **_field_grid(recs, first),
        )
        data.update(field_data)
        coords.update(field_coords)
    return xr.Dataset(data, coords=coords)


def _unstack(flat: xr.Dataset, points: pd.DataFrame, model: str | None) -> xr.Dataset:
    """The grid form: ``point`` unstacked into the axes (cells not among the points not_run),
    the up-sweep first, the initial conditions in the config's order."""
    axes = cube_axes(points)
    fill = {"pattern": pattern_code(NOT_RUN), "status": Status.NOT_RUN.flag, _RECORD: -1}
    ds = flat.set_index(point=axes).unstack("point", fill_value=fill)
    if SWEEP in axes:  # unstack sorts: put the up-sweep first
        ds = ds.reindex({SWEEP: [v for v in SWEEPS if v in set(ds[SWEEP].values)]})
    # and the initial conditions in the order of the config (panels follow it)
    ds = ds.reindex(init=list(dict.fromkeys(points["init"].astype(str))))
    ds = ds.transpose(*axes, ...)
    for a in axes:
        ds[a].attrs = axis_attrs(a, model)
    return ds


def _cube_attrs(flat: xr.Dataset, attrs: Mapping[str, Any] | None) -> dict[str, Any]:
    """The cube's global attributes: CF, provenance, status counts, the study's ``attrs``."""
    counts = {k: int((flat["status"] == v).sum()) for k, v in STATUS_FLAGS.items()}
    # the version of the inputs (pglsolver.study.provenance checked them), never assumed
    version = (attrs or {}).get("numerics_version", NUMERICS_VERSION)
    return clean_attrs(
        {
            "Conventions": CONVENTIONS,
            "title": "pglsolver result cube: pattern classes over a parameter grid of the PGLE",
            "institution": "pglsolver",
            "source": f"pglsolver {__version__} (numerics_version {version})",
            "references": "Blair, Aranson, Crabtree, Vinokur, Tsimring & Josserand, "
            "High-acceleration patterns in thin vibrated granular layers, Phys. Rev. E 61 (2000)",
            "comment": "status counts: " + json.dumps(counts),
            "pglsolver_version": __version__,
            # a setting that varies over the points is a coordinate (zeta of a K axis), no attribute
            **{k: v for k, v in (attrs or {}).items() if k not in flat.coords},
            "numerics_version": version,
            "history": history_line("pglsolver.cube.merge.merge"),
        }
    )


def _points_file(flat: xr.Dataset, axes: list[str], attrs: Mapping[str, Any]) -> xr.Dataset:
    """The point-indexed form written to ``points.nc``: ``point`` numbered in grid order."""
    pts = flat.assign_coords(point=np.arange(flat.sizes["point"], dtype=np.int32))
    pts["point"].attrs = {"long_name": "index of the point in the study's point list"}
    for a in axes:
        pts[a].attrs = axis_attrs(a, attrs.get("model"))
    pts.attrs = {
        **attrs,
        "title": "pglsolver result points: the study's points in a list (irregular grids)",
        "comment": attrs["comment"] + "; one entry per point of the study, in grid order",
    }
    return pts


def merge(
    points: pd.DataFrame,
    runs_dir: str | os.PathLike,
    out: str | os.PathLike | None = None,
    *,
    fields: bool = True,
    attrs: Mapping[str, Any] | None = None,
    drift: bool = False,
    points_out: str | os.PathLike | None = None,
    workers: int = 1,
) -> xr.Dataset:
    """Build the cube of ``points`` (columns: the study's axes, ``sweep``) from
    ``runs_dir/<point>/``; ``attrs["model"]`` names the model whose axes they are (None: pgle).

    Per point the state file gives status, times and fields, the label file the class and
    features (and with ``drift`` the drift file ``v``, ``v_stderr``). The records are stacked
    along ``point``, indexed by the axes and unstacked into the grid (cells of the product of
    the axes that are not among ``points`` — an irregular, refined grid — are ``not_run``).
    Written atomically to ``out`` when given; ``points_out`` gets the point-indexed form
    (:func:`point_form`). ``workers``: processes reading the point files (:func:`read_points`).
    """
    import dask

    recs = read_points(points, runs_dir, fields=fields, drift=drift, workers=workers)
    flat = point_dataset(points, recs, fields=fields, drift=drift)
    # the grid form of everything but the fields; their grid form reads each cell's state file
    scalars = flat.drop_vars([*FIELDS, "x", "y"], errors="ignore")
    model = (attrs or {}).get("model")
    ds = _unstack(scalars.assign({_RECORD: ("point", np.arange(len(recs)))}), points, model)
    where = ds[_RECORD].values
    ds = ds.drop_vars(_RECORD)
    cell = {int(where[c]): c for c in zip(*np.nonzero(where >= 0), strict=True)}  # of a record
    first = first_fields(recs) if fields else None
    if first is not None:
        states = {cell[j]: r["psi"] for j, r in enumerate(recs) if r["psi"] is not None}
        sources = field_sources(where.shape, states)
        field_data, field_coords = field_vars(
            sources, tuple(cube_axes(points)), shape=first["shape"], **_field_grid(recs, first)
        )
        ds = ds.assign(field_data).assign_coords(field_coords)
    ds.attrs = _cube_attrs(flat, attrs)
    # one block of fields at a time, in this thread (netCDF4 is not thread-safe)
    with dask.config.set(scheduler="synchronous"):
        if out is not None:
            write_atomic(ds, out, encoding=cube_encoding(ds))
        if points_out is not None:
            if out is not None and first is not None:  # the fields from one file, the cube
                in_cube = {
                    (j,): (Path(out), cell[j]) if isinstance(r["psi"], Path) else r["psi"]
                    for j, r in enumerate(recs)
                    if r["psi"] is not None
                }
                sources = field_sources((len(recs),), in_cube)
                grid = _field_grid(recs, first)
                flat = flat.assign(field_vars(sources, ("point",), shape=first["shape"], **grid)[0])
            pts = _points_file(flat, cube_axes(points), ds.attrs)
            write_atomic(pts, points_out, encoding=cube_encoding(pts, chunked=False))
    return ds


def cube_encoding(ds: xr.Dataset, *, chunked: bool = True) -> dict[str, dict[str, Any]]:
    """netCDF encodings: zlib, no _FillValue on flags and coordinates; ``chunked``: one chunk
    per field and the grid in one chunk (a cube; ``points.nc`` is written unchunked)."""
    enc: dict[str, dict[str, Any]] = {}
    axes = cube_axes(ds)
    grid_shape = tuple(ds.sizes[a] for a in axes)
    for name, var in ds.variables.items():
        e: dict[str, Any] = {}
        if name in ds.coords:
            if var.dtype.kind != "O":
                e["_FillValue"] = None
        elif name in ("pattern", "status"):
            e.update(dtype="int8", _FillValue=None)
            if chunked:
                e.update(zlib=True, chunksizes=grid_shape)
        elif var.dtype.kind == "f" and var.dims[-2:] == ("y", "x"):
            # a field: byte-shuffled, then zlib level 1: paper_b4's merge 47.6 -> 39.0 s, its
            # cube 3 % larger than with level 4 unshuffled
            e.update(zlib=True, complevel=1, shuffle=True)
            if chunked:
                e["chunksizes"] = (1,) * len(axes) + tuple(var.shape[-2:])
        elif var.dtype.kind == "f":
            e.update(zlib=True, complevel=4)
            if chunked:
                e["chunksizes"] = grid_shape
        enc[name] = e
    return enc


