"""Linear stability of the uniform states of eq1 / eq2a-eq2b: phase-diagram lines 1, 2, 3.

Conventions: ``omega`` is the detuning, ``b`` the dispersion ratio, ``gamma`` the forcing
amplitude (all dimensionless, units "1"). ``s = sqrt(gamma^2 - omega^2)`` (eq2a/eq2b). Every line
function takes ``(omega, b)``, broadcasts over ``omega`` and returns ``gamma`` on the line, NaN
where the line does not exist.

Rotation before eq2a (corrected): with ``psi_tilde = psi exp(i phi) = A + iB`` eq1 becomes eq2a/eq2b
only if ``gamma cos 2phi = s`` and ``gamma sin 2phi = -omega``; the paper prints
``sin 2phi = +omega/gamma``, which leaves a term ``2 omega A`` in eq2b.
"""

from __future__ import annotations

import numpy as np

from pglsolver.theory._common import (
    TheoryError,
    finite_array,
    finite_scalar,
    has_flat_states,
    s_of,
)

__all__ = [
    "flat_growth_rate",
    "flat_jacobian",
    "flat_state",
    "kc2",
    "line1",
    "line2",
    "line3",
    "rotation_angle",
    "s_c",
    "trivial_growth_rate",
    "trivial_matrix",
]


def rotation_angle(omega: float, gamma: float) -> float:
    """Angle phi of psi_tilde = psi exp(i phi) that turns eq1 into eq2a/eq2b [rad].

    Solves gamma cos 2phi = s, gamma sin 2phi = -omega, i.e. ``phi = -atan2(omega, s) / 2``
    (the paper prints sin 2phi = +omega/gamma, a sign slip). The uniform states of eq1 are
    ``psi = +-sqrt(s-1) exp(-i phi)``.
    """
    omega = finite_scalar("omega", omega)
    gamma = finite_scalar("gamma", gamma)
    s = s_of(omega, gamma)
    if np.isnan(s):
        raise TheoryError(f"gamma={gamma!r}: needs gamma^2 >= omega^2 (omega={omega!r})")
    return -0.5 * float(np.arctan2(omega, s))


def flat_state(omega: float, gamma: float) -> tuple[float, float]:
    """Amplitude R = √(s−1) and phase θ of the uniform states ψ = ±R e^{iθ} of eq1.

    Substituting ψ = R e^{iθ} into eq1 gives γ e^{−2iθ} = 1 + R² − iω, so γ cos 2θ = 1 + R²
    and γ sin 2θ = ω: R² = s − 1 with s = √(γ² − ω²) (eq2a) and θ = ½ atan2(ω, s) =
    −:func:`rotation_angle`. The one home of (R, θ): solver diagnostics, initial states, the
    classifier and the drift measurement all call it. :class:`TheoryError` naming ``gamma``
    where s ≤ 1 (no flat states).
    """
    omega = finite_scalar("omega", omega)
    gamma = finite_scalar("gamma", gamma)
    s = float(np.nan_to_num(s_of(omega, gamma)))  # 0 where γ < |ω|
    if not has_flat_states(omega, gamma):
        raise TheoryError(
            f"gamma={gamma!r}: no flat states: s = sqrt(gamma^2 - omega^2) = {s:.4g} <= 1 "
            f"at omega={omega}"
        )
    return float(np.sqrt(s - 1.0)), 0.5 * float(np.arctan2(omega, s))


def trivial_matrix(k: float, omega: float, gamma: float, b: float) -> np.ndarray:
    """Linearisation of eq1 about psi = 0 for the Fourier mode k, in (Re psi, Im psi) (eq1).

    ``M(k) = [[gamma-1-k^2, -omega+b k^2], [omega-b k^2, -gamma-1-k^2]]``.
    """
    k2 = k * k
    return np.array(
        [[gamma - 1.0 - k2, -omega + b * k2], [omega - b * k2, -gamma - 1.0 - k2]], dtype=float
    )


def trivial_growth_rate(k, omega: float, gamma: float, b: float) -> np.ndarray:
    """Largest real part of the growth rates of psi = 0 at wavenumber k (eq1, cond1).

    ``lambda(k) = -1 - k^2 + Re sqrt(gamma^2 - (omega - b k^2)^2)``; vectorised over k.
    """
    k2 = np.asarray(k, dtype=float) ** 2
    disc = gamma * gamma - (omega - b * k2) ** 2
    return -1.0 - k2 + np.sqrt(np.maximum(disc, 0.0))


