"""Line 7 at small b (sigma = 0 of coef3) against computations that share no code with
pglsolver.theory, and the interface branch a straight-wall start relaxes to (int_s, eq16, eq1).

The reference is written here:

* the straight wall of int_s is odd, (A, B)(-x) = -(A, B)(x), and is solved by Chebyshev
  collocation on the half line [0, L] (A = B = 0 at x = 0; A = sqrt(s-1), B = 0 at x = L) with
  Newton's method, followed down in gamma from above line 7 by continuation;
* sigma comes from the translation mode: the right and left null vectors v, w of the even-parity
  collocation matrix of L (Neumann at x = 0) give the solvability condition of coef3,
  ``sigma = w.K v / w.v`` with ``K = [[1, -b], [b, 1]]`` (corrected eq16); the direct growth
  rates lambda(k) (eigenvalues of ``L - k^2 K``) check it, ``lambda ~ -sigma k^2``;
* 1-D runs of eq1 itself (psi frame, periodic Fourier, exponential time differencing of the
  2 x 2 linear part) from two tanh walls of the atlas's width sqrt(2)/sqrt(s-1).

Near line 3 int_s has several wall solutions: the single wall (one zero of A) and bound states
of three walls, the tight ones unstable in 1-D. A fresh Newton solve from the b = 0 tanh lands
on the tight three-wall state there, which is why line 7 was missed at b = 0.5 and misplaced at
b = 1 (docs/theory.md, "Interface branches at small b").
"""

import numpy as np
import pytest
import scipy.linalg as sl
import scipy.sparse as sp
from scipy.optimize import brentq
from scipy.sparse.linalg import eigs, splu

from pglsolver.theory import TheoryError
from pglsolver.theory.interface import interface_fd, line7, surface_tension
from pglsolver.theory.linear import line3


def _cheb(n, L):
    """Chebyshev points x_0 = 0 ... x_n = L and the first-derivative matrix on [0, L]."""
    t = np.cos(np.pi * np.arange(n + 1) / n)
    c = np.r_[2.0, np.ones(n - 1), 2.0] * (-1.0) ** np.arange(n + 1)
    D = np.outer(c, 1 / c) / (t[:, None] - t[None, :] + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))
    return L * (1 - t) / 2, D * (-2.0 / L)


def _lu(M):
    """SuperLU of a dense matrix: single-threaded, unlike LAPACK's, which a loaded 2-core
    machine slows down 10-30x with two BLAS threads."""
    return splu(sp.csc_matrix(M))


class Wall:
    """The odd wall of int_s on the Chebyshev grid of [0, L] (n + 1 points), at one gamma."""

    def __init__(self, omega, b, n, L):
        self.omega, self.b, self.n = omega, b, n
        self.x, self.D = _cheb(n, L)
        self.D2 = np.einsum("ij,jk->ik", self.D, self.D)  # no threaded BLAS (see _lu)

    def at(self, gamma):
        self.gamma = gamma
        self.s = np.sqrt(gamma * gamma - self.omega**2)
        self.a = np.sqrt(self.s - 1.0)
        return self

    def full(self, u):
        m = self.n - 1
        return np.r_[0.0, u[:m], self.a], np.r_[0.0, u[m:], 0.0]

    def residual(self, u):
        A, B = self.full(u)
        r2 = A * A + B * B
        Axx, Bxx = self.D2 @ A, self.D2 @ B
        f = (self.s - 1) * A - 2 * self.omega * B - r2 * A + Axx - self.b * Bxx
        g = -(self.s + 1) * B - r2 * B + Bxx + self.b * Axx
        return np.r_[f[1:-1], g[1:-1]]

    def operator(self, u, k=0.0, parity="odd"):
        """L - k^2 K (eq L, corrected eq16) on odd (Dirichlet at 0) or even (Neumann at 0)
        perturbations, Dirichlet at L; acting on the values at x_1 .. x_{n-1}."""
        A, B = self.full(u)
        n, b, om, s = self.n, self.b, self.omega, self.s
        d2 = self.D2[1:n, 1:n].copy()
        if parity == "even":  # v_0 from D v = 0 at x = 0 (no matrix product: see _lu)
            d2 -= np.outer(self.D2[1:n, 0], self.D[0, 1:n] / self.D[0, 0])
        a, bb, eye, k2 = A[1:n], B[1:n], np.eye(n - 1), k * k
        return np.block(
            [
                [d2 + np.diag(s - 1 - 3 * a * a - bb * bb) - k2 * eye,
                 -b * d2 + np.diag(-2 * om - 2 * a * bb) + b * k2 * eye],
                [b * d2 + np.diag(-2 * a * bb) - b * k2 * eye,
                 d2 + np.diag(-s - 1 - a * a - 3 * bb * bb) - k2 * eye],
            ]
        )  # fmt: skip

    def newton(self, u, tol=1e-11):
        """Newton's method with step halving."""
        for _ in range(40):
            r = self.residual(u)
            nr = np.max(abs(r))
            if nr < tol:
                return u
            du, t = _lu(self.operator(u)).solve(-r), 1.0
            while t > 1e-3 and np.max(abs(self.residual(u + t * du))) >= nr:
                t /= 2
            u = u + t * du
        raise AssertionError(f"Chebyshev Newton did not converge at gamma={self.gamma}")

    def tanh(self, width=None):
        w = np.sqrt(2.0 / (self.s - 1.0)) if width is None else width
        xi = self.x[1:-1]
        return np.r_[self.a * np.tanh(xi / w), 0 * xi]

    def walls(self, u):
        A, _ = self.full(u)
        return 2 * int(np.count_nonzero(np.diff(np.sign(A[1:])) != 0)) + 1

    def sigma(self, u):
        """coef3 from the null vectors of the even-parity operator (translation mode)."""
        lu = _lu(self.operator(u, parity="even"))
        A, B = self.full(u)
        v = np.r_[(self.D @ A)[1:-1], (self.D @ B)[1:-1]]
        w = v.copy()
        for _ in range(4):
            v = lu.solve(v)
            w = lu.solve(w, trans="T")
            v, w = v / np.max(abs(v)), w / np.max(abs(w))
        m = self.n - 1
        kv = np.r_[v[:m] - self.b * v[m:], self.b * v[:m] + v[m:]]
        return float(w @ kv / (w @ v))

    def growth(self, u, k, parity="even", near=0.01):
        """Largest Re lambda of L - k^2 K in one parity sector among the four eigenvalues
        nearest ``near`` (shift-invert)."""
        M = sp.csc_matrix(self.operator(u, k, parity))
        return float(np.max(eigs(M, k=4, sigma=near, return_eigenvectors=False).real))


