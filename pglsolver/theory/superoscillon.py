"""Axisymmetric super-oscillon of eq1 (Fig. sup_osc) and its radial stability spectrum.

Stationary axisymmetric solutions of eq2a/eq2b with ``lap = d_r^2 + (1/r) d_r``, regular at r = 0
(A'(0) = B'(0) = 0) and on the flat state at r = R (A = sqrt(s-1), B = 0). Two discretisations:

* :func:`superoscillon` - Newton's method on a cell-centred 2nd-order finite-difference grid
  ``r_i = (i + 1/2) h`` (the ghost value at -h/2 mirrors r = h/2), from a bump on the flat state;
* :func:`superoscillon_bvp` - ``scipy.integrate.solve_bvp`` with its singular term ``S y / r``,
  started from the FD solution (an independent check).

Perturbations ``exp(lambda t + i m theta)`` of the solution obey the linearised operator L of
eq (L) with ``lap -> d_r^2 + (1/r) d_r - m^2/r^2``; :func:`radial_spectrum` gives its rightmost
eigenvalues. m = 1 contains the translation modes (lambda = 0). :func:`leading_mode` gives the
eigenfunction of the rightmost one (Fig. sup_osc b). The branch of these states in gamma, its
folds and stability: :mod:`pglsolver.theory.superoscillon_branch`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_bvp
from scipy.sparse.linalg import eigs

from pglsolver.theory._common import (
    TheoryError,
    damped_newton,
    finite_scalar,
    require_s_above_one,
)

__all__ = [
    "RadialGrid",
    "RadialMode",
    "RadialSolution",
    "leading_mode",
    "radial_spectrum",
    "superoscillon",
    "superoscillon_bvp",
]


@dataclass(frozen=True)
class RadialSolution:
    """Axisymmetric stationary solution A(r), B(r) of eq2a/eq2b on r (cell centres or BVP mesh)."""

    omega: float
    gamma: float
    b: float
    s: float
    r: np.ndarray
    A: np.ndarray
    B: np.ndarray
    method: str


class RadialGrid:
    """The cell-centred radial grid r = (j + 1/2) h, j < n, h = radius/n, with the FD Laplacian
    d_r^2 + (1/r) d_r (a mirror ghost at r = -h/2, A = sqrt(s - 1) beyond the edge), and the
    residual and Jacobian of the radial problem of eq1 on it (the super-oscillon's and its
    branch's)."""

    def __init__(self, omega, gamma, b, s, radius, n):
        self.omega, self.gamma, self.b, self.s = omega, gamma, b, s
        h = radius / n
        r = (np.arange(n) + 0.5) * h
        main = np.full(n, -2.0 / h**2)
        main[0] += 1.0 / h**2 - 1.0 / (2 * h * r[0])  # mirror ghost at -h/2
        up = 1.0 / h**2 + 1.0 / (2 * h * r[:-1])
        lo = 1.0 / h**2 - 1.0 / (2 * h * r[1:])
        self.D = sp.diags([lo, main, up], [-1, 0, 1], format="csc")
        self.edge = 1.0 / h**2 + 1.0 / (2 * h * r[-1])  # weight of the ghost A(R + h/2)
        self.bcA = np.zeros(n)
        self.bcA[-1] = self.edge * np.sqrt(s - 1.0)
        self.r, self.n, self.h = r, n, h

    @classmethod
    def of(cls, sol: RadialSolution) -> RadialGrid:
        """The grid an FD solution lives on (its r, its parameters)."""
        h = sol.r[1] - sol.r[0]
        return cls(sol.omega, sol.gamma, sol.b, sol.s, sol.r[-1] + h / 2, sol.r.size)

    def at(self, gamma: float, s: float) -> RadialGrid:
        """The same grid at another gamma (s = sqrt(gamma^2 - omega^2) > 1): D is shared."""
        new = object.__new__(RadialGrid)
        new.__dict__.update(self.__dict__)
        new.gamma, new.s = gamma, s
        new.bcA = np.zeros(self.n)
        new.bcA[-1] = self.edge * np.sqrt(s - 1.0)
        return new

    def residual(self, A, B):
        om, b, s = self.omega, self.b, self.s
        r2 = A * A + B * B
        la, lb = self.D @ A + self.bcA, self.D @ B
        return np.concatenate(
            [(s - 1) * A - 2 * om * B - r2 * A + la - b * lb, -(s + 1) * B - r2 * B + lb + b * la]
        )

    def operator(self, A, B, m=0):
        om, b, s = self.omega, self.b, self.s
        dm = self.D - sp.diags(m * m / self.r**2) if m else self.D
        d = sp.diags
        return sp.bmat(
            [
                [d(s - 1 - 3 * A * A - B * B) + dm, d(-2 * om - 2 * A * B) - b * dm],
                [d(-2 * A * B) + b * dm, d(-(s + 1) - A * A - 3 * B * B) + dm],
            ],
            format="csc",
        )

    def newton(self, A, B, tol=1e-10, maxit=60):
        return damped_newton(self.residual, self.operator, A, B, tol, maxit, 1e-4)


_GUESSES = ((2.0, 6.0), (2.0, 8.0), (2.5, 6.0), (1.5, 5.0), (3.0, 8.0))


def superoscillon(
    omega: float = 1.0,
    gamma: float = 1.8,
    b: float = 4.0,
    radius: float = 60.0,
    n: int = 1200,
    depth: float | None = None,
    width: float | None = None,
) -> RadialSolution:
    """Axisymmetric localised solution of eq1 on the flat state (Fig. sup_osc), by FD Newton.

    Initial guess ``A = a (1 - depth exp(-r^2/width^2))``, ``B = 0``, a = sqrt(s-1); by default a
    short list of (depth, width) is tried until Newton converges to a non-flat solution whose
    core reaches the opposite phase (A(0) < -a/2). Raises :class:`TheoryError` otherwise.
    """
    omega = finite_scalar("omega", omega)
    gamma = finite_scalar("gamma", gamma)
    b = finite_scalar("b", b)
    s = require_s_above_one(omega, gamma)
    a = np.sqrt(s - 1.0)
    grid = RadialGrid(omega, gamma, b, s, finite_scalar("radius", radius), int(n))
    tries = [(depth, width)] if depth is not None and width is not None else _GUESSES
    for dep, wid in tries:
        A0 = a * (1.0 - dep * np.exp(-(grid.r**2) / wid**2))
        A, B, ok = grid.newton(A0, np.zeros_like(A0))
        if ok and A[0] < -0.5 * a:
            return RadialSolution(omega, gamma, b, s, grid.r, A, B, "finite differences")
    raise TheoryError(
        f"gamma={gamma!r}: no super-oscillon found at omega={omega!r}, b={b!r} (Newton from "
        f"bumps (depth, width) in {tries} did not converge to a localised state)"
    )


def superoscillon_bvp(sol: RadialSolution, tol: float = 1e-8) -> RadialSolution:
    """Re-solve the radial problem with ``solve_bvp`` from ``sol`` (regular singular point r = 0).

    ``y = (A, A', B, B')``; ``y' = S y / r + f`` with S = diag(0, -1, 0, -1) carrying the
    ``(1/r) d_r`` of the Laplacian; boundary conditions A'(0) = B'(0) = 0 (implied by S) and
    A(R) = sqrt(s-1), B(R) = 0 at R = last r + h/2.
    """
    om, b, s = sol.omega, sol.b, sol.s
    a = np.sqrt(s - 1.0)
    h = sol.r[1] - sol.r[0]
    x = np.concatenate([[0.0], sol.r, [sol.r[-1] + h / 2]])
    A = np.concatenate([[sol.A[0]], sol.A, [a]])
    B = np.concatenate([[sol.B[0]], sol.B, [0.0]])
    y0 = np.vstack([A, np.gradient(A, x), B, np.gradient(B, x)])
    y0[1, 0] = y0[3, 0] = 0.0
    smat = np.diag([0.0, -1.0, 0.0, -1.0])
    den = 1.0 + b * b

    def fun(_r, y):
        aa, _, bb, _ = y
        r2 = aa * aa + bb * bb
        f = (s - 1) * aa - 2 * om * bb - r2 * aa
        g = -(s + 1) * bb - r2 * bb
        return np.vstack([y[1], -(f + b * g) / den, y[3], (b * f - g) / den])

    def bc(ya, yb):
        return np.array([ya[1], ya[3], yb[0] - a, yb[2]])

    res = solve_bvp(fun, bc, x, y0, S=smat, tol=tol, max_nodes=200000)
    if not res.success:
        raise TheoryError(
            f"gamma={sol.gamma!r}: solve_bvp did not converge for the super-oscillon at "
            f"omega={om!r}, b={b!r} ({res.message})"
        )
    yy = res.sol(sol.r)
    return RadialSolution(sol.omega, sol.gamma, b, s, sol.r, yy[0], yy[2], "solve_bvp")


def radial_spectrum(sol: RadialSolution, m: int = 0, n_eig: int = 6) -> np.ndarray:
    """Rightmost eigenvalues of L (eq L) about ``sol`` for azimuthal number m, sorted by real part.

    Shift-invert near 0; on an FD grid ``sol`` (from :func:`superoscillon`). Returns complex
    eigenvalues, largest real part first.
    """
    if sol.method != "finite differences":
        raise TheoryError(f"sol.method={sol.method!r}: radial_spectrum needs the FD solution")
    grid = RadialGrid.of(sol)
    w = eigs(grid.operator(sol.A, sol.B, int(m)), k=n_eig, sigma=0.02, return_eigenvectors=False)
    return w[np.argsort(-w.real)]


@dataclass(frozen=True)
class RadialMode:
    """Eigenfunction (vA, vB)(r) e^{i m theta} of L (eq L) about a :class:`RadialSolution`,
    eigenvalue ``lam``; normalised to max(|vA|, |vB|) = 1, the largest entry positive."""

    m: int
    lam: complex
    r: np.ndarray
    vA: np.ndarray
    vB: np.ndarray


def leading_mode(sol: RadialSolution, m: int = 0) -> RadialMode:
    """The eigenfunction of the rightmost eigenvalue of L (eq L) about ``sol`` for azimuthal
    number m (Fig. sup_osc b: m = 0); for m = 1 the translation zero mode is skipped.

    ``sol`` must be on the FD grid (:func:`superoscillon` or a branch point). The mode is real
    for a real eigenvalue (the imaginary part is dropped after fixing the phase).
    """
    if sol.method != "finite differences":
        raise TheoryError(f"sol.method={sol.method!r}: leading_mode needs the FD solution")
    grid = RadialGrid.of(sol)
    w, v = eigs(grid.operator(sol.A, sol.B, int(m)), k=6, sigma=0.05)
    order = list(np.argsort(-w.real))
    if m == 1:
        order.remove(int(np.argmin(abs(w))))
    j = order[0]
    vec = v[:, j]
    big = vec[np.argmax(abs(vec))]
    vec = (vec / big).real  # phase fixed by the largest entry, which becomes +1
    n = sol.r.size
    return RadialMode(int(m), complex(w[j]), sol.r, vec[:n], vec[n:])
