"""Hexagon amplitude equations eq14 near s = s_c: coefficients and lines 4, 5, 6.

For ``s = s_c - eps`` the three triad amplitudes obey eq14,
``dA_j/dt = 2 eps A_j + a2 A_{j+1}* A_{j-1}* - a3 (|A_j|^2 + 2|A_{j-1}|^2 + 2|A_{j+1}|^2) A_j``,
obtained by projecting eq2a/eq2b, expanded about A = sqrt(s-1), onto the adjoint vector
(1, eta+) (eq13) of the critical mode (1, eta) (eq11).

Projection (our derivation): with U = Psi, V = eta Psi the quadratic terms are
``Psi^2 (-3a - a eta^2, -2 a eta)`` (a = +-sqrt(s-1)), the cubic ones
``-(1+eta^2) Psi^2 (U, V)``.
Hence ``a2 = 2 sqrt(s-1) (2 + (1+eta^2)/(1+eta eta+))`` (coef, up to the overall sign that only
swaps up/down hexagons) and ``a3 = 1 + eta^2`` per unit of ``Psi^3``'s resonant coefficient, i.e.
``a3 = 3 (1 + eta^2)`` in eq14's normalisation. The paper prints ``a3 = 3(1 + eta eta+)``: the
cubic term is proportional to (U, V) = (1, eta) Psi, whose projection onto (1, eta+) divided by
the norm (1 + eta eta+) leaves 1, so eta+ drops out. (As in the paper, second-harmonic and mean
modes driven by the quadratic terms are not included in a3.)

Thresholds of eq14 (Cross & Hohenberg): hexagons exist for eps > eps_A = -a2^2/(40 a3), stripes
are stable for eps > eps_R = a2^2/(2 a3), hexagons for eps < eps_B = 2 a2^2/a3.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from pglsolver.theory._common import TheoryError, finite_array, finite_scalar
from pglsolver.theory.linear import kc2, line3, s_c

__all__ = [
    "EPS_FACTORS",
    "amplitude_coefficients",
    "eta",
    "eta_plus",
    "hexagon_line",
    "line4",
    "line5",
    "line6",
]

#: eps_X = factor * a2^2 / a3 for the three critical values of eq14.
EPS_FACTORS: dict[str, float] = {"R": 0.5, "B": 2.0, "A": -1.0 / 40.0}
_LINE_OF = {"R": 4, "B": 5, "A": 6}


def eta(s, omega, b):
    """eta of eq11 at s, with k^2 = k_c^2(s) (kc): ``(2(s-1) + k^2)/(b k^2 - 2 omega)``."""
    k2 = kc2(s, omega, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        return (2.0 * (np.asarray(s, float) - 1.0) + k2) / (b * k2 - 2.0 * omega)


def eta_plus(s, omega, b):
    """eta+ of the adjoint vector eq13 at s, k^2 = k_c^2(s): ``-(2(s-1) + k^2)/(b k^2)``."""
    k2 = kc2(s, omega, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        return -(2.0 * (np.asarray(s, float) - 1.0) + k2) / (b * k2)


def amplitude_coefficients(s, omega, b) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (a2, a3) of eq14 at s (coef, with a3 corrected; see module docstring).

    ``a2 = 2 sqrt(s-1) (2 + (1+eta^2)/(1+eta eta+))`` for the state A = +sqrt(s-1) (sign
    convention: the one the paper prints), ``a3 = 3 (1 + eta^2)``. NaN where s <= 1.
    """
    s = np.asarray(s, float)
    e = eta(s, omega, b)
    ep = eta_plus(s, omega, b)
    with np.errstate(all="ignore"):
        root = np.sqrt(np.where(s > 1.0, s - 1.0, np.nan))
        a2 = 2.0 * root * (2.0 + (1.0 + e * e) / (1.0 + e * ep))
        a3 = 3.0 * (1.0 + e * e)
    return a2, a3


