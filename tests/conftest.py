"""Shared test settings: headless plotting, strict floating point, a seeded rng."""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")


@pytest.fixture(autouse=True)
def _strict_floats():
    """Any floating-point overflow, division by zero or invalid operation fails the test."""
    old = np.seterr(all="raise", under="ignore")
    yield
    np.seterr(**old)


@pytest.fixture
def rng():
    """A seeded generator, so every random test repeats exactly."""
    return np.random.default_rng(12345)
