"""The density model (eq0a, eq0b) with ρ uniform is eq1 in other units, as the page's check of
the density coupling (pglsolver.paper.claims.density_rescaled) assumes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pglsolver.numerics.grid import Domain, Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.models import DensityParams, PGLEParams, build_model
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.steppers import build_stepper
from pglsolver.paper.claims import density_rescaled

EQ1 = {"model": "pgle", "omega": 2.0, "gamma": 2.9, "b": 4.0, "L": 20.0, "N": 32, "dt": 0.1,
       "stepper": "etdrk4", "init": "interface", "seed": 1, "noise": 0.1, "t_end": 3.0}  # fmt: skip


def _gap(rho0: float, dt: float, t: float = 3.0) -> tuple[float, float, float]:
    """max |ψ_density − √c ψ_eq1| at t, its scale max|ψ|, and max |ρ − ρ0|: the eq1 run
    (EQ1) and the density run of density_rescaled at ζ = 0, both by ETDRK4 at dt' = dt,
    dt'/c, from the same state (ψ = √c ψ')."""
    dens, _ = density_rescaled({**EQ1, "dt": dt}, [t], K=0.0, rho0=rho0)
    c = 1.0 + rho0
    spec = RunSpec.from_dict(EQ1)
    g1 = Grid(Domain(20.0, 20.0, 32, 32))
    g2 = Grid(Domain(dens["L"], dens["L"], 32, 32))
    m1 = build_model("pgle", PGLEParams(2.0, 2.9, 4.0), g1)
    m2 = build_model("density", DensityParams(dens["omega"], dens["gamma"], 4.0,
                                              zeta=0.0, beta=1.0, rho0=rho0), g2)  # fmt: skip
    X1 = make_initial(spec, g1)
    assert np.ptp(X1[0]) > 1.0  # two walls: the comparison is not of a flat state
    X2 = np.concatenate([math.sqrt(c) * X1, np.full((1, 32, 32), rho0)])
    n = round(t / dt)
    build_stepper("etdrk4", m1, dt).advance(X1, n)
    build_stepper("etdrk4", m2, dens["dt"]).advance(X2, n)
    return (float(np.max(abs(X2[:2] - math.sqrt(c) * X1))), float(np.max(abs(X2[:2]))),
            float(np.max(abs(X2[2] - rho0))))  # fmt: skip


@pytest.mark.parametrize("rho0", [1.0, 0.3])
def test_density_model_at_zeta_zero_is_eq1_rescaled(rho0):
    """ζ = 0 keeps ρ = ρ0; with c = 1 + ρ0 the density run of density_rescaled (ω = cω',
    γ = cγ', L = L'/√c, dt = dt'/c) from ψ = √c ψ' is √c times the eq1 run: the two differ
    by the schemes' error alone (the density model puts −ρ0ψ in its nonlinear part, eq1 has
    no such term), which falls at ETDRK4's fourth order as dt halves."""
    coarse, scale, rho = _gap(rho0, 0.1)
    fine, _, _ = _gap(rho0, 0.05)
    assert rho < 1e-12
    assert fine < 1e-6 * scale
    assert 12 < coarse / fine < 20  # 2^4 = 16 for a fourth-order scheme


def test_density_rescaled_times_and_coupling():
    """Snapshot times t'/c, noise ×√c, ζ = Kβ/ρ0 (so that K = ζρ0/β)."""
    run, times = density_rescaled({**EQ1, "t_end": 40.0}, [10.0, 40.0], K=1.4, rho0=0.5,
                                  beta=2.0)  # fmt: skip
    assert times == pytest.approx([10.0 / 1.5, 40.0 / 1.5])
    assert run["t_end"] == pytest.approx(40.0 / 1.5)
    assert run["noise"] == pytest.approx(0.1 * math.sqrt(1.5))
    assert run["zeta"] * run["rho0"] / run["beta"] == pytest.approx(1.4)
