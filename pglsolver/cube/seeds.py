"""Chance made visible: each cell's class fractions over its seeds.

Above line 7 a noise start's final state is partly chance (flat, interfaces or super-oscillons,
docs/numerics.md "Stationary states"), so one seed per cell draws one sample as if it were the
phase. With a seed axis, :func:`seed_fractions` gives for each cell (every point axis of the
cube but ``seed``) the fraction of its solved seeds (status ok, provisional or not_converged:
the points with a final field) in each class, their number, the majority class and whether the
seeds disagree; :func:`fractions_table` is the same as one row per cell.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.analysis.patterns import NOT_RUN, flag_attrs, flag_names, pattern_code
from pglsolver.cube.shape import cube_axes
from pglsolver.status import SOLVED_STATUSES, STATUS_FLAGS

__all__ = ["SEED", "fractions_table", "seed_fractions"]

SEED = "seed"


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
