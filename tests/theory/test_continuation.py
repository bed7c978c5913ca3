"""Pseudo-arclength continuation on problems with known folds (pglsolver.theory.continuation)."""

import numpy as np
import pytest
import scipy.sparse as sp

from pglsolver.theory import TheoryError
from pglsolver.theory.continuation import continue_branch, newton_fixed, point_at

ONE = np.ones(1)


def test_cubic_two_folds_reversed():
    """x^3 - x + lam = 0: lam = x - x^3 has a minimum at x = -1/sqrt3 and a maximum at
    x = +1/sqrt3 (lam = -+2/(3 sqrt3)); from x = -1.5 (lam = 1.875) down in lam, the branch must
    turn at both and come out on the x > 1 part."""
    br = continue_branch(
        lambda u, lam: u**3 - u + lam,
        lambda u, lam: np.atleast_2d(3 * u**2 - 1),
        lambda u, lam: ONE,
        np.array([-1.5]),
        1.875,
        ds=0.05,
        direction=-1,
        lam_range=(-3, 3),
    )
    f = 2 / (3 * np.sqrt(3))
    assert [fo.kind for fo in br.folds] == ["min", "max"]
    assert br.folds[0].lam == pytest.approx(-f, abs=1e-10)
    assert br.folds[1].lam == pytest.approx(f, abs=1e-10)
    np.testing.assert_allclose([fo.u[0] for fo in br.folds], [-1 / np.sqrt(3), 1 / np.sqrt(3)],
                               atol=1e-6)  # fmt: skip
    # lam decreases, then increases, then decreases: the direction reverses at each fold
    d = np.sign(np.diff(br.lam))
    assert d[0] < 0
    assert d[-1] < 0
    assert np.any(d > 0)
    assert np.all(np.diff(br.u[:, 0]) > 0)  # x moves one way throughout
    np.testing.assert_allclose(br.u[:, 0] ** 3 - br.u[:, 0] + br.lam, 0, atol=1e-9)
    assert br.u[-1, 0] > 1
    assert br.stop_reason == "lam left lam_range"


def test_square_root_fold():
    """x^2 + lam = 0: x = +-sqrt(-lam), one fold at lam = 0; going up in lam from x = 1 the
    branch turns there and continues on x < 0 with lam decreasing."""
    br = continue_branch(
        lambda u, lam: u**2 + lam,
        lambda u, lam: np.atleast_2d(2 * u),
        lambda u, lam: ONE,
        np.array([1.0]),
        -1.0,
        ds=0.1,
        lam_range=(-2, 2),
    )
    assert len(br.folds) == 1
    assert br.folds[0].kind == "max"
    assert abs(br.folds[0].lam) < 1e-10
    assert abs(br.folds[0].u[0]) < 1e-6
    assert np.sign(br.t_lam[0]) == 1
    assert np.sign(br.t_lam[-1]) == -1
    assert br.u[-1, 0] < -1
    np.testing.assert_allclose(br.u[-1, 0], -np.sqrt(-br.lam[-1]), rtol=1e-9)


def _bratu(n):
    """u'' + lam e^u = 0 on (0, 1), u(0) = u(1) = 0, 2nd-order FD on n interior points."""
    h = 1.0 / (n + 1)
    L = sp.diags([1.0, -2.0, 1.0], [-1, 0, 1], shape=(n, n), format="csc") / h**2
    return (
        lambda u, lam: L @ u + lam * np.exp(u),
        lambda u, lam: L + sp.diags(lam * np.exp(u)),
        lambda u, lam: np.exp(u),
    )


def test_bratu_fold_sparse():
    """Bratu's problem has its fold at lam* = 3.513830719 (u(1/2) = 1.18684); the 2nd-order FD
    fold converges to it as h^2: the error ratio between n = 99 and 199 is about 4."""
    folds = []
    for n in (99, 199):
        F, J, Fl = _bratu(n)
        br = continue_branch(F, J, Fl, np.zeros(n), 0.5, ds=0.2, lam_range=(0.1, 4),
                             stop=lambda u, lam: "u(1/2) > 4" if u.max() > 4 else None)  # fmt: skip
        assert len(br.folds) == 1
        assert br.folds[0].kind == "max"
        assert br.stop_reason == "u(1/2) > 4"
        folds.append(br.folds[0])
    err = np.array([fo.lam - 3.513830719 for fo in folds])
    assert abs(err[1]) < 2e-4
    assert err[0] / err[1] == pytest.approx(4, rel=0.05)
    assert folds[1].u.max() == pytest.approx(1.18684, abs=2e-3)


def test_newton_fixed_reports_failure():
    with pytest.raises(TheoryError, match="lam=1"):
        newton_fixed(lambda u, lam: u**2 + lam, lambda u, lam: np.atleast_2d(2 * u),
                     np.array([1.0]), 1.0, maxit=20)  # fmt: skip


def test_point_at_stays_on_its_side_of_a_fold():
    """Near the fold of x^2 + lam = 0, Newton at fixed lam from the midpoint of two branch points
    x = +-0.1 converges to whichever root it likes; point_at must give the root of the piece."""
    F = lambda u, lam: u**2 + lam  # noqa: E731
    J = lambda u, lam: np.atleast_2d(2 * u)  # noqa: E731
    Fl = lambda u, lam: ONE  # noqa: E731
    top = (np.array([0.1]), -0.01)
    near_fold = (np.array([0.001]), -1e-6)
    assert point_at(F, J, Fl, top, near_fold, -0.0025)[0] == pytest.approx(0.05, rel=1e-9)
    bottom = (np.array([-0.1]), -0.01)
    assert point_at(F, J, Fl, (np.array([-0.001]), -1e-6), bottom, -0.0025)[0] == pytest.approx(
        -0.05, rel=1e-9
    )
    with pytest.raises(TheoryError, match="not between"):
        point_at(F, J, Fl, top, near_fold, 0.5)
