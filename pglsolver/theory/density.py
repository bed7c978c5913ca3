r"""Theory of the density model (eq0a, eq0b): onset, steady density, rolls against squares.

.. math::
    \partial_t\psi = \gamma\psi^* - (1 - i\omega)\psi + (1 + ib)\nabla^2\psi - |\psi|^2\psi
                     - \rho\psi, \qquad
    \partial_t\rho = \zeta\nabla\cdot(\rho\nabla|\psi|^2) + \beta\nabla^2\rho

``rho0`` is the mean of ρ (conserved), ``K = ζρ0/β`` the coupling (:func:`coupling`).
Derivations (docs/density.md has them at length):

*Onset.* About ψ = 0, ρ = ρ0 the ρ mode decays as −βk² and ψ obeys eq1 with damping
a = 1 + ρ0. Rescaling t → at, x → √a x maps it onto eq1 with (ω/a, γ/a, b), so the onset is
a × line 1 at ω/a: γ_c = (ω + ab)/√(1+b²), k_c² = (bω − a)/(1+b²) for bω > a, else
γ_c = √(a² + ω²) at k = 0 (cond1 of eq1 with 1 → a).

*Steady density.* Write ρ = e^{−κ|ψ|²}u with κ = ζ/β; then the flux of eq0b is
−βe^{−κ|ψ|²}∇u, and ∫u ∇·(e^{−κ|ψ|²}∇u) = −∫e^{−κ|ψ|²}|∇u|² = 0 on the periodic box forces
u = const. Every stationary state therefore has ρ = ρ0 e^{−κ|ψ|²}/⟨e^{−κ|ψ|²}⟩ (mean over the
box), and steady patterns depend on ζ, β, ρ0 only through K (β sets only the time scale).

*Selection.* Near onset expand that density to first order,
ρ = ρ0[1 − κ(|ψ|² − ⟨|ψ|²⟩)], so the cubic terms of eq0a are
−(1 − K)|ψ|²ψ − K⟨|ψ|²⟩ψ (all real multiples of ψ). The critical mode is ψ = e^{iφ}u with u
real; for u = Σ_j a_j e^{ik_j·x} + c.c. with |k_1| = |k_2|, k_1 ⊥ k_2, projecting onto
e^{ik_1·x} gives ȧ_1 = μa_1 − [g_s|a_1|² + g_c|a_2|²]a_1 with (:func:`cubic_coefficients`)
g_s = 3(1−K) + 2K = 3 − K and g_c = 6(1−K) + 2K = 6 − 4K. Rolls are stable iff g_c > g_s
(K < 1), squares iff g_s > |g_c| (K > 1); squares are subcritical for g_s + g_c < 0
(K > 9/5), rolls for K > 3. With μ the growth rate of ψ = 0 at the pattern's wavenumber,
max|ψ| = 2√(μ/g_s) for rolls and 4√(μ/(g_s+g_c)) for squares (:func:`pattern_amplitude`).

*Study axes* (config/density.yaml): :func:`zeta_at` is the ζ of a coupling K,
:func:`forcing_at` the γ a relative distance ε above γ_c, and :data:`K_LINES` the lines of
constant K the phase diagram draws (pglsolver.figures.diagram.density_lines).

*The paper's slip* (text after eq0b): it says squares and a subcritical onset appear "at
small ζρ0β⁻¹ (which corresponds to low frequencies and thick layers)". With β ∝ f² (same
paragraph), low frequencies and thick layers (large ρ0) make K *large*, and the analysis above
gives squares only for K > 1 and supercritical rolls for small K: the parenthesis is right and
"small" should read "large" (tests/theory/test_density.py pins this).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from pglsolver.theory._common import TheoryError, finite_array, finite_scalar
from pglsolver.theory.linear import line1, trivial_growth_rate

__all__ = [
    "K_LINES",
    "K_SQUARES",
    "K_SUBCRITICAL_ROLLS",
    "K_SUBCRITICAL_SQUARES",
    "Selection",
    "coupling",
    "cubic_coefficients",
    "forcing_at",
    "growth_rate",
    "onset_gamma",
    "onset_k2",
    "pattern_amplitude",
    "selection",
    "steady_density",
    "zeta_at",
]

#: K above which squares, not rolls, are the stable pattern near onset (g_s = g_c).
K_SQUARES = 1.0
#: K above which the square branch is subcritical (g_s + g_c = 0).
K_SUBCRITICAL_SQUARES = 9.0 / 5.0
#: K above which the roll branch is subcritical (g_s = 0).
K_SUBCRITICAL_ROLLS = 3.0
#: The lines of constant K of a phase diagram over K: K -> its name and what changes there
#: (:func:`selection`).
K_LINES: dict[float, str] = {
    K_SQUARES: "K = 1: rolls | squares",
    K_SUBCRITICAL_SQUARES: "K = 9/5: squares subcritical",
    K_SUBCRITICAL_ROLLS: "K = 3: rolls subcritical",
}


def coupling(zeta: float, beta: float, rho0: float) -> float:
    """K = ζρ0/β, the one combination of the density coefficients steady states see (eq0b)."""
    zeta, rho0 = finite_scalar("zeta", zeta), finite_scalar("rho0", rho0)
    beta = finite_scalar("beta", beta)
    if beta <= 0:
        raise TheoryError(f"beta={beta!r}: must be > 0")
    return zeta * rho0 / beta


def zeta_at(K: float, beta: float, rho0: float) -> float:
    """ζ = Kβ/ρ0: the ζ whose coupling (:func:`coupling`) is ``K`` (eq0b); ρ0 must not be 0."""
    K, rho0 = finite_scalar("K", K), finite_scalar("rho0", rho0)
    if rho0 == 0:
        raise TheoryError(f"rho0={rho0!r}: K = zeta rho0/beta fixes no zeta at rho0 = 0")
    return K / coupling(1.0, beta, rho0)


def _damping(rho0: float) -> float:
    """a = 1 + ρ0, the linear damping of ψ about ρ = ρ0 (eq0a); it must be positive."""
    a = 1.0 + finite_scalar("rho0", rho0)
    if a <= 0:
        raise TheoryError(f"rho0={rho0!r}: needs 1 + rho0 > 0 (positive damping)")
    return a


def onset_gamma(omega, b: float, rho0: float) -> np.ndarray:
    """γ_c(ω) at which ψ = 0, ρ = ρ0 loses stability (eq0a/eq0b linearised), vectorised over ω.

    a × line 1 of eq1 at ω/a, a = 1 + ρ0: (ω + ab)/√(1+b²) where bω > a, else √(a² + ω²).
    """
    a = _damping(rho0)
    return a * line1(finite_array("omega", omega) / a, b)


def forcing_at(epsilon, omega, b: float, rho0: float) -> np.ndarray:
    """γ = (1 + ε) γ_c(ω, b, ρ0): the forcing a relative distance ε above the onset (eq0a),
    vectorised over ε and ω."""
    return (1.0 + finite_array("epsilon", epsilon)) * onset_gamma(omega, b, rho0)


def onset_k2(omega, b: float, rho0: float) -> np.ndarray:
    """k_c² = (bω − (1+ρ0))/(1+b²) at onset (eq0a); 0 where the k = 0 mode goes first."""
    a = _damping(rho0)
    b = finite_scalar("b", b)
    return np.maximum((b * finite_array("omega", omega) - a) / (1.0 + b * b), 0.0)


def growth_rate(k, omega: float, gamma: float, b: float, rho0: float) -> np.ndarray:
    """Largest growth rate of ψ about ψ = 0, ρ = ρ0 at wavenumber k (eq0a), vectorised over k.

    λ(k) = −(1+ρ0) − k² + Re√(γ² − (ω − bk²)²); the ρ mode (−βk², eq0b) never grows.
    """
    a = _damping(rho0)
    k = finite_array("k", k)
    return a * trivial_growth_rate(k / np.sqrt(a), omega / a, gamma / a, b)


def steady_density(abs2, rho0: float, zeta: float, beta: float) -> np.ndarray:
    """ρ = ρ0 e^{−κ|ψ|²}/⟨e^{−κ|ψ|²}⟩, κ = ζ/β: the density of any stationary state (eq0b).

    ``abs2`` is |ψ|² on a uniform periodic mesh (the mean is the box average), so ⟨ρ⟩ = ρ0.
    """
    abs2 = finite_array("abs2", abs2)
    kappa = coupling(zeta, beta, 1.0)
    w = np.exp(-kappa * (abs2 - abs2.min()))  # shifted: same ratio, no underflow of the mean
    return finite_scalar("rho0", rho0) * w / w.mean()


def cubic_coefficients(K) -> tuple[np.ndarray, np.ndarray]:
    """(g_s, g_c) = (3 − K, 6 − 4K): self and cross coupling of the square amplitude equations.

    From eq0a with the steady density of eq0b expanded to first order (module docstring).
    """
    K = finite_array("K", K)
    return 3.0 - K, 6.0 - 4.0 * K


class Selection(NamedTuple):
    """The pattern stable near onset at coupling K and whether its branch is subcritical."""

    pattern: str  # "stripes" (rolls) or "squares", the classifier's class names
    subcritical: bool


def selection(K: float) -> Selection:
    """Rolls ("stripes") for K < 1, squares for K ≥ 1; subcritical past 9/5 (squares), 3 (rolls)."""
    K = finite_scalar("K", K)
    if K < K_SQUARES:
        return Selection("stripes", K > K_SUBCRITICAL_ROLLS)
    return Selection("squares", K > K_SUBCRITICAL_SQUARES)


def pattern_amplitude(pattern: str, K: float, mu: float) -> float:
    """max|ψ| of weakly nonlinear rolls (2√(μ/g_s)) or squares (4√(μ/(g_s+g_c))) (eq0a, eq0b).

    ``mu`` is :func:`growth_rate` at the pattern's wavenumber; NaN where the branch is
    subcritical (no small-amplitude state) or μ ≤ 0.
    """
    gs, gc = (float(g) for g in cubic_coefficients(K))
    mu = finite_scalar("mu", mu)
    if pattern == "stripes":
        g, peak = gs, 2.0
    elif pattern == "squares":
        g, peak = gs + gc, 4.0
    else:
        raise TheoryError(f"pattern={pattern!r}: must be 'stripes' or 'squares'")
    return peak * float(np.sqrt(mu / g)) if (g > 0 and mu > 0) else float("nan")
