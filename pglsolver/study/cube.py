"""The result cube: merge of a study's point files, its netCDF form, lazy opening.

A cube has dims ``omega, gamma, b, q, Phi, init, seed`` (plus ``y, x`` for the final fields) and
holds, per point: ``pattern`` (int8 CF flag, :mod:`pglsolver.analysis.patterns`),
``confidence``, one variable per classifier feature, ``status`` (int8 CF flag
:data:`~pglsolver.io.STATUS_FLAGS`), ``failure_reason``, ``t_reached``, ``wall_time`` and
optionally ``psi_re``, ``psi_im``. Every grid point is present: points without a state file are
``not_run``, failed solves are ``failed`` with their reason. A hysteresis cube (dim ``sweep``)
also holds ``start``, the state each solve started from as its state file records it
(:func:`start_of`): its ``init`` coordinate is the grid's init, not the chained start.
Queries: :mod:`.query`.

The merge reads each point's few attributes and scalars with netCDF4 directly
(:func:`~pglsolver.io.nc_read`, decoded as xarray decodes them: a few ms a point where two
xarray opens took ~20). ``psi_re``, ``psi_im`` are dask arrays written a block at a time: the
first :data:`FIELD_MEMORY_BYTES` of fields are kept from that read, the others are read again
from their state files while the cube is written (``points.nc`` then takes them from the cube),
so the merge's memory stays bounded on a study of any size.

(About 600 lines: the merge's named steps, its block-wise field writing, the cube's CF encoding
and its point form are one file format; the provenance checks and the queries live apart.)
"""

from __future__ import annotations

import json
import os
import uuid
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import netCDF4
import numpy as np
import pandas as pd
import xarray as xr
from xarray.backends.locks import HDF5_LOCK, NETCDFC_LOCK, combine_locks

from pglsolver import NUMERICS_VERSION, __version__
from pglsolver.analysis.patterns import NOT_RUN, flag_attrs, pattern_code, pattern_name
from pglsolver.errors import ParameterError, QueryError, RunFileError
from pglsolver.io import (
    DRIFT_ATTRS,
    DRIFT_FILE,
    LABEL_FILE,
    RECORD_STATUSES,
    STATE_FILE,
    STATUS_FLAGS,
    Status,
    clean_attrs,
    expect_kind,
    flag_variable_attrs,
    history_line,
    nc_read,
    read_drift,
    run_status,
    write_atomic,
)
from pglsolver.numerics.params import INIT_KINDS
from pglsolver.study.points import (
    ALL_AXES,
    DERIVED_AXES,
    SWEEP,
    SWEEPS,
    parse_point_path,
    point_path,
    point_paths,
)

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
    SWEEP: {"long_name": "direction of the continuation sweep (hysteresis study)"},
    # axes of some studies only (pglsolver.study.points.ALL_AXES)
    "epsilon": {"long_name": "relative distance gamma/gamma_c - 1 above the onset", "units": "1"},
    "eps": {"long_name": "non-local coupling amplitude eps (eq. w)", "units": "1"},
    "r0": {"long_name": "range r0 of the non-local coupling (eq. w)", "units": "1"},
    "zeta": {"long_name": "coupling zeta of psi and rho (eq0b)", "units": "1"},
    "beta": {"long_name": "diffusion beta of rho (eq0b)", "units": "1"},
    "rho0": {"long_name": "mean rho0 of the layer thickness rho (eq0b)", "units": "1"},
    "K": {"long_name": "coupling K = zeta rho0/beta of the density model (eq0b)", "units": "1"},
}
#: The coordinate a derived axis (DERIVED_AXES) adds: the run parameter it set, per point, as
#: the point's state file records it (NaN where not run).
RUN_COORD_ATTRS: dict[str, dict[str, str]] = {
    "gamma": {"long_name": "forcing amplitude gamma of each solve (from epsilon)", "units": "1"},
    "zeta": {"long_name": "coupling zeta of each solve (from K)", "units": "1"},
}
_SCALAR_ATTRS: dict[str, dict[str, Any]] = {
    "confidence": {"long_name": "classifier confidence", "units": "1"},
    "t_reached": {"long_name": "time reached by the solve", "units": "1"},
    "wall_time": {"long_name": "wall-clock time of the solve", "units": "s"},
    "failure_reason": {"long_name": "why the solve failed (empty when it did not)"},
    "v": {
        **DRIFT_ATTRS["v"],
        "comment": "pglsolver.analysis.drift.interface_velocity; NaN where not measured",
    },
    "v_stderr": DRIFT_ATTRS["v_stderr"],
    "drift_reason": {"long_name": "why no interface velocity was measured (empty when it was)"},
    "start": {
        "long_name": "initial state the solve started from (its state file's init)",
        "comment": "an init kind, or continued:<point path> of the point whose final state, "
        "plus the point's seeded noise of amplitude perturb (a state-file attribute), started "
        "it; empty where not run",
    },
}


