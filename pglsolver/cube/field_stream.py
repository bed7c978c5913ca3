"""The cube's final fields as dask arrays, read block by block from where they are.

A block holds at most :data:`FIELD_BLOCK_BYTES` of ``psi_re``, ``psi_im``; each cell's source is
the array the point reader kept, or a file and an index (a state file, or the cube itself when
``points.nc`` is written), read when the block is computed under xarray's netCDF lock (its
private ``xarray.backends.locks``: netCDF4 and HDF5 are not thread-safe). So the merge's memory
stays bounded on a study of any size.
"""

from __future__ import annotations

import uuid
from pathlib import Path
from typing import Any

import netCDF4
import numpy as np
from xarray.backends.locks import HDF5_LOCK, NETCDFC_LOCK, combine_locks

from pglsolver.cube.point_reader import FIELDS, read_fields

#: netCDF4 (the C library) is not thread-safe: a field block reads under xarray's own lock.
_NC_LOCK = combine_locks([NETCDFC_LOCK, HDF5_LOCK])


def field_block(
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
                    block[(slice(None), *idx)] = read_fields(nc, source[1], shape)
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


def field_vars(
    sources: np.ndarray,
    dims: tuple[str, ...],
    xy: tuple[np.ndarray, np.ndarray],
    shape: tuple,
    box_units: bool = False,
) -> tuple[dict[str, Any], dict[str, Any]]:
    """``psi_re``, ``psi_im`` on ``dims`` + (y, x) and the x, y coords: dask arrays read from
    ``sources`` (:func:`field_block`) when computed, :data:`FIELD_BLOCK_BYTES` a block, so
    the fields are never all in memory. ``box_units``: x, y are in units of each point's box
    side (the boxes differ between points)."""
    import dask.array as da

    cells = max(1, FIELD_BLOCK_BYTES // (2 * 4 * int(np.prod(shape))))
    chunks = ((2,), *_block_chunks(sources.shape, cells), *((n,) for n in shape))
    both = da.map_blocks(
        field_block,
        sources=sources,
        shape=tuple(shape),
        name=f"cube-fields-{uuid.uuid4().hex}",
        chunks=chunks,
        dtype=np.float32,
        meta=np.empty((0,) * len(chunks), dtype=np.float32),
    )
    data: dict[str, Any] = {}
    for i, name in enumerate(FIELDS):
        part = "real" if i == 0 else "imaginary"
        data[name] = (
            (*dims, "y", "x"),
            both[i],
            {"long_name": f"{part} part of the final order parameter psi", "units": "1"},
        )
    x, y = xy
    coords = {
        a: (a, v, {"long_name": f"{a} position{of_box} (cell centres, periodic)", "units": "1"})
        for a, v, of_box in (("x", x, " / Lx" * box_units), ("y", y, " / Ly" * box_units))
    }
    return data, coords


def field_sources(shape: tuple[int, ...], psi: dict[tuple[int, ...], Any]) -> np.ndarray:
    """The block sources (:func:`field_block`) of a grid of ``shape``: of each cell in
    ``psi`` its record's ``psi`` (an array, or the state file: ``(file, ())``), or a
    ``(file, index)`` given for it; None elsewhere."""
    out = np.full(shape, None, dtype=object)
    for cell, source in psi.items():
        out[cell] = (source, ()) if isinstance(source, Path) else source
    return out


def first_fields(recs: list[dict[str, Any]]) -> dict[str, Any] | None:
    """The record of the first point with fields (its ``xy``, ``shape``), None if none has."""
    return next((r for r in recs if r["psi"] is not None), None)
