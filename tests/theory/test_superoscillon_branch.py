"""The branch of super-oscillons in gamma (omega = 1, b = 4): states, folds, stability, file."""

import numpy as np
import pytest
import xarray as xr

from pglsolver.theory import TheoryError
from pglsolver.theory.interface import line7
from pglsolver.theory.superoscillon import leading_mode, radial_spectrum, superoscillon
from pglsolver.theory.superoscillon_branch import (
    _Family,
    branch_dataset,
    leading_eigenvalues,
    states_at,
    superoscillon_branch,
    write_branch,
)


def a0(sol):
    return (9 * sol.A[0] - sol.A[1]) / 8


@pytest.fixture(scope="module")
def branch(so_branch):
    return so_branch


@pytest.fixture(scope="module")
def at18(branch):
    return states_at(branch, 1.8)


def test_four_states_at_1_8(branch, at18):
    """An independent Chebyshev computation found four axisymmetric states at gamma = 1.8:
    A(0) = -0.339 (unstable), -0.942 (stable), -0.759 (unstable), -0.667 (stable), in that
    order along the branch."""
    np.testing.assert_allclose([a0(s) for s in at18], [-0.339, -0.942, -0.759, -0.667],
                               atol=2e-3)  # fmt: skip
    fam = _Family(1.0, 4.0, 60.0, 1200, 1.8)
    for s in at18:
        assert np.max(abs(fam.F(np.concatenate([s.A, s.B]), 1.8))) < 1e-9
    # the start of the branch is the state of superoscillon() (Fig. sup_osc)
    np.testing.assert_allclose(at18[1].A, superoscillon(1.0, 1.8, 4.0).A, atol=1e-8)


def test_eigenvalues_of_the_states_at_1_8(at18):
    """Leading eigenvalues (m = 0..3) of the four states: the first stable state has
    lambda0 = -0.00896 (the paper prints lambda = -0.0009, a dropped zero: see
    test_superoscillon.test_leading_eigenvalue), the second stable one lambda0 = -0.00061;
    the two others have a positive m = 0 eigenvalue."""
    lam = np.array([leading_eigenvalues(s) for s in at18])
    assert lam[1, 0] == pytest.approx(-0.00896, abs=1e-4)
    assert lam[3, 0] == pytest.approx(-0.00061, abs=1e-4)
    assert np.all(lam[[1, 3]] < 0)  # stable in every m
    assert lam[0, 0] == pytest.approx(0.282, abs=5e-3)
    assert 0 < lam[2, 0] < 0.01
    # same number from the original spectrum function
    assert radial_spectrum(at18[1], 0)[0].real == pytest.approx(lam[1, 0], abs=1e-9)


def test_folds_and_line7(branch):
    """Three folds: the saddle-node at 2.0340 (where the stable state meets the small unstable
    one), the fold going down at 1.78838 (Chebyshev: 1.78837) and one at 1.80289; the first
    fold going down lies 1.2e-4 above line 7 (1.788257)."""
    assert branch.fold_kind == ["max", "min", "max"]
    np.testing.assert_allclose(branch.fold_gamma, [2.0340, 1.78838, 1.80289], atol=3e-5)
    assert branch.fold_gamma[1] == pytest.approx(1.7884, abs=1e-4)
    g7 = float(np.ravel(line7(1.0, 4.0))[0])
    assert 0 < branch.fold_gamma[1] - g7 < 2e-4
    # the direction in gamma reverses at each fold and nowhere else
    turns = np.nonzero(np.diff(np.sign(np.diff(branch.gamma))))[0]
    assert turns.size == 3


def test_jacobian_singular_at_folds(branch):
    """At a fold the fixed-gamma Jacobian is singular: the m = 0 eigenvalue crosses 0 there,
    so it has opposite signs at the points on either side (an independent check of the fold)."""
    for i, g, A, B in zip(branch.fold_index, branch.fold_gamma, branch.fold_A, branch.fold_B,
                          strict=True):  # fmt: skip
        sol = branch.solution(i)
        fold = type(sol)(1.0, g, 4.0, float(np.sqrt(g * g - 1)), sol.r, A, B, sol.method)
        assert abs(radial_spectrum(fold, 0)[0]) < 2e-6
        before = leading_eigenvalues(branch.solution(i), modes=(0,))[0]
        after = leading_eigenvalues(branch.solution(i + 1), modes=(0,))[0]
        assert before * after < 0


def test_leading_mode_is_localised(at18):
    """Fig. sup_osc b: the eigenfunction of the largest eigenvalue is localised on the spot."""
    mode = leading_mode(at18[1])
    assert mode.lam.real == pytest.approx(-0.00896, abs=1e-4)
    assert max(abs(mode.vA).max(), abs(mode.vB).max()) == pytest.approx(1.0)
    amp = np.hypot(mode.vA, mode.vB)
    assert np.max(amp[mode.r > 30]) < 1e-3
    # it is an eigenvector: L v = lam v
    from pglsolver.theory.superoscillon import RadialGrid

    s = at18[1]
    L = RadialGrid(1.0, 1.8, 4.0, s.s, 60.0, 1200).operator(s.A, s.B)
    v = np.concatenate([mode.vA, mode.vB])
    assert np.max(abs(L @ v - mode.lam.real * v)) < 1e-6