def cube_axes(ds: xr.Dataset | pd.DataFrame) -> list[str]:
    """The point dims of a cube (or the columns of a point table that become them):
    those of :data:`~.points.ALL_AXES` it has (:data:`AXES`, or with ``epsilon`` and model
    axes), plus ``sweep`` last in a hysteresis cube."""
    names = ds.columns if isinstance(ds, pd.DataFrame) else ds.dims
    return [a for a in (*ALL_AXES, SWEEP) if a in names]


# label-file variables that are not features (status covers "converged")
_NOT_FEATURES = ("pattern", "confidence", "converged")


def _cf_units(units: str) -> str:
    """UDUNITS-valid units: lengths and wavenumbers in model units are dimensionless, "1"."""
    return "1" if "length" in units or "area" in units else units


def status_attrs() -> dict[str, Any]:
    """CF flag attributes of the int8 ``status`` variable."""
    return flag_variable_attrs(STATUS_FLAGS, "status of the solve")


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
#: The final fields a cube holds, in this order.
_FIELDS = ("psi_re", "psi_im")
#: netCDF4 (the C library) is not thread-safe: a field block reads under xarray's own lock.
_NC_LOCK = combine_locks([NETCDFC_LOCK, HDF5_LOCK])
#: A temporary variable of the merge: the record (point) each grid cell holds, -1 for none.
_RECORD = "_record"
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


def _read_fields(nc: netCDF4.Dataset, index: tuple, shape: tuple[int, ...]) -> np.ndarray:
    """``psi_re``, ``psi_im`` at ``index`` of an open file as a float32 (2, Ny, Nx) array."""
    psi = np.empty((2, *shape), dtype=np.float32)
    for i, name in enumerate(_FIELDS):
        value = nc_read(nc[name], index, attrs=False)[0]
        if value.shape != shape:
            raise RunFileError(
                f"{nc.filepath()}: {name} has shape {value.shape}, the study's fields {shape}"
            )
        psi[i] = value  # float32, as the cube stores them
    return psi


def _read_point(
    state: Path, label: Path, fields: bool, seen: _Seen | None = None
) -> dict[str, Any]:
    """One point's record: status and times of its state file, class and features of its
    label file, and (``fields``) its final psi as float32 (``psi``: the array while ``seen``
    holds under :data:`FIELD_MEMORY_BYTES`, else the state file to read it from; the first
    point with fields also gives ``xy`` and ``shape``). ``feature_attrs`` holds the attributes
    of the features ``seen`` has not met yet (the cube takes the first ones)."""
    seen = _Seen() if seen is None else seen
    rec: dict[str, Any] = {
        **run_status({"status": Status.NOT_RUN.value}),
        "pattern": NOT_RUN,
        "confidence": np.nan,
        "features": {},
        "feature_attrs": {},
        "psi": None,
        "xy": None,
        "start": "",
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
        if fields and "psi_re" in nc.variables and rec["status"] not in RECORD_STATUSES:
            if seen.shape is None:
                seen.xy = tuple(nc_read(nc[n], attrs=False)[0] for n in ("x", "y"))
                seen.shape = nc["psi_re"].shape
                rec["xy"], rec["shape"] = seen.xy, seen.shape
            size = 2 * 4 * int(np.prod(seen.shape))
            if seen.field_bytes + size <= FIELD_MEMORY_BYTES:
                rec["psi"] = _read_fields(nc, (), seen.shape)
                seen.field_bytes += size
            else:
                rec["psi"] = state
    if rec["status"] not in STATUS_FLAGS:
        rec["failure_reason"] = f"unknown status {rec['status']!r} in {state}"
        rec["status"] = Status.FAILED.value
    if rec["status"] not in RECORD_STATUSES and label.is_file():  # a record's label: not_run
        with netCDF4.Dataset(label, "r") as lab:  # a label file has no coordinates
            rec["pattern"] = pattern_name(int(nc_read(lab["pattern"], attrs=False)[0]))
            rec["confidence"] = float(nc_read(lab["confidence"], attrs=False)[0])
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
    points: pd.DataFrame, runs_dir: str | os.PathLike, *, fields: bool, drift: bool
) -> list[dict[str, Any]]:
    """The record of every point of ``points`` from its files in ``runs_dir/<point>/``."""
    recs = []
    seen = _Seen()
    for path in point_paths(points):
        d = Path(runs_dir) / path
        recs.append(_read_point(d / STATE_FILE, d / LABEL_FILE, fields, seen))
        if drift:
            recs[-1]["drift"] = read_drift(d / DRIFT_FILE)
    return recs


