"""eq14 coefficients (coef) by an independent numerical projection, and lines 4-6 against the
Jacobian eigenvalues of the hexagon / stripe fixed points of eq14 (3-mode real ODE system)."""

import numpy as np
import pytest
from scipy.linalg import eig
from scipy.optimize import brentq

from pglsolver.theory import TheoryError
from pglsolver.theory.amplitude import amplitude_coefficients, eta, eta_plus, hexagon_line
from pglsolver.theory.linear import flat_jacobian, kc2, line3, s_c

B = 4.0


def _nonlinear_part(u, v, a):
    """Nonlinear terms of eq2a/eq2b expanded about A = a, B = 0 (U = A - a, V = B)."""
    aa, bb = a + u, v
    r2 = aa * aa + bb * bb
    # full reaction terms minus their linearisation about (a, 0)
    fa = -r2 * aa - (-(a**3) - 3 * a * a * u)
    fb = -r2 * bb - (-(a * a) * v)
    return fa, fb


def _projected_coefficients(omega: float, b: float):
    """a2 and the self/cross cubic coefficients by FFT projection on a hexagonal 2D cell."""
    s = float(s_c(omega, b))
    a = np.sqrt(s - 1)
    k = np.sqrt(kc2(s, omega, b))
    gamma = np.sqrt(s * s + omega * omega)
    jac = flat_jacobian(k, omega, gamma, b)
    w, vl, vr = eig(jac, left=True)
    i = int(np.argmin(abs(w)))
    right = vr[:, i].real / vr[0, i].real
    left = vl[:, i].real / vl[0, i].real
    nx, ny = 32, 32
    lx, ly = 4 * np.pi / k, 4 * np.pi / (np.sqrt(3) * k)
    x = np.arange(nx) * lx / nx
    y = np.arange(ny) * ly / ny
    xx, yy = np.meshgrid(x, y, indexing="xy")
    kv = k * np.array([[1.0, 0.0], [-0.5, np.sqrt(3) / 2], [-0.5, -np.sqrt(3) / 2]])

    def mode_coeff(amps, order):
        psi = sum(
            2 * np.real(am * np.exp(1j * (kj[0] * xx + kj[1] * yy)))
            for am, kj in zip(amps, kv, strict=True)
        )
        u, v = right[0] * psi, right[1] * psi
        eps = 1e-3
        # separate quadratic and cubic parts by scaling the amplitude
        fp = _nonlinear_part(eps * u, eps * v, a)
        fm = _nonlinear_part(-eps * u, -eps * v, a)
        if order == 2:
            fa, fb = [(p + m) / (2 * eps**2) for p, m in zip(fp, fm, strict=True)]
        else:
            fa, fb = [(p - m) / (2 * eps**3) for p, m in zip(fp, fm, strict=True)]
        proj = left[0] * fa + left[1] * fb
        c = np.fft.fft2(proj) / (nx * ny)
        # mode k1 = (k, 0) sits at index (0, 2) in the (y, x) array
        return c[0, 2] / (left @ right)

    a2 = mode_coeff([1.0, 1.0, 1.0], 2).real
    self3 = -mode_coeff([1.0, 0.0, 0.0], 3).real
    cross3 = -(mode_coeff([1.0, 1.0, 0.0], 3).real) - self3
    return a2, self3, cross3, right[1], left[1]


@pytest.mark.parametrize("omega", [0.5, 1.0, 2.0])
def test_coefficients_by_numerical_projection(omega):
    """a2 of coef and a3 = 3(1 + eta^2), checked by projecting the FFT of the nonlinear terms.

    The paper prints a3 = 3(1 + eta eta+). The cubic terms are -(U^2+V^2)(U, V) with
    (U, V) = (1, eta) Psi, so projecting onto (1, eta+) and dividing by the norm (1 + eta eta+)
    gives (1 + eta^2); eta+ cancels. The numerical projection below confirms 3(1 + eta^2) and
    rules out the printed form.
    """
    s = float(s_c(omega, B))
    a2_num, self3, cross3, eta_num, etap_num = _projected_coefficients(omega, B)
    assert eta_num == pytest.approx(float(eta(s, omega, B)), rel=1e-9)
    assert etap_num == pytest.approx(float(eta_plus(s, omega, B)), rel=1e-9)
    a2, a3 = amplitude_coefficients(s, omega, B)
    # sign: projection gives the coefficient for A = +sqrt(s-1); coef's sign is a convention
    assert abs(a2_num) == pytest.approx(float(a2), rel=1e-6)
    assert self3 == pytest.approx(float(a3), rel=1e-6)
    assert cross3 == pytest.approx(2 * float(a3), rel=1e-6)
    e, ep = float(eta(s, omega, B)), float(eta_plus(s, omega, B))
    assert abs(self3 - 3 * (1 + e * ep)) > 1e-3  # the printed a3 is not what projection gives


