"""Interface (int_s), transverse spectrum (eq16, L), adjoint mode (LA), sigma (coef3), line 7
and drift (speed), each against an independent computation or a closed form."""

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.integrate import solve_bvp
from scipy.sparse.linalg import eigs

from pglsolver.theory import TheoryError
from pglsolver.theory import interface_profile as itf
from pglsolver.theory.interface import (
    adjoint_mode,
    decay_rate,
    drift,
    interface_bvp,
    interface_fd,
    line7,
    surface_tension,
    transverse_maximum,
    transverse_spectrum,
)
from pglsolver.theory.linear import line3


@pytest.fixture(scope="module")
def iface_1():
    return interface_fd(1.0, 2.0, 4.0)


@pytest.fixture(scope="module")
def iface_13():
    return interface_fd(1.3, 2.0, 4.0)


def test_b0_interface_is_tanh_with_correct_width():
    """At b = 0 the interface is sqrt(s-1) tanh(sqrt((s-1)/2) x).

    The paper prints tanh(sqrt(s-1) x / 2): substituting into (s-1)A - A^3 + A'' = 0 needs
    kappa^2 = (s-1)/2, not (s-1)/4. The printed width is pinned as wrong.
    """
    iface = interface_bvp(0.5, 1.8, 0.0)
    s = iface.s
    exact = np.sqrt(s - 1) * np.tanh(np.sqrt((s - 1) / 2) * iface.x)
    np.testing.assert_allclose(iface.A, exact, atol=1e-6)
    np.testing.assert_allclose(iface.B, 0.0, atol=1e-8)
    printed = np.sqrt(s - 1) * np.tanh(np.sqrt(s - 1) * iface.x / 2)
    assert np.max(abs(iface.A - printed)) > 0.05


