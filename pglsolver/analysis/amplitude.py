"""What a pattern is made of: its locked component A measured against the flat-state amplitude.

A domain pattern (interface, decorated interface, labyrinth) is made of the two flat states
ψ± = ±a e^{iθ} of eq1, a = √(s − 1), s = √(γ² − ω²), θ = ½ atan2(ω, s) (eq2a,
:func:`pglsolver.theory.linear.flat_state`): A = Re(ψ e^{−iθ}) sits on plateaus |A| ≈ a, with
overshoots of tens of percent at the walls. Rolls (stripes, bent or not) modulate A around zero
and swing to about 2a between lines 2 and 3; below line 2 (s ≤ 1) there is no flat state at all.
These features need the run's ω, γ (and b for the still plateaus); without them they are NaN.
"""

from __future__ import annotations

import numpy as np

from pglsolver.analysis.settings import ClassifierSettings
from pglsolver.analysis.spectrum import gradient_periodic, smooth_periodic
from pglsolver.theory._common import has_flat_states
from pglsolver.theory.linear import flat_state, trivial_growth_rate

#: long_name and units of the features of :func:`amplitude_features`.
AMPLITUDE_INFO: dict[str, tuple[str, str]] = {
    "a_theory": ("flat-state amplitude sqrt(s-1) of eq1 (0: s <= 1, NaN: omega, gamma unknown)",
                 "1"),
    "swing_a": ("(q99(A) - q01(A)) / (2 a), A = Re(psi exp(-i theta_flat))", "1"),
    "plateau_a": ("area fraction where | |A|/a - 1 | < plateau_band", "1"),
    "still_plateau_a": ("plateau_a where also |grad A_s| < still_gradient a k_ref (A_s smoothed)",
                        "1"),
}

#: Quantiles of A whose difference is the swing (robust against a few grid points).
SWING_QUANTILES = (0.01, 0.99)
#: k of the fastest growth of ψ = 0 is searched on [0, K_SEARCH_MAX] with this many points.
K_SEARCH_MAX, K_SEARCH_POINTS = 3.0, 3001


def flat_amplitude(omega: float, gamma: float) -> tuple[float, float]:
    """(a, θ) of the flat states of eq1 (eq2a); (0, nan) where s ≤ 1 (no flat states)."""
    if not has_flat_states(omega, gamma):
        return 0.0, float("nan")
    return flat_state(omega, gamma)


def k_fastest(omega: float, gamma: float, b: float) -> float:
    """Wavenumber of the fastest growth of ψ = 0 (eq1, cond1); the line-1 onset value
    k² = (bω − 1)/(1 + b²) where nothing grows (0 if that is negative)."""
    k = np.linspace(0.0, K_SEARCH_MAX, K_SEARCH_POINTS)
    lam = trivial_growth_rate(k, omega, gamma, b)
    if lam.max() > 0:
        return float(k[int(np.argmax(lam))])
    return float(np.sqrt(max((b * omega - 1.0) / (1.0 + b * b), 0.0)))


def amplitude_features(
    psi: np.ndarray,
    box: tuple[float, float],
    omega: float | None,
    gamma: float | None,
    b: float | None = None,
    *,
    settings: ClassifierSettings | None = None,
) -> dict[str, float]:
    """The features of :data:`AMPLITUDE_INFO` of the field ψ (Ny, Nx).

    Swing and plateaus are measured on ψ itself; the gradient of the still plateaus on A
    smoothed with a Gaussian of ``smooth_length`` (so that noise on the plateaus does not
    count as slope); ``plateau_band``, ``still_gradient`` and ``smooth_length`` are fields of
    ``settings`` (default ``ClassifierSettings()``). ``swing_a``, ``plateau_a``,
    ``still_plateau_a`` are NaN when ω, γ are unknown (None) or there is no flat state (a = 0);
    ``still_plateau_a`` also when b is unknown.
    """
    st = settings or ClassifierSettings()
    out = swing_and_plateaus(psi, omega, gamma, settings=st)
    if b is not None and out["plateau_a"] == out["plateau_a"]:  # not NaN: a flat state exists
        out["still_plateau_a"] = still_plateaus(psi, box, omega, gamma, b, settings=st)
    return out


def _phase_locked(psi: np.ndarray, omega: float, gamma: float) -> tuple[float, np.ndarray | None]:
    """(a, A = Re(ψ e^{-iθ})) against the flat state (eq2a); A is None where s ≤ 1."""
    a, theta = flat_amplitude(float(omega), float(gamma))
    if a <= 0:
        return a, None
    return a, (np.asarray(psi, complex) * np.exp(-1j * theta)).real


def swing_and_plateaus(
    psi: np.ndarray, omega: float | None, gamma: float | None, *,
    settings: ClassifierSettings | None = None,
) -> dict[str, float]:  # fmt: skip
    """``a_theory``, ``swing_a`` and ``plateau_a`` of :func:`amplitude_features` (and
    ``still_plateau_a`` NaN: :func:`still_plateaus` computes it)."""
    st = settings or ClassifierSettings()
    out = dict.fromkeys(AMPLITUDE_INFO, float("nan"))
    if omega is None or gamma is None:
        return out
    a, A = _phase_locked(psi, omega, gamma)
    out["a_theory"] = a
    if A is None:
        return out
    q_lo, q_hi = np.quantile(A, SWING_QUANTILES)
    out["swing_a"] = float((q_hi - q_lo) / (2.0 * a))
    out["plateau_a"] = float((np.abs(np.abs(A) / a - 1.0) < st.plateau_band).mean())
    return out


def still_plateaus(
    psi: np.ndarray, box: tuple[float, float], omega: float, gamma: float, b: float, *,
    settings: ClassifierSettings | None = None,
) -> float:  # fmt: skip
    """``still_plateau_a`` of :func:`amplitude_features` (NaN where there is no flat state)."""
    st = settings or ClassifierSettings()
    a, A = _phase_locked(psi, omega, gamma)
    if A is None:
        return float("nan")
    plateau = np.abs(np.abs(A) / a - 1.0) < st.plateau_band
    k_ref = max(k_fastest(float(omega), float(gamma), float(b)), 2 * np.pi / max(box))
    g = np.hypot(*gradient_periodic(smooth_periodic(A, box, st.smooth_length), box))
    return float((plateau & (g < st.still_gradient * a * k_ref)).mean())
