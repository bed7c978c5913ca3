"""The batched split step gives, point for point, the fields of single SplitStep runs.

Each point of a batch is compared with a run of :class:`~pglsolver.numerics.steppers.SplitStep`
alone, made with the same calls; the two differ only in the order of round-off (the batched
FFT plan, a division instead of a reciprocal), so they agree to 1e-12 relative.
"""

import numpy as np
import pytest
from batch_split import BatchSplitStep, advance_batch

from pglsolver.errors import ParameterError
from pglsolver.numerics.grid import Domain, Grid
from pglsolver.numerics.models.pgle import PGLE, PGLEParams
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.steppers import SplitStep

GRID = Grid(Domain(Lx=24.0, Ly=20.0, Nx=32, Ny=32))
DT = 0.05
#: every coefficient differs between points: ω, γ, b, q, Φ
MIXED = [
    PGLEParams(omega=1.0, gamma=2.5, b=0.5),
    PGLEParams(omega=2.0, gamma=2.9, b=4.0, q=0.3, Phi=0.7),
    PGLEParams(omega=0.5, gamma=1.2, b=-1.0, q=0.1, Phi=-2.0),
    PGLEParams(omega=-1.5, gamma=3.5, b=2.0, q=0.05, Phi=3.0),
]
TOL = 1e-12


def single(p: PGLEParams, X0: np.ndarray, chunks: list[int]) -> np.ndarray:
    """The field of one SplitStep run from X0 advanced by each chunk of steps in turn."""
    st, X = SplitStep(PGLE(p, GRID), DT), X0.copy()
    for n in chunks:
        if n:
            st.advance(X, n)
    return X


def rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.fixture
def X0(rng):
    return 0.3 * rng.standard_normal((len(MIXED), 2, *GRID.shape))


@pytest.mark.parametrize("chunk", [None, 1, 3])
def test_mixed_parameters_match_single_runs(X0, chunk):
    # own stop times, a point idle in one call, two calls: the fused half steps close per point;
    # chunk None: all 4 points stepped together, 3: chunks of 3 and 1 (two shapes)
    calls = [[30, 17, 0, 25], [10, 20, 12, 0]]
    st, X = BatchSplitStep(MIXED, GRID, DT, chunk=chunk), X0.copy()
    for n in calls:
        assert not st.advance(X, n).any()
    assert st.status.steps.tolist() == [40, 37, 12, 25]
    for i, p in enumerate(MIXED):
        Y = single(p, X0[i], [c[i] for c in calls])
        assert rel_diff(X[i], Y) <= TOL, i
        assert rel_diff(Y, X0[i]) > 0.1  # the points did evolve, each in its own way
    others = single(MIXED[0], X0[1], [40])  # a point run with another point's parameters
    assert rel_diff(X[1], others) > 1e-3


@pytest.mark.parametrize(
    ("gamma", "poison", "reason", "steps"),
    [
        # γ = 400 grows by e^{(γ-1)dt} ≈ 5e8 a step: from 1e-15 it passes |ψ| = 1e3 in 2 steps
        (400.0, 1e-15, "blew up after", 2),
        # a NaN in the field: caught at the first check
        (2.0, np.nan, "blew up after", 0),
        # γ = 1e5 overflows the propagator itself: the point fails before its first step
        (1e5, 1.0, "propagator overflows", 0),
    ],
    ids=["amplitude", "nan", "propagator"],
)
@pytest.mark.parametrize("every", [1, 10])
def test_blow_up_fails_that_point_alone(X0, gamma, poison, reason, steps, every):
    params = [*MIXED[:2], PGLEParams(omega=1.0, gamma=gamma, b=0.5), MIXED[3]]
    if np.isnan(poison):
        X0[2, 0, 3, :5] = poison
    else:
        X0[2] *= poison
    st, X = BatchSplitStep(params, GRID, DT, max_amplitude=1e3, check_every=every), X0.copy()
    failed = st.advance(X, 30)
    assert failed.tolist() == [False, False, True, False]
    assert st.status.reason[2].startswith(reason)
    # found at the first check (every `every` steps, before the cubic flow) past its bound
    found = 0 if reason.startswith("propagator") else (steps // every + 1) * every - 1
    assert st.status.steps[2] == found
    for i in (0, 1, 3):
        assert rel_diff(X[i], single(params[i], X0[i], [30])) <= TOL, i
    with np.errstate(all="ignore"):  # alone, the point does leave its bound
        Y = single(params[2], X0[2], [30])
    assert not np.max(np.abs(Y)) <= 1e3
    frozen = X[2].copy()
    assert st.advance(X, 5).tolist() == failed.tolist()  # a failed point stays frozen
    np.testing.assert_array_equal(X[2], frozen)


def test_advance_batch_takes_each_spec_to_its_own_t_end(X0):
    base = {"L": 24.0, "N": 32, "Ly": 20.0, "dt": DT}
    specs = [
        RunSpec.from_dict({**base, **vars(p), "t_end": t})
        for p, t in zip(MIXED, [1.0, 2.0, 0.5, 1.5], strict=True)
    ]
    X, status = advance_batch(specs, list(X0))
    assert status.steps.tolist() == [20, 40, 10, 30]
    for i, s in enumerate(specs):
        assert rel_diff(X[i], single(s.params, X0[i], [status.steps[i]])) <= TOL


@pytest.mark.parametrize(
    ("change", "field"), [({"dt": 0.1}, "dt"), ({"N": 16}, "domain"), ({"eps": 0.01}, "eps")]
)
def test_mismatched_or_unsupported_points_are_refused(X0, change, field):
    base = {"L": 24.0, "N": 32, "omega": 1.0, "gamma": 2.0, "b": 0.5, "dt": DT, "t_end": 1.0}
    specs = [RunSpec.from_dict(base), RunSpec.from_dict({**base, **change})]
    with pytest.raises(ParameterError, match=f"^{field}="):
        advance_batch(specs, list(X0[:2]))


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda st, X: st.advance(X[:, :, :16], 5), "X"),
        (lambda st, X: st.advance(X, [5, -1, 5, 5]), "nsteps"),
        (lambda st, X: st.advance(X, 2.5), "nsteps"),
    ],
)
def test_bad_advance_is_refused_and_leaves_the_state(X0, call, field):
    st, X = BatchSplitStep(MIXED, GRID, DT), X0.copy()
    with pytest.raises(ParameterError, match=f"^{field}="):
        call(st, X)
    np.testing.assert_array_equal(X, X0)
