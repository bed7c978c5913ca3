"""pglsolver.parallel.map_chunks: the result of one process, in the items' order, and errors of
the other processes as raised (the merge's multi-process reading is tested on real files in
tests/cube/test_merge_reader.py)."""

from __future__ import annotations

import itertools
import pickle

import pytest

from pglsolver import errors, parallel


@pytest.mark.parametrize("workers", [1, 3, 12])
def test_chunks_come_back_in_order(monkeypatch, workers):
    monkeypatch.setattr(parallel, "MIN_PER_WORKER", 1)
    items = list(range(11, 0, -1))
    assert parallel.map_chunks(list, items, workers) == items
    # sorted per chunk: the chunks are contiguous and as even as can be
    got = parallel.map_chunks(sorted, items, workers)
    n = min(workers, len(items))
    bounds = [round(i * len(items) / n) for i in range(n + 1)]
    assert got == [x for a, b in itertools.pairwise(bounds) for x in sorted(items[a:b])]


def test_few_items_stay_in_this_process():
    """Under MIN_PER_WORKER items a process no process is spawned: a function that cannot be
    pickled (a lambda) runs."""
    items = list(range(parallel.MIN_PER_WORKER + 5))
    assert parallel.map_chunks(lambda c: [x * 2 for x in c], items, 2) == [2 * x for x in items]


@pytest.mark.parametrize(
    "err",
    [
        errors.ParameterError("omega", float("nan"), "must be a finite number"),
        errors.MissingKeys(["--omega", "--dt"], "required"),
        errors.InapplicableStart("init", "flat", "no flat states"),
        errors.OutputPathError("output", "/x.nc", "is a folder"),
        errors.RunFileError("x.nc: not a run file"),
    ],
)
def test_errors_cross_a_process_boundary(err):
    """A worker's error reaches the merge as raised: the same class, message and field."""
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is type(err)
    assert str(back) == str(err)
    assert getattr(back, "field", None) == getattr(err, "field", None)
