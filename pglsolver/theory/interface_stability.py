"""Stability of the flat interface: transverse spectrum (corrected eq16, L), adjoint null mode
(LA), surface tension sigma (coef3) and line 7 (sigma = 0).

Corrected eq16: with a perturbation exp(lambda t + i k y) the Laplacian becomes d_x^2 - k^2,
so the perturbation obeys ``L v = lambda v + k^2 [[1, -b], [b, 1]] v``, i.e.
``L v = (lambda + k^2) v + b k^2 (-B~, A~)``. The paper prints ``+ b k^2 (B~, -A~)`` (sign
slip). coef3 as printed is the solvability condition of the corrected equation.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq, minimize_scalar
from scipy.sparse.linalg import eigs, splu

from pglsolver.theory._common import TheoryError, finite_array, finite_scalar
from pglsolver.theory.interface_profile import (
    Interface,
    d1,
    decay_rate,
    finite_differences,
    interface_fd,
)
from pglsolver.theory.linear import line2, line3

__all__ = ["TransverseMaximum", "adjoint_mode", "line7", "surface_tension", "transverse_maximum",
           "transverse_spectrum"]  # fmt: skip


def transverse_spectrum(k, iface: Interface, n_eig: int = 6) -> np.ndarray:
    """Largest growth rate lambda(k) of transverse modulations of the interface (corrected eq16).

    Eigenvalues of ``L - k^2 [[1, -b], [b, 1]]`` (eq L) nearest to 0 by shift-invert; returns the
    one with the largest real part for each k (real part), vectorised over k.
    """
    ks = np.atleast_1d(finite_array("k", k))
    fd = finite_differences(iface)
    op = fd.operator(iface.A[1:-1], iface.B[1:-1])
    km = fd.k_matrix()
    out = np.empty(ks.shape)
    for i, kk in enumerate(ks):
        w = eigs(op - kk * kk * km, k=n_eig, sigma=0.05, which="LM", return_eigenvectors=False)
        out[i] = np.max(w.real)
    return out.reshape(np.shape(k)) if np.ndim(k) else out[0]


class TransverseMaximum(NamedTuple):
    """The unstable band of lambda(k) (corrected eq16): its largest rate, where, and its edge."""

    k_max: float  #: wavenumber of the largest growth rate
    lam_max: float  #: lambda(k_max), per unit time
    k_band_top: float  #: the largest k with lambda > 0 (0: no unstable band)


#: lambda(k) at most this counts as 0: the translation mode's lambda(0) is 0 to round-off.
BAND_TOL = 1e-9


def transverse_maximum(iface: Interface, k_hi: float = 1.0, n: int = 51,
                       xtol: float = 1e-7) -> TransverseMaximum:  # fmt: skip
    """The maximum of lambda(k) (:func:`transverse_spectrum`, corrected eq16) on 0 <= k <=
    ``k_hi`` and the top of its unstable band, by a root finder: bracketed on ``n`` grid
    points, then Brent's bounded minimisation of -lambda around the grid's maximum and
    Brent's root of lambda(k) = 0 at the band's edge (both to ``xtol`` in k)."""
    k = np.linspace(0.0, k_hi, n)
    lam = np.asarray(transverse_spectrum(k, iface), float)
    j = int(np.argmax(lam))
    if lam[j] <= BAND_TOL:
        return TransverseMaximum(float(k[j]), float(lam[j]), 0.0)
    lo, hi = k[max(j - 1, 0)], k[min(j + 1, n - 1)]
    res = minimize_scalar(lambda x: -float(transverse_spectrum(x, iface)), bounds=(lo, hi),
                          method="bounded", options={"xatol": xtol})  # fmt: skip
    k_max, lam_max = float(res.x), float(-res.fun)
    above = np.nonzero(lam > BAND_TOL)[0]
    top = int(above.max())
    if top == n - 1:
        raise TheoryError(f"the unstable band reaches k_hi={k_hi}: widen it")
    edge = brentq(lambda x: float(transverse_spectrum(x, iface)) - BAND_TOL, k[top], k[top + 1],
                  xtol=xtol)  # fmt: skip
    return TransverseMaximum(k_max, lam_max, float(edge))


def adjoint_mode(iface: Interface) -> tuple[np.ndarray, np.ndarray]:
    """Localised null mode (A+, B+) of the adjoint operator L+ (LA), on iface.x.

    The discrete adjoint with respect to sum(.) h on a uniform grid is the transpose of the
    discretised L. Normalised so that int (A+ A0' + B+ B0') dx = 1.
    """
    fd = finite_differences(iface)
    op = fd.operator(iface.A[1:-1], iface.B[1:-1])
    # inverse iteration on L^T: its null mode dominates (L has an O(h^4) eigenvalue there)
    lu = splu(op.T.tocsc())
    v = np.concatenate([d1(iface.A, iface.h)[1:-1], d1(iface.B, iface.h)[1:-1]])
    for _ in range(3):
        v = lu.solve(v)
        v /= np.max(abs(v))
    n = fd.n
    ap = np.concatenate([[0.0], v[:n], [0.0]])
    bp = np.concatenate([[0.0], v[n:], [0.0]])
    h = iface.h
    norm = np.sum(ap * d1(iface.A, h) + bp * d1(iface.B, h)) * h
    return ap / norm, bp / norm


def surface_tension(iface: Interface) -> float:
    """Surface tension sigma of the interface (coef3): lambda(k) = -sigma k^2 + O(k^4).

    ``sigma = 1 + b int(A0' B+ - B0' A+) / int(A0' A+ + B0' B+)`` with (A+, B+) from
    :func:`adjoint_mode`; derived from the corrected eq16 (coef3 as printed is right).
    """
    ap, bp = adjoint_mode(iface)
    h = iface.h
    a1, b1 = d1(iface.A, h), d1(iface.B, h)
    num = np.sum(a1 * bp - b1 * ap) * h
    den = np.sum(a1 * ap + b1 * bp) * h
    return float(1.0 + iface.b * num / den)


def line7(
    omega, b: float, gamma_max: float | None = None, min_decay: float = 0.1, ratio: float = 0.5
) -> np.ndarray:
    """Line 7: gamma where the surface tension of the straight wall vanishes, sigma = 0 (coef3).

    Interfaces are unstable (sigma < 0) below it. Near line 3 int_s has more than one interface
    solution: the single wall, and past a fold of its branch just above line 3 bound states of
    three and more walls, unstable in 1-D (docs/theory.md, "Interface branches at small b").
    Line 7 is the zero of sigma of the single wall, the state a straight-wall start relaxes to.
    For each omega that wall is solved at ``gamma_max`` (default: 4 above the lowest gamma where
    the flat state decays spatially at rate >= ``min_decay``) and followed down in gamma by
    continuation, each profile from the one above, at gamma - g0 = ratio^i (gamma_max - g0)
    (g0 = max(line 2, line 3): the steps shrink towards line 3, where the wall changes fastest),
    until sigma changes sign; brentq solves sigma = 0 between those two points, each evaluation
    continued from the upper one. NaN where sigma > 0 down to the lowest gamma or down to the end
    of the single wall's branch.
    """
    om = finite_array("omega", omega)
    b = finite_scalar("b", b)
    if not 0.0 < ratio < 1.0:
        raise TheoryError(f"ratio={ratio!r}: must lie in (0, 1)")
    flat = np.atleast_1d(om)
    out = np.full(flat.shape, np.nan)
    for i, w in enumerate(flat):
        w = float(w)
        lo = _gamma_low(w, b, min_decay)
        g_hi = lo + 4.0 if (gamma_max is None and lo is not None) else gamma_max
        if lo is None or lo >= g_hi:
            continue
        out[i] = _wall_root(w, b, lo, float(g_hi), _gamma_floor(w, b), ratio)
    return out.reshape(om.shape) if om.ndim else out[0]


def _wall_root(w: float, b: float, lo: float, hi: float, g0: float, ratio: float) -> float:
    """sigma = 0 of the single wall followed down from ``hi`` to ``lo`` (see :func:`line7`)."""
    try:
        upper = interface_fd(w, hi, b)
    except TheoryError:
        return np.nan
    if upper.walls != 1:  # pragma: no cover - the tanh start far above line 3 is one wall
        return np.nan
    if surface_tension(upper) <= 0:  # line 7 lies above the range
        return np.nan
    while upper.gamma > lo:
        g = max(lo, g0 + ratio * (upper.gamma - g0))
        lower = None
        for _ in range(4):  # halve the step where the continuation does not converge
            lower = _continued(w, g, b, upper)
            if lower is not None:
                break
            g = 0.5 * (g + upper.gamma)
        if lower is None:  # the single wall's branch ends (a fold just above line 3)
            return np.nan
        s_lo = surface_tension(lower)
        if s_lo < 0:
            return _root_below(w, b, g, upper)
        upper = lower
    return np.nan


def _root_below(w: float, b: float, g: float, upper: Interface) -> float:
    """brentq on sigma between ``g`` and ``upper.gamma``, each wall continued from ``upper``."""

    def sig(gg: float) -> float:
        got = _continued(w, gg, b, upper)
        if got is None:
            raise TheoryError(f"gamma={gg!r}: the wall did not continue inside the bracket")
        return surface_tension(got)

    return float(brentq(sig, g, upper.gamma, xtol=1e-7))


def _continued(w: float, g: float, b: float, guess: Interface) -> Interface | None:
    """The single wall at gamma ``g`` from Newton started at ``guess``; None if Newton does not
    converge or lands on a state of several walls."""
    try:
        iface = interface_fd(w, g, b, guess=guess, fallback=False)
    except TheoryError:
        return None
    return iface if iface.walls == 1 else None


def _gamma_floor(omega: float, b: float) -> float:
    """max(line 2, line 3): where the flat states appear or (above line 3) become stable."""
    g3 = float(line3(omega, b))
    return max(float(line2(omega, b)), g3 if np.isfinite(g3) else 0.0)


def _gamma_low(omega, b, min_decay=0.1):
    """Lowest gamma where the flat state decays spatially at rate >= min_decay (above 2 and 3)."""
    g = _gamma_floor(omega, b)

    def f(gg):
        return decay_rate(omega, gg, b)[0] - min_decay

    g = g * (1 + 1e-9) + 1e-9
    hi = g + 0.05
    while f(hi) < 0:
        hi += 0.5
        if hi > 50:
            return None
    if f(g) >= 0:
        return g
    return brentq(f, g, hi, xtol=1e-8)
