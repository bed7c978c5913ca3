"""A toy scheme for tests/numerics/test_toy_registry.py: Lie splitting (first order), all of it in
this file plus the one registry line the test adds, as a new scheme of pglsolver would be."""

from __future__ import annotations

import math

import numpy as np

from pglsolver.numerics.steppers import Scheme, StepCost, Stepper


class LieStep(Stepper):
    """Lie splitting: the exact linear propagator exp(dt L), then the model's nonlinear flow."""

    name = "lie"
    order = 1
    dt_rule = "no limit"

    @classmethod
    def max_dt(cls, gamma: float) -> float:
        """inf: both sub-steps are exact flows of eq1's parts."""
        return math.inf

    def __init__(self, model, dt: float, **kw) -> None:
        super().__init__(model, dt, **kw)
        (self.E,) = self._functions([np.exp], scale=self.fft.scale)
        self.g = self._k0_function(lambda z: np.expm1(z) / z, dt) @ self.forcing * dt

    def advance(self, X: np.ndarray, nsteps: int) -> None:
        """``nsteps`` Lie steps."""
        f = self.fft
        for _ in range(nsteps):
            f.real[...] = X
            spec = f.forward()
            self.E.apply(self.fview(spec), self.fview(spec), self._tmp)
            spec[:, 0, 0] += self.g
            X[...] = f.backward()
            self.model.nonlinear_flow(X, self.dt)


LIE = Scheme("lie", LieStep, 1, "Trotter, Proc. Amer. Math. Soc. 10, 545 (1959)",
             StepCost(seconds_per_point_log=10e-9, bytes_per_point=250.0))  # fmt: skip
