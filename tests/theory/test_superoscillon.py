"""Super-oscillon (Fig. sup_osc): radial solution, its two discretisations and its spectrum."""

import numpy as np
import pytest

from pglsolver.theory import TheoryError
from pglsolver.theory.superoscillon import radial_spectrum, superoscillon, superoscillon_bvp


@pytest.fixture(scope="module")
def so():
    return superoscillon(1.0, 1.8, 4.0)


def test_superoscillon_is_localised_on_flat_state(so):
    a = np.sqrt(so.s - 1)
    assert so.A[0] < -0.5 * a  # the core sits in the opposite phase
    far = so.r > 40
    assert np.max(abs(so.A[far] - a)) < 1e-4
    assert np.max(abs(so.B[far])) < 1e-4


def test_fd_and_solve_bvp_agree(so):
    """Two discretisations of the radial problem (FD Newton and solve_bvp with S/r)."""
    bvp = superoscillon_bvp(so)
    np.testing.assert_allclose(bvp.A, so.A, atol=1e-3)
    np.testing.assert_allclose(bvp.B, so.B, atol=1e-3)


def test_translation_mode_m1(so):
    """m = 1 contains the translation modes: eigenvalue 0 (to discretisation accuracy)."""
    assert abs(radial_spectrum(so, m=1)[0]) < 2e-5


def test_leading_eigenvalue(so):
    """Leading (m = 0) eigenvalue of the super-oscillon at b = 4, omega = 1, gamma = 1.8: -0.0090.

    The paper prints lambda = -0.0009. Our value is converged: -0.008909, -0.008949, -0.008960
    for h = 0.1, 0.05, 0.025 and unchanged between R = 60 and 150; m = 1 gives the translation
    zero and m = 2 gives -0.030, so no other mode is closer to 0. The paper's number is ten times
    smaller, most likely a dropped zero; on this state's branch lambda0 = -0.0009 is reached
    only at gamma = 1.78861, 2.5e-4 above the branch's fold at 1.78836 (at gamma = 1.79 we find
    -0.0026; below the fold the state does not exist: see
    test_superoscillon_branch.test_where_the_papers_lambda_is_reached), so we pin the careful
    value.
    """
    lam0 = radial_spectrum(so, m=0)[0]
    assert abs(lam0.imag) < 1e-10
    assert lam0.real == pytest.approx(-0.00895, abs=2e-4)
    assert abs(lam0.real - (-0.0009)) > 5e-3
    finer = superoscillon(1.0, 1.8, 4.0, n=2400)
    assert radial_spectrum(finer, m=0)[0].real == pytest.approx(lam0.real, abs=5e-5)
    assert radial_spectrum(so, m=2)[0].real < lam0.real


def test_destabilises_as_gamma_decreases():
    """Sec. IV: decreasing gamma destabilises the localised mode (lambda -> 0-)."""
    lam = [radial_spectrum(superoscillon(1.0, g, 4.0), 0)[0].real for g in (1.79, 1.8, 1.83)]
    assert lam[0] > lam[1] > lam[2]
    assert lam[0] < 0


def test_no_superoscillon_reported():
    with pytest.raises(TheoryError, match=r"gamma=1\.2"):
        superoscillon(1.0, 1.2, 4.0)  # below line 2: no flat state
