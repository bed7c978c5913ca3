"""A toy model for tests/numerics/test_toy_registry.py: the whole of it is this file (and the one
registry line the test adds), as a new model of pglsolver would be.

.. math:: \\partial_t u = -a u + D \\nabla^2 u

Linear, so each Fourier mode decays (or grows, a < 0) exactly as exp(−(a + D k²) t). Its two
parameters are declared once (:data:`TOY_PARAMS`): its coefficients' checks, its study axes
(``a`` and ``D``, no ω or γ), its ``pgl run`` flags and its cube's axis attributes come from
them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pglsolver.numerics.models.base import Block, Model
from pglsolver.numerics.models.parameters import Param, check_fields

TOY_PARAMS: tuple[Param, ...] = (
    Param("a", "decay rate a of the toy model",
          "decay rate a, the term -a u of d_t u = -a u + D lap u", required=True),
    Param("D", "diffusion coefficient D of the toy model",
          "diffusion coefficient D > 0, the term D lap u", default=1.0, exclusive_minimum=0.0),
)  # fmt: skip


@dataclass(frozen=True)
class ToyParams:
    """Decay rate ``a`` and diffusion ``D`` > 0 (:data:`TOY_PARAMS`)."""

    a: float
    D: float = TOY_PARAMS[1].default  # type: ignore[assignment]

    def __post_init__(self) -> None:
        check_fields(self, TOY_PARAMS)


class ToyDecay(Model):
    """Diffusion with decay, state X = (u,)."""

    name = "toy"
    params_class = ToyParams
    components = ("psi_re",)
    exact_flow = True
    parameters = TOY_PARAMS

    def linear_blocks(self, k2: np.ndarray) -> list[Block]:
        """Symbol −a − D k² (K, 1, 1)."""
        return [((0,), (-self.params.a - self.params.D * k2)[:, None, None])]

    def nonlinear(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """N = 0."""
        out[...] = 0.0
        return out

    def nonlinear_flow(self, X: np.ndarray, h: float) -> None:
        """N = 0: nothing moves."""