def flat_jacobian(k: float, omega: float, gamma: float, b: float) -> np.ndarray:
    """Linearisation of eq2a/eq2b about A = +-sqrt(s-1), B = 0 at wavenumber k (eq4).

    ``J(k) = [[-2(s-1)-k^2, -2 omega + b k^2], [-b k^2, -2s-k^2]]`` (the same for both signs).
    """
    s = s_of(omega, gamma)
    k2 = k * k
    return np.array(
        [[-2.0 * (s - 1.0) - k2, -2.0 * omega + b * k2], [-b * k2, -2.0 * s - k2]], dtype=float
    )


def flat_growth_rate(k, omega: float, gamma: float, b: float) -> np.ndarray:
    """Largest real part of the eigenvalues of :func:`flat_jacobian` (eq4), vectorised over k."""
    s = s_of(omega, gamma)
    k2 = np.asarray(k, dtype=float) ** 2
    tr = -2.0 * (2.0 * s - 1.0) - 2.0 * k2
    det = 4.0 * s * (s - 1.0) + k2 * (4.0 * s - 2.0 - 2.0 * omega * b) + (1.0 + b * b) * k2 * k2
    disc = tr * tr / 4.0 - det
    return tr / 2.0 + np.sqrt(np.maximum(disc, 0.0))


def kc2(s, omega, b) -> np.ndarray:
    """Squared critical wavenumber of the flat states at s (kc): ``-(2s-1-omega b)/(1+b^2)``.

    It minimises det J(k) over k^2; the instability is a finite-k one only where it is > 0.
    """
    return -(2.0 * np.asarray(s, float) - 1.0 - omega * b) / (1.0 + b * b)


def s_c(omega, b: float) -> np.ndarray:
    """Critical s below which the flat states lose stability to periodic modulation (sc).

    Positive root of ``4 b^2 s^2 - 4 b (b - omega) s - (1 + omega b)^2 = 0`` (min_k det J = 0):
    ``s_c = [sqrt((1+omega^2)(1+b^2)) + sgn(b)(b - omega)] / (2|b|)`` (the paper's form for b > 0).
    NaN for b = 0 (no finite-k instability).
    """
    omega = finite_array("omega", omega)
    b = finite_scalar("b", b)
    if b == 0.0:
        return np.full_like(omega, np.nan, dtype=float)
    return (np.sqrt((1.0 + omega**2) * (1.0 + b * b)) + np.sign(b) * (b - omega)) / (2.0 * abs(b))


def line1(omega, b: float) -> np.ndarray:
    """Line 1: onset of instability of psi = 0 (cond1), gamma as a function of omega.

    Neutral curve ``gamma^2 = (1 + k^2)^2 + (omega - b k^2)^2``, minimised over ``k^2 >= 0``:
    the minimum is at ``k^2 = (b omega - 1)/(1 + b^2)``, giving cond1
    ``gamma^2 = (omega + b)^2/(1 + b^2)``, only where ``b omega > 1``. Where ``b omega <= 1`` the
    k = 0 mode goes first and the onset is ``gamma^2 = 1 + omega^2`` (s = 1, line 2).
    """
    omega = finite_array("omega", omega)
    b = finite_scalar("b", b)
    pattern = b * omega > 1.0
    g2 = np.where(pattern, (omega + b) ** 2 / (1.0 + b * b), 1.0 + omega**2)
    return np.sqrt(g2)


def line2(omega, b: float) -> np.ndarray:
    """Line 2: s = 1, i.e. ``gamma = sqrt(1 + omega^2)``; the flat states exist above it (eq2a)."""
    omega = finite_array("omega", omega)
    finite_scalar("b", b)
    return np.sqrt(1.0 + omega**2)


def line3(omega, b: float) -> np.ndarray:
    """Line 3: s = s_c (sc, kc); the flat states are stable above it.

    ``gamma = sqrt(s_c^2 + omega^2)``. The line exists where the instability is at finite k,
    ``k_c^2(s_c) > 0``, and where the flat states exist there, ``s_c > 1``; both hold exactly
    where ``b omega > 1`` (at b omega = 1: s_c = 1, k_c = 0). Elsewhere NaN: the flat states are
    stable wherever they exist.
    """
    omega = finite_array("omega", omega)
    b = finite_scalar("b", b)
    sc = s_c(omega, b)
    with np.errstate(invalid="ignore"):
        ok = (sc > 1.0) & (kc2(sc, omega, b) > 0.0)
        return np.where(ok, np.sqrt(sc**2 + omega**2), np.nan)
