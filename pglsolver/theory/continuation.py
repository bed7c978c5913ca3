"""Pseudo-arclength continuation of F(u, lam) = 0 through folds (Keller), with fold location.

Written here rather than taken from a library: pacopy (the Python continuation package the issue
names) is, from version 0.2.x on, a proprietary wheel that needs a licence manager, and the
others on PyPI are unmaintained or wrap Fortran/Julia; what the super-oscillon branch needs is
small: a predictor along the tangent, a Newton corrector on the bordered system with one sparse
LU per iteration (as :func:`pglsolver.theory._common.damped_newton`), step-size control and the
folds located to Newton accuracy.

A point of the branch is ``(u, lam)``; the arclength uses the weighted product
``<a, b> = sum(weight * a * b)`` on u plus ``dlam^2``. Keller's scheme: predictor
``(u, lam) + ds * t``, corrector Newton on

    F(u, lam) = 0,    <t_u, u - u_k> + t_lam (lam - lam_k) = ds,

whose Jacobian ``[[J, F_lam], [weight t_u^T, t_lam]]`` stays regular at a fold (where J alone is
singular). The tangent of a corrected point solves the same bordered matrix with right-hand side
``(0, 1)``, which keeps its orientation. A fold is where ``t_lam`` changes sign between two points;
it is located by a root search (brentq) on ``t_lam`` of the corrected point along the step.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.optimize import brentq
from scipy.sparse.linalg import splu

from pglsolver.theory._common import TheoryError

__all__ = ["Branch", "Fold", "continue_branch", "newton_fixed", "point_at"]

Residual = Callable[[np.ndarray, float], np.ndarray]
Jacobian = Callable[[np.ndarray, float], sp.spmatrix]


@dataclass(frozen=True)
class Fold:
    """A fold (turning point) of a branch: ``lam`` extremal there, between points ``index`` and
    ``index + 1``; ``kind`` is ``"max"`` (the branch turns back to smaller lam) or ``"min"``."""

    lam: float
    u: np.ndarray
    index: int
    kind: str


@dataclass
class Branch:
    """Points ``(u[i], lam[i])`` in arclength order, their tangents' ``t_lam`` and the folds."""

    lam: np.ndarray
    u: np.ndarray
    t_lam: np.ndarray
    arclength: np.ndarray
    folds: list[Fold] = field(default_factory=list)
    stop_reason: str = ""


def _csc(m) -> sp.csc_matrix:
    return sp.csc_matrix(m) if sp.issparse(m) else sp.csc_matrix(np.atleast_2d(m))


def newton_fixed(
    F: Residual, J: Jacobian, u: np.ndarray, lam: float, tol: float = 1e-10, maxit: int = 40
) -> np.ndarray:
    """Newton's method on F(u, lam) = 0 at fixed lam; TheoryError if it does not converge."""
    u = np.array(u, dtype=float)
    for _ in range(maxit):
        res = F(u, lam)
        if np.max(abs(res)) < tol:
            return u
        try:
            u = u + splu(_csc(J(u, lam))).solve(-res)
        except RuntimeError:  # an exactly singular Jacobian
            break
    raise TheoryError(f"lam={lam!r}: Newton did not converge (|F| = {np.max(abs(res)):.3g})")


class _Bordered:
    """The bordered Jacobian [[J, F_lam], [w t_u^T, t_lam]] of the arclength-augmented system."""

    def __init__(self, J, F_lam, wt_u, t_lam):
        n = wt_u.size
        Jc = _csc(J).tocoo()
        idx = np.arange(n)
        rows = np.concatenate([Jc.row, idx, np.full(n + 1, n)])
        cols = np.concatenate([Jc.col, np.full(n, n), idx, [n]])
        data = np.concatenate([Jc.data, F_lam, wt_u, [t_lam]])
        self.lu = splu(
            sp.csc_matrix((data, (rows, cols)), shape=(n + 1, n + 1)),
            permc_spec="COLAMD",
            # Threshold pivoting near the diagonal: the default (1.0) lets the dense border
            # row be chosen as pivot, which fills the LU (100x the time at 2400 unknowns).
            diag_pivot_thresh=1e-3,
        )

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        return self.lu.solve(rhs)


