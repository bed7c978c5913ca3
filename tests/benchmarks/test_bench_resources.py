"""``bench_resources.measure`` from repeated fresh-interpreter solves (the jobs are faked here)."""

from __future__ import annotations

import itertools

import bench_resources as resources
import pytest


def _fake(pairs):
    """A stand-in for one solve job: the walls of (short, long) pairs in call order."""
    calls = itertools.cycle(itertools.chain.from_iterable(pairs))
    return lambda N, stepper, dt, n, tmp: (next(calls), 100.0)


def test_step_time_is_the_difference_of_medians(monkeypatch):
    # (short, long) wall pairs; one outlier per kind that a median ignores
    pairs = [(1.0, 3.0), (5.0, 3.2), (1.2, 30.0)]
    monkeypatch.setattr(resources, "_timed_solve", _fake(pairs))
    m = resources.measure(64, "split", steps=100, repeats=3)
    assert m["startup_s"] == pytest.approx(1.2)
    assert m["step_s"] == pytest.approx((3.2 - 1.2) / 100)


def test_no_positive_difference_is_refused_not_negative(monkeypatch):
    """issue 13: `--measure` printed a negative step time (-0.14 ms) on a noisy machine."""
    monkeypatch.setattr(resources, "_timed_solve", _fake([(1.5, 1.4)]))
    with pytest.raises(ValueError, match=r"steps=200: .*more steps"):
        resources.measure(64, "split", steps=200, repeats=3)