def _eps(which: str, s, omega, b):
    a2, a3 = amplitude_coefficients(s, omega, b)
    with np.errstate(all="ignore"):
        return EPS_FACTORS[which] * a2 * a2 / a3


def _improved_root(which: str, om: float, b: float, sc: float) -> float:
    """Root of F(s) = s - s_c + eps_X(s) nearest s_c on the side where it must lie."""

    def f(s: float) -> float:
        return float(s - sc + _eps(which, s, om, b))

    if which == "A":  # eps_A < 0: s > s_c
        grid = sc + np.linspace(0.0, 2.0, 201)[1:]
    else:  # eps > 0: 1 < s < s_c
        grid = sc - (sc - 1.0) * np.linspace(0.0, 1.0, 201)[1:-1]
    vals = grid - sc + _eps(which, grid, om, b)
    prev_s, prev_f = sc, f(sc)
    if not np.isfinite(prev_f):
        return float("nan")
    for s_i, f_i in zip(grid, vals, strict=True):
        if not np.isfinite(f_i):
            return float("nan")  # coefficients singular before a root: no continuous branch
        if np.sign(f_i) != np.sign(prev_f):
            return float(brentq(f, min(prev_s, s_i), max(prev_s, s_i), xtol=1e-13))
        prev_s, prev_f = s_i, f_i
    return float("nan")


def hexagon_line(omega, b: float, which: str, improved: bool = True) -> np.ndarray:
    """Lines 4 (which="R"), 5 ("B"), 6 ("A"): s = s_c - eps_X from eq14 and coef.

    ``improved=False``: coefficients evaluated at s_c (the formal weakly nonlinear result).
    ``improved=True`` (the paper's "substituting s = s_c + eps instead of s_c in coef"; our
    reading): the coefficients a2, a3 - through sqrt(s-1), eta(s), eta+(s) and k_c^2(s) - are
    evaluated at the s of the line itself, and the implicit equation ``s = s_c - eps_X(s)`` is
    solved with brentq (root nearest s_c). Returns gamma = sqrt(s^2 + omega^2); NaN where line 3
    does not exist, where the line would fall below s = 1, or where no root exists.
    """
    if which not in EPS_FACTORS:
        raise TheoryError(
            f"which={which!r}: must be one of 'R' (line 4), 'B' (line 5), 'A' (line 6)"
        )
    omega = finite_array("omega", omega)
    b = finite_scalar("b", b)
    sc = s_c(omega, b)
    exists = np.isfinite(line3(omega, b))
    out = np.full(omega.shape, np.nan)
    flat_om = np.atleast_1d(omega)
    flat_sc = np.atleast_1d(sc)
    flat_ok = np.atleast_1d(exists)
    res = np.full(flat_om.shape, np.nan)
    for i, (om, scv, ok) in enumerate(zip(flat_om, flat_sc, flat_ok, strict=True)):
        if not ok:
            continue
        if improved:
            s = _improved_root(which, float(om), b, float(scv))
        else:
            s = float(scv - _eps(which, scv, om, b))
        if np.isfinite(s) and s > 1.0:
            res[i] = np.sqrt(s * s + om * om)
    out[...] = res.reshape(out.shape) if out.ndim else res[0]
    return out


def line4(omega, b: float, improved: bool = True) -> np.ndarray:
    """Line 4: s = s_c - eps_R, stripes stable below it (eq14, coef); see :func:`hexagon_line`."""
    return hexagon_line(omega, b, "R", improved)


def line5(omega, b: float, improved: bool = True) -> np.ndarray:
    """Line 5: s = s_c - eps_B, hexagons stable above it (eq14, coef); see :func:`hexagon_line`."""
    return hexagon_line(omega, b, "B", improved)


def line6(omega, b: float, improved: bool = True) -> np.ndarray:
    """Line 6: s = s_c - eps_A, hexagons exist below it (eq14, coef); see :func:`hexagon_line`."""
    return hexagon_line(omega, b, "A", improved)
