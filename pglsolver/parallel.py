"""Work over many files on the cores a job was given: contiguous chunks, one per process.

The merge reads every point's files twice (the audit of :mod:`pglsolver.study.provenance`,
then :mod:`pglsolver.cube.point_reader`), ~10 ms a point of opening netCDF files, while the
study waits for it on every other core. :func:`map_chunks` gives each of ``workers`` processes
a contiguous slice of the items and concatenates their results in the items' order, so the
result is the one a single process gives. The extra processes are spawned, not forked: the
parent may hold netCDF/HDF5 files open (xarray caches its handles), which a forked child must
not share.
"""

from __future__ import annotations

import itertools
import multiprocessing
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any, TypeVar

T = TypeVar("T")
R = TypeVar("R")

#: below this many items (files) per process a spawned interpreter (~1.5 s CPU of imports) does
#: not pay: a 396-point study (632 files) merges in one process
MIN_PER_WORKER = 500


def map_chunks(
    func: Callable[..., list[R]], items: Sequence[T], workers: int, *args: Any
) -> list[R]:
    """``func(chunk, *args)`` over ``workers`` contiguous chunks of ``items``, concatenated in
    order; the first chunk in this process, the others in spawned ones (``func`` and its
    arguments must be picklable: a module-level function). One process where there are fewer
    than :data:`MIN_PER_WORKER` items a process."""
    n = max(1, min(int(workers), len(items) // MIN_PER_WORKER))
    if n == 1:
        return list(func(items, *args))
    bounds = [round(i * len(items) / n) for i in range(n + 1)]
    chunks = [items[a:b] for a, b in itertools.pairwise(bounds)]
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(n - 1, mp_context=spawn) as pool:
        rest = [pool.submit(func, chunk, *args) for chunk in chunks[1:]]
        out = list(func(chunks[0], *args))
        for fut in rest:
            out.extend(fut.result())
    return out


__all__ = ["MIN_PER_WORKER", "map_chunks"]