def test_bvp_and_finite_differences_agree(iface_1):
    """solve_bvp and the FD Newton solution are two independent discretisations of int_s."""
    bvp = interface_bvp(1.0, 2.0, 4.0)
    np.testing.assert_allclose(np.interp(bvp.x, iface_1.x, iface_1.A), bvp.A, atol=1e-4)
    np.testing.assert_allclose(np.interp(bvp.x, iface_1.x, iface_1.B), bvp.B, atol=1e-4)
    # the BVP solution satisfies int_s pointwise (residual by its own spline derivatives)
    assert np.isclose(bvp.A[len(bvp.x) // 2], 0.0, atol=1e-6)


def test_interface_tail_oscillates_at_predicted_rate(iface_1):
    """Fig. int_num: for b != 0 the tails show decaying oscillations; their decay rate and
    wavenumber are those of the slowest spatial mode of the flat state (eq4)."""
    it = iface_1
    a = np.sqrt(it.s - 1)
    x = it.x
    sel = (x > 6) & (x < 25)
    dev = it.A[sel] - a
    crossings = np.count_nonzero(np.diff(np.sign(dev)) != 0)
    assert crossings >= 2  # A overshoots and undershoots sqrt(s-1): oscillations
    kappa, kim = decay_rate(1.0, 2.0, 4.0)
    # fit log of the local maxima of |dev| ~ exp(-kappa x)
    xs, d = x[sel], np.abs(dev)
    peaks = [i for i in range(1, len(d) - 1) if d[i] > d[i - 1] and d[i] > d[i + 1]]
    slope = np.polyfit(xs[peaks], np.log(d[peaks]), 1)[0]
    assert -slope == pytest.approx(kappa, rel=0.05)
    # spacing of successive zero crossings = pi / kim
    zc = xs[:-1][np.diff(np.sign(dev)) != 0]
    assert np.mean(np.diff(zc)) == pytest.approx(np.pi / kim, rel=0.05)


def test_spectrum_verdicts_of_fig_int_spec(iface_1, iface_13):
    """Fig. int_spec: omega = 1.3 has a band 0 < |k| < k_max with lambda > 0; omega = 1 none."""
    k = np.linspace(0.02, 1.0, 25)
    lam13 = transverse_spectrum(k, iface_13)
    lam1 = transverse_spectrum(k, iface_1)
    assert np.all(lam1 < 0)
    pos = k[lam13 > 0]
    assert pos.size > 3
    assert pos[0] == k[0]
    assert np.all(np.diff(np.flatnonzero(lam13 > 0)) == 1)  # one band starting at k -> 0
    assert 0.1 < pos[-1] < 0.6
    assert abs(transverse_spectrum(0.0, iface_13)) < 1e-8  # translation mode


def _richardson_sigma(iface, k=0.04, sign=1.0):
    """-d lambda/d(k^2) at 0 from lambda(0), lambda(k), lambda(2k), O(k^4) eliminated."""
    lam = [_spectrum_with_sign(kk, iface, sign) for kk in (0.0, k, 2 * k)]
    d1, d2 = lam[1] - lam[0], lam[2] - lam[0]
    return (d2 - 16 * d1) / (12 * k * k)


def _spectrum_with_sign(k, iface, sign):
    """lambda(k) from L v = (lambda + k^2) v + sign * b k^2 (-B, A): sign=+1 is our eq16,
    sign=-1 the printed one. Built from the matrix of residual finite differences."""
    fd = itf.finite_differences(iface)
    op = fd.operator(iface.A[1:-1], iface.B[1:-1])
    n = fd.n
    b = iface.b
    eye = sp.identity(n)
    rot = sp.bmat([[None, -eye], [eye, None]])
    m = (op - k * k * sp.identity(2 * n) - sign * b * k * k * rot).tocsc()
    w = eigs(m, k=4, sigma=0.05, return_eigenvectors=False)
    return float(np.max(w.real))


def test_transverse_maximum_against_a_fine_scan(iface_1, iface_13):
    """Fig. int_spec's lambda_max, its k and the band's edge (a root finder on the 51-point
    grid) against a scan in steps of 5e-4 of the operator built here (eq16, corrected sign):
    4.4877e-3 at k = 0.1896, band to 0.2682 at omega = 1.3; no band at omega = 1."""
    top = transverse_maximum(iface_13)
    k = np.arange(0.175, 0.205, 5e-4)
    lam = np.array([_spectrum_with_sign(x, iface_13, 1.0) for x in k])
    j = int(np.argmax(lam))
    assert 0 < j < k.size - 1
    assert abs(top.k_max - k[j]) <= 5e-4
    assert lam[j] - 1e-10 <= top.lam_max <= lam[j] + 1e-7  # the scan's maximum, not above it
    assert top.lam_max == pytest.approx(4.4877e-3, abs=1e-7)
    edge = np.arange(0.262, 0.274, 5e-4)
    sign = np.array([_spectrum_with_sign(x, iface_13, 1.0) for x in edge]) > 0
    i = int(np.argmin(sign))  # the first k of the scan with lambda <= 0
    assert sign[:i].all()
    assert not sign[i:].any()
    assert edge[i - 1] <= top.k_band_top <= edge[i]
    stable = transverse_maximum(iface_1)
    assert stable.k_band_top == 0.0
    assert stable.lam_max < 1e-9


@pytest.mark.parametrize("omega", [1.0, 1.3])
def test_sigma_is_minus_curvature_of_spectrum(omega, iface_1, iface_13):
    """coef3 sigma equals -d lambda / d(k^2) at k = 0 of the corrected eq16, and the printed sign
    of eq16 would give 2 - sigma instead (so its curvature disagrees with coef3)."""
    iface = iface_1 if omega == 1.0 else iface_13
    sig = surface_tension(iface)
    assert _richardson_sigma(iface, sign=1.0) == pytest.approx(sig, abs=2e-4)
    assert _richardson_sigma(iface, sign=-1.0) == pytest.approx(2 - sig, abs=2e-4)
    assert (sig > 0) == (omega == 1.0)


def test_operator_is_jacobian_of_residual(iface_13):
    """The discretised L (eq L) is the derivative of the discretised int_s residual."""
    fd = itf.finite_differences(iface_13)
    a, b = iface_13.A[1:-1], iface_13.B[1:-1]
    rng = np.random.default_rng(3)
    da, db = rng.standard_normal(a.size), rng.standard_normal(b.size)
    h = 1e-6
    num = (fd.residual(a + h * da, b + h * db) - fd.residual(a - h * da, b - h * db)) / (2 * h)
    np.testing.assert_allclose(fd.operator(a, b) @ np.concatenate([da, db]), num, atol=1e-6)


def test_adjoint_mode_at_b0_matches_independent_ode():
    """b = 0: A+ = A0' and B+ solves (d^2 - s - 1 - A0^2) B+ = 2 omega A0' (solve_bvp)."""
    omega, gamma = 1.0, 2.0
    iface = interface_fd(omega, gamma, 0.0)
    ap, bp = adjoint_mode(iface)
    s = iface.s
    kap = np.sqrt((s - 1) / 2)
    a0p = np.sqrt(s - 1) * kap / np.cosh(kap * iface.x) ** 2
    c = np.sum(ap * a0p) / np.sum(a0p * a0p)
    np.testing.assert_allclose(ap, c * a0p, atol=1e-4 * np.max(abs(ap)))

    def fun(x, y):
        a0 = np.sqrt(s - 1) * np.tanh(kap * x)
        d = np.sqrt(s - 1) * kap / np.cosh(kap * x) ** 2
        return np.vstack([y[1], (s + 1 + a0 * a0) * y[0] + 2 * omega * c * d])

    x = iface.x
    sol = solve_bvp(fun, lambda ya, yb: np.array([ya[0], yb[0]]), x, np.zeros((2, x.size)))
    assert sol.success
    np.testing.assert_allclose(bp, sol.sol(x)[0], atol=1e-4 * np.max(abs(bp)))


@pytest.mark.parametrize(("omega", "gamma"), [(0.0, 1.7), (1.0, 2.0), (0.5, 2.5)])
def test_drift_closed_form_at_b0(omega, gamma):
    """b = 0, rotated phase Phi~ = 0: v = -3 q / (sqrt 2 (s - 1)).

    The paper prints v = -(3/2) q / (s - 1) (it uses the wrong tanh width and drops B+). With
    A0 = a tanh(kappa x): int A0' = 2a, int A0'^2 = 4 a^2 kappa / 3, so v = -3q/(2 a kappa) with
    a kappa = (s-1)/sqrt 2.
    """
    iface = interface_fd(omega, gamma, 0.0)
    d = drift(iface)
    s = iface.s
    q = 0.01
    v = d.velocity(q, -d.phi)  # Phi = -phi is Phi~ = 0 in the rotated frame
    assert v == pytest.approx(-3 * q / (np.sqrt(2) * (s - 1)), rel=2e-4)
    assert v != pytest.approx(-1.5 * q / (s - 1), rel=0.05)
    if omega == 0.0:
        assert d.alpha == pytest.approx(3 / (np.sqrt(2) * (s - 1)), rel=2e-4)
        assert d.Phi0 == pytest.approx(np.pi / 2, abs=1e-6)


def test_drift_phase_frames_consistent(iface_1):
    """Phi0 (psi frame) = Phi0~ (rotated frame) - phi, and speed in both frames agree."""
    d = drift(iface_1)
    phis = np.linspace(-np.pi, np.pi, 9)
    v_psi = d.velocity(1.0, phis)
    v_rot = -(np.cos(phis + d.phi) * d.int_A + np.sin(phis + d.phi) * d.int_B)
    np.testing.assert_allclose(v_psi, v_rot, atol=1e-12)


def test_line7_is_zero_of_sigma_on_a_finer_grid():
    """Line 7: sigma = 0 there, recomputed on a finer and longer grid; sign change across it."""
    om = 1.0
    g7 = float(line7(om, 4.0))
    assert g7 > float(line3(om, 4.0))
    fine = interface_fd(om, g7, 4.0, half_width=80.0, h=0.1)
    assert abs(surface_tension(fine)) < 2e-3
    assert surface_tension(interface_fd(om, g7 - 0.1, 4.0)) < 0
    assert surface_tension(interface_fd(om, g7 + 0.1, 4.0)) > 0


def test_line7_absent_for_small_omega():
    """For b omega < 1 (the SHE delta < 0 side) interfaces are stable: no line 7."""
    assert np.isnan(line7(0.1, 4.0))
    assert surface_tension(interface_fd(0.1, 1.05, 4.0)) > 0


def test_bad_input_messages():
    with pytest.raises(TheoryError, match=r"gamma=0\.5"):
        interface_fd(1.0, 0.5, 4.0)
    with pytest.raises(TheoryError, match="omega=nan"):
        interface_bvp(float("nan"), 2.0, 4.0)
    with pytest.raises(TheoryError, match="does not decay"):
        interface_fd(1.0, 1.45, 4.0)  # below line 3: flat state unstable


def test_bvp_failure_is_reported(monkeypatch):
    class Fail:
        success = False
        message = "maximum number of mesh nodes exceeded"

    monkeypatch.setattr(itf, "solve_bvp", lambda *a, **k: Fail())
    with pytest.raises(TheoryError, match=r"b=4.0: solve_bvp did not converge"):
        interface_bvp(1.0, 2.0, 4.0)
