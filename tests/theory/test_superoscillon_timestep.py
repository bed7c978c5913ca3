"""Continued super-oscillons against time stepping of eq1 (issue 23): stable states stay, unstable
ones leave, as the sign of their leading eigenvalue says.

Each state of the branch is laid on a 2-D periodic box (L = 32, N = 96, spot in the middle),
written as a plain psi file and continued by :func:`pglsolver.numerics.solver.run` with seeded
noise (``perturb`` = 1e-3) for t = 60. Measured max |psi - psi0| every 10: the stable
states move by 0.006 (1.8) and 0.001 (1.99) at once (the 2-D mesh's own equilibrium is that
close) and then not at all; the unstable ones leave: 0.003, 0.047, 0.93, 1.1, ... at 1.8 (growth
0.27 between t = 10 and 20 against lambda0 = 0.285) and 0.001, 0.002, 0.006, 0.020, 0.085, 1.06
at 1.99 (0.11 to 0.14 against 0.13).
"""

import numpy as np
import pytest
import xarray as xr

from pglsolver.io import grid_coords, write_atomic
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.theory.linear import flat_state
from pglsolver.theory.superoscillon_branch import leading_eigenvalues, states_at

L, N, T = 32.0, 96, 60.0


def plane(sol):
    """psi(y, x) = (A + i B)(r) e^{i theta} with r from the box centre (theta: flat phase)."""
    x = grid_coords(L, L, N, N)["x"].values
    X, Y = np.meshgrid(x, x)
    r = np.hypot(X - L / 2, Y - L / 2)
    a = np.sqrt(sol.s - 1)
    A = np.interp(r, sol.r, sol.A, right=a)
    B = np.interp(r, sol.r, sol.B, right=0.0)
    _, theta = flat_state(sol.omega, sol.gamma)
    return (A + 1j * B) * np.exp(1j * theta)


def continued(sol, tmp_path, name):
    psi0 = plane(sol)
    path = tmp_path / f"{name}.nc"
    ds = xr.Dataset(
        {"psi_re": (("y", "x"), psi0.real), "psi_im": (("y", "x"), psi0.imag)},
        coords=grid_coords(L, L, N, N),
    )
    write_atomic(ds, path)
    spec = RunSpec.from_dict(dict(omega=sol.omega, gamma=sol.gamma, b=sol.b, L=L, N=N, dt=0.1,
                                  t_end=T, stepper="etdrk4", init=str(path), perturb=1e-3,
                                  seed=1, snapshot_every=10.0))  # fmt: skip
    out = run(spec, progress=False)
    snaps = out["psi_re_snap"].values + 1j * out["psi_im_snap"].values
    return np.max(abs(snaps - psi0), axis=(1, 2))


@pytest.fixture(scope="module")
def branch(so_branch):
    return so_branch


@pytest.mark.parametrize("gamma", [1.8, 1.99])
def test_fate_matches_eigenvalue_sign(branch, gamma, tmp_path):
    # the two states nearest the saddle-node in arclength: the small unstable one, the stable
    sols = states_at(branch, gamma)[:2]
    lam0 = [leading_eigenvalues(s)[0] for s in sols]
    assert lam0[0] > 0.1
    assert lam0[1] < -0.005
    for name, sol, lam in zip(("unstable", "stable"), sols, lam0, strict=True):
        dev = continued(sol, tmp_path, name)  # max |psi - psi0| every 10 time units
        if lam < 0:
            assert np.all(dev < 0.02), f"stable state (lambda0={lam:.4f}) moved: {dev}"
            assert dev[-1] - dev[0] < 1e-3, f"stable state (lambda0={lam:.4f}) drifts: {dev}"
        else:
            assert np.all(np.diff(dev[:4]) > 0), f"unstable state (lambda0={lam:.4f}): {dev}"
            assert dev[-1] > 0.2, f"unstable state (lambda0={lam:.4f}) stayed: {dev}"
