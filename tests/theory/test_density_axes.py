"""The density theory's grid-axis conversions: zeta_at inverts coupling, forcing_at is
(1 + epsilon) times the onset, and the K lines are the selection's thresholds."""

from __future__ import annotations

import numpy as np
import pytest

from pglsolver.theory._common import TheoryError
from pglsolver.theory.density import (
    K_LINES,
    coupling,
    cubic_coefficients,
    forcing_at,
    onset_gamma,
    selection,
    zeta_at,
)


@pytest.mark.parametrize(("K", "beta", "rho0"), [(1.1, 1.0, 1.0), (0.8, 2.0, 0.5), (2.0, 0.3, 3.0)])
def test_zeta_at_inverts_coupling(K, beta, rho0):
    zeta = zeta_at(K, beta, rho0)
    assert zeta == pytest.approx(K * beta / rho0, rel=1e-15)
    assert coupling(zeta, beta, rho0) == pytest.approx(K, rel=1e-15)


def test_zeta_at_refuses_rho0_zero_and_bad_beta():
    with pytest.raises(TheoryError, match=r"rho0=0\.0"):
        zeta_at(1.0, 1.0, 0.0)
    with pytest.raises(TheoryError, match=r"beta=-1\.0"):
        zeta_at(1.0, -1.0, 1.0)


def test_forcing_at_is_relative_to_the_onset():
    omega = np.array([3.0, 3.5, 4.5])
    eps = np.array([0.0, 0.02, 0.08])
    g = forcing_at(eps, omega, 2.0, 1.0)
    np.testing.assert_allclose(g / onset_gamma(omega, 2.0, 1.0) - 1, eps, rtol=0, atol=1e-15)
    # omega = 3.5, b = 2, rho0 = 1: gamma_c = (3.5 + 2 * 2)/sqrt(5)
    assert float(forcing_at(0.0, 3.5, 2.0, 1.0)) == pytest.approx(7.5 / np.sqrt(5), rel=1e-15)


def test_K_lines_are_where_selection_changes():
    below, above = {}, {}
    for K in K_LINES:
        below[K], above[K] = selection(K - 1e-9), selection(K + 1e-9)
    assert (below[1.0].pattern, above[1.0].pattern) == ("stripes", "squares")
    assert (below[1.8].subcritical, above[1.8].subcritical) == (False, True)
    gs, _ = cubic_coefficients(3.0)
    assert float(gs) == 0.0  # K = 3: the roll branch's cubic coefficient changes sign
    assert K_LINES[1.0].startswith("K = 1:")
    assert K_LINES[1.8].startswith("K = 9/5:")