def test_branch_file(branch, tmp_path):
    ds = branch_dataset(branch, line7_gamma=1.788258)
    path = write_branch(ds, tmp_path / "branch.nc")
    with xr.open_dataset(path) as back:
        np.testing.assert_array_equal(back["gamma"].values, branch.gamma)
        assert list(back["fold_kind"].values) == ["max", "min", "max"]
        assert back.attrs["line7_gamma"] == 1.788258
        assert back["A"].dims == ("point", "r")
        assert "superoscillon-branch" in back.attrs["history"]


def test_bad_start_grid():
    with pytest.raises(TheoryError, match="start"):
        superoscillon_branch(1.0, 4.0, 1.8, n=600, start=superoscillon(1.0, 1.8, 4.0))


def test_where_the_papers_lambda_is_reached(branch):
    """The paper's lambda = -0.0009 (Fig. sup_osc b) belongs, on the branch of its state, to
    gamma = 1.78863 (h = 0.05; 1.78861 for h -> 0), 2.5e-4 above the fold at 1.78838 where the
    state ceases to exist, not to gamma = 1.8 (lambda0 = -0.00896 there) and not to gamma ~ 1.787
    (below the fold: no state). It is reached once more at 2.03400, just below the saddle-node;
    the second stable branch (A(0) = -0.667 at 1.8) never gets below lambda0 = -0.000613."""
    below = states_at(branch, 1.787)
    assert all(a0(s) > -0.75 for s in below)  # only the small unstable state is left there
    first = states_at(branch, 1.78863)[1]  # on the stable branch (arclength order)
    assert a0(first) == pytest.approx(-0.885, abs=2e-3)
    assert leading_eigenvalues(first, modes=(0,))[0] == pytest.approx(-0.0009, abs=2e-5)
    second = [leading_eigenvalues(s, modes=(0,))[0] for s in states_at(branch, 1.7998)]
    assert second[-1] == pytest.approx(-0.000613, abs=2e-5)


def test_large_spot_fit_recovers_known_coefficients():
    """Synthetic branch: spots A = tanh(r - R_i) with gamma_i = 1.9 + 0.02/R_i + 0.8/R_i^2 after
    a fold; the fit over R in [20, radius - 30] returns the three coefficients."""
    from pglsolver.theory.superoscillon_branch import SuperoscillonBranch, large_spot_fit

    r = (np.arange(2000) + 0.5) * 0.05
    Rs = np.concatenate([[5.0, 6.0], np.linspace(12, 90, 60)])
    g = 1.9 + 0.02 / Rs + 0.8 / Rs**2
    A = np.tanh(r[None, :] - Rs[:, None])
    br = SuperoscillonBranch(1.0, 4.0, 100.0, r, g, A, 0 * A, np.array([1]), np.array([1.95]),
                             ["max"], A[:1], 0 * A[:1])  # fmt: skip
    np.testing.assert_allclose(br.spot, Rs, atol=1e-3)
    np.testing.assert_allclose(large_spot_fit(br), [1.9, 0.02, 0.8], rtol=1e-3, atol=1e-6)
    with pytest.raises(TheoryError, match="rmin=80"):
        large_spot_fit(br, rmin=80.0)


@pytest.fixture(scope="module")
def branch_12():
    """The branch at Fig. supos's omega = 1.2, b = 4, continued from (c)'s gamma = 2.2."""
    return superoscillon_branch(1.2, 4.0, 2.2)


def test_no_stable_superoscillon_at_supos_b(branch_12):
    """Fig. supos (b) shows super-oscillons bound to an interface at omega = 1.2, gamma = 1.75.
    In local eq1 (no eq. w term) an isolated axisymmetric super-oscillon there is stable
    (leading eigenvalues of m = 0..3 all < 0) only between the branch's lower end, where the
    spot's radius grows without bound as gamma -> 2.048 = line 7 (2.0473: below it a wall's
    line tension is negative, and a spot grows), and its saddle-node at 2.3447: at
    gamma = 1.75 (and at (a)'s 1.85) this branch's only state is the small one, unstable
    (lambda0 = +0.237 at 1.75; other families of localised states there are not followed
    here). With eq. w the walls of supos (b) feel gamma0 + w = 2.056, not 1.75, just above
    the branch's lower end (docs/paper.md, supos (b))."""
    for gamma in (1.75, 1.85):
        states = states_at(branch_12, gamma)
        assert len(states) == 1
        lam = leading_eigenvalues(states[0])
        assert max(lam.real) > 0.2
    assert leading_eigenvalues(states_at(branch_12, 1.75)[0])[0].real == pytest.approx(0.2373,
                                                                                     abs=2e-3)
    assert branch_12.gamma.min() == pytest.approx(1.6488, abs=2e-3)  # the small state's end
    assert branch_12.gamma[-1] == pytest.approx(line7(1.2, 4.0), abs=2e-3)  # the large spot's
    assert max(branch_12.fold_gamma) == pytest.approx(2.3447, abs=2e-3)

    def any_stable(gamma):
        return any(max(leading_eigenvalues(s).real) < 0 for s in states_at(branch_12, gamma))

    assert [any_stable(g) for g in (1.75, 2.0, 2.06, 2.34, 2.35)] == [False, False, True, True,
                                                                      False]  # fmt: skip