def _rhs3(x, mu, a2, a3):
    a1, a2_, a3_ = x
    return np.array(
        [
            mu * a1 + a2 * a2_ * a3_ - a3 * (a1**2 + 2 * a2_**2 + 2 * a3_**2) * a1,
            mu * a2_ + a2 * a3_ * a1 - a3 * (a2_**2 + 2 * a3_**2 + 2 * a1**2) * a2_,
            mu * a3_ + a2 * a1 * a2_ - a3 * (a3_**2 + 2 * a1**2 + 2 * a2_**2) * a3_,
        ]
    )


def _max_eig(x, mu, a2, a3):
    h = 1e-7
    jac = np.empty((3, 3))
    for j in range(3):
        d = np.zeros(3)
        d[j] = h
        jac[:, j] = (_rhs3(x + d, mu, a2, a3) - _rhs3(x - d, mu, a2, a3)) / (2 * h)
    return np.max(np.linalg.eigvals(jac).real)


def _thresholds_numeric(a2, a3):
    """eps_R, eps_B, eps_A from fixed points and Jacobians of eq14 (mu = 2 eps)."""

    def stripe(mu):
        return _max_eig(np.array([np.sqrt(mu / a3), 0, 0]), mu, a2, a3)

    def hexagon(mu):
        h = (a2 + np.sqrt(a2 * a2 + 20 * a3 * mu)) / (10 * a3)
        assert np.allclose(_rhs3(np.full(3, h), mu, a2, a3), 0, atol=1e-12)
        return _max_eig(np.full(3, h), mu, a2, a3)

    scale = a2 * a2 / a3
    mu_r = brentq(stripe, 1e-3 * scale, 10 * scale, xtol=1e-14)
    mu_b = brentq(hexagon, 1e-3 * scale, 10 * scale, xtol=1e-14)
    # saddle node of hexagons: discriminant of mu h + a2 h^2 - 5 a3 h^3 = 0 (h != 0)
    mu_a = brentq(lambda m: a2 * a2 + 20 * a3 * m, -scale, 0.0, xtol=1e-14)
    return mu_r / 2, mu_b / 2, mu_a / 2


@pytest.mark.parametrize("omega", [0.5, 1.0, 2.0, 3.0])
def test_lines_4_6_formal_thresholds_against_jacobians(omega):
    """Non-improved lines: s = s_c - eps_X(s_c) with eps_X from the eq14 fixed-point analysis."""
    sc = float(s_c(omega, B))
    a2, a3 = (float(c) for c in amplitude_coefficients(sc, omega, B))
    eps_r, eps_b, eps_a = _thresholds_numeric(a2, a3)
    assert eps_r == pytest.approx(a2 * a2 / (2 * a3), rel=1e-6)
    assert eps_b == pytest.approx(2 * a2 * a2 / a3, rel=1e-6)
    g6 = float(hexagon_line(omega, B, "A", improved=False))
    assert g6 == pytest.approx(np.sqrt((sc - eps_a) ** 2 + omega**2), rel=1e-8)
    for which, eps in (("R", eps_r), ("B", eps_b)):
        g = float(hexagon_line(omega, B, which, improved=False))
        if sc - eps > 1:
            assert g == pytest.approx(np.sqrt((sc - eps) ** 2 + omega**2), rel=1e-8)
        else:  # formal estimate falls below s = 1, where flat states do not exist
            assert np.isnan(g)


@pytest.mark.parametrize("omega", [0.5, 1.0, 2.0, 3.0])
def test_improved_lines_self_consistent(omega):
    """Improved lines: s on the line equals s_c - eps_X(s), eps_X from Jacobians at that s."""
    sc = float(s_c(omega, B))
    for which, idx in (("R", 0), ("B", 1), ("A", 2)):
        g = float(hexagon_line(omega, B, which, improved=True))
        s = np.sqrt(g * g - omega * omega)
        a2, a3 = (float(c) for c in amplitude_coefficients(s, omega, B))
        eps = _thresholds_numeric(a2, a3)[idx]
        assert s == pytest.approx(sc - eps, abs=1e-9)
        assert s > 1


def test_line_order_at_b4():
    """Fig. phase ordering at b = 4: 2 < 5 < 4 < 3 < 6 (improved estimate)."""
    om = np.linspace(0.5, 3, 11)
    l2 = np.sqrt(1 + om**2)
    l3 = line3(om, B)
    l4, l5, l6 = (hexagon_line(om, B, w) for w in ("R", "B", "A"))
    assert np.all((l2 < l5) & (l5 < l4) & (l4 < l3) & (l3 < l6))


def test_bad_which():
    with pytest.raises(TheoryError, match="which"):
        hexagon_line(1.0, B, "Q")
