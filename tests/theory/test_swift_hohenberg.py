"""SHE limit: delta_c, k_c, the SHE front, delta_th and int_pos (sh, sh1, delta, int_pos)."""

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from pglsolver.theory import TheoryError
from pglsolver.theory.interface import line7
from pglsolver.theory.linear import kc2, line3, s_c
from pglsolver.theory.swift_hohenberg import (
    DELTA_C,
    K_C,
    delta_of,
    delta_th,
    int_pos_line,
    sh_front,
)


def _max_rate(delta):
    """max_k of the growth rate of A = 1 in sh1, by finite-difference linearisation."""

    def rate(k):  # d/dA of A - A^3 at A = 1, plus the Fourier symbol of -delta lap - lap^2
        h = 1e-6
        react = ((1 + h) - (1 + h) ** 3 - ((1 - h) - (1 - h) ** 3)) / (2 * h)
        return react + delta * k * k - k**4

    res = minimize_scalar(lambda k: -rate(k), bounds=(0, 3), method="bounded",
                          options={"xatol": 1e-12})  # fmt: skip
    return -res.fun, res.x


def test_delta_c_and_kc():
    """delta_c = 2 sqrt 2 and k_c = 2^(1/4) ~ 1.189.

    The paper prints k_c = sqrt 2; lambda = -2 + delta k^2 - k^4 is maximal at k^2 = delta/2,
    so at delta_c it is k_c^2 = sqrt 2, not k_c.
    """
    assert pytest.approx(2 * np.sqrt(2)) == DELTA_C
    rate, k = _max_rate(DELTA_C)
    assert rate == pytest.approx(0.0, abs=1e-9)
    assert k == pytest.approx(K_C, rel=1e-6)
    assert pytest.approx(1.189207, rel=1e-6) == K_C
    assert abs(k - np.sqrt(2)) > 0.2
    assert _max_rate(DELTA_C - 0.01)[0] < 0 < _max_rate(DELTA_C + 0.01)[0]


def test_corrected_delta_matches_full_model_line3():
    """As omega b -> 1 the full model's line 3 (sc) must map onto delta = delta_c of sh1.

    With our reduction (fourth-order coefficient b(b+omega)/2) it does, and k_c^2 of kc maps onto
    sqrt 2. With eq (delta) as printed (coefficient b^2/2) the limit is 2 sqrt 2 sqrt(1 + 1/b^2)
    = 2.916 at b = 4, not 2 sqrt 2: the printed sh drops the lap^2 part of B in -2 omega B.
    """
    b = 4.0
    om = 1 / b + 1e-5
    g = float(line3(om, b))
    assert float(delta_of(om, g, b)) == pytest.approx(DELTA_C, rel=1e-4)
    assert float(delta_of(om, g, b, paper=True)) == pytest.approx(
        DELTA_C * np.sqrt(1 + 1 / b**2), rel=1e-4
    )
    s = float(s_c(om, b))
    scale = np.sqrt(b * (b + om) / (2 * (s - 1)))  # x-rescaling squared: k^2 -> k^2 * scale
    assert kc2(s, om, b) * scale == pytest.approx(np.sqrt(2), rel=1e-4)


def test_sh_front_solves_ode():
    f = sh_front(1.0)
    # residual of A'''' = A - A^3 - delta A'' with finite differences of the sampled A''
    a4 = np.gradient(np.gradient(f.A2, f.x), f.x)
    resid = a4 - (f.A - f.A**3 - f.delta * f.A2)
    assert np.max(abs(resid[5:-5])) < 1e-3
    assert abs(f.A[0]) < 1e-12
    assert f.A[-1] == pytest.approx(1.0)


def test_delta_th():
    """delta_th from delta int A0'^2 = 2 int A0''^2 with the front at that delta: 1.0165.

    The paper quotes 1.011. Our value is converged in the BVP tolerance and interval (1e-9
    relative between L = 40 and 60). Evaluating the integrals with the delta = 0 front gives 0.626,
    so the paper's number is not that; its 0.5 % deficit is most likely the accuracy of its
    shooting. We pin the careful value.
    """
    d = delta_th()
    assert d == pytest.approx(1.01646, abs=2e-5)
    f = sh_front(d, half_width=60.0, n=4001, tol=1e-11)
    i1, i2 = f.integrals()
    assert d == pytest.approx(2 * i2 / i1, rel=1e-7)
    assert d != pytest.approx(1.011, abs=3e-3)


def test_int_pos_approaches_line7():
    """int_pos (corrected) is the omega b -> 1 limit of line 7 of the full model: the ratio of
    s - 1 tends to 1 (0.978 at omega = 0.3, b = 4); the printed int_pos is 6 % off there."""
    om = np.array([0.3, 0.4])
    g7 = line7(om, 4.0)
    d = delta_th()
    ratio = []
    for paper in (False, True):
        gi = int_pos_line(om, 4.0, d, paper=paper)
        ratio.append((np.sqrt(g7**2 - om**2) - 1) / (np.sqrt(gi**2 - om**2) - 1))
    assert 0.96 < ratio[0][0] < 1.0
    assert ratio[0][0] > ratio[0][1]  # closer to 1 nearer omega b = 1
    assert abs(ratio[1][0] - 1) > abs(ratio[0][0] - 1)
    assert np.isnan(int_pos_line(0.2, 4.0, d))


def test_bad_delta():
    with pytest.raises(TheoryError, match=r"delta=3\.0"):
        sh_front(3.0)
    with pytest.raises(TheoryError, match="delta=nan"):
        sh_front(float("nan"))
