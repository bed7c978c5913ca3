"""Shared helpers of the theory package: the error class and input checks."""

from __future__ import annotations

import numpy as np

from pglsolver.errors import PglError


class TheoryError(PglError, ValueError):
    """Bad input to, or failure of, a theory computation; the message names parameter and value."""


def finite_array(name: str, value: object) -> np.ndarray:
    """``value`` as a float array; :class:`TheoryError` naming ``name`` if not all finite."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise TheoryError(f"{name}={value!r}: not a real number") from exc
    if not np.all(np.isfinite(arr)):
        bad = float(arr[~np.isfinite(arr)].ravel()[0]) if arr.ndim else float(arr)
        raise TheoryError(f"{name}={bad!r}: must be finite")
    return arr


def finite_scalar(name: str, value: object) -> float:
    """``value`` as a finite float, else :class:`TheoryError` naming ``name``."""
    arr = finite_array(name, value)
    if arr.ndim != 0:
        raise TheoryError(f"{name}={value!r}: must be a scalar")
    return float(arr)


def s_of(omega: float, gamma: float) -> float:
    """s = sqrt(gamma^2 - omega^2) (eq2a/eq2b); NaN where gamma^2 < omega^2."""
    d = gamma * gamma - omega * omega
    return float(np.sqrt(d)) if d >= 0 else float("nan")


def require_s_above_one(omega: float, gamma: float) -> float:
    """s of (omega, gamma), or TheoryError if the flat states (s > 1) do not exist there."""
    s = s_of(omega, gamma)
    if not s > 1.0:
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
