"""The Swift–Hohenberg equation (sh1), the limit of eq1 near s = 1."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pglsolver.numerics.models.base import Block, Model
from pglsolver.numerics.models.parameters import Param, check_fields

SH_PARAMS: tuple[Param, ...] = (
    Param("delta", "coefficient delta of the Swift-Hohenberg equation (sh1)",
          "coefficient delta of the Swift-Hohenberg equation d_t A = A - A^3 - delta lap A - "
          "lap^2 A", label="sh1", required=True),
)  # fmt: skip


@dataclass(frozen=True)
class SHParams:
    """Coefficient δ of the Swift–Hohenberg equation (sh1), declared in :data:`SH_PARAMS`."""

    delta: float

    def __post_init__(self) -> None:
        check_fields(self, SH_PARAMS)


class SwiftHohenberg(Model):
    r"""Real Swift–Hohenberg equation (sh1), state X = (A,):

    .. math:: \partial_t A = A - A^3 - \delta\nabla^2 A - \nabla^4 A

    Linear symbol 1 + δk² − k⁴; the nonlinear flow ∂tA = −A³ is solved exactly.
    """

    name = "sh"
    params_class = SHParams
    components = ("psi_re",)
    exact_flow = True
    parameters = SH_PARAMS
    studied = False

    @classmethod
    def flat_frame(cls, params: SHParams) -> tuple[float, float]:
        """The uniform states A = ±1 of sh1: R = 1, θ = 0."""
        return 1.0, 0.0

    @classmethod
    def most_unstable_k(cls, params: SHParams, kmax: float = 4.0) -> float:
        """k² = δ/2, the maximum of −2 + δk² − k⁴ (sh1 about A = ±1)."""
        return math.sqrt(max(params.delta, 1e-12) / 2)

    def linear_blocks(self, k2: np.ndarray) -> list[Block]:
        """Symbol 1 + δ k² − k⁴ (K, 1, 1)."""
        return [((0,), (1 + self.params.delta * k2 - k2**2)[:, None, None])]

    def nonlinear(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """N = −A³."""
        if self.kern is not None:
            self.kern.sh_n(X, out)
            return out
        np.multiply(-X[0] * X[0], X[0], out=out[0])
        return out

    def nonlinear_flow(self, X: np.ndarray, h: float) -> None:
        """Exact: A(h) = A / sqrt(1 + 2h A²)."""
        if self.kern is not None:
            self.kern.sh_flow(X, self.dtype.type(2 * h), self.dtype.type(1))
            return
        X[0] /= np.sqrt(1 + 2 * h * X[0] ** 2)
