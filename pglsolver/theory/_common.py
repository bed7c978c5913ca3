"""Shared helpers of the theory package: the error class and input checks."""

from __future__ import annotations

from typing import Any

import numpy as np

from pglsolver.errors import PglError, finite_number


class TheoryError(PglError, ValueError):
    """Bad input to, or failure of, a theory computation; the message names parameter and value."""


def finite_array(name: str, value: object) -> np.ndarray:
    """``value`` as a float array; :class:`TheoryError` naming ``name`` and the first value
    that is not a finite number (:func:`pglsolver.errors.finite_number`)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        finite_number(name, value, TheoryError)  # a lone non-number: named as such
        raise TheoryError(f"{name}={value!r}: must be a real number") from None
    if not np.all(np.isfinite(arr)):
        finite_number(name, float(arr[~np.isfinite(arr)].ravel()[0]), TheoryError)
    return arr


def finite_scalar(name: str, value: object) -> float:
    """``value`` as a finite float, else :class:`TheoryError` naming ``name``."""
    arr = finite_array(name, value)
    if arr.ndim != 0:
        raise TheoryError(f"{name}={value!r}: must be a scalar")
    return float(arr)


def s_of(omega: Any, gamma: Any) -> Any:
    """s = √(γ² − ω²) (eq2a/eq2b), of numbers or arrays (broadcast); NaN where γ² < ω². The
    one home of s: the models, the theory, the classifier and the figures call it."""
    d = np.subtract(np.multiply(gamma, gamma), np.multiply(omega, omega))
    with np.errstate(invalid="ignore"):
        s = np.sqrt(np.where(d >= 0, d, np.nan))
    return float(s) if s.ndim == 0 else s


def has_flat_states(omega: Any, gamma: Any) -> Any:
    """Whether eq1 has the flat states ψ = ±√(s−1) e^{iθ} at (ω, γ): s > 1 (eq2a); of numbers
    (a bool) or arrays (broadcast)."""
    flat = np.asarray(s_of(omega, gamma)) > 1.0
    return bool(flat) if flat.ndim == 0 else flat


def require_s_above_one(omega: float, gamma: float) -> float:
    """s of (omega, gamma), or TheoryError if the flat states (s > 1) do not exist there."""
    s = s_of(omega, gamma)
    if not has_flat_states(omega, gamma):
        raise TheoryError(
            f"gamma={gamma!r}: at omega={omega!r} s = sqrt(gamma^2 - omega^2) = {s:.6g} must exceed"
            " 1 for the flat states A = +-sqrt(s-1) (and an interface) to exist"
        )
    return s


def damped_newton(
    residual, operator, A, B, tol: float, maxit: int, min_step: float, accept: float | None = None
):
    """Newton's method with step halving for a discretised pair (A, B) of profiles.

    ``residual(A, B)`` returns the stacked residual, ``operator(A, B)`` its sparse Jacobian.
    Returns ``(A, B, converged)``: converged when the max residual fell below ``tol``, or below
    ``accept`` (None: not converged) once a full step no longer reduces it (the residual is at
    rounding level) or after ``maxit`` iterations.
    """
    from scipy.sparse.linalg import splu

    n = A.size
    for _ in range(maxit):
        res = residual(A, B)
        nr = np.max(abs(res))
        if nr < tol:
            return A, B, True
        step = splu(operator(A, B)).solve(-res)
        t = 1.0
        while t > min_step:
            An, Bn = A + t * step[:n], B + t * step[n:]
            if np.max(abs(residual(An, Bn))) < nr:
                break
            if t == 1.0 and accept is not None and nr < accept:
                return A, B, True  # a full Newton step no longer helps: rounding level
            t /= 2
        A, B = An, Bn
    ok = accept is not None and np.max(abs(residual(A, B))) < accept
    return A, B, ok