class _Continuer:
    def __init__(self, F, J, F_lam, weight, tol, maxit):
        self.F, self.J, self.F_lam = F, J, F_lam
        self.w, self.tol, self.maxit = weight, tol, maxit

    def tangent(self, u, lam, t_u, t_lam):
        """Unit tangent at (u, lam) oriented like (t_u, t_lam)."""
        bm = _Bordered(self.J(u, lam), self.F_lam(u, lam), self.w * t_u, t_lam)
        rhs = np.zeros(u.size + 1)
        rhs[-1] = 1.0
        v = bm.solve(rhs)
        nrm = np.sqrt(np.sum(self.w * v[:-1] ** 2) + v[-1] ** 2)
        return v[:-1] / nrm, v[-1] / nrm

    def correct(self, u0, lam0, t_u, t_lam, ds):
        """Corrected point at arclength ds from (u0, lam0) along (t_u, t_lam); None if Newton
        fails. Returns (u, lam, iterations)."""
        u, lam = u0 + ds * t_u, lam0 + ds * t_lam
        for it in range(self.maxit):
            try:
                res = self.F(u, lam)
            except TheoryError:  # the corrector strayed out of F's domain: a failed step
                return None
            arc = np.sum(self.w * t_u * (u - u0)) + t_lam * (lam - lam0) - ds
            if np.max(abs(res)) < self.tol and abs(arc) < self.tol:
                return u, lam, it
            if not np.all(np.isfinite(res)):
                return None
            step = _Bordered(self.J(u, lam), self.F_lam(u, lam), self.w * t_u, t_lam).solve(
                -np.concatenate([res, [arc]])
            )
            u, lam = u + step[:-1], lam + step[-1]
        return None


def continue_branch(
    F: Residual,
    J: Jacobian,
    F_lam: Residual,
    u0: np.ndarray,
    lam0: float,
    *,
    ds: float = 0.01,
    direction: int = 1,
    max_steps: int = 500,
    lam_range: tuple[float, float] = (-np.inf, np.inf),
    weight: float | np.ndarray | None = None,
    ds_min: float = 1e-7,
    ds_max: float | None = None,
    tol: float = 1e-10,
    maxit: int = 12,
    stop: Callable[[np.ndarray, float], str | None] | None = None,
    locate_folds: bool = True,
) -> Branch:
    """Follow the branch of F(u, lam) = 0 through (u0, lam0) by pseudo-arclength steps.

    ``J(u, lam)`` is dF/du (sparse or dense), ``F_lam(u, lam)`` dF/dlam. ``direction`` = +1
    starts towards increasing lam. The step ``ds`` (in the arclength of ``weight``, default
    ``1/len(u)``) halves when Newton fails or needs more than 6 iterations and grows by 1.5 (up
    to ``ds_max``, default 10 ds) when it needs at most 3; a corrected point further than
    ds/2 from the predicted one counts as a failure (a jump across a fold). The branch stops after
    ``max_steps`` points, when lam leaves ``lam_range``, when ``stop(u, lam)`` returns a reason,
    or when the step falls below ``ds_min``; ``Branch.stop_reason`` says which. Folds are
    located (``locate_folds``) to the corrector's tolerance.
    """
    u0 = np.asarray(u0, dtype=float).ravel()
    w = np.full(u0.size, 1.0 / u0.size) if weight is None else np.broadcast_to(weight, u0.shape)
    ds_max = 10 * ds if ds_max is None else ds_max
    c = _Continuer(F, J, F_lam, w, tol, maxit)
    u = newton_fixed(F, J, u0, lam0, tol=tol)
    lam = float(lam0)
    # Initial tangent: J t_u = -F_lam t_lam with t_lam = direction (solve with the fixed-lam J).
    t_u = splu(_csc(J(u, lam))).solve(-F_lam(u, lam)) * direction
    t_u, t_lam = c.tangent(u, lam, t_u, float(direction))
    us, lams, tls, arcs = [u], [lam], [t_lam], [0.0]
    folds: list[Fold] = []
    reason = "max_steps"
    h = ds
    while len(lams) < max_steps:
        got = c.correct(u, lam, t_u, t_lam, h)
        if got is not None:
            # a corrector that travelled further than the step itself has probably jumped
            # to another part of the branch (past a fold): refuse, as a failed step
            du, dl = got[0] - u - h * t_u, got[1] - lam - h * t_lam
            jump = np.sqrt(np.sum(w * du * du) + dl * dl)
            got = None if jump > 0.5 * h else got
        if got is None or got[2] > 6:
            h /= 2
            if h < ds_min:
                reason = "step below ds_min"
                break
            continue
        un, lamn, its = got
        tun, tln = c.tangent(un, lamn, t_u, t_lam)
        if locate_folds and np.sign(tln) != np.sign(t_lam) and t_lam != 0:
            folds.append(_locate_fold(c, u, lam, t_u, t_lam, h, tln, len(lams) - 1))
        u, lam, t_u, t_lam = un, lamn, tun, tln
        us.append(u)
        lams.append(lam)
        tls.append(t_lam)
        arcs.append(arcs[-1] + h)
        if its <= 3:
            h = min(1.5 * h, ds_max)
        if not lam_range[0] <= lam <= lam_range[1]:
            reason = "lam left lam_range"
            break
        if stop is not None and (why := stop(u, lam)):
            reason = why
            break
    return Branch(np.array(lams), np.array(us), np.array(tls), np.array(arcs), folds, reason)


