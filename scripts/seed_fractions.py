"""Chance above line 7, for docs/paper_b4.md: the class fractions over the seeds of a study
with several seeds (config/seeds_b4.yaml) against γ − line 7.

The study runs every point to its cap with a label window as long as the cap, so that none
stops early; whether a point was still changing there is then asked of its run file's label
history with the stop's own window put back
(:func:`pglsolver.analysis.convergence.change_at_end`: the stationary rule's change ratio at
the cap, > 1: still changing). Writes, into OUT: ``points.csv`` (every point: its class and
confidence at the cap and that change ratio), ``fractions.csv`` (one row per cell:
:func:`pglsolver.cube.seeds.chance_table`),
``bands.md`` (the cells pooled in bands of γ − line 7: :func:`pooled_fractions`), ``chance.png``
(:func:`pglsolver.figures.seeds.chance_figure`) and ``phase_diagram.png`` (each cell's majority
class, ringed where the seeds disagree; a point is provisional where the stationary rule finds
it still changing at the cap, ok otherwise: the study's own status, provisional everywhere,
only says that no point was allowed to stop). Seconds, from the cube alone::

    snakemake --cores 2 --configfile config/seeds_b4.yaml
    python scripts/seed_fractions.py results/seeds_b4/cube.nc docs/seeds_b4
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import xarray as xr

from pglsolver.analysis.convergence import change_at_end
from pglsolver.cube.boundaries import markdown_table
from pglsolver.cube.seeds import chance_table, pooled_fractions
from pglsolver.figures import phase_diagram
from pglsolver.figures.seeds import chance_figure
from pglsolver.figures.style import provenance
from pglsolver.io import SOLVED_STATUSES, STATUS_FLAGS, Status, write_text_atomic
from pglsolver.numerics.params import Numerics
from pglsolver.study.points import point_path

#: Bands of γ − line 7 of bands.md: below line 7, then the super-oscillons' band of paper_b4
#: (0.11–0.24 above line 7) and beyond.
BANDS = (-0.5, -0.25, 0.0, 0.1, 0.25, 0.45, 0.7)


def change_ratios(cube: xr.Dataset, runs: Path) -> xr.DataArray:
    """Each point's stationary-rule change ratio at its cap (NaN without a run file), from
    ``runs/<point>/state.nc``, with the default label window."""
    ratio = xr.full_like(cube["status"], np.nan, dtype=float)
    floor = Numerics.__dataclass_fields__["label_window"].default
    for idx in np.ndindex(ratio.shape):
        point = {d: cube[d].values[i].item() for d, i in zip(ratio.dims, idx, strict=True)}
        state = runs / point_path(point) / "state.nc"
        with xr.open_dataset(state, engine="netcdf4") as ds:
            if "label_time" in ds.dims:
                ratio[idx] = change_at_end(ds.load(), label_window=floor).ratio
    return ratio.assign_attrs(long_name="stationary rule's change ratio at the cap", units="1")


def points_csv(cube: xr.Dataset) -> str:
    """Every solved point: its axes that vary, class, confidence and change ratio at the cap."""
    from pglsolver.analysis.patterns import flag_names

    names = flag_names(cube["pattern"].attrs)
    df = cube[["pattern", "confidence", "label_change_ratio"]].to_dataframe().reset_index()
    df["pattern"] = [names[int(c)] for c in df["pattern"]]
    keep = [a for a in ("omega", "gamma", "seed") if a in df]
    df = df[[*keep, "pattern", "confidence", "label_change_ratio"]]
    return df.rename(columns={"label_change_ratio": "change_ratio"}).to_csv(
        index=False, float_format="%.6g")


def at_cap(cube: xr.Dataset) -> xr.Dataset:
    """The cube with each solved point's status from its change ratio at the cap:
    provisional above 1 (still changing), ok otherwise."""
    solved = cube["status"].isin([STATUS_FLAGS[s] for s in SOLVED_STATUSES])
    moving = cube["label_change_ratio"] > 1
    status = xr.where(solved, xr.where(moving, Status.PROVISIONAL.flag, Status.OK.flag),
                      cube["status"])  # fmt: skip
    return cube.assign(status=status.astype(np.int8).assign_attrs(cube["status"].attrs))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cube", type=Path, help="the study's cube.nc")
    ap.add_argument("out", type=Path, help="folder of the tables and pictures")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    with xr.open_dataset(args.cube, engine="netcdf4") as ds:
        names = [v for v in ("pattern", "status", "confidence", "label_change_ratio") if v in ds]
        cube = ds[names].load()
    cube["label_change_ratio"] = change_ratios(cube, args.cube.parent / "runs")
    write_text_atomic(points_csv(cube), args.out / "points.csv")
    table = chance_table(cube)
    write_text_atomic(table.to_csv(index=False, float_format="%.6g"), args.out / "fractions.csv")
    bands = pooled_fractions(table, BANDS)
    study = cube.attrs.get("study", args.cube.parent.name)
    write_text_atomic(
        f"# Class fractions over seeds against γ − line 7 — {study}\n\n"
        + markdown_table(bands)
        + "\n`fraction_<class>`: of the band's seeds (every seed once), `seed_dependent_cells`: "
        "cells whose seeds end in more than one class, `changing`: seeds whose coarsening "
        "measures still changed at their end by more than the stop's tolerance "
        "(label_change_ratio > 1).\n",
        args.out / "bands.md",
    )
    chance_figure(table, args.out / "chance.png", title=f" — {study}", meta=provenance(cube))
    phase_diagram(at_cap(cube), args.out / "phase_diagram.png")
    print(markdown_table(bands))


if __name__ == "__main__":
    main()
