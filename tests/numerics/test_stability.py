"""The time-step rule of pglsolver.numerics.stability against the steppers themselves."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pglsolver.errors import ParameterError
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.numerics.stability import check_dt, max_stable_dt

T = 48.0


def final(stepper: str, omega: float, gamma: float, dt: float) -> np.ndarray:
    spec = RunSpec.from_dict(dict(omega=omega, gamma=gamma, b=4.0, L=25.0, N=32, dt=dt,
                                  t_end=T, seed=1, stepper=stepper, init="noise",
                                  max_amplitude=1e6))  # fmt: skip
    ds = run(spec, progress=False)
    return ds.psi_re.values + 1j * ds.psi_im.values


def step_dividing(dt: float) -> float:
    """The largest T/n <= dt, so that every run ends at exactly t = T."""
    return T / math.ceil(T / dt)


def rel_error(f: np.ndarray, ref: np.ndarray) -> float:
    if not np.all(np.isfinite(f)):
        return math.inf
    return float(np.max(np.abs(f - ref)) / np.max(np.abs(ref)))


@pytest.mark.parametrize(("omega", "gamma"), [(1.5, 2.5), (0.0, 4.0)])
def test_etdrk4_is_accurate_at_the_safe_dt_and_breaks_past_the_edge(omega, gamma):
    """At dt = max_stable_dt the ETDRK4 error after t = 48 from noise stays below 1e-3; at 1.6
    times it (dt (γ − 1) = 0.96, past the measured edge 0.78–0.90) it jumps past 1e-2: the rule
    is safe and not needlessly small."""
    limit = max_stable_dt("etdrk4", gamma)
    assert limit == pytest.approx(0.6 / (gamma - 1))
    ref = final("etdrk4", omega, gamma, step_dividing(limit / 10))
    assert rel_error(final("etdrk4", omega, gamma, step_dividing(limit)), ref) < 1e-3
    assert rel_error(final("etdrk4", omega, gamma, step_dividing(1.6 * limit)), ref) > 1e-2


def test_split_has_no_edge_its_error_grows_smoothly():
    """The split step has no stability limit (exact linear and cubic flows): at γ = 4, at 1.6
    and 3 times ETDRK4's edge, its field stays finite and the error grows with dt."""
    assert max_stable_dt("split", 4.0) == math.inf
    edge = max_stable_dt("etdrk4", 4.0)
    ref = final("etdrk4", 0.0, 4.0, step_dividing(edge / 10))
    errs = [
        rel_error(final("split", 0.0, 4.0, step_dividing(f * edge)), ref) for f in (0.5, 1.6, 3)
    ]
    assert all(np.isfinite(errs))
    assert errs[0] < errs[1] < errs[2] < 1.0


def test_check_dt_names_field_value_and_bound():
    check_dt("etdrk4", 0.2, 4.0)  # 0.2 = 0.6 / 3: at the bound
    with pytest.raises(ParameterError, match=r"numerics\.dt=0\.25: .*dt <= 0\.2\b"):
        check_dt("etdrk4", 0.25, 4.0, field="numerics.dt")
    check_dt("split", 5.0, 4.0)
    with pytest.raises(ParameterError, match="stepper='rk2'"):
        max_stable_dt("rk2", 2.0)