def _scalar_vars(recs: list[dict[str, Any]], drift: bool) -> dict[str, Any]:
    """The per-point variables of the cube other than features and fields."""

    def col(key: str, dtype: Any = None) -> np.ndarray:
        return np.array([r[key] for r in recs], dtype=dtype)

    pattern = np.array([pattern_code(r["pattern"]) for r in recs], np.int8)
    status = np.array([STATUS_FLAGS[r["status"]] for r in recs], np.int8)
    data: dict[str, Any] = {
        "pattern": ("point", pattern, flag_attrs()),
        "confidence": ("point", col("confidence"), _SCALAR_ATTRS["confidence"]),
        "status": ("point", status, status_attrs()),
        "failure_reason": ("point", col("failure_reason", object), _SCALAR_ATTRS["failure_reason"]),
        "t_reached": ("point", col("t_reached"), _SCALAR_ATTRS["t_reached"]),
        "wall_time": ("point", col("wall_time"), _SCALAR_ATTRS["wall_time"]),
    }
    if drift:
        for k, name in enumerate(("v", "v_stderr", "drift_reason")):
            arr = np.array([r["drift"][k] for r in recs], dtype=object if k == 2 else float)
            data[name] = ("point", arr, _SCALAR_ATTRS[name])
    return data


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


def _field_block(
    sources: np.ndarray, shape: tuple[int, ...], block_info: dict | None = None
) -> np.ndarray:
    """One block of the fields: ``psi_re``, ``psi_im`` (float32, first axis) of the cells of
    ``sources`` the block covers, NaN where a cell's source is None. A source is the (2, Ny,
    Nx) array, or a file and the index of the cell's fields in it (``()`` in a state file).
    One file is open at a time (an open HDF5 file holds a megabyte or so of caches), once for
    a run of cells it holds (the cube)."""
    loc = block_info[None]["array-location"][1:-2]  # type: ignore[index]
    cells = sources[tuple(slice(a, b) for a, b in loc)]
    block = np.full((2, *cells.shape, *shape), np.nan, dtype=np.float32)
    path, nc = None, None
    try:
        for idx in np.ndindex(cells.shape):
            source = cells[idx]
            if isinstance(source, np.ndarray):
                block[(slice(None), *idx)] = source
            elif source is not None:
                with _NC_LOCK:
                    if source[0] != path:
                        if nc is not None:
                            nc.close()
                        nc = None  # (if the next open fails)
                        nc, path = netCDF4.Dataset(source[0], "r"), source[0]
                    block[(slice(None), *idx)] = _read_fields(nc, source[1], shape)
    finally:
        if nc is not None:
            with _NC_LOCK:
                nc.close()
    return block