def _branch(omega, b, n, L, gamma, dg_start=0.6, ratio=0.5):
    """The single wall at ``gamma``, followed down from line 3 + dg_start (fresh tanh there)."""
    g3 = float(line3(omega, b))
    wall = Wall(omega, b, n, L).at(g3 + dg_start)
    u = wall.newton(wall.tanh())
    assert wall.walls(u) == 1
    g = g3 + dg_start
    while g > gamma:
        g = max(gamma, g3 + ratio * (g - g3))
        u = wall.at(g).newton(u)
    return wall, u


def _reference_line7(omega, b, n, L, dg_start=0.6, ratio=0.5):
    """sigma = 0 of the single wall followed down from line 3 + dg_start."""
    g3 = float(line3(omega, b))
    wall, u = _branch(omega, b, n, L, g3 + dg_start, dg_start, ratio)
    g = g3 + dg_start
    assert wall.sigma(u) > 0
    while True:
        gn = g3 + ratio * (g - g3)
        un = wall.at(gn).newton(u)
        assert wall.walls(un) == 1
        if wall.sigma(un) < 0:
            break
        g, u = gn, un
    return brentq(lambda gg: wall.at(gg).sigma(wall.newton(u)), gn, g, xtol=1e-9)


# (omega, b): line 7 quoted for the independent computation (None at b = 4, where
# docs/theory.md gives 4 decimals), where the Chebyshev continuation starts (gamma - line 3)
# and its coarser grid (n, L); the finer one is (1.5 n, 1.5 L). L is 30 or more decay lengths
# of the flat state at the root, n resolves the wall and its tail oscillation.
CASES = {
    (2.2, 0.5): (2.42198, 0.6, 80, 120.0),
    (2.6, 0.5): (2.81783, 0.6, 90, 100.0),
    (3.0, 0.5): (3.22742, 0.6, 80, 90.0),
    (2.0, 1.0): (2.43382, 0.6, 80, 60.0),
    (1.0, 4.0): (None, 0.6, 100, 40.0),
    (2.0, 4.0): (None, 2.0, 100, 40.0),
    (3.0, 4.0): (None, 2.0, 100, 40.0),
}


@pytest.fixture(scope="module")
def reference():
    """Reference line 7 on the two grids of each case."""
    out = {}
    for key, (_, dg, n, L) in CASES.items():
        out[key] = tuple(
            _reference_line7(*key, int(f * n), f * L, dg_start=dg) for f in (1.0, 1.5)
        )
    return out


