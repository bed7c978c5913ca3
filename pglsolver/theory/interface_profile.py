"""The flat interface of eq2a/eq2b: its profile (int_s; Fig. int_num) and the operator L (eq L).

Two discretisations, used as checks of each other:

* :func:`interface_bvp` solves int_s with ``scipy.integrate.solve_bvp`` on [-L, L];
* :func:`interface_fd` solves int_s by Newton's method on a uniform grid with 4th-order finite
  differences (:class:`FiniteDifferences`). Its Jacobian is the discretised operator L of eq (L),
  so the spectrum, the adjoint null mode, sigma and the drift
  (:mod:`~pglsolver.theory.interface_stability`, :mod:`~pglsolver.theory.interface_drift`) use the
  same matrices (fast enough for line 7).

Boundary conditions: A(-L) = -sqrt(s-1), A(L) = +sqrt(s-1), B(+-L) = 0. The interval half-width
L defaults to 25 decay lengths of the slowest spatial mode of the flat state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_bvp

from pglsolver.theory._common import (
    TheoryError,
    damped_newton,
    finite_scalar,
    require_s_above_one,
    s_of,
)

__all__ = [
    "FiniteDifferences",
    "Interface",
    "d1",
    "decay_rate",
    "finite_differences",
    "interface_bvp",
    "interface_fd",
]


@dataclass(frozen=True)
class Interface:
    """A stationary interface of int_s sampled on a grid (x includes both end points)."""

    omega: float
    gamma: float
    b: float
    s: float
    x: np.ndarray
    A: np.ndarray
    B: np.ndarray
    method: str

    @property
    def h(self) -> float:
        """Grid step (uniform grids only)."""
        return float(self.x[1] - self.x[0])

    @property
    def walls(self) -> int:
        """Number of sign changes of A: 1 for a single straight wall, 3, 5, ... for the bound
        states of several walls that int_s also has near line 3 (docs/theory.md)."""
        sign = np.sign(self.A[self.A != 0.0])
        return int(np.count_nonzero(sign[1:] != sign[:-1]))


def _check(omega, gamma, b):
    omega = finite_scalar("omega", omega)
    gamma = finite_scalar("gamma", gamma)
    b = finite_scalar("b", b)
    s = require_s_above_one(omega, gamma)
    return omega, gamma, b, s


def decay_rate(omega: float, gamma: float, b: float) -> tuple[float, float]:
    """Slowest spatial decay rate kappa and its wavenumber of perturbations of the flat state.

    Spatial modes exp(mu x) of J(k) (eq4) with k^2 = -mu^2 solve
    ``(1+b^2) k^4 + (4s - 2 - 2 omega b) k^2 + 4 s (s-1) = 0``. Returns
    ``(min Re mu, |Im mu| of that root)``; kappa = 0 where the flat state is unstable (s <= s_c).
    """
    omega, gamma, b, s = _check(omega, gamma, b)
    roots = np.roots([1.0 + b * b, 4.0 * s - 2.0 - 2.0 * omega * b, 4.0 * s * (s - 1.0)])
    mu = np.sqrt(-roots.astype(complex))
    i = int(np.argmin(abs(mu.real)))
    return float(abs(mu[i].real)), float(abs(mu[i].imag))


def _default_grid(omega, gamma, b, half_width, h):
    kappa, kim = decay_rate(omega, gamma, b)
    if kappa < 1e-3:
        raise TheoryError(
            f"gamma={gamma!r}: at omega={omega!r}, b={b!r} the flat state does not decay "
            f"spatially (decay rate {kappa:.3g}): no localised interface (s at or below s_c)"
        )
    if half_width is None:
        half_width = max(10.0, 25.0 / kappa)
    if h is None:
        # resolve the fastest spatial mode and the tail oscillation
        s = s_of(omega, gamma)
        roots = np.roots([1.0 + b * b, 4.0 * s - 2.0 - 2.0 * omega * b, 4.0 * s * (s - 1.0)])
        mu_max = float(np.max(abs(np.sqrt(-roots.astype(complex)))))
        h = min(0.2, 0.5 / max(mu_max, kim, 1e-12))
    n = int(np.ceil(2 * half_width / h))
    return np.linspace(-half_width, half_width, n + 1)


def _tanh_guess(x, s, b):
    a = np.sqrt(s - 1.0)
    kap = np.sqrt((s - 1.0) / 2.0)
    return a * np.tanh(kap * x), np.zeros_like(x)


def interface_bvp(
    omega: float,
    gamma: float,
    b: float,
    half_width: float | None = None,
    tol: float = 1e-8,
    n_out: int | None = None,
) -> Interface:
    """Interface of int_s by ``solve_bvp`` on [-L, L] (int_s; Fig. int_num).

    Solves ``A'' - b B'' = -F``, ``B'' + b A'' = -G`` with F, G the reaction terms of eq2a/eq2b,
    i.e. ``A'' = -(F + b G)/(1+b^2)``, ``B'' = (b F - G)/(1+b^2)``, from the b = 0 solution
    ``A = sqrt(s-1) tanh(sqrt((s-1)/2) x)`` continued in b. Raises :class:`TheoryError` if it does
    not converge.
    """
    omega, gamma, b, s = _check(omega, gamma, b)
    x = _default_grid(omega, gamma, b, half_width, None)
    a = np.sqrt(s - 1.0)
    a0, b0 = _tanh_guess(x, s, 0.0)
    kap = np.sqrt((s - 1.0) / 2.0)
    y = np.vstack([a0, kap * a * (1 - np.tanh(kap * x) ** 2), b0, np.zeros_like(x)])
    mesh = x
    sol = None
    for bb in _continuation_values(b):

        def fun(_x, y, bb=bb):
            aa, ap, b_, bp = y
            r2 = aa * aa + b_ * b_
            f = (s - 1.0) * aa - 2.0 * omega * b_ - r2 * aa
            g = -(s + 1.0) * b_ - r2 * b_
            den = 1.0 + bb * bb
            return np.vstack([ap, -(f + bb * g) / den, bp, (bb * f - g) / den])

        def bc(ya, yb):
            return np.array([ya[0] + a, ya[2], yb[0] - a, yb[2]])

        sol = solve_bvp(fun, bc, mesh, y, tol=tol, max_nodes=200000)
        if not sol.success:
            raise TheoryError(
                f"b={b!r}: solve_bvp did not converge for the interface at omega={omega!r}, "
                f"gamma={gamma!r} (continuation step b={bb:.3g}: {sol.message})"
            )
        mesh, y = sol.x, sol.y
    xs = x if n_out is None else np.linspace(x[0], x[-1], n_out)
    yy = sol.sol(xs)
    return Interface(omega, gamma, b, s, xs, yy[0], yy[2], "solve_bvp")


def _continuation_values(b):
    n = int(np.ceil(abs(b) / 1.0))
    return list(np.linspace(0.0, b, n + 1)[1:]) if n else [0.0]


# --------------------------------------------------------------------------- finite differences
def _d2_full(n_int, h):
    """4th-order d^2/dx^2 on interior nodes, acting on all n_int + 2 nodes (2nd order at ends)."""
    m = n_int + 2
    c5 = np.array([-1.0, 16.0, -30.0, 16.0, -1.0]) / (12.0 * h * h)
    full = sp.diags(
        [np.full(m - abs(o), c) for o, c in zip(range(-2, 3), c5, strict=True)],
        list(range(-2, 3)),
        shape=(m, m),
        format="lil",
    )
    for i in (1, n_int):  # 3-point stencil next to the boundary nodes
        full[i, :] = 0.0
        full[i, i - 1 : i + 2] = np.array([1.0, -2.0, 1.0]) / (h * h)
    return full.tocsr()[1:-1, :]


def d1(f: np.ndarray, h: float) -> np.ndarray:
    """4th-order first derivative (2nd order at the two ends of each side)."""
    d = np.gradient(f, h, edge_order=2)
    d[2:-2] = (f[:-4] - 8 * f[1:-3] + 8 * f[3:-1] - f[4:]) / (12 * h)
    return d


class FiniteDifferences:
    """Discretised int_s and operator L (eq L) on a uniform grid x (end points fixed)."""

    def __init__(self, omega, gamma, b, s, x):
        self.omega, self.gamma, self.b, self.s, self.x = omega, gamma, b, s, x
        self.h = x[1] - x[0]
        self.n = len(x) - 2
        full = _d2_full(self.n, self.h)
        self.D2 = full[:, 1:-1].tocsc()
        self.bc = full[:, [0, -1]]
        a = np.sqrt(s - 1.0)
        self.bcA = self.bc @ np.array([-a, a])
        self.eye = sp.identity(self.n, format="csc")
        n, d2, eye = self.n, self.D2, self.eye
        self._static = sp.bmat(
            [
                [d2 + (s - 1.0) * eye, -2.0 * omega * eye - b * d2],
                [b * d2, d2 - (s + 1.0) * eye],
            ],
            format="csc",
        )
        i = np.arange(n)
        self._rows = np.concatenate([i, i, i + n, i + n])
        self._cols = np.concatenate([i, i + n, i, i + n])

    def residual(self, A, B):
        om, b, s = self.omega, self.b, self.s
        r2 = A * A + B * B
        lapA = self.D2 @ A + self.bcA
        lapB = self.D2 @ B
        f = (s - 1.0) * A - 2.0 * om * B - r2 * A + lapA - b * lapB
        g = -(s + 1.0) * B - r2 * B + lapB + b * lapA
        return np.concatenate([f, g])

    def operator(self, A, B):
        """Sparse matrix of L (eq L) linearised about (A, B) on the interior nodes."""
        ab = -2.0 * A * B
        data = np.concatenate([-3 * A * A - B * B, ab, ab, -A * A - 3 * B * B])
        var = sp.csc_matrix((data, (self._rows, self._cols)), shape=self._static.shape)
        return (self._static + var).tocsc()

    def k_matrix(self):
        """The matrix [[1, -b], [b, 1]] multiplying k^2 (corrected eq16)."""
        return sp.bmat([[self.eye, -self.b * self.eye], [self.b * self.eye, self.eye]], "csc")


def _newton(fd: FiniteDifferences, A, B, tol=1e-11, maxit=30):
    return damped_newton(fd.residual, fd.operator, A, B, tol, maxit, 1e-3, accept=1e-8)


def interface_fd(
    omega: float,
    gamma: float,
    b: float,
    half_width: float | None = None,
    h: float | None = None,
    guess: Interface | None = None,
    fallback: bool = True,
) -> Interface:
    """Interface of int_s by Newton's method with 4th-order finite differences (int_s).

    Starts from ``guess`` (interpolated, e.g. a neighbouring parameter point) or from the b = 0
    tanh solution continued in b; with ``fallback=False`` a guess that does not converge is an
    error instead of a restart from tanh (continuation along one branch: near line 3 the tanh
    restart can land on a bound state of three walls). Raises :class:`TheoryError` if Newton
    does not converge.
    """
    omega, gamma, b, s = _check(omega, gamma, b)
    x = _default_grid(omega, gamma, b, half_width, h)
    xi = x[1:-1]
    if guess is not None:
        scale = np.sqrt((s - 1.0) / (guess.s - 1.0))
        A = np.interp(xi, guess.x, guess.A, left=-guess.A[-1], right=guess.A[-1]) * scale
        B = np.interp(xi, guess.x, guess.B, left=0.0, right=0.0) * scale
        fd = FiniteDifferences(omega, gamma, b, s, x)
        A, B, ok = _newton(fd, A, B)
        if ok:
            return _fd_result(fd, A, B)
        if not fallback:
            raise TheoryError(
                f"gamma={gamma!r}: Newton iteration for the interface did not converge from the "
                f"guess at gamma={guess.gamma!r} (omega={omega!r}, b={b!r})"
            )
    A, B = _tanh_guess(xi, s, 0.0)
    ok = False
    for bb in _continuation_values(b):
        fd = FiniteDifferences(omega, gamma, bb, s, x)
        A, B, ok = _newton(fd, A, B)
        if not ok:
            break
    if not ok:
        raise TheoryError(
            f"gamma={gamma!r}: Newton iteration for the interface did not converge at "
            f"omega={omega!r}, b={b!r}"
        )
    return _fd_result(fd, A, B)


def _fd_result(fd: FiniteDifferences, A, B) -> Interface:
    a = np.sqrt(fd.s - 1.0)
    return Interface(
        fd.omega,
        fd.gamma,
        fd.b,
        fd.s,
        fd.x,
        np.concatenate([[-a], A, [a]]),
        np.concatenate([[0.0], B, [0.0]]),
        "finite differences",
    )


def finite_differences(iface: Interface) -> FiniteDifferences:
    """The discretisation of int_s and L (eq L) on the grid of ``iface``."""
    return FiniteDifferences(iface.omega, iface.gamma, iface.b, iface.s, iface.x)
