"""eq2_1 model (stationary position, relaxation, detuned response) and the fits."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from pglsolver.theory import TheoryError
from pglsolver.theory.experiment import (
    fit_relaxation,
    fit_response,
    fit_stationary,
    relaxation,
    response_amplitude,
    stationary_position,
)

Q, ALPHA, TAU, PHI0 = 0.0125, 80.0, 3.0, 4.5 - 2 * np.pi


def _rhs(phase):
    return lambda t, x: -x / TAU + Q * ALPHA * np.sin(phase(t) - PHI0)


def test_stationary_and_response_against_ode_integration():
    """Closed forms of eq2_1 against solve_ivp: the fixed point and the detuned response."""
    for phi in (0.3, 2.0, -1.0):
        sol = solve_ivp(_rhs(lambda t, p=phi: p), (0, 20 * TAU), [0.0], rtol=1e-10, atol=1e-12)
        assert sol.y[0, -1] == pytest.approx(
            stationary_position(phi, Q, ALPHA, TAU, PHI0), rel=1e-6
        )
    for df in (0.01, 0.05, 0.2):
        t_end = 15 * TAU + 3 / df
        t = np.linspace(15 * TAU, t_end, 4000)
        sol = solve_ivp(_rhs(lambda tt, d=df: 2 * np.pi * d * tt), (0, t_end), [0.0], t_eval=t,
                        rtol=1e-10, atol=1e-12)  # fmt: skip
        amp = 0.5 * (sol.y[0].max() - sol.y[0].min())
        assert amp == pytest.approx(float(response_amplitude(df, Q * ALPHA, TAU)), rel=1e-3)


def _within(fit, name, true, k=3.0):
    assert abs(fit.values[name] - true) < k * fit.stderr[name], (name, fit.values, fit.stderr)
    assert fit.stderr[name] > 0


def test_fit_stationary_recovers_parameters(rng):
    phi = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    noise = 0.05
    x = stationary_position(phi, Q, ALPHA, TAU, PHI0) + noise * rng.standard_normal(phi.size)
    fit = fit_stationary(phi, x, q=Q, tau=TAU, sigma=noise)
    _within(fit, "X_max", Q * ALPHA * TAU)
    _within(fit, "Phi0", PHI0)
    _within(fit, "alpha", ALPHA)


def test_fit_relaxation_recovers_tau(rng):
    t = np.linspace(0, 5 * TAU, 60)
    noise = 0.01
    mu = relaxation(t, 0.8, TAU, 0.05) + noise * rng.standard_normal(t.size)
    fit = fit_relaxation(t, mu, sigma=noise)
    _within(fit, "tau", TAU)
    _within(fit, "mu0", 0.8)
    _within(fit, "offset", 0.05)


def test_fit_response_recovers_v0_tau_alpha(rng):
    df = np.linspace(0.0, 0.5, 30)
    noise = 0.02
    xm = response_amplitude(df, Q * ALPHA, TAU) * (1 + noise * rng.standard_normal(df.size))
    fit = fit_response(df, xm, q=Q, sigma=noise * response_amplitude(df, Q * ALPHA, TAU))
    _within(fit, "V0", Q * ALPHA)
    _within(fit, "tau", TAU)
    _within(fit, "alpha", ALPHA)


def test_fit_bad_input():
    with pytest.raises(TheoryError, match="X: has 2 values"):
        fit_stationary([0, 1, 2], [1, 2], q=0.1)
    with pytest.raises(TheoryError, match="mu"):
        fit_relaxation([0, 1, 2, 3], [1, np.nan, 0.3, 0.2])
    with pytest.raises(TheoryError, match="delta_f: need at least 3"):
        fit_response([0.1, 0.2], [1, 2])
