"""Chance made visible: each cell's class fractions over its seeds.

Above line 7 a noise start's final state is partly chance (flat, interfaces or super-oscillons,
docs/numerics.md "Stationary states"), so one seed per cell draws one sample as if it were the
phase. With a seed axis, :func:`seed_fractions` gives for each cell (every point axis of the
cube but ``seed``) the fraction of its solved seeds (status ok, provisional or not_converged:
the points with a final field) in each class, their number, the majority class and whether the
seeds disagree; :func:`fractions_table` is the same as one row per cell, :func:`chance_table`
adds γ − line 7 and :func:`pooled_fractions` pools it in bands of γ − line 7. :func:`collapse_seeds`
is the cube seen through them: each cell drawn as its majority class and marked where the seeds
disagree, the form the phase diagram and the boundary table read.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.analysis.patterns import NOT_RUN, flag_attrs, flag_names, pattern_code
from pglsolver.cube.shape import cube_axes
from pglsolver.status import SOLVED_STATUSES, STATUS_FLAGS, Status

__all__ = ["SEED", "chance_table", "collapse_seeds", "fractions_table", "has_seeds",
           "pooled_fractions", "seed_fractions"]  # fmt: skip

SEED = "seed"


def has_seeds(cube: xr.Dataset) -> bool:
    """Whether ``cube`` has a seed axis of more than one value (a cube, not a point form)."""
    return SEED in cube.dims and cube.sizes[SEED] > 1


def seed_fractions(cube: xr.Dataset) -> xr.Dataset:
    """Per cell: ``class_fraction`` (dims ``class`` and the cell's axes; NaN where no seed was
    solved), ``n_seeds`` (solved seeds), ``majority`` (the class code of the largest fraction,
    the smaller registry code on a tie; ``not_run`` where none was solved) and ``seed_dependent`` (1
    where the solved seeds are not all of one class). The cube's own flag table decodes its
    ``pattern`` codes. ValueError where the cube has no seed axis."""
    if SEED not in cube.dims:
        raise ValueError(
            f"the cube has no {SEED!r} axis (axes: {', '.join(cube_axes(cube))}): class "
            "fractions over seeds need a study with several seeds (grid.seed)"
        )
    cube = cube[["pattern", "status"]].load()  # a lazy cube too (argmax's indexer)
    table = flag_names(cube["pattern"].attrs)  # the cube's codes -> names
    # in the registry's order, so that a tie goes to the same class whatever the cube's table
    names = dict(sorted(((c, n) for c, n in table.items() if n != NOT_RUN),
                        key=lambda cn: pattern_code(cn[1])))  # fmt: skip
    solved_flags = [STATUS_FLAGS[s] for s in SOLVED_STATUSES]
    solved = cube["status"].isin(solved_flags)
    n = solved.sum(SEED)
    counts = xr.concat([((cube["pattern"] == code) & solved).sum(SEED) for code in names],
                       dim=pd.Index(list(names.values()), name="class"))  # fmt: skip
    frac = (counts / n).where(n > 0)
    best = counts.argmax("class")  # the first of the largest: the smaller code
    codes = np.array([pattern_code(c) for c in names.values()], dtype=np.int8)
    majority = xr.where(n > 0, xr.DataArray(codes, dims="class").isel({"class": best}),
                        pattern_code(NOT_RUN))  # fmt: skip
    dependent = ((counts > 0).sum("class") > 1).astype(np.int8)
    return xr.Dataset(
        {
            "class_fraction": frac.assign_attrs(
                long_name="fraction of the cell's solved seeds in each class", units="1"
            ),
            "n_seeds": n.astype(np.int32).assign_attrs(
                long_name="seeds of the cell with a final field (ok, provisional, not_converged)",
                units="1",
            ),
            "majority": majority.astype(np.int8).assign_attrs(
                flag_attrs(), long_name="the class most of the cell's seeds end in"
            ),
            "seed_dependent": dependent.assign_attrs(
                long_name="1 where the cell's solved seeds end in more than one class",
                units="1",
            ),
        },
        attrs={"comment": "pglsolver.cube.seeds.seed_fractions of the cube"},
    )


def fractions_table(cube: xr.Dataset) -> pd.DataFrame:
    """:func:`seed_fractions` as one row per cell: its axes, ``n_seeds``, one
    ``fraction_<class>`` column per class that some cell's seed ends in, ``majority`` (the
    class name) and ``seed_dependent``."""
    ds = seed_fractions(cube)
    frac = ds["class_fraction"]
    seen = [str(c) for c in frac["class"].values if bool((frac.sel({"class": c}) > 0).any())]
    cols = {f"fraction_{c}": frac.sel({"class": c}, drop=True) for c in seen}
    flat = xr.Dataset({"n_seeds": ds["n_seeds"], **cols, "majority": ds["majority"],
                       "seed_dependent": ds["seed_dependent"]})  # fmt: skip
    df = flat.to_dataframe().reset_index()
    table = flag_names(ds["majority"].attrs)
    df["majority"] = [table[int(v)] for v in df["majority"]]
    return df


#: A collapsed cell's status where some seed has a final field: the first of these that a
#: solved seed has (one provisional seed makes the cell provisional), else ok.
_SOLVED_ORDER = (Status.PROVISIONAL, Status.NOT_CONVERGED)
#: ... and where none has: the first of these that a seed has, else not_run.
_UNSOLVED_ORDER = (Status.FAILED, Status.NOT_APPLICABLE)


def _registry_codes(cube: xr.Dataset) -> xr.DataArray:
    """The cube's ``pattern`` in the registry's codes (its own flag table decoded)."""
    table = flag_names(cube["pattern"].attrs)
    lookup = {int(c): pattern_code(n) for c, n in table.items()}
    return xr.apply_ufunc(np.vectorize(lambda c: lookup.get(int(c), pattern_code(NOT_RUN)),
                                       otypes=[np.int8]), cube["pattern"])  # fmt: skip


def collapse_seeds(cube: xr.Dataset) -> xr.Dataset:
    """The cube with its seeds collapsed to one cell each (:func:`seed_fractions`).

    ``pattern`` is the cell's majority class (the registry's codes, ``flag_attrs``),
    ``seed_dependent`` and ``n_seeds`` say whether its solved seeds disagree and how many there
    were (their fractions: :func:`seed_fractions`); ``status`` is provisional if a solved seed is,
    else not_converged if one is, else ok, and where no seed was solved failed,
    not_applicable or not_run (the first that a seed has); ``confidence`` (if the cube has it)
    is the mean over the seeds of the majority class. The seed axis keeps one value, the
    smallest seed, whose attribute ``seeds`` lists them all, so every point axis is still a
    dimension (:mod:`pglsolver.cube.refine`). ValueError where the cube has no seed axis.
    """
    cube = cube[[v for v in ("pattern", "status", "confidence") if v in cube]].load()
    fr = seed_fractions(cube)
    solved = cube["status"].isin([STATUS_FLAGS[s] for s in SOLVED_STATUSES])
    n = fr["n_seeds"]
    status = xr.full_like(n, Status.OK.flag, dtype=np.int8)
    for st in reversed(_SOLVED_ORDER):
        status = xr.where(((cube["status"] == st.flag) & solved).any(SEED), st.flag, status)
    unsolved = xr.full_like(status, Status.NOT_RUN.flag)
    for st in reversed(_UNSOLVED_ORDER):
        unsolved = xr.where((cube["status"] == st.flag).any(SEED), st.flag, unsolved)
    status = xr.where(n > 0, status, unsolved).astype(np.int8)
    seeds = [int(s) for s in cube[SEED].values]
    out = xr.Dataset(
        {
            "pattern": fr["majority"],
            "status": status.assign_attrs(cube["status"].attrs),
            "seed_dependent": fr["seed_dependent"],
            "n_seeds": n,
        },
        attrs={**cube.attrs, "seeds": " ".join(map(str, seeds))},
    )
    if "confidence" in cube:
        mine = solved & (_registry_codes(cube) == fr["majority"])
        conf = cube["confidence"].where(mine).mean(SEED)
        out["confidence"] = conf.assign_attrs(cube["confidence"].attrs)
    out = out.expand_dims({SEED: [min(seeds)]})
    out[SEED].attrs = {
        **cube[SEED].attrs,
        "seeds": " ".join(map(str, seeds)),
        "comment": "the smallest of the seeds collapsed (attribute seeds)",
    }
    return out.transpose(*cube["pattern"].dims, ...)


def chance_table(cube: xr.Dataset, line7: pd.DataFrame | None = None) -> pd.DataFrame:
    """:func:`fractions_table` of an eq1 cube against line 7: its columns plus ``line7`` (γ of
    line 7 at the cell's ω and b, :func:`pglsolver.theory.interface_stability.line7`, or the
    ``omega``, ``b``, ``line7`` rows of ``line7``), ``gamma_minus_line7`` and ``changing`` (the
    fraction of the cell's solved seeds whose coarsening measures still changed at their end by
    more than their tolerance, ``label_change_ratio`` > 1; NaN without it)."""
    df = fractions_table(cube)
    if "b" not in df:
        df["b"] = float(cube.attrs.get("b", np.nan))
    if line7 is None:
        from pglsolver.theory.interface_stability import line7 as solve_line7

        cells = df[["omega", "b"]].drop_duplicates()
        line7 = cells.assign(line7=[float(solve_line7(w, b)) for w, b in cells.to_numpy()])
    df = df.merge(line7[["omega", "b", "line7"]], on=["omega", "b"], how="left")
    df["gamma_minus_line7"] = df["gamma"] - df["line7"]
    if "label_change_ratio" in cube:
        sub = cube[["status", "label_change_ratio"]].load()
        solved = sub["status"].isin([STATUS_FLAGS[s] for s in SOLVED_STATUSES])
        moving = (sub["label_change_ratio"] > 1) & solved
        frac = (moving.sum(SEED) / solved.sum(SEED)).where(solved.sum(SEED) > 0)
        got = frac.to_dataframe(name="changing").reset_index()[[*frac.dims, "changing"]]
        df = df.merge(got, on=[a for a in frac.dims if a in df.columns], how="left")
    else:
        df["changing"] = np.nan
    return df


def pooled_fractions(table: pd.DataFrame, edges: Sequence[float]) -> pd.DataFrame:
    """A :func:`chance_table` pooled in bands of γ − line 7 (``edges``, left-closed): per
    band its cells, seeds, the fraction of those seeds in each class (each seed counted once),
    the cells whose seeds disagree and the fraction of seeds still changing at their end."""
    frac = [c for c in table.columns if c.startswith("fraction_")]
    band = pd.cut(table["gamma_minus_line7"], list(edges), right=False)
    rows = []
    for interval, cells in table.groupby(band, observed=True, sort=True):
        n = cells["n_seeds"].to_numpy(float)
        row = {"band": f"[{interval.left:+g}, {interval.right:+g})", "cells": len(cells),
               "seeds": int(n.sum())}  # fmt: skip
        for c in frac:
            row[c] = float(np.nansum(cells[c].to_numpy(float) * n) / n.sum())
        row["seed_dependent_cells"] = int(cells["seed_dependent"].sum())
        row["changing"] = float(np.nansum(cells["changing"].to_numpy(float) * n) / n.sum())
        rows.append(row)
    return pd.DataFrame(rows)
