"""The run's diagnostics: one sample of the field per diagnostics time (dim ``time``).

A sample holds the mean |ψ|², the relative rate ‖∂tψ‖/‖ψ‖ (∂tψ the true right-hand side of the
model, not a difference quotient), the area fractions of the two flat phases A > R/2 and
A < −R/2, and the mean of the phase-locked component A = Re(ψ e^{−iθ}), with (R, θ) the flat
state of eq1 (NaN fractions where it does not exist). All dimensionless.
"""

from __future__ import annotations

import math
from types import ModuleType

import numpy as np

from pglsolver.errors import ParameterError
from pglsolver.numerics.initial import locked_frame
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.params import RunSpec

#: the diagnostics time series of a run, in the order they are written
DIAGNOSTICS = ("mean_abs2", "rate", "frac_plus", "frac_minus", "mean_locked")


def sample_frame(spec: RunSpec) -> tuple[float, float]:
    """(R, θ) of the flat states for the samples; R = NaN where they do not exist."""
    try:
        return locked_frame(spec)
    except ParameterError:
        return math.nan, 0.0


def diagnostics(
    spec: RunSpec,
    X: np.ndarray,
    dX: np.ndarray,
    frame: tuple[float, float],
    kern: ModuleType | None = None,
) -> dict[str, float]:
    """One sample of :data:`DIAGNOSTICS` of the state X with ∂tX = dX, (R, θ) = ``frame``.

    ``kern``: the compiled kernels (the stepper's), for one pass over the fields instead of
    numpy's eight (the same values to round-off: sums in another order); None: numpy.
    """
    R, theta = frame
    ncomp = MODELS[spec.model].psi_components()
    if kern is not None and ncomp in (1, 2):
        return _compiled_sample(kern, X, dX, ncomp, R, theta)
    psi2 = np.sum(X[:ncomp] ** 2, axis=0)
    A = X[0] * math.cos(theta) + (X[1] * math.sin(theta) if ncomp == 2 else 0.0)
    norm = math.sqrt(float(np.sum(psi2)))
    rate = math.sqrt(float(np.sum(dX[:ncomp] ** 2))) / norm if norm > 0 else 0.0
    return {
        "mean_abs2": float(psi2.mean()),
        "rate": rate,
        "frac_plus": float(np.mean(A > R / 2)) if R == R else math.nan,
        "frac_minus": float(np.mean(A < -R / 2)) if R == R else math.nan,
        "mean_locked": float(A.mean()),
    }


def _compiled_sample(
    kern: ModuleType, X: np.ndarray, dX: np.ndarray, ncomp: int, R: float, theta: float
) -> dict[str, float]:
    """:func:`diagnostics` by the one-pass kernel ``diag_sums``."""
    dt = X.dtype.type
    half = dt(R / 2) if R == R else dt(math.inf)  # no flat states: no point in either phase
    p2, r2, a, above, below = kern.diag_sums(X, dX, ncomp, dt(math.cos(theta)),
                                             dt(math.sin(theta)), half)  # fmt: skip
    n = X[0].size
    return {
        "mean_abs2": p2 / n,
        "rate": math.sqrt(r2) / math.sqrt(p2) if p2 > 0 else 0.0,
        "frac_plus": above / n if R == R else math.nan,
        "frac_minus": below / n if R == R else math.nan,
        "mean_locked": a / n,
    }
