"""The experiment model of Sec. VIII: relaxation of the interface position (eq2_1) and fits.

``dX/dt = -X/tau + q alpha sin(Phi - Phi0)`` (eq2_1). Stationary position
``X = q alpha tau sin(Phi - Phi0)``; relaxation after switching the drive off
``X(t) = X0 exp(-t/tau)`` (the measured subharmonic acceleration mu is proportional to X, plus a
constant offset); with detuning Delta f the phase grows as 2 pi Delta f t and the periodic response
has amplitude ``X_m = V0 / sqrt(tau^-2 + (2 pi Delta f)^2)``, ``V0 = q alpha``.

Units are those of the data: X in length units, t and tau in time units, Delta f in 1/time,
Phi in radians.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import curve_fit

from pglsolver.theory._common import TheoryError, finite_array, finite_scalar

__all__ = [
    "FitResult",
    "fit_relaxation",
    "fit_response",
    "fit_stationary",
    "relaxation",
    "response_amplitude",
    "stationary_position",
]


@dataclass(frozen=True)
class FitResult:
    """Fitted parameters with one-sigma standard errors (from the curve_fit covariance)."""

    values: dict[str, float]
    stderr: dict[str, float]
    covariance: np.ndarray = field(repr=False)

    def __getitem__(self, name: str) -> float:
        return self.values[name]


def stationary_position(Phi, q: float, alpha: float, tau: float, Phi0: float):
    """Stationary interface position ``X = q alpha tau sin(Phi - Phi0)`` (eq2_1, dX/dt = 0)."""
    return q * alpha * tau * np.sin(np.asarray(Phi, float) - Phi0)


def relaxation(t, X0: float, tau: float, offset: float = 0.0):
    """Free relaxation (q = 0) of eq2_1: ``X0 exp(-t/tau) + offset``."""
    return X0 * np.exp(-np.asarray(t, float) / tau) + offset


def response_amplitude(delta_f, V0: float, tau: float):
    """Amplitude of the periodic response to detuning Delta f (eq2_1):
    ``X_m = V0 / sqrt(tau^-2 + (2 pi Delta f)^2)``."""
    df = np.asarray(delta_f, float)
    return V0 / np.sqrt(tau**-2 + (2 * np.pi * df) ** 2)


def _result(names, popt, pcov) -> FitResult:
    if not np.all(np.isfinite(pcov)):
        raise TheoryError("data: fit covariance is not finite (too few or degenerate points)")
    err = np.sqrt(np.diag(pcov))
    return FitResult(
        {n: float(v) for n, v in zip(names, popt, strict=True)},
        {n: float(e) for n, e in zip(names, err, strict=True)},
        pcov,
    )


def _xy(xname, x, yname, y, nmin):
    x = finite_array(xname, x).ravel()
    y = finite_array(yname, y).ravel()
    if x.size != y.size:
        raise TheoryError(f"{yname}: has {y.size} values but {xname} has {x.size}")
    if x.size < nmin:
        raise TheoryError(f"{xname}: need at least {nmin} data points, got {x.size}")
    return x, y


def _sigma(sigma, n):
    if sigma is None:
        return None
    s = finite_array("sigma", sigma).ravel()
    if s.size not in (1, n) or np.any(s <= 0):
        raise TheoryError(f"sigma={sigma!r}: must be positive, scalar or one per point")
    return np.broadcast_to(s, (n,))


def fit_stationary(Phi, X, q: float, tau: float | None = None, sigma=None) -> FitResult:
    """Fit ``X = A sin(Phi - Phi0)`` to measured stationary positions (eq2_1).

    Returns amplitude ``X_max = q alpha tau`` and ``Phi0`` (wrapped into (-pi, pi]); with
    ``tau`` given also ``alpha = X_max / (q tau)`` (error propagated, tau taken as exact).
    Linear least squares in (a cos Phi0, a sin Phi0) gives the start, curve_fit the errors.
    """
    Phi, X = _xy("Phi", Phi, "X", X, 3)
    q = finite_scalar("q", q)
    sig = _sigma(sigma, X.size)
    design = np.column_stack([np.sin(Phi), -np.cos(Phi)])
    (c, s), *_ = np.linalg.lstsq(design, X, rcond=None)
    p0 = [np.hypot(c, s), np.arctan2(s, c)]

    def model(ph, amp, ph0):
        return amp * np.sin(ph - ph0)

    popt, pcov = curve_fit(model, Phi, X, p0=p0, sigma=sig, absolute_sigma=sig is not None)
    amp, ph0 = popt
    if amp < 0:
        amp, ph0 = -amp, ph0 + np.pi
    ph0 = float(np.angle(np.exp(1j * ph0)))
    res = _result(["X_max", "Phi0"], [amp, ph0], pcov)
    if tau is not None:
        tau = finite_scalar("tau", tau)
        vals = {**res.values, "alpha": amp / (q * tau)}
        errs = {**res.stderr, "alpha": res.stderr["X_max"] / abs(q * tau)}
        return FitResult(vals, errs, pcov)
    return res


def fit_relaxation(t, mu, sigma=None) -> FitResult:
    """Fit ``mu(t) = mu0 exp(-t/tau) + offset`` to a relaxation record (eq2_1 with q = 0).

    Returns ``mu0``, ``tau``, ``offset``.
    """
    t, mu = _xy("t", t, "mu", mu, 4)
    sig = _sigma(sigma, mu.size)
    span = float(np.ptp(t)) or 1.0
    off0 = float(mu[np.argmax(t)])
    p0 = [float(mu[np.argmin(t)]) - off0, span / 3.0, off0]
    try:
        popt, pcov = curve_fit(relaxation, t - t.min(), mu, p0=p0, sigma=sig,
                               absolute_sigma=sig is not None, maxfev=20000)  # fmt: skip
    except RuntimeError as exc:
        raise TheoryError(f"mu: relaxation fit did not converge ({exc})") from exc
    return _result(["mu0", "tau", "offset"], popt, pcov)


def fit_response(delta_f, X_m, q: float | None = None, sigma=None) -> FitResult:
    """Fit ``X_m(Delta f) = V0 / sqrt(tau^-2 + (2 pi Delta f)^2)`` (eq2_1 with detuning).

    Returns ``V0`` and ``tau`` and, if the subharmonic amplitude ``q`` is given,
    ``alpha = V0 / q``.
    """
    df, xm = _xy("delta_f", delta_f, "X_m", X_m, 3)
    sig = _sigma(sigma, xm.size)
    # start: X_m(0) ~ V0 tau; large-Delta f tail ~ V0 / (2 pi Delta f)
    i = int(np.argmax(np.abs(df)))
    v0 = float(xm[i] * 2 * np.pi * abs(df[i])) or 1.0
    tau0 = float(np.max(xm)) / v0
    try:
        popt, pcov = curve_fit(response_amplitude, df, xm, p0=[v0, tau0], sigma=sig,
                               absolute_sigma=sig is not None, maxfev=20000)  # fmt: skip
    except RuntimeError as exc:
        raise TheoryError(f"X_m: response fit did not converge ({exc})") from exc
    popt[1] = abs(popt[1])
    res = _result(["V0", "tau"], popt, pcov)
    if q is not None:
        q = finite_scalar("q", q)
        vals = {**res.values, "alpha": res.values["V0"] / q}
        errs = {**res.stderr, "alpha": res.stderr["V0"] / abs(q)}
        return FitResult(vals, errs, pcov)
    return res
