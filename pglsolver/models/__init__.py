"""One module per equation; :func:`build_model` picks the class for a :class:`RunSpec`."""

from __future__ import annotations

from pglsolver.domain import Grid
from pglsolver.models.base import Model
from pglsolver.models.density import DensityModel
from pglsolver.models.pgle import PGLE
from pglsolver.models.swift_hohenberg import SwiftHohenberg

MODELS: dict[str, type[Model]] = {"pgle": PGLE, "sh": SwiftHohenberg, "density": DensityModel}


def build_model(
    name: str, params: object, grid: Grid, threads: int = 1, planner: str = "estimate"
) -> Model:
    """Instantiate the model registered under ``name``."""
    return MODELS[name](params, grid, threads=threads, planner=planner)


__all__ = ["MODELS", "PGLE", "DensityModel", "Model", "SwiftHohenberg", "build_model"]
