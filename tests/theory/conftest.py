"""Shared fixtures of the theory tests: the super-oscillon branch (a few seconds) once."""

import pytest

from pglsolver.theory.superoscillon_branch import superoscillon_branch


@pytest.fixture(scope="session")
def so_branch():
    """The super-oscillon branch at omega = 1, b = 4 from gamma = 1.8 (R = 60, h = 0.05)."""
    return superoscillon_branch(1.0, 4.0, 1.8)
