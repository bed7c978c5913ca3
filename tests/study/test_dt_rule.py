"""A study's dt must be stable at its largest γ (pglsolver.numerics.stability)."""

from __future__ import annotations

from pathlib import Path

import pytest

from pglsolver.errors import ParameterError
from pglsolver.numerics.stability import max_stable_dt
from pglsolver.study.config import load_config

ROOT = Path(__file__).resolve().parents[2]


def study(stepper: str, dt: float, gamma_stop: float) -> dict:
    return {
        "study": "dt_rule",
        "grid": {"omega": [1.0], "gamma": {"start": 1.5, "stop": gamma_stop, "num": 3}},
        "mesh": {"L": 20.0, "N": 16},
        "numerics": {"stepper": stepper, "dt": dt, "t_end": 10.0},
    }


def test_etdrk4_dt_past_the_edge_at_the_largest_gamma_is_refused():
    """dt = 0.25 is safe for ETDRK4 up to γ = 3.4 and not at γ = 4: the error names the
    field, the value and the bound at the grid's largest γ."""
    assert max_stable_dt("etdrk4", 3.4) == pytest.approx(0.25)
    load_config(study("etdrk4", 0.25, 3.4))
    with pytest.raises(ParameterError, match=r"numerics\.dt=0\.25: .*gamma=4: .*dt <= 0\.2\b"):
        load_config(study("etdrk4", 0.25, 4.0))
    load_config(study("split", 0.25, 4.0))  # no edge


@pytest.mark.parametrize("path", sorted((ROOT / "config").glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_study_passes_the_rule(path):
    """load_config applies the rule: a shipped study whose dt is unstable would be refused."""
    assert load_config(str(path))["numerics"]["dt"] > 0
