"""Swift-Hohenberg limit near s = 1 (sh, sh1, delta, int_pos).

Near s = 1 and omega b ~ 1, eq2b gives ``B = b lap(A) / (s + 1 - lap) ~ (b/2)(lap A + lap^2 A/2)``.
The paper keeps only ``B = b lap(A)/2`` and prints sh with ``-(b^2/2) lap^2 A``. But the
``lap^2 A / 2`` part of B enters eq2a through ``-2 omega B`` at the same order as ``-b lap B``
(omega b ~ 1), so the correct reduction is
``dA/dt = (s-1)A - A^3 + (1 - omega b) lap A - (b (b + omega)/2) lap^2 A``.
Rescaling ``t -> (s-1) t, A -> A/sqrt(s-1), x -> x / (b(b+omega)/(2(s-1)))^(1/4)`` gives sh1,
``dA/dt = A - A^3 - delta lap(A) - lap^2(A)`` with
``delta = (omega b - 1) sqrt(2 / ((s-1) b (b + omega)))`` instead of eq (delta)'s
``(omega b - 1)/b sqrt(2/(s-1))`` (which is smaller by sqrt(1 + omega/b), 3 % at b = 4). The
full model's line 3 tends to delta = 2 sqrt 2 only with the corrected delta (tested).

Linearising sh1 about A = 1 gives ``lambda(k) = -2 + delta k^2 - k^4``: unstable for
``delta > delta_c = 2 sqrt 2`` at ``k_c^2 = delta_c / 2 = sqrt 2``, i.e. ``k_c = 2^(1/4)``
(the paper prints k_c = sqrt 2, which is k_c^2).

Interface threshold: sh1 is variational, its linearisation about the front A0 is self-adjoint, and
to first order in k^2 ``lambda = k^2 (delta int A0'^2 - 2 int A0''^2) / int A0'^2``. The front
itself depends on delta, so delta_th solves ``delta int A0'(delta)^2 = 2 int A0''(delta)^2``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_bvp, trapezoid
from scipy.optimize import brentq

from pglsolver.theory._common import TheoryError, finite_array, finite_scalar, s_of

__all__ = [
    "DELTA_C",
    "K_C",
    "SHFront",
    "delta_of",
    "delta_th",
    "int_pos_line",
    "sh_front",
    "sh_growth_rate",
]

#: Threshold of the flat state A = 1 of sh1 and its critical wavenumber.
DELTA_C: float = 2.0 * np.sqrt(2.0)
K_C: float = 2.0**0.25


def sh_growth_rate(k, delta: float) -> np.ndarray:
    """Growth rate of perturbations of A = 1 in sh1: ``-2 + delta k^2 - k^4``."""
    k2 = np.asarray(k, float) ** 2
    return -2.0 + delta * k2 - k2 * k2


def delta_of(omega, gamma, b: float, paper: bool = False) -> np.ndarray:
    """delta of sh1 at (omega, gamma, b) (delta, corrected); NaN where s <= 1.

    ``paper=False``: ``(omega b - 1) sqrt(2/((s-1) b (b+omega)))`` (our reduction, see module
    docstring); ``paper=True``: eq (delta) as printed, ``(omega b - 1)/b sqrt(2/(s-1))``.
    """
    omega = finite_array("omega", omega)
    gamma = finite_array("gamma", gamma)
    b = finite_scalar("b", b)
    if b == 0.0:
        raise TheoryError("b=0.0: the SHE limit (delta) needs b != 0")
    s = s_of(omega, gamma)
    with np.errstate(invalid="ignore", divide="ignore"):
        c4 = b * b if paper else b * (b + omega)
        return np.where(s > 1, (omega * b - 1.0) * np.sqrt(2.0 / ((s - 1.0) * c4)), np.nan)


@dataclass(frozen=True)
class SHFront:
    """Odd stationary front of sh1 from A = -1 to +1, sampled on x in [0, L] (A(-x) = -A(x))."""

    delta: float
    x: np.ndarray
    A: np.ndarray
    A1: np.ndarray
    A2: np.ndarray

    def integrals(self) -> tuple[float, float]:
        """(int A0'^2, int A0''^2) over the whole line (twice the half-line integrals)."""
        return 2.0 * trapezoid(self.A1**2, self.x), 2.0 * trapezoid(self.A2**2, self.x)


def sh_front(delta: float, half_width: float = 40.0, n: int = 2001, tol: float = 1e-9) -> SHFront:
    """Stationary front of sh1 by ``solve_bvp`` (sh1), a 4th-order ODE (see below).

    ``A'''' = A - A^3 - delta A''`` on [0, L] for the odd front: A(0) = A''(0) = 0,
    A(L) = 1, A'(L) = 0. Starts from
    tanh(x / sqrt 2) (the delta = 0 front of the second-order part). Raises :class:`TheoryError`
    if the BVP does not converge (e.g. for delta near or above delta_c, where the flat state is
    unstable).
    """
    delta = finite_scalar("delta", delta)
    if delta >= DELTA_C:
        raise TheoryError(f"delta={delta!r}: A = 1 is unstable for delta >= 2 sqrt 2; no front")
    x = np.linspace(0.0, half_width, n)
    t = np.tanh(x / np.sqrt(2.0))
    sech2 = 1 - t * t
    y0 = np.vstack(
        [t, sech2 / np.sqrt(2), -t * sech2, (-sech2 * sech2 + 2 * t * t * sech2) / np.sqrt(2)]
    )

    def fun(_x, y):
        return np.vstack([y[1], y[2], y[3], y[0] - y[0] ** 3 - delta * y[2]])

    def bc(ya, yb):
        return np.array([ya[0], ya[2], yb[0] - 1.0, yb[1]])

    sol = solve_bvp(fun, bc, x, y0, tol=tol, max_nodes=100000)
    if not sol.success:
        raise TheoryError(
            f"delta={delta!r}: solve_bvp did not converge for the SHE front ({sol.message})"
        )
    y = sol.sol(x)
    return SHFront(delta, x, y[0], y[1], y[2])


def delta_th(self_consistent: bool = True) -> float:
    """Threshold delta of the transverse instability of the SHE interface (int_pos solvability).

    ``self_consistent=True``: root of ``delta int A0'^2 - 2 int A0''^2 = 0`` with the front
    A0 computed at that same delta (the correct reading). ``False``: the integrals evaluated
    with the delta = 0 front, ``2 int A0''^2 / int A0'^2`` (what a calculation that ignores the
    delta-dependence of the front gives).
    """
    if not self_consistent:
        i1, i2 = sh_front(0.0).integrals()
        return 2.0 * i2 / i1

    def g(d):
        i1, i2 = sh_front(d).integrals()
        return d * i1 - 2.0 * i2

    return float(brentq(g, 0.5, 2.0, xtol=1e-10))


def int_pos_line(omega, b: float, dth: float | None = None, paper: bool = False) -> np.ndarray:
    """Neutral curve of the interface instability in the SHE limit (int_pos), gamma(omega).

    delta = delta_th solved for s: ``s = 1 + 2 (omega b - 1)^2 / (delta_th^2 b (b + omega))``
    (corrected; ``paper=True``: int_pos as printed, with ``b^2``), ``gamma = sqrt(s^2 + omega^2)``;
    only for ``omega b > 1`` (delta > 0; for delta < 0 the SHE interface is stable), else NaN.
    """
    omega = finite_array("omega", omega)
    b = finite_scalar("b", b)
    d = delta_th() if dth is None else finite_scalar("dth", dth)
    c4 = b * b if paper else b * (b + omega)
    s = 1.0 + 2.0 * (omega * b - 1.0) ** 2 / (d * d * c4)
    return np.where(omega * b > 1.0, np.sqrt(s * s + omega**2), np.nan)