@pytest.mark.parametrize("key", list(CASES))
def test_reference_line7_reproduces_the_quoted_values(key, reference):
    """The two Chebyshev grids agree to 1e-7 (spectral convergence, domain long enough), and
    the root is the value quoted for the independent computation (to its 5 decimals)."""
    r1, r2 = reference[key]
    assert abs(r1 - r2) < 1e-7
    if CASES[key][0] is not None:
        assert r1 == pytest.approx(CASES[key][0], abs=1e-5)


@pytest.mark.parametrize("key", list(CASES))
def test_line7_matches_the_reference(key, reference):
    """pglsolver's line 7 (4th-order finite differences, h <= 0.2) against the reference.

    Tolerance 2e-5: the reference grids agree to 1e-7, so this bounds the finite-difference
    error of the project's wall (the largest of these cases: 8e-6 at b = 4, omega = 3, the
    sharpest wall; 1.4e-5 at b = 1, omega = 3 over the atlas's b and omega).
    Before the fix line 7 was NaN at b = 0.5 (omega = 2.2, 2.6, 3.0) and 2.30912 at b = 1,
    omega = 2; at b = 4 it was, and is, 1.7883, 3.1125, 4.4636 at omega = 1, 2, 3
    (docs/theory.md).
    """
    got = float(line7(key[0], key[1]))
    assert got == pytest.approx(reference[key][0], abs=2e-5)
    assert got > float(line3(*key))
    if key[1] == 4.0:
        assert got == pytest.approx({1.0: 1.7883, 2.0: 3.1125, 3.0: 4.4636}[key[0]], abs=1e-4)


def test_sigma_against_direct_growth_rates():
    """lambda(k) of the corrected eq16 at small k: lambda / k^2 -> -sigma (Richardson over
    k = 0.02, 0.04), so sign(lambda) = -sign(sigma): unstable just below line 7 (b = 0.5,
    omega = 2.2), stable just above."""
    for gamma in (2.4205, 2.4235):
        wall, u = _branch(2.2, 0.5, 80, 120.0, gamma)
        sig = wall.sigma(u)
        lam0 = wall.growth(u, 0.0)
        l1, l2 = (wall.growth(u, k) - lam0 for k in (0.02, 0.04))
        curv = (16 * l1 - l2) / (12 * 0.02**2)
        assert abs(lam0) < 1e-8  # the translation mode
        assert curv == pytest.approx(-sig, abs=2e-4)
        assert np.sign(l1) == -np.sign(sig)
        assert (sig < 0) == (gamma < 2.42198)


def _run_1d(omega, gamma, b, P=400.0, n=1024, dt=0.5, t_max=5000.0):
    """eq1 in 1-D from two tanh walls psi = R e^{i theta} tanh-profile (width sqrt(2)/R, the
    atlas's interface start), periodic box P, to a stationary state (max |d psi/dt| < 1e-9).

    Returns the profile rotated so that the flat states are +-R real (A, B of eq2a/eq2b) and
    the last rate of change.
    """
    s = np.sqrt(gamma * gamma - omega * omega)
    R, theta = np.sqrt(s - 1), 0.5 * np.arctan2(omega, s)
    x = np.arange(n) * P / n
    w = np.sqrt(2) / R
    psi = -R * np.tanh((x - P / 4) / w) * np.tanh((x - 3 * P / 4) / w) * np.exp(1j * theta)
    k = 2 * np.pi * np.fft.rfftfreq(n, P / n)
    E, Phi = np.empty((k.size, 2, 2)), np.empty((k.size, 2, 2))
    for i, kk in enumerate(k):
        k2 = kk * kk
        M = np.array([[gamma - 1 - k2, -omega + b * k2], [omega - b * k2, -gamma - 1 - k2]])
        ex = sl.expm(np.block([[M * dt, np.eye(2) * dt], [np.zeros((2, 4))]]))
        E[i], Phi[i] = ex[:2, :2], ex[:2, 2:]
    u, t, rate = np.array([psi.real, psi.imag]), 0.0, np.inf
    while t < t_max and rate > 1e-9:
        nl = np.fft.rfft(-(u[0] ** 2 + u[1] ** 2) * u, axis=1)
        new = np.fft.irfft(
            np.einsum("kij,jk->ik", E, np.fft.rfft(u, axis=1))
            + np.einsum("kij,jk->ik", Phi, nl),
            n,
            axis=1,
        )
        rate = np.max(abs(new - u)) / dt
        u, t = new, t + dt
    rot = (u[0] + 1j * u[1]) * np.exp(-1j * theta)
    return rot.real, rot.imag, rate


