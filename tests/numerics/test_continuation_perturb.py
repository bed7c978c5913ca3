"""A continued run file with ``perturb`` > 0 gets the seeded noise of a fresh start (issue 13).

Without it a continued unstable state is exactly steady: the flat state at ω = 1, b = 4,
γ = 1.47 (below line 3 = 1.489, where eq4 gives it a growth rate σ = 0.053 at k = 0.405)
passed the steady-state test and stayed flat in a hysteresis sweep. Box L = 50, N = 64.
"""

import numpy as np
import pytest

from pglsolver.analysis.classify import classify
from pglsolver.errors import ParameterError
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.runfile import load_field
from pglsolver.numerics.solver import run
from pglsolver.theory import line3
from pglsolver.theory.linear import flat_growth_rate

BASE = dict(omega=1.0, b=4.0, L=50.0, N=64, dt=0.1, stepper="etdrk4", seed=3, steady_tol=1e-4)
BELOW, ABOVE = 1.47, 1.52  # either side of line 3


def flat_file(tmp_path, gamma):
    """A run file holding the exact flat state (no noise) at ``gamma``."""
    path = tmp_path / f"flat_{gamma}.nc"
    spec = {**BASE, "gamma": gamma, "init": "flat", "noise": 0.0, "t_end": 1.0}
    run(RunSpec.from_dict({**spec, "steady_tol": None}), out=path)
    return path


def sigma(gamma):
    """Largest growth rate of the flat state (eq4) over k."""
    return float(flat_growth_rate(np.linspace(1e-3, 3, 3000), 1.0, gamma, 4.0).max())


def deviation(ds):
    """rms of ψ − ⟨ψ⟩ at each snapshot: the part of the field that is not flat."""
    psi = ds["psi_re_snap"].values + 1j * ds["psi_im_snap"].values
    return np.sqrt(np.mean(np.abs(psi - psi.mean(axis=(1, 2), keepdims=True)) ** 2, axis=(1, 2)))


def label(ds, gamma):
    psi = ds["psi_re"].values + 1j * ds["psi_im"].values
    return classify(psi, (50.0, 50.0), omega=1.0, gamma=gamma, b=4.0).pattern


def continued(path, gamma, perturb, t_end):
    spec = {**BASE, "gamma": gamma, "init": str(path), "perturb": perturb, "t_end": t_end}
    return run(RunSpec.from_dict({**spec, "snapshot_every": 10.0}))


def test_brackets_line_3():
    g3 = float(np.ravel(line3(1.0, 4.0))[0])
    assert BELOW < g3 < ABOVE
    assert sigma(BELOW) > 0 > sigma(ABOVE)


def test_unstable_flat_state_continued_with_noise_grows_into_stripes(tmp_path):
    path = flat_file(tmp_path, BELOW)
    exact = continued(path, BELOW, 0.0, 300.0)  # the defect: an exact continuation is steady
    assert exact.attrs["stop_reason"] == "steady"
    assert label(exact, BELOW) == "flat"
    ds = continued(path, BELOW, 0.01, 300.0)
    assert label(ds, BELOW) in ("stripes", "labyrinth")
    dev, t = deviation(ds), ds["t_snap"].values
    assert dev[-1] > 30 * dev[0]  # a pattern of amplitude O(R) = 0.28, from 0.01 noise
    # the early (linear) growth is the flat state's growth rate of eq4
    i, j = np.searchsorted(t, [20.0, 40.0])
    rate = np.log(dev[j] / dev[i]) / (t[j] - t[i])
    assert rate == pytest.approx(sigma(BELOW), rel=0.25)


def test_stable_flat_state_continued_with_noise_stays_flat(tmp_path):
    ds = continued(flat_file(tmp_path, ABOVE), ABOVE, 0.01, 300.0)
    assert ds.attrs["stop_reason"] == "steady"
    assert label(ds, ABOVE) == "flat"
    dev, t = deviation(ds), ds["t_snap"].values
    rate = np.log(dev[-1] / dev[0]) / (t[-1] - t[0])
    assert rate == pytest.approx(sigma(ABOVE), rel=0.25)  # decays at the rate of eq4


def test_perturbation_is_the_seeded_noise_of_a_fresh_start_and_reproducible(tmp_path):
    path = flat_file(tmp_path, BELOW)
    spec = RunSpec.from_dict({**BASE, "gamma": BELOW, "init": str(path), "perturb": 0.02,
                              "t_end": 5.0})  # fmt: skip
    grid = Grid(spec.domain)
    X, _ = load_field(path, spec, grid)
    X0, _ = load_field(path, RunSpec.from_dict({**spec.to_dict(), "perturb": 0.0}), grid)
    fresh = RunSpec.from_dict({**spec.to_dict(), "init": "noise", "noise": 0.02})
    np.testing.assert_allclose(X - X0, make_initial(fresh, grid), rtol=0, atol=1e-15)
    a, b = run(spec), run(spec)
    np.testing.assert_array_equal(a["psi_re"].values, b["psi_re"].values)
    np.testing.assert_array_equal(a["psi_im"].values, b["psi_im"].values)
    assert a.attrs["perturb"] == 0.02  # the run file records it
    other = run(RunSpec.from_dict({**spec.to_dict(), "seed": 4}))
    assert not np.array_equal(a["psi_re"].values, other["psi_re"].values)


def test_negative_perturb_is_refused():
    with pytest.raises(ParameterError, match=r"perturb=-0.1: must be >= 0"):
        RunSpec.from_dict({**BASE, "gamma": BELOW, "perturb": -0.1, "t_end": 1.0})
