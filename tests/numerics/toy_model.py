"""A toy model for tests/numerics/test_toy_registry.py: the whole of it is this file (and the one
registry line the test adds), as a new model of pglsolver would be.

.. math:: \\partial_t u = -a u + \\nabla^2 u

Linear, so each Fourier mode decays exactly as exp(−(a + k²) t).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from pglsolver.numerics.models.base import Block, Model
from pglsolver.numerics.validate import positive, set_field


@dataclass(frozen=True)
class ToyParams:
    """Decay rate ``a`` > 0."""

    a: float

    def __post_init__(self) -> None:
        set_field(self, "a", positive("a", self.a))


class ToyDecay(Model):
    """Diffusion with decay, state X = (u,)."""

    name = "toy"
    params_class = ToyParams
    components = ("psi_re",)
    exact_flow = True
    config_schema: ClassVar[Mapping[str, Mapping[str, Any]]] = {
        "a": {"type": "number", "exclusiveMinimum": 0, "default": 1.0,
              "description": "decay rate a (toy)"},
    }  # fmt: skip
    grid_axes = ("a",)

    def linear_blocks(self, k2: np.ndarray) -> list[Block]:
        """Symbol −a − k² (K, 1, 1)."""
        return [((0,), (-self.params.a - k2)[:, None, None])]

    def nonlinear(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """N = 0."""
        out[...] = 0.0
        return out

    def nonlinear_flow(self, X: np.ndarray, h: float) -> None:
        """N = 0: nothing moves."""
