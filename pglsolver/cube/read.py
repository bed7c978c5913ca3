"""Reading a result cube: lazy opening, the points file, a cube as a list of points."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from pglsolver.cube.shape import cube_axes
from pglsolver.errors import QueryError
from pglsolver.io import Status, expect_kind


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
