"""Batches of about equal predicted cost (pglsolver.study.batches)."""

from __future__ import annotations

import numpy as np
import pytest

from pglsolver.study.batches import balanced
from pglsolver.study.config import load_config, solve_params
from pglsolver.study.resources import run_seconds


def _check_partition(batches, n):
    flat = [i for b in batches for i in b]
    assert sorted(flat) == list(range(n))  # every point once
    assert all(b == sorted(b) for b in batches)


def test_equal_costs_are_dealt_round_robin():
    """Equal caps (paper_b4): point i goes to batch i mod K, so neighbours in the grid, which
    cost alike, are spread over every batch."""
    batches = balanced([1.0] * 10, 4)
    assert batches == [[0, 3, 6, 9], [1, 4, 7], [2, 5, 8]]
    _check_partition(batches, 10)


@pytest.mark.parametrize("size", [1, 3, 16])
def test_batches_even_out_the_cost(rng, size):
    """Against the grid-order cut of the same number of batches, the longest batch is no
    longer, and within the largest single cost of the mean (the LPT bound)."""
    costs = np.concatenate([rng.uniform(1, 2, 60), rng.uniform(20, 40, 20), rng.uniform(1, 2, 60)])
    batches = balanced(costs, size)
    _check_partition(batches, len(costs))
    k = -(-len(costs) // size)
    assert len(batches) == k
    totals = [costs[b].sum() for b in batches]
    in_order = [costs[i : i + size].sum() for i in range(0, len(costs), size)]
    assert max(totals) <= max(in_order) + 1e-9
    assert max(totals) <= costs.sum() / k + costs.max() + 1e-9


def test_size_one_and_bad_size():
    assert balanced([3.0, 1.0, 2.0], 1) == [[0], [2], [1]]  # most expensive first
    assert balanced([], 4) == []
    with pytest.raises(ValueError, match="size=0"):
        balanced([1.0], 0)


def test_run_seconds_follows_the_steps_and_the_mesh():
    """The prediction is the cap's steps times the per-step model: linear in the steps, growing
    with the mesh (faster than its points: the FFT's log N), Nx x Ny as its geometric mean."""
    cfg = load_config({"grid": {"omega": [1.0], "gamma": [2.0]}, "mesh": {"L": 50.0, "N": 64},
                       "numerics": {"t_end": 100.0, "dt": 0.1}})  # fmt: skip
    run = solve_params(cfg, {"omega": 1.0, "gamma": 2.0, "b": 4.0, "q": 0.0, "Phi": 0.0,
                             "init": "noise", "seed": 1})  # fmt: skip
    one = run_seconds(run)
    assert run_seconds({**run, "t_end": 200.0}) == pytest.approx(2 * one, rel=1e-9)
    assert run_seconds({**run, "dt": 0.05}) == pytest.approx(2 * one, rel=1e-9)
    sizes = [run_seconds({**run, "N": n}) for n in (64, 128, 256)]
    assert sizes[0] < sizes[1] < sizes[2]
    assert run_seconds({**run, "N": None, "Nx": 128, "Ny": 32}) == pytest.approx(one, rel=1e-9)
