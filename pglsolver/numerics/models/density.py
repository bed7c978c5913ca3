"""The coupled order-parameter / density model (eq0a, eq0b)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from pglsolver.numerics.models.base import DEFAULT_SETUP, Block, FieldSetup, Model
from pglsolver.numerics.models.parameters import KEY, Param, check_fields
from pglsolver.numerics.models.pgle import (
    EQ1_PARAMS,
    FORCING_PARAMS,
    Eq1States,
    _fview,
    pgle_symbol,
)

#: The coupling to the layer thickness ρ (eq0b) and its derived axis K.
DENSITY_PARAMS: tuple[Param, ...] = (
    Param("zeta", "coupling zeta of psi and rho (eq0b)",
          "transport coefficient zeta of the layer thickness, d_t rho = zeta div(rho grad "
          "|psi|^2) + beta lap rho", label="eq0b", default=1.0, required=True, role=KEY),
    Param("beta", "diffusion beta of rho (eq0b)",
          "diffusion beta > 0 of the layer thickness rho", label="eq0b", default=1.0,
          required=True, exclusive_minimum=0.0, role=KEY),
    Param("rho0", "mean rho0 of the layer thickness rho (eq0b)",
          "mean thickness rho0 of the layer (the mean of rho)", label="eq0b", default=0.0,
          role=KEY),
    Param("K", "coupling K = zeta rho0/beta of the density model (eq0b)",
          "coupling K = zeta rho0/beta of the density model: sets zeta = K beta/rho0 per point "
          "(rolls for K < 1, squares for K > 1: pglsolver.theory.density)", label="eq0b",
          role=KEY, sets="zeta"),
)  # fmt: skip
#: Its parameters: eq1's, the thickness coupling; q and Phi are axes of its studies (on their
#: point paths, at 0) that its equation does not take.
DENSITY_MODEL_PARAMS: tuple[Param, ...] = (
    *EQ1_PARAMS,
    *(dataclasses.replace(p, runs=False) for p in FORCING_PARAMS),
    *DENSITY_PARAMS,
)
_P = {p.name: p for p in DENSITY_PARAMS}


@dataclass(frozen=True)
class DensityParams:
    """Coefficients of the coupled density model (eq0a, eq0b); ``rho0`` is the mean of ρ.
    Declared in :data:`DENSITY_MODEL_PARAMS`."""

    omega: float
    gamma: float
    b: float
    zeta: float
    beta: float
    rho0: float = _P["rho0"].default  # type: ignore[assignment]

    def __post_init__(self) -> None:
        check_fields(self, DENSITY_MODEL_PARAMS)


class DensityModel(Eq1States, Model):
    r"""PGLE coupled to the layer thickness ρ, state X = (Re ψ, Im ψ, ρ):

    .. math::
        \partial_t\psi &= \gamma\psi^* - (1 - i\omega)\psi + (1 + ib)\nabla^2\psi
                          - |\psi|^2\psi - \rho\psi \\
        \partial_t\rho &= \zeta\nabla\cdot(\rho\nabla|\psi|^2) + \beta\nabla^2\rho

    (eq0a, eq0b). The flux term is a divergence evaluated spectrally, so its k = 0 mode is
    exactly zero and ∫ρ is conserved to round-off by both steppers.
    """

    name = "density"
    params_class = DensityParams
    components = ("psi_re", "psi_im", "rho")
    file_fields = components
    parameters = DENSITY_MODEL_PARAMS
    has_onset = True
    own_theory = "density"

    @classmethod
    def uniform_values(cls, params: DensityParams) -> dict[str, float]:
        """ρ = ρ0."""
        return {"rho": params.rho0}

    @classmethod
    def derived_value(cls, axis: str, value: float, params: Mapping[str, float]) -> float:
        """``K``: ζ = Kβ/ρ0 (eq0b, :func:`pglsolver.theory.density.zeta_at`)."""
        if axis != "K":
            raise KeyError(axis)
        from pglsolver.theory.density import zeta_at

        return zeta_at(value, float(params["beta"]), float(params["rho0"]))

    @classmethod
    def onset_gamma(cls, eps: float, omega: float, b: float, params: Mapping[str, float]) -> float:
        """γ = (1 + ε) γ_c(ω, b, ρ0) (eq0a, :func:`pglsolver.theory.density.forcing_at`)."""
        from pglsolver.theory.density import forcing_at

        return float(forcing_at(eps, omega, b, float(params["rho0"])))

    def __init__(self, params: DensityParams, grid, setup: FieldSetup = DEFAULT_SETUP):
        super().__init__(params, grid, setup)
        self._dkx, self._dky = self.derivative_wavenumbers()
        if self.kern is not None:  # full planes for the compiled derivatives
            self._kxy = [np.ascontiguousarray(np.broadcast_to(k, grid.spectral_shape))
                         for k in (self._dkx, self._dky)]  # fmt: skip

    def linear_blocks(self, k2: np.ndarray) -> list[Block]:
        """The 2×2 PGLE block for ψ and −β k² for ρ."""
        M = pgle_symbol(self.params, k2)
        return [((0, 1), M), ((2,), (-self.params.beta * k2)[:, None, None])]

    def nonlinear(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """N = (−(|ψ|² + ρ)ψ, ζ ∇·(ρ ∇|ψ|²))."""
        if self.kern is not None:
            return self._nonlinear_compiled(X, out)
        a = X[0] ** 2 + X[1] ** 2
        damp = a + X[2]
        np.multiply(-damp, X[0], out=out[0])
        np.multiply(-damp, X[1], out=out[1])
        f1, f2 = self.fft(1), self.fft(2)
        f1.real[0] = a
        ah = f1.forward()[0]
        f2.spec[0] = 1j * self._dkx * ah
        f2.spec[1] = 1j * self._dky * ah
        flux = f2.backward()
        flux *= X[2] * (self.params.zeta * f2.scale)
        fh = f2.forward()
        f1.spec[0] = 1j * self._dkx * fh[0] + 1j * self._dky * fh[1]
        out[2] = f1.backward()[0] * f1.scale
        return out

    def _nonlinear_compiled(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """:meth:`nonlinear` with the compiled kernels (the same operations, fused)."""
        k, (kx, ky) = self.kern, self._kxy
        f1, f2 = self.fft(1), self.fft(2)
        k.density_local(X, out, f1.real[0])
        k.grad_spectra(_fview(f1.forward()), kx, ky, _fview(f2.spec))
        flux = f2.backward()
        k.scale_by_field(flux, X[2], self.dtype.type(self.params.zeta * f2.scale))
        k.divergence_spectrum(_fview(f2.forward()), kx, ky, _fview(f1.spec)[0])
        np.multiply(f1.backward()[0], f1.scale, out=out[2])
        return out