def _locate_fold(c: _Continuer, u, lam, t_u, t_lam, h, t_lam_end, index) -> Fold:
    """The point between arclength 0 and h along the step from (u, lam) where t_lam = 0."""
    cache: dict[float, tuple] = {}

    def tl(sig: float) -> float:
        if sig == 0.0:
            return t_lam
        got = c.correct(u, lam, t_u, t_lam, sig)
        if got is None:
            raise TheoryError(f"lam={lam!r}: corrector failed while locating a fold")
        cache[sig] = got
        return c.tangent(got[0], got[1], t_u, t_lam)[1]

    sig = brentq(tl, 0.0, h, xtol=1e-12 * max(h, 1.0), rtol=1e-12, maxiter=100)
    if sig not in cache:
        tl(sig)
    uf, lamf, _ = cache[sig]
    return Fold(float(lamf), uf, index, "max" if t_lam > 0 else "min")


def point_at(
    F: Residual,
    J: Jacobian,
    F_lam: Residual,
    start: tuple[np.ndarray, float],
    end: tuple[np.ndarray, float],
    lam: float,
    weight: float | np.ndarray | None = None,
    tol: float = 1e-10,
) -> np.ndarray:
    """The solution u at ``lam`` on the piece of branch between two of its points ``start`` and
    ``end`` = (u, lam) (lam between theirs, no fold in between).

    Unlike Newton at fixed lam from an interpolated guess, which near a fold may fall onto the
    other side of the branch, this corrects along the secant (the arclength condition on the
    hyperplane at distance sigma from ``start``) and finds sigma with brentq.
    """
    u0, l0 = np.asarray(start[0], float), float(start[1])
    u1, l1 = np.asarray(end[0], float), float(end[1])
    if not min(l0, l1) <= lam <= max(l0, l1):
        raise TheoryError(f"lam={lam!r}: not between the segment's ends {l0!r} and {l1!r}")
    if lam == l0:
        return u0
    if lam == l1:
        return u1
    w = np.full(u0.size, 1.0 / u0.size) if weight is None else np.broadcast_to(weight, u0.shape)
    c = _Continuer(F, J, F_lam, w, tol, 20)
    du, dl = u1 - u0, l1 - l0
    length = float(np.sqrt(np.sum(w * du * du) + dl * dl))
    t_u, t_l = du / length, dl / length
    got: dict[float, np.ndarray] = {}

    def g(sig: float) -> float:
        if sig == 0.0:
            return l0 - lam
        res = c.correct(u0, l0, t_u, t_l, sig)
        if res is None:
            raise TheoryError(f"lam={lam!r}: corrector failed on the segment")
        got[sig] = res[0]
        return res[1] - lam

    sig = brentq(g, 0.0, length, xtol=1e-13 * max(length, 1.0))
    if sig not in got:
        g(sig)
    return newton_fixed(F, J, got[sig], lam, tol=tol)
