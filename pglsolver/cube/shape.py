"""The shape of a cube: its point axes, the plane a figure draws, its panels, a panel's points.

One home for what figures, queries and the CLI ask of a cube's shape. Every function works on a
cube (dims ``omega, gamma, b, ...``) and on its point form (dim ``point``, the axes as
coordinates: ``points.nc``, :func:`pglsolver.cube.read.point_form`).
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.io import study_config_of
from pglsolver.numerics.models import DEFAULT_MODEL, model_class
from pglsolver.numerics.models.parameters import AXIS
from pglsolver.status import Status
from pglsolver.study.points import ALL_AXES, DERIVED_AXES, MODEL_AXES, ONSET_AXIS, SWEEP


def cube_axes(ds: xr.Dataset | pd.DataFrame) -> list[str]:
    """The point dims of a cube (or the columns of a point table that become them): those
    of :data:`~pglsolver.study.points.ALL_AXES` it has (:data:`AXES`, or with ``epsilon`` and
    model axes), plus ``sweep`` last in a hysteresis cube."""
    names = ds.columns if isinstance(ds, pd.DataFrame) else ds.dims
    return [a for a in (*ALL_AXES, SWEEP) if a in names]


def axis_values(ds: xr.Dataset, a: str) -> np.ndarray:
    """The values of axis ``a``: the dim's (a cube) or the distinct ones in order (point form)."""
    v = ds[a].values
    return pd.unique(v) if "point" in ds.dims else v


def figure_axes(ds: xr.Dataset) -> list[str]:
    """The point axes of a cube (its dims) or of a point form (its coordinates), in
    :data:`~pglsolver.study.points.ALL_AXES` order, ``sweep`` last; the coordinate a derived
    axis adds (``gamma`` of an ``epsilon`` axis) is none."""
    names = ds.coords if "point" in ds.dims else ds.dims
    derived = {v for k, v in DERIVED_AXES.items() if k in names}
    return [a for a in (*ALL_AXES, SWEEP) if a in names and a not in derived]


def plane_axes(ds: xr.Dataset) -> tuple[str, str]:
    """The (x, y) axes of a figure's plane: the first two number axes of the cube's model
    (attribute ``model``, none: pgle; pgle and density: (ω, γ)), with ``epsilon`` in place of
    γ where the cube has it, and the first model axis that varies (the density model's K,
    ...) in place of x where x has one value or the model has no lines 1–7 over it (see
    :func:`~pglsolver.study.schema.has_eq1_lines`); the axes left out split panels."""
    from pglsolver.study.schema import has_eq1_lines

    model = ds.attrs.get("model") or DEFAULT_MODEL
    cls = model_class(model) or model_class(DEFAULT_MODEL)
    first = [p.name for p in cls.parameters if p.role == AXIS and p.kind is float][:2]
    if len(first) < 2:
        raise ValueError(f"model {model}: a figure's plane needs two number axes, it has {first}")
    axes = figure_axes(ds)
    varying = [a for a in axes if a in MODEL_AXES.get(model, ()) and len(axis_values(ds, a)) > 1]
    over_x = has_eq1_lines(model) and len(axis_values(ds, first[0])) > 1
    x = varying[0] if varying and not over_x else first[0]
    y = ONSET_AXIS if ONSET_AXIS in axes and DERIVED_AXES[ONSET_AXIS] == first[1] else first[1]
    return x, y


def panels(ds: xr.Dataset) -> list[dict[str, Any]]:
    """One selection per panel: every b, and every value of another axis that varies (every
    axis off the plane of :func:`plane_axes`).

    Works on a cube and on its point form (dim ``point``, :func:`select` picks a panel).
    """
    plane = plane_axes(ds)
    present = [a for a in figure_axes(ds) if a not in plane]
    axes = [a for a in present if a == "b" or len(axis_values(ds, a)) > 1]
    fixed = {a: axis_values(ds, a)[0] for a in present if a not in axes}
    combos = itertools.product(*(axis_values(ds, a) for a in axes))
    return [{**fixed, **dict(zip(axes, vals, strict=True))} for vals in combos]


def select(ds: xr.Dataset, sel: Mapping[str, Any]) -> xr.Dataset:
    """The part of a cube (``ds.sel``) or of a point form (the matching points) in ``sel``."""
    if "point" not in ds.dims:
        return ds.sel(sel)
    keep = np.ones(ds.sizes["point"], bool)
    for a, v in sel.items():
        keep &= ds[a].values == v
    return ds.isel(point=np.flatnonzero(keep))


def is_point_form(ds: xr.Dataset) -> bool:
    """Whether to draw ``ds`` as points, not grid cells: a point form (``points.nc``), or a
    cube of a study with extra (refined) points — a union grid whose filler is not_run."""
    if "point" in ds.dims:
        return True
    cfg = study_config_of(ds.attrs)
    if cfg is not None:
        return bool(cfg.get("points") or cfg.get("point_files"))
    st = ds["status"].values  # no provenance: not_run cells beside solved ones = filler
    return bool((st == Status.NOT_RUN.flag).any() and (st != Status.NOT_RUN.flag).any())


def is_sweep(ds: xr.Dataset) -> bool:
    """Whether the (ω, γ) plane of ``ds`` (:func:`plane_axes`) is a line or a point: a 1-D
    sweep, a drift study."""
    return min(len(axis_values(ds, a)) for a in plane_axes(ds)) < 2
