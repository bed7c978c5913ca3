"""Queries of a result cube: points by axis values (exact or nearest) and by class or status.

``pgl query`` prints what :func:`query` returns; :func:`select` is the sub-cube behind it.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_FLAGS, flag_names
from pglsolver.cube.shape import cube_axes
from pglsolver.errors import QueryError, finite_number
from pglsolver.io import STATUS_FLAGS
from pglsolver.study.axes import TEXT_AXES

__all__ = ["ESSENTIALS", "QueryError", "essentials", "query", "run_files", "select"]

#: The columns ``pgl query`` prints by default (after the axes); the features on request.
ESSENTIALS: tuple[str, ...] = (
    "pattern", "confidence", "status", "t_reached", "failure_reason", "run_file",
)  # fmt: skip


def _match(
    ds: xr.Dataset, name: str, value: Any, nearest: bool, notes: list[str] | None = None
) -> Any:
    """The coordinate value of axis ``name`` that ``value`` selects (QueryError otherwise).
    A number axis (the grid axes, and model axes such as a density cube's K) takes the nearest
    value with ``nearest``; an exact tie takes the smaller value and says so in ``notes``."""
    if name not in ds.dims:
        raise QueryError(
            f"{name}={value!r}: the cube has no axis {name!r} (axes: {', '.join(cube_axes(ds))})"
        )
    coord = ds[name].values
    if name in TEXT_AXES:
        if str(value) not in [str(c) for c in coord]:
            raise QueryError(
                f"{name}={value!r}: not in the cube (values: {', '.join(map(str, coord))})"
            )
        return str(value)
    v = finite_number(name, value, QueryError)
    c = coord.astype(float)
    lo, hi = float(c.min()), float(c.max())
    tol = 1e-9 * max(1.0, abs(v))
    if v < lo - tol or v > hi + tol:
        raise QueryError(f"{name}={value!r}: outside the cube's range [{lo:g}, {hi:g}]")
    d = np.abs(c - v)
    i = int(np.argmin(d))
    if d[i] > tol and not nearest:
        raise QueryError(
            f"{name}={value!r}: not a grid value (nearest: {c[i]:g}); "
            "use --nearest (nearest=True) to take the nearest point"
        )
    tied = np.flatnonzero(np.abs(d - d[i]) <= 1e-12 * max(1.0, abs(v)))
    if d[i] > tol and len(tied) > 1:
        i = int(tied[np.argmin(c[tied])])
        if notes is not None:
            notes.append(f"{name}={value!r} lies halfway between the grid values "
                         f"{' and '.join(f'{c[j]:g}' for j in sorted(tied, key=lambda j: c[j]))}"
                         f": took the smaller, {c[i]:g}")  # fmt: skip
    return coord[i]


def select(
    ds: xr.Dataset,
    sel: Mapping[str, Any],
    *,
    nearest: bool = False,
    notes: list[str] | None = None,
) -> xr.Dataset:
    """The sub-cube at the given axis values (exact grid values, or the nearest ones; a tie
    broken is said in ``notes``)."""
    idx = {
        name: _match(ds, name, value, nearest, notes)
        for name, value in sel.items()
        if value is not None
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
    one class/status. A tie that ``nearest`` broke is said in the table's ``attrs["notes"]``.
    """
    notes: list[str] = []
    sub = select(ds, sel or {}, nearest=nearest, notes=notes)
    axes = cube_axes(sub)
    scalars = [n for n, v in sub.data_vars.items() if set(v.dims) <= set(axes)]
    df = sub[scalars].to_dataframe().reset_index()
    names = flag_names(sub["pattern"].attrs)  # the cube's own table
    df["pattern"] = [names.get(int(c), "?") for c in df["pattern"]]
    inv = {v: k for k, v in STATUS_FLAGS.items()}
    df["status"] = [inv[int(c)] for c in df["status"]]
    if pattern is not None:
        known = dict.fromkeys([*PATTERN_FLAGS, *names.values()])
        if pattern not in known:
            raise QueryError(f"pattern={pattern!r}: unknown class; one of {', '.join(known)}")
        df = df[df["pattern"] == pattern]
    if status is not None:
        if status not in STATUS_FLAGS:
            raise QueryError(f"status={status!r}: unknown; one of {', '.join(STATUS_FLAGS)}")
        df = df[df["status"] == status]
    lead = [*axes, "pattern", "confidence", "status"]
    out = df[lead + [c for c in df.columns if c not in lead]].reset_index(drop=True)
    out.attrs["notes"] = notes
    return out


def run_files(df: pd.DataFrame, cube: str | os.PathLike, axes: list[str]) -> list[str]:
    """The run file (``runs/<point>/state.nc`` beside the cube) of each row of a :func:`query`
    table, whose point is its values of ``axes`` (the cube's :func:`cube_axes`, not derived
    columns such as a density cube's gamma); an empty string where the point has none
    (not_run, or the run files were removed)."""
    from pglsolver.study.layout import StudyLayout

    layout = StudyLayout.of_cube(cube)
    out = []
    for _, row in df.iterrows():
        f = layout.state({a: row[a] for a in axes})
        out.append(str(f) if f.is_file() else "")
    return out


def essentials(df: pd.DataFrame) -> pd.DataFrame:
    """The axes and :data:`ESSENTIALS` columns of a :func:`query` table (no features)."""
    keep = [c for c in df.columns if c in (*cube_axes(df), *ESSENTIALS)]
    return df[keep]
