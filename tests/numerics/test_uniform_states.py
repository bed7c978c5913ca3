"""The solver relaxes to the flat period-doubled states of eq1 (amplitude √(s−1), phase θ)."""

import cmath
import math

import numpy as np
import pytest

from pglsolver.errors import InapplicableStart, ParameterError
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run

CASES = [(0.0, 1.5, 0.0), (0.5, 2.0, 4.0), (1.0, 2.5, 1.0), (2.0, 3.5, 4.0), (-1.0, 2.0, 0.5)]


def test_no_flat_states_is_a_parameter_error():
    """Below s = 1 a flat start is refused naming gamma, with the theory's reason."""
    spec = RunSpec.from_dict(
        dict(omega=1.0, gamma=1.2, b=4, L=8, N=8, dt=0.1, t_end=1, init="flat", stepper="split")
    )
    with pytest.raises(ParameterError, match="no flat states") as e:
        run(spec)
    assert e.value.field == "gamma"
    assert str(e.value).startswith("gamma=1.2: no flat states: s = ")


@pytest.mark.parametrize("kind", ["flat", "interface", "spot", "hexagons"])
def test_starts_from_the_flat_states_do_not_exist_below_s_1(kind):
    """s = sqrt(1.2^2 - 1) = 0.66 <= 1: the starts built from the flat states (hexagons take
    their phase) are not applicable there (InapplicableStart, still a ParameterError naming
    gamma and s); noise is built, and at s > 1 every kind is."""
    d = dict(omega=1.0, gamma=1.2, b=4, L=40, N=16, dt=0.1, t_end=1, stepper="split")
    spec = RunSpec.from_dict({**d, "init": kind})
    with pytest.raises(InapplicableStart, match=r"gamma=1\.2: .*s = sqrt\(gamma\^2") as e:
        make_initial(spec, Grid(spec.domain))
    assert isinstance(e.value, ParameterError)
    assert e.value.field == "gamma"
    spec = RunSpec.from_dict({**d, "init": "noise"})
    assert np.isfinite(make_initial(spec, Grid(spec.domain))).all()
    spec = RunSpec.from_dict({**d, "gamma": 2.5, "init": kind})  # s = 2.29
    assert np.isfinite(make_initial(spec, Grid(spec.domain))).all()


@pytest.mark.parametrize(("omega", "gamma", "b"), CASES)
@pytest.mark.parametrize("sign", [1, -1])
def test_solver_relaxes_to_flat_state(omega, gamma, b, sign, psi_file):
    """From a state 30 % off in amplitude and 0.3 rad off in phase, the solver reaches ±R e^{iθ}.

    The expected values come from γ e^{−2iθ} = 1 + R² − iω, solved here with cmath (the code
    uses atan2): R² = √(γ² − ω²) − 1, θ = −½ arg(1 + R² − iω).
    """
    R = math.sqrt(math.sqrt(gamma**2 - omega**2) - 1)
    theta = -0.5 * cmath.phase(1 + R**2 - 1j * omega)
    start = sign * 0.7 * R * cmath.exp(1j * (theta + 0.3)) * np.ones((8, 8))
    spec = RunSpec.from_dict(
        dict(
            omega=omega,
            gamma=gamma,
            b=b,
            L=2.0,
            N=8,
            dt=0.05,
            t_end=200,
            stepper="etdrk4",
            init=psi_file(start, 2.0, 2.0),
            steady_tol=1e-10,
            steady_window=5,
        )
    )
    ds = run(spec)
    psi = ds.psi_re.values + 1j * ds.psi_im.values
    assert ds.attrs["status"] == "ok"
    assert np.allclose(psi, sign * R * cmath.exp(1j * theta), atol=1e-8)
