"""Largest safe time step of each stepper for eq1 (the PGLE) at forcing γ: the rule a study's
config is checked against. Each scheme states its own limit (``max_dt``, ``dt_rule`` of its class
in :data:`~pglsolver.numerics.steppers.SCHEMES`); this module asks it, by the scheme's name.

The split step (:class:`~pglsolver.numerics.steppers.SplitStep`) advances both the linear part
and the cubic term of eq1 exactly, so no dt makes it unstable: its error grows smoothly with dt
(docs/numerics.md). ETDRK4 treats the linear part exactly but the cubic term −|ψ|²ψ explicitly,
so it has a stability edge set by the stiffness of that term, ~|ψ|² ~ the flat-state amplitude
R² = s − 1 ≤ γ − 1 (eq4; s = √(γ² − ω²)). Measured on a small box from noise (L = 25, N = 32,
t = 48; the edge is where the error against a dt/100 run jumps past 1e-2), at
γ = 2, 2.5, 3, 3.5, 4 and ω = 0, 1.5, 3: the edge is dt·(γ − 1) = 0.78–0.90 wherever γ ≥ 2
(no edge below dt = 1 for γ ≤ 1.5 or where the pattern is weak).
:meth:`pglsolver.numerics.steppers.ETDRK4.max_dt` returns :data:`ETDRK4_EDGE_SAFE` / (γ − 1),
0.6 / (γ − 1): 75 % of the lowest edge measured.
``tests/numerics/test_stability.py`` pins both the margin and the edge.
"""

from __future__ import annotations

from pglsolver.errors import ParameterError
from pglsolver.numerics.steppers import ETDRK4_EDGE_SAFE, SCHEMES


def max_stable_dt(stepper: str, gamma: float) -> float:
    """The largest dt at which ``stepper`` is safe for eq1 at forcing ``gamma`` (inf: no limit):
    its scheme's ``max_dt`` (``split``: inf; ``etdrk4``: 0.6 / (γ − 1) for γ > 1, inf for
    γ ≤ 1). :class:`ParameterError` naming ``stepper`` where no rule is known for it."""
    scheme = SCHEMES.get(stepper)
    limit = scheme.cls.max_dt(gamma) if scheme is not None else None
    if limit is None:
        raise ParameterError("stepper", stepper, "no stability rule is known for it")
    return limit


def check_dt(stepper: str, dt: float, gamma_max: float, field: str = "dt") -> None:
    """Refuse a ``dt`` that ``stepper`` cannot take at the largest forcing ``gamma_max``.

    The error names ``field`` and its value, the bound and the remedies (a smaller dt, or the
    split stepper, which has no edge).
    """
    limit = max_stable_dt(stepper, gamma_max)
    if dt > limit * (1 + 1e-9):  # a bound that rounds (0.6 / 3) is still allowed
        raise ParameterError(
            field,
            dt,
            f"too large for stepper {stepper!r} at gamma={gamma_max:g}: it is stable for "
            f"dt <= {limit:.3g} = {SCHEMES[stepper].cls.dt_rule} (docs/numerics.md); "
            "take a smaller dt or the split stepper",
        )


__all__ = ["ETDRK4_EDGE_SAFE", "check_dt", "max_stable_dt"]
