"""Adaptive refinement of a study at pattern-class boundaries in (omega, gamma).

A result cube (:mod:`pglsolver.cube.merge`) classifies every solved point. :func:`boundary_edges`
walks each grid line of the cube — omega varying at fixed (gamma, b, q, Phi, init, seed), and
gamma varying at fixed (omega, b, q, Phi, init, seed) — and pairs consecutive *solved* points
(status ok, not_converged or provisional) whose pattern classes differ. :func:`refine_points`
puts new points on each such edge: ``--levels n`` gives the ``2^n − 1`` equally spaced
interior points ``lo + k (hi − lo) / 2^n``, k = 1 … 2^n − 1, i.e. the edge subdivided n times in
one round.
Repeating rounds of ``levels = 1`` is bisection (one point per boundary edge and round), the
cheapest way to the same resolution; larger ``levels`` trade points for fewer rounds.

Rules:

* Points with status ``not_run`` are absent (a cube merged from a refined point list is a union
  grid with most cells not_run); failed and not applicable points (status ``failed``,
  ``not_applicable``) are on the line but have no class: an edge touching one is not refined,
  and no edge reaches across it.
* A cell of a cube whose seeds were collapsed (:func:`pglsolver.cube.seeds.collapse_seeds`) and
  disagree (``seed_dependent``) is treated the same way: its class is chance, so it bounds
  nothing.
* New values are canonically rounded with :func:`pglsolver.study.points.canonical` (10
  significant digits of the axis's largest magnitude, the same rounding as the grid), so equal
  points give equal paths; a new point equal to a solved point of the cube, or to another new
  point, is listed once / not at all.

The new points go to a point-list fragment (:func:`pglsolver.study.points.write_fragment`) that a
next round passes as ``point_files``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.errors import ParameterError, PglError
from pglsolver.io import SOLVED_STATUSES, STATUS_FLAGS, Status
from pglsolver.study.points import AXES, FLOAT_AXES, round_like, typed

__all__ = [
    "REFINE_AXES",
    "RefineError",
    "boundary_edges",
    "locate_boundaries",
    "refine_points",
]

#: The axes along which boundaries are found and refined.
REFINE_AXES: tuple[str, ...] = ("omega", "gamma")

_STATUS_OK = tuple(STATUS_FLAGS[s] for s in SOLVED_STATUSES)
_STATUS_NOT_RUN = Status.NOT_RUN.flag


class RefineError(PglError, ValueError):
    """A cube or fragment that cannot be refined / read; the message names the file or key."""


def _points_table(cube: xr.Dataset) -> pd.DataFrame:
    """Solved or failed points of the cube: columns AXES, pattern, status (not_run dropped)."""
    missing = [a for a in AXES if a not in cube.dims]
    other = [str(d) for d in cube.dims if d not in AXES and d not in ("x", "y", "sweep")]
    if other and "pattern" in cube and "status" in cube:
        model = cube.attrs.get("model", "?")
        raise RefineError(
            f"cube: a {model} study over ({', '.join(other)}) cannot be refined: refinement "
            f"fragments hold points in {', '.join(AXES)} only; add values to the config's "
            f"grid.{other[0]} (or grid.{other[-1]}) instead and rerun the study"
        )
    if missing or "pattern" not in cube or "status" not in cube:
        what = [*missing] + [v for v in ("pattern", "status") if v not in cube]
        raise RefineError(f"cube: lacks {', '.join(what)} (not a pglsolver result cube)")
    names = ["pattern", "status", *(["seed_dependent"] if "seed_dependent" in cube else [])]
    sub = cube[names].load()
    df = sub.to_dataframe().reset_index()
    df = df[df["status"].astype(int) != _STATUS_NOT_RUN].copy()
    df["pattern"] = df["pattern"].astype(int)
    df["status"] = df["status"].astype(int)
    df["init"] = df["init"].astype(str)
    df["seed"] = df["seed"].astype("int64")
    for a in FLOAT_AXES:
        df[a] = df[a].astype(float)
    return df.reset_index(drop=True)


def boundary_edges(cube: xr.Dataset, axes: tuple[str, ...] = REFINE_AXES) -> pd.DataFrame:
    """Pairs of consecutive solved points along each grid line whose classes differ (a
    seed-dependent cell of a collapsed cube is no solved point).

    Returns one row per edge: ``axis`` (the varying axis), the coordinates :data:`AXES` of the
    lower point, ``hi`` (the upper value along ``axis``), ``pattern_lo`` and ``pattern_hi``
    (flag values of :mod:`pglsolver.analysis.patterns`).
    """
    df = _points_table(cube)
    rows: list[dict[str, Any]] = []
    for axis in axes:
        if axis not in REFINE_AXES:
            raise ParameterError("axes", axis, f"must be among {', '.join(REFINE_AXES)}")
        others = [a for a in AXES if a != axis]
        for _, line in df.groupby(others, sort=True):
            line = line.sort_values(axis)
            vals = line[axis].to_numpy()
            pat = line["pattern"].to_numpy()
            ok = np.isin(line["status"].to_numpy(), _STATUS_OK) & (pat >= 0)
            if "seed_dependent" in line:
                ok &= line["seed_dependent"].to_numpy() == 0
            recs = line[list(AXES)].to_dict("records")
            for i in range(len(vals) - 1):
                if ok[i] and ok[i + 1] and pat[i] != pat[i + 1]:
                    rows.append(
                        {"axis": axis, **recs[i], "hi": float(vals[i + 1]),
                         "pattern_lo": int(pat[i]), "pattern_hi": int(pat[i + 1])}
                    )  # fmt: skip
    cols = ["axis", *AXES, "hi", "pattern_lo", "pattern_hi"]
    return pd.DataFrame(rows, columns=cols)


def locate_boundaries(cube: xr.Dataset, axis: str = "omega") -> pd.DataFrame:
    """Boundary positions along ``axis``: the midpoint of each boundary edge and its half-width.

    Columns: the fixed axes, ``position`` = (lo + hi)/2, ``error`` = (hi − lo)/2 (the bracket),
    ``pattern_lo``, ``pattern_hi``. The resolution of a refined cube is that of its finest
    edges, which is what :func:`refine_points` buys.
    """
    e = boundary_edges(cube, (axis,))
    out = e[[a for a in AXES if a != axis]].copy()
    out["position"] = 0.5 * (e[axis] + e["hi"])
    out["error"] = 0.5 * (e["hi"] - e[axis])
    out["pattern_lo"] = e["pattern_lo"]
    out["pattern_hi"] = e["pattern_hi"]
    return out.reset_index(drop=True)


def refine_points(cube: xr.Dataset, levels: int = 1) -> pd.DataFrame:
    """New points at the class boundaries of ``cube`` in (omega, gamma).

    Parameters
    ----------
    cube
        A result cube (``pglsolver.cube.read.open_cube``), full grid or a union of refined rounds.
    levels
        Each boundary edge [lo, hi] gets the ``2^levels − 1`` interior points
        ``lo + k (hi − lo) / 2^levels``.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`AXES` (dtypes as :func:`pglsolver.study.config.grid`), canonically
        rounded, sorted, without duplicates and without any solved point of the cube.
    """
    if isinstance(levels, bool) or not float(levels).is_integer() or not 1 <= levels <= 10:
        raise ParameterError("levels", levels, "must be an integer from 1 to 10")
    levels = int(levels)
    edges = boundary_edges(cube)
    frac = np.arange(1, 2**levels) / 2**levels
    rows: list[dict[str, Any]] = []
    for e in edges.to_dict("records"):
        lo, hi = float(e[e["axis"]]), float(e["hi"])
        for f in frac:
            rows.append({**{a: e[a] for a in AXES}, e["axis"]: lo + f * (hi - lo)})
    new = typed(pd.DataFrame(rows, columns=list(AXES)))
    if new.empty:
        return new
    for a in REFINE_AXES:
        new[a] = round_like(new[a].to_numpy(), cube[a].values)
    existing = _points_table(cube)[list(AXES)]
    key = list(AXES)
    new = new.drop_duplicates(key)
    merged = new.merge(existing.drop_duplicates(key), on=key, how="left", indicator=True)
    new = merged[merged["_merge"] == "left_only"][key]
    return typed(new.sort_values(key).reset_index(drop=True))
