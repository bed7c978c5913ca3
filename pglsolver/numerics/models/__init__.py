"""One module per equation, each with its coefficients class; :data:`MODELS` registers them.

:data:`MODELS` is the one list of model names: :class:`~pglsolver.numerics.params.RunSpec`,
the CLI, the initial states, the run file, the study's schema and grid and the figures read a
model's facts from its class (:class:`~pglsolver.numerics.models.base.Model`: components, file
fields, flat states, its parameters each declared once (:mod:`.parameters`: the config keys,
grid axes, ``pgl run`` flags and cube attributes are built from them), whether eq1's theory
applies, its onset). A new model is one module and one entry of :data:`MODELS`.
"""

from __future__ import annotations

from pglsolver.numerics.grid import Grid
from pglsolver.numerics.models.base import DEFAULT_SETUP, FieldSetup, Model
from pglsolver.numerics.models.density import DensityModel, DensityParams
from pglsolver.numerics.models.pgle import PGLE, W_NORMS, PGLEParams
from pglsolver.numerics.models.swift_hohenberg import SHParams, SwiftHohenberg

#: the model of a run (and of a file) that names none
DEFAULT_MODEL = "pgle"

#: name -> model class (which carries ``params_class`` and ``components``)
MODELS: dict[str, type[Model]] = {m.name: m for m in (PGLE, SwiftHohenberg, DensityModel)}

#: the coefficients of any registered model
ModelParams = PGLEParams | SHParams | DensityParams


def model_class(name: str | None) -> type[Model] | None:
    """The registered class of model ``name`` (None: ``pgle``, a file that names no model);
    None for a name that is not registered."""
    return MODELS.get(DEFAULT_MODEL if name is None else name)


def is_eq1(name: str | None) -> bool:
    """Whether eq1's theory applies to runs of model ``name`` (:attr:`Model.eq1`; None: pgle,
    a file that names no model; an unknown name: False)."""
    cls = model_class(name)
    return bool(cls is not None and cls.eq1)


def build_model(name: str, params: object, grid: Grid, setup: FieldSetup = DEFAULT_SETUP) -> Model:
    """Instantiate the model registered under ``name`` with its fields held as ``setup`` says
    (threads, planner, precision, kernels: :class:`FieldSetup`)."""
    return MODELS[name](params, grid, setup)


__all__ = [
    "DEFAULT_MODEL",
    "DEFAULT_SETUP",
    "MODELS",
    "PGLE",
    "W_NORMS",
    "DensityModel",
    "DensityParams",
    "FieldSetup",
    "Model",
    "ModelParams",
    "PGLEParams",
    "SHParams",
    "SwiftHohenberg",
    "build_model",
    "is_eq1",
    "model_class",
]