def _fourier_at(f, P, xq):
    """Trigonometric interpolation of periodic samples f at the points xq."""
    c = np.fft.rfft(f) / f.size
    c[1 : (f.size + 1) // 2] *= 2
    k = 2 * np.pi * np.fft.rfftfreq(f.size, P / f.size)
    return np.real(np.exp(1j * np.outer(xq, k)) @ c)


@pytest.mark.parametrize(
    ("omega", "b", "gamma", "n", "L"),
    [
        (2.0, 1.0, 2.30, 60, 60.0),
        (2.0, 1.0, 2.37, 60, 60.0),
        (2.0, 1.0, 2.43, 60, 60.0),
        (2.2, 0.5, 2.4205, 80, 90.0),
        (2.2, 0.5, 2.4235, 80, 90.0),
    ],
)
def test_straight_walls_relax_to_the_single_wall(omega, b, gamma, n, L):
    """A 1-D run of eq1 from tanh walls ends on the single wall continued down from large gamma
    (profiles equal to 1e-6 at the Chebyshev points), with that wall's sigma: negative between
    the old line 7 (2.30923) and the new one (2.43382) at b = 1, omega = 2, and at b = 0.5 just
    below (2.4205) the new line 7, positive just above it (2.4235)."""
    P = 400.0
    A, B, rate = _run_1d(omega, gamma, b, P=P)
    assert rate < 1e-9
    assert np.count_nonzero(np.diff(np.sign(A)) != 0) == 2  # two walls, no pattern
    wall, u = _branch(omega, b, n, L, gamma)
    Aw, Bw = wall.full(u)
    xq = P / 4 + wall.x  # the wall at P/4 rises from -R to +R
    assert np.max(abs(_fourier_at(A, P, xq) - Aw)) < 1e-6
    assert np.max(abs(_fourier_at(B, P, xq) - Bw)) < 1e-6
    assert (wall.sigma(u) < 0) == (gamma < {1.0: 2.43382, 0.5: 2.42198}[b])


def test_no_straight_wall_below_the_fold():
    """At b = 1, omega = 2 the single wall's branch folds at gamma = 2.28735, 0.014 above line 3
    (scripts/interface_branches.py): at 2.28, between line 3 and the fold, the 1-D run from tanh
    walls does not settle on walls but fills the box with stripes, and the Chebyshev
    continuation of the single wall does not reach it."""
    A, _, _ = _run_1d(2.0, 2.28, 1.0, t_max=500.0)
    assert np.count_nonzero(np.diff(np.sign(A)) != 0) > 20
    with pytest.raises(AssertionError, match="did not converge"):
        _branch(2.0, 1.0, 60, 60.0, 2.28)


@pytest.mark.parametrize(
    ("omega", "b", "gamma", "d"), [(2.0, 1.0, 2.32, 2.0), (2.2, 0.5, 2.434, 4.0)]
)
def test_tight_three_wall_solution_is_unstable_in_1d(omega, b, gamma, d):
    """The second interface solution near line 3: three walls (-R -> +R -> -R -> +R) a few
    units apart, bound by their oscillating tails. sigma > 0 on it (0.13 and 0.14 here, where
    the single wall has -0.11 and +0.046), but its 1-D spectrum has a positive eigenvalue in
    both parity sectors: no straight-wall start stays there. The fresh finite-difference solve
    from tanh lands on it; the old line-7 search mixed its sigma with the single wall's."""
    wall = Wall(omega, b, 80, 90.0).at(gamma)
    xi = wall.x[1:-1]
    u = wall.newton(np.r_[wall.a * (np.tanh(xi + d) - np.tanh(xi) + np.tanh(xi - d)), 0 * xi])
    assert wall.walls(u) == 3
    assert wall.sigma(u) > 0.1
    assert wall.growth(u, 0.0, "odd", near=0.5) > 0.01
    assert wall.growth(u, 0.0, "even", near=0.5) > 0.01
    fresh = interface_fd(omega, gamma, b)
    assert fresh.walls == 3
    assert surface_tension(fresh) == pytest.approx(wall.sigma(u), abs=1e-4)
    single = _branch(omega, b, 80, 90.0, gamma)
    assert single[0].sigma(single[1]) < 0.05


def test_continuation_without_fallback_reports_failure():
    """interface_fd(..., fallback=False) raises instead of restarting from tanh, so a
    continuation cannot jump to another branch silently: the single wall at b = 1, omega = 2
    ends in a fold at gamma = 2.2874 (just above line 3, 2.2735), and Newton from the wall at
    2.31 does not converge at 2.28, where the tanh restart would find another state."""
    upper = interface_fd(2.0, 2.31, 1.0, guess=interface_fd(2.0, 2.6, 1.0))
    assert upper.walls == 1
    with pytest.raises(TheoryError, match=r"gamma=2\.28.*did not converge from the guess"):
        interface_fd(2.0, 2.28, 1.0, guess=upper, fallback=False)
