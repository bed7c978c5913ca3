"""The run's diagnostics: one sample of the field per diagnostics time (dim ``time``).

A sample holds the mean |ψ|², the relative rate ‖∂tψ‖/‖ψ‖ (∂tψ the true right-hand side of the
model, not a difference quotient), the area fractions of the two flat phases A > R/2 and
A < −R/2, and the mean of the phase-locked component A = Re(ψ e^{−iθ}), with (R, θ) the flat
state of eq1 (NaN fractions where it does not exist). All dimensionless.
"""

from __future__ import annotations

import math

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
    spec: RunSpec, X: np.ndarray, dX: np.ndarray, frame: tuple[float, float]
) -> dict[str, float]:
    """One sample of :data:`DIAGNOSTICS` of the state X with ∂tX = dX, (R, θ) = ``frame``."""
    R, theta = frame
    ncomp = MODELS[spec.model].psi_components()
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
