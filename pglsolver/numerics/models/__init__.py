"""One module per equation, each with its coefficients class; :data:`MODELS` registers them.

:data:`MODELS` is the one list of model names: :class:`~pglsolver.numerics.params.RunSpec`,
the CLI and the initial states read names, coefficient classes and components from it.
"""

from __future__ import annotations

from pglsolver.numerics.grid import Grid
from pglsolver.numerics.models.base import Model
from pglsolver.numerics.models.density import DensityModel, DensityParams
from pglsolver.numerics.models.pgle import PGLE, W_NORMS, PGLEParams
from pglsolver.numerics.models.swift_hohenberg import SHParams, SwiftHohenberg

#: name -> model class (which carries ``params_class`` and ``components``)
MODELS: dict[str, type[Model]] = {m.name: m for m in (PGLE, SwiftHohenberg, DensityModel)}

#: the coefficients of any registered model
ModelParams = PGLEParams | SHParams | DensityParams


def build_model(
    name: str,
    params: object,
    grid: Grid,
    threads: int = 1,
    planner: str = "estimate",
    precision: str = "float64",
    kernels: str = "auto",
) -> Model:
    """Instantiate the model registered under ``name`` (``precision``: dtype of its fields;
    ``kernels``: :data:`pglsolver.numerics.kernels.KERNELS`)."""
    return MODELS[name](
        params, grid, threads=threads, planner=planner, precision=precision, kernels=kernels
    )


__all__ = [
    "MODELS",
    "PGLE",
    "W_NORMS",
    "DensityModel",
    "DensityParams",
    "Model",
    "ModelParams",
    "PGLEParams",
    "SHParams",
    "SwiftHohenberg",
    "build_model",
]
