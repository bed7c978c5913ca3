"""The flat interface of eq2a/eq2b: profile (int_s), transverse spectrum (eq16, L), adjoint null
mode (LA), surface tension (coef3), line 7 (sigma = 0) and drift under subharmonic forcing
(eq_11, speed).

Two discretisations, used as checks of each other:

* :func:`interface_bvp` solves int_s with ``scipy.integrate.solve_bvp`` on [-L, L];
* :func:`interface_fd` solves int_s by Newton's method on a uniform grid with 4th-order finite
  differences. Its Jacobian is the discretised operator L of eq (L), so the spectrum, the
  adjoint null mode and sigma use the same matrices (fast enough for line 7).

Boundary conditions: A(-L) = -sqrt(s-1), A(L) = +sqrt(s-1), B(+-L) = 0. The interval half-width
L defaults to 25 decay lengths of the slowest spatial mode of the flat state.

Corrected eq16: with a perturbation exp(lambda t + i k y) the Laplacian becomes d_x^2 - k^2,
so the perturbation obeys ``L v = lambda v + k^2 [[1, -b], [b, 1]] v``, i.e.
``L v = (lambda + k^2) v + b k^2 (-B~, A~)``. The paper prints ``+ b k^2 (B~, -A~)`` (sign
slip). coef3 as printed is the solvability condition of the corrected equation.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.integrate import solve_bvp
from scipy.optimize import brentq
from scipy.sparse.linalg import eigs, splu

from pglsolver.theory._common import (
    TheoryError,
    damped_newton,
    finite_array,
    finite_scalar,
    require_s_above_one,
)
from pglsolver.theory.linear import line2, line3, rotation_angle

__all__ = [
    "Drift",
    "Interface",
    "adjoint_mode",
    "decay_rate",
    "drift",
    "interface_bvp",
    "interface_fd",
    "line7",
    "surface_tension",
    "transverse_spectrum",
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


@dataclass(frozen=True)
class Drift:
    """Interface drift under forcing q exp(i Phi) (eq_11, speed): v = q alpha sin(Phi - Phi0).

    ``Phi0`` is the phase in the original psi frame of eq_11 [rad, in (-pi, pi]];
    ``Phi0_rotated`` the same in the rotated (A, B) frame, where the forcing phase is
    ``Phi + phi`` with phi from :func:`pglsolver.theory.linear.rotation_angle`. ``alpha >= 0``;
    v is the velocity along +x of the interface that rises from A = -sqrt(s-1) at x -> -inf to
    +sqrt(s-1) at x -> +inf. ``int_A``, ``int_B`` are the integrals of the adjoint mode divided by
    the norm integral in speed.
    """

    alpha: float
    Phi0: float
    Phi0_rotated: float
    phi: float
    int_A: float
    int_B: float

    def velocity(self, q, Phi):
        """v(q, Phi) = q alpha sin(Phi - Phi0) (speed), Phi in the psi frame [rad]."""
        return np.asarray(q) * self.alpha * np.sin(np.asarray(Phi) - self.Phi0)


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
        s = np.sqrt(gamma * gamma - omega * omega)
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


def _d1(f, h):
    """4th-order first derivative (2nd order at the two ends of each side)."""
    d = np.gradient(f, h, edge_order=2)
    d[2:-2] = (f[:-4] - 8 * f[1:-3] + 8 * f[3:-1] - f[4:]) / (12 * h)
    return d


class _FD:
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


def _newton(fd: _FD, A, B, tol=1e-11, maxit=30):
    return damped_newton(fd.residual, fd.operator, A, B, tol, maxit, 1e-3, accept=1e-8)


def interface_fd(
    omega: float,
    gamma: float,
    b: float,
    half_width: float | None = None,
    h: float | None = None,
    guess: Interface | None = None,
) -> Interface:
    """Interface of int_s by Newton's method with 4th-order finite differences (int_s).

    Starts from ``guess`` (interpolated, e.g. a neighbouring parameter point) or from the b = 0
    tanh solution continued in b. Raises :class:`TheoryError` if Newton does not converge.
    """
    omega, gamma, b, s = _check(omega, gamma, b)
    x = _default_grid(omega, gamma, b, half_width, h)
    xi = x[1:-1]
    if guess is not None:
        scale = np.sqrt((s - 1.0) / (guess.s - 1.0))
        A = np.interp(xi, guess.x, guess.A, left=-guess.A[-1], right=guess.A[-1]) * scale
        B = np.interp(xi, guess.x, guess.B, left=0.0, right=0.0) * scale
        fd = _FD(omega, gamma, b, s, x)
        A, B, ok = _newton(fd, A, B)
        if ok:
            return _fd_result(fd, A, B)
    A, B = _tanh_guess(xi, s, 0.0)
    ok = False
    for bb in _continuation_values(b):
        fd = _FD(omega, gamma, bb, s, x)
        A, B, ok = _newton(fd, A, B)
        if not ok:
            break
    if not ok:
        raise TheoryError(
            f"gamma={gamma!r}: Newton iteration for the interface did not converge at "
            f"omega={omega!r}, b={b!r}"
        )
    return _fd_result(fd, A, B)


def _fd_result(fd: _FD, A, B) -> Interface:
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


def _fd_of(iface: Interface) -> _FD:
    return _FD(iface.omega, iface.gamma, iface.b, iface.s, iface.x)


def transverse_spectrum(k, iface: Interface, n_eig: int = 6) -> np.ndarray:
    """Largest growth rate lambda(k) of transverse modulations of the interface (corrected eq16).

    Eigenvalues of ``L - k^2 [[1, -b], [b, 1]]`` (eq L) nearest to 0 by shift-invert; returns the
    one with the largest real part for each k (real part), vectorised over k.
    """
    ks = np.atleast_1d(np.asarray(k, dtype=float))
    if not np.all(np.isfinite(ks)):
        raise TheoryError(f"k={k!r}: must be finite")
    fd = _fd_of(iface)
    op = fd.operator(iface.A[1:-1], iface.B[1:-1])
    km = fd.k_matrix()
    out = np.empty(ks.shape)
    for i, kk in enumerate(ks):
        w = eigs(op - kk * kk * km, k=n_eig, sigma=0.05, which="LM", return_eigenvectors=False)
        out[i] = np.max(w.real)
    return out.reshape(np.shape(k)) if np.ndim(k) else out[0]


def adjoint_mode(iface: Interface) -> tuple[np.ndarray, np.ndarray]:
    """Localised null mode (A+, B+) of the adjoint operator L+ (LA), on iface.x.

    The discrete adjoint with respect to sum(.) h on a uniform grid is the transpose of the
    discretised L. Normalised so that int (A+ A0' + B+ B0') dx = 1.
    """
    fd = _fd_of(iface)
    op = fd.operator(iface.A[1:-1], iface.B[1:-1])
    # inverse iteration on L^T: its null mode dominates (L has an O(h^4) eigenvalue there)
    lu = splu(op.T.tocsc())
    v = np.concatenate([_d1(iface.A, iface.h)[1:-1], _d1(iface.B, iface.h)[1:-1]])
    for _ in range(3):
        v = lu.solve(v)
        v /= np.max(abs(v))
    n = fd.n
    ap = np.concatenate([[0.0], v[:n], [0.0]])
    bp = np.concatenate([[0.0], v[n:], [0.0]])
    h = iface.h
    norm = np.sum(ap * _d1(iface.A, h) + bp * _d1(iface.B, h)) * h
    return ap / norm, bp / norm


def surface_tension(iface: Interface) -> float:
    """Surface tension sigma of the interface (coef3): lambda(k) = -sigma k^2 + O(k^4).

    ``sigma = 1 + b int(A0' B+ - B0' A+) / int(A0' A+ + B0' B+)`` with (A+, B+) from
    :func:`adjoint_mode`; derived from the corrected eq16 (coef3 as printed is right).
    """
    ap, bp = adjoint_mode(iface)
    h = iface.h
    a1, b1 = _d1(iface.A, h), _d1(iface.B, h)
    num = np.sum(a1 * bp - b1 * ap) * h
    den = np.sum(a1 * ap + b1 * bp) * h
    return float(1.0 + iface.b * num / den)


def drift(iface: Interface) -> Drift:
    """Susceptibility alpha and phase Phi0 of the interface drift (eq_11, speed).

    In the rotated frame the forcing q exp(i Phi) of eq_11 is q exp(i Phi~), Phi~ = Phi + phi,
    and solvability gives ``v = -q [cos Phi~ int A+ + sin Phi~ int B+] / int(A+ A0' + B+ B0')``
    (speed) = ``q alpha sin(Phi~ - Phi0~)`` with ``alpha = sqrt(C^2 + S^2)``,
    ``Phi0~ = atan2(C, -S)``, C, S the normalised integrals of A+, B+. Returned ``Phi0`` is in
    the psi frame of eq_11: ``Phi0 = Phi0~ - phi``, wrapped into (-pi, pi].
    """
    ap, bp = adjoint_mode(iface)  # normalised: int(A+ A0' + B+ B0') = 1
    h = iface.h
    c = float(np.sum(ap) * h)
    sn = float(np.sum(bp) * h)
    alpha = float(np.hypot(c, sn))
    p0r = float(np.arctan2(c, -sn))
    phi = rotation_angle(iface.omega, iface.gamma)
    p0 = float(np.angle(np.exp(1j * (p0r - phi))))
    return Drift(alpha, p0, p0r, phi, c, sn)


def line7(
    omega, b: float, gamma_max: float | None = None, n_scan: int = 12, min_decay: float = 0.1
) -> np.ndarray:
    """Line 7: gamma where the surface tension vanishes, sigma(omega, gamma, b) = 0 (coef3).

    Interfaces are unstable (sigma < 0) below it. For each omega the search runs over gamma from
    just above max(line 2, line 3) (where the flat state decays spatially at rate >= min_decay) to
    ``gamma_max`` (default: that lower end + 4); it starts at the previous omega's root
    (continuation) and uses brentq. NaN where sigma does not change sign in that range.
    """
    om = finite_array("omega", omega)
    b = finite_scalar("b", b)
    flat = np.atleast_1d(om)
    out = np.full(flat.shape, np.nan)
    prev_root = None
    cache: dict = {}
    for i, w in enumerate(flat):
        w = float(w)
        lo = _gamma_low(w, b, min_decay)
        g_hi = lo + 4.0 if (gamma_max is None and lo is not None) else gamma_max
        if lo is None or lo >= g_hi:
            continue

        memo: dict[float, float] = {}

        def sig(g, w=w, memo=memo):
            # Memoised: the interface continues from the last solution, so a re-evaluation at a
            # bracket end could land on another value; brentq must see the bracketing values.
            g = float(g)
            if g not in memo:
                memo[g] = _sigma_at(w, g, b, cache)
            return memo[g]

        root = None
        if prev_root is not None and lo < prev_root < g_hi:
            steps = np.array([0.0, -0.02, 0.02, -0.06, 0.06, -0.15, 0.15, -0.4, 0.4])
            vals: dict[float, float] = {}
            for g in np.clip(prev_root + steps, lo, g_hi):
                vals[float(g)] = sig(g)
                root = _bracket(vals)
                if root:
                    break
        if root is None:
            # The global scan solves each point afresh: continuing across the coarse scan can
            # land on another branch of int_s and fake a sign change (seen at omega=1.25, b=4).
            grid = lo + (g_hi - lo) * np.linspace(0.0, 1.0, n_scan) ** 2
            fresh = {float(g): _sigma_at(w, float(g), b, {}) for g in grid}
            root = _bracket(fresh)
            if root is not None:
                memo.clear()
                memo.update({k: fresh[k] for k in root})
                cache.clear()
        if root is None:
            prev_root = None
            continue
        g = brentq(sig, root[0], root[1], xtol=1e-6)
        out[i] = g
        prev_root = g
    return out.reshape(om.shape) if om.ndim else out[0]


def _sigma_at(w: float, g: float, b: float, cache: dict) -> float:
    """σ at (w, g, b), continuing from the last interface in ``cache``; NaN where FD fails."""
    try:
        iface = interface_fd(w, g, b, guess=cache.get("last"))
    except TheoryError:
        return np.nan
    cache["last"] = iface
    return surface_tension(iface)


def _bracket(vals: dict[float, float]) -> tuple[float, float] | None:
    """First adjacent pair of the sorted sample points where the finite values change sign."""
    for g1, g2 in itertools.pairwise(sorted(vals)):
        v1, v2 = vals[g1], vals[g2]
        if np.isfinite(v1) and np.isfinite(v2) and v1 * v2 < 0:
            return g1, g2
    return None


def _gamma_low(omega, b, min_decay=0.1):
    """Lowest gamma where the flat state decays spatially at rate >= min_decay (above 2 and 3)."""
    g3 = float(line3(omega, b))
    g = max(float(line2(omega, b)), g3 if np.isfinite(g3) else 0.0)

    def f(gg):
        return decay_rate(omega, gg, b)[0] - min_decay

    g = g * (1 + 1e-9) + 1e-9
    hi = g + 0.05
    while f(hi) < 0:
        hi += 0.5
        if hi > 50:
            return None
    if f(g) >= 0:
        return g
    return brentq(f, g, hi, xtol=1e-8)