def _block_chunks(shape: tuple[int, ...], cells: int) -> tuple[tuple[int, ...], ...]:
    """Dask chunks of a grid ``shape`` with at most ``cells`` cells a block (the last axes
    whole first)."""
    chunks: list[tuple[int, ...]] = []
    for n in reversed(shape):
        k = max(1, min(n, cells))
        chunks.append((k,) * (n // k) + ((n % k,) if n % k else ()))
        cells = cells // n if k == n else 1
    return tuple(reversed(chunks))


#: Bytes of fields a dask block holds (psi_re and psi_im of its cells).
FIELD_BLOCK_BYTES = 4 * 2**20


def _field_vars(
    sources: np.ndarray, dims: tuple[str, ...], xy: tuple[np.ndarray, np.ndarray], shape: tuple
) -> tuple[dict[str, Any], dict[str, Any]]:
    """``psi_re``, ``psi_im`` on ``dims`` + (y, x) and the x, y coords: dask arrays read from
    ``sources`` (:func:`_field_block`) when computed, :data:`FIELD_BLOCK_BYTES` a block, so
    the fields are never all in memory."""
    import dask.array as da

    cells = max(1, FIELD_BLOCK_BYTES // (2 * 4 * int(np.prod(shape))))
    chunks = ((2,), *_block_chunks(sources.shape, cells), *((n,) for n in shape))
    both = da.map_blocks(
        _field_block,
        sources=sources,
        shape=tuple(shape),
        name=f"cube-fields-{uuid.uuid4().hex}",
        chunks=chunks,
        dtype=np.float32,
        meta=np.empty((0,) * len(chunks), dtype=np.float32),
    )
    data: dict[str, Any] = {}
    for i, name in enumerate(_FIELDS):
        part = "real" if i == 0 else "imaginary"
        data[name] = (
            (*dims, "y", "x"),
            both[i],
            {"long_name": f"{part} part of the final order parameter psi", "units": "1"},
        )
    x, y = xy
    coords = {
        "x": ("x", x, {"long_name": "x position (cell centres, periodic)", "units": "1"}),
        "y": ("y", y, {"long_name": "y position (cell centres, periodic)", "units": "1"}),
    }
    return data, coords


def _sources(shape: tuple[int, ...], psi: dict[tuple[int, ...], Any]) -> np.ndarray:
    """The block sources (:func:`_field_block`) of a grid of ``shape``: of each cell in
    ``psi`` its record's ``psi`` (an array, or the state file: ``(file, ())``), or a
    ``(file, index)`` given for it; None elsewhere."""
    out = np.full(shape, None, dtype=object)
    for cell, source in psi.items():
        out[cell] = (source, ()) if isinstance(source, Path) else source
    return out


def _first_fields(recs: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The record of the first point with fields (its ``xy``, ``shape``), None if none has."""
    return next((r for r in recs if r["psi"] is not None), None)


def point_dataset(
    points: pd.DataFrame, recs: list[dict[str, Any]], *, fields: bool, drift: bool
) -> xr.Dataset:
    """The records stacked along dim ``point``, the axes as coordinates (seed int32); the
    fields (lazy, :func:`_field_vars`) last."""
    data = {**_scalar_vars(recs, drift), **_feature_vars(recs)}
    if SWEEP in points:
        start = np.array([r["start"] for r in recs], dtype=object)
        data["start"] = ("point", start, _SCALAR_ATTRS["start"])
    coords: dict[str, Any] = {a: ("point", points[a].to_numpy()) for a in cube_axes(points)}
    coords["seed"] = ("point", points["seed"].to_numpy().astype(np.int32))
    for axis, name in DERIVED_AXES.items():  # e.g. epsilon: the gamma each solve used
        if axis in points and name not in points:
            run = np.array([r.get("run", {}).get(name, np.nan) for r in recs], dtype=float)
            coords[name] = ("point", run, RUN_COORD_ATTRS[name])
    first = _first_fields(recs) if fields else None
    if first is not None:
        states = {(j,): r["psi"] for j, r in enumerate(recs) if r["psi"] is not None}
        field_data, field_coords = _field_vars(
            _sources((len(recs),), states), ("point",), first["xy"], first["shape"]
        )
        data.update(field_data)
        coords.update(field_coords)
    return xr.Dataset(data, coords=coords)


def _unstack(flat: xr.Dataset, points: pd.DataFrame) -> xr.Dataset:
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
        ds[a].attrs = AXIS_ATTRS[a]
    return ds


def _cube_attrs(flat: xr.Dataset, attrs: Mapping[str, Any] | None) -> dict[str, Any]:
    """The cube's global attributes: CF, provenance, status counts, the study's ``attrs``."""
    counts = {k: int((flat["status"] == v).sum()) for k, v in STATUS_FLAGS.items()}
    # the version of the inputs (pglsolver.study.provenance checked them), never assumed
    version = (attrs or {}).get("numerics_version", NUMERICS_VERSION)
    return clean_attrs(
        {
            "Conventions": CUBE_CONVENTIONS,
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
            "history": history_line("pglsolver.study.cube.merge"),
        }
    )


def _points_file(flat: xr.Dataset, axes: list[str], attrs: Mapping[str, Any]) -> xr.Dataset:
    """The point-indexed form written to ``points.nc``: ``point`` numbered in grid order."""
    pts = flat.assign_coords(point=np.arange(flat.sizes["point"], dtype=np.int32))
    pts["point"].attrs = {"long_name": "index of the point in the study's point list"}
    for a in axes:
        pts[a].attrs = AXIS_ATTRS[a]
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
) -> xr.Dataset:
    """Build the cube of ``points`` (columns :data:`AXES`, ``sweep``) from ``runs_dir/<point>/``.

    Per point the state file gives status, times and fields, the label file the class and
    features (and with ``drift`` the drift file ``v``, ``v_stderr``). The records are stacked
    along ``point``, indexed by the axes and unstacked into the grid (cells of the product of
    the axes that are not among ``points`` — an irregular, refined grid — are ``not_run``).
    Written atomically to ``out`` when given; ``points_out`` gets the point-indexed form
    (:func:`point_form`).
    """
    import dask

    recs = read_points(points, runs_dir, fields=fields, drift=drift)
    flat = point_dataset(points, recs, fields=fields, drift=drift)
    # the grid form of everything but the fields; their grid form reads each cell's state file
    scalars = flat.drop_vars([*_FIELDS, "x", "y"], errors="ignore")
    ds = _unstack(scalars.assign({_RECORD: ("point", np.arange(len(recs)))}), points)
    where = ds[_RECORD].values
    ds = ds.drop_vars(_RECORD)
    cell = {int(where[c]): c for c in zip(*np.nonzero(where >= 0), strict=True)}  # of a record
    first = _first_fields(recs) if fields else None
    if first is not None:
        states = {cell[j]: r["psi"] for j, r in enumerate(recs) if r["psi"] is not None}
        field_data, field_coords = _field_vars(
            _sources(where.shape, states), tuple(cube_axes(points)), first["xy"], first["shape"]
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
                flat = flat.assign(
                    _field_vars(
                        _sources((len(recs),), in_cube), ("point",), first["xy"], first["shape"]
                    )[0]
                )
            pts = _points_file(flat, cube_axes(points), ds.attrs)
            write_atomic(pts, points_out, encoding=cube_encoding(pts, chunked=False))
    return ds


def point_form(cube: xr.Dataset, *, solved_only: bool = False) -> xr.Dataset:
    """A cube as a list of points: dim ``point``, the axes (omega, gamma, …) as coordinates.

    Every cell of the cube becomes a point (an irregular grid's filler cells are ``not_run``);
    ``solved_only`` keeps the points with a state file (status other than ``not_run``). The
    study's own point list, without filler cells, is ``points.nc`` (:func:`open_points`).
    """
    axes = cube_axes(cube)
    flat = cube.stack(point=axes).reset_index("point")
    flat = flat.assign_coords(point=np.arange(flat.sizes["point"], dtype=np.int32))
    if solved_only:
        flat = flat.isel(point=np.flatnonzero(flat["status"].values != Status.NOT_RUN.flag))
    return flat


def open_points(path: str | os.PathLike) -> xr.Dataset:
    """Open ``points.nc`` (written by :func:`merge` with ``points_out``), loaded."""
    path = Path(path)
    if not path.is_file():
        raise QueryError(f"{path}: no such points file")
    expect_kind(path, "points", "points")
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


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
        elif var.dtype.kind == "f":
            e.update(zlib=True, complevel=4)
            if chunked and var.dims[-2:] == ("y", "x"):
                e["chunksizes"] = (1,) * len(axes) + tuple(var.shape[-2:])
            elif chunked:
                e["chunksizes"] = grid_shape
        enc[name] = e
    return enc


def open_cube(path: str | os.PathLike) -> xr.Dataset:
    """Open a cube lazily: every data variable is a dask array chunked as on disk.

    Refuses a file that is not a cube (a run file, a corrupt file: ParameterError) and warns
    when its ``numerics_version`` differs from this pglsolver's (:func:`check_version`).
    """
    path = Path(path)
    if not path.is_file():
        raise QueryError(f"{path}: no such cube file")
    expect_kind(path, "cube", "cube")
    ds = xr.open_dataset(path, engine="netcdf4", chunks={})
    from pglsolver.study.provenance import check_version

    check_version(ds.attrs, str(path))
    return ds
