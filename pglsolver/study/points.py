"""Grid points of a study: their axes, point tables, ``name~value`` paths and point-list files.

A point is one value per axis of its study (:mod:`pglsolver.study.axes`: the model's own axes,
e.g. omega, gamma, b, q, Phi for pgle, and init, seed; plus ``sweep`` in a hysteresis study).
A study may also vary further parameters of its model (:data:`MODEL_AXES`, e.g. the density
model's coupling ``K``) and give γ as ``epsilon``, its relative distance above the onset
(:data:`ONSET_AXIS`): :func:`grid_axes` names a study's axes, :func:`check_grid_axes` refuses
those its model does not have, and :func:`run_values` turns a point into its run parameters
(K -> ζ, ε -> γ). A point table is a DataFrame with the axes as columns and the dtypes of
:func:`typed`; the study's grid (:func:`pglsolver.study.config.grid`), the ``points:`` list of
a config and the fragments of ``pgl refine`` are point tables. A point's directory
``omega~0.25/gamma~1.2/.../seed~1`` is :class:`snakemake.utils.Paramspace`'s instance pattern:
:func:`paramspace` builds the one the workflow uses, and :func:`point_paths` /
:func:`parse_point_path` go through it, so paths and points convert one way only. A fragment
is an explicit point list (YAML) of the axes :data:`AXES`::

    points:
    - {omega: 0.75, gamma: 2.0, b: 4.0, q: 0.0, Phi: 0.0, init: noise, seed: 1}
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml
from snakemake.utils import Paramspace

from pglsolver.errors import ParameterError
from pglsolver.io import read_yaml_mapping, write_text_atomic
from pglsolver.numerics.models import MODELS
from pglsolver.study.axes import ALL_AXES as ALL_AXES
from pglsolver.study.axes import AXES as AXES
from pglsolver.study.axes import DERIVED_AXES as DERIVED_AXES
from pglsolver.study.axes import FLOAT_AXES as FLOAT_AXES
from pglsolver.study.axes import MODEL_AXES as MODEL_AXES
from pglsolver.study.axes import ONSET_AXIS as ONSET_AXIS
from pglsolver.study.axes import ONSET_MODELS as ONSET_MODELS
from pglsolver.study.axes import STUDY_MODELS, axis_owners, axis_param, base_axes, model_axes
from pglsolver.study.axes import SWEEP as SWEEP
from pglsolver.study.axes import SWEEPS as SWEEPS
from pglsolver.study.schema import validate_points

#: Significant digits kept by :func:`canonical` (relative to the largest value of an axis).
CANONICAL_DIGITS = 10

_KINDS = {float: "float64", int: "int64", str: "object"}
_DTYPES = {a: _KINDS[axis_param(a).kind] for a in ALL_AXES}


def point_axes(columns: Iterable[str]) -> tuple[str, ...]:
    """The axes among these keys of a point (or table), in :data:`ALL_AXES` order: ``sweep``
    first when present."""
    cols = set(columns)
    axes = tuple(a for a in ALL_AXES if a in cols)
    return (SWEEP, *axes) if SWEEP in cols else axes


def grid_axes(config: Mapping[str, Any]) -> tuple[str, ...]:
    """The axes of a validated study config's grid, in :data:`ALL_AXES` order (no ``sweep``)."""
    return tuple(a for a in ALL_AXES if a in config["grid"])


def _spec_values(spec: Any) -> list[float]:
    """The numbers of an axis as written (a list, or a ``{start, stop, num}`` range)."""
    if isinstance(spec, Mapping):
        return [float(v) for v in np.linspace(spec["start"], spec["stop"], spec["num"])]
    return [float(v) for v in spec]


def check_grid_axes(config: Mapping[str, Any]) -> None:
    """The grid's axes must be its model's (:func:`~pglsolver.study.axes.model_axes`).

    Each axis of the model without a default is given (``gamma`` or ``epsilon``); not both
    ``gamma`` and ``epsilon``; no axis of another model; an axis the model's equation does not
    take (the density model's q, Phi) only at its default; not both a derived axis and the
    parameter it sets (``K`` and ``zeta``); no extra points (``points``, ``point_files``: their
    fragments hold :data:`AXES`) in a study with other axes; ``hysteresis.axis`` an axis of
    the grid. Raises :class:`~pglsolver.errors.ParameterError` naming the key and its value.
    """
    g, model = config["grid"], config["model"]["name"]
    cls = MODELS[model]
    onset_sets = DERIVED_AXES[ONSET_AXIS]
    for name in base_axes(model):
        p = axis_param(name, model)
        if name in g or p.default is not None or (name == onset_sets and ONSET_AXIS in g):
            continue
        hint = f" (or grid.{ONSET_AXIS}, γ/γ_c − 1 above the onset)" if name == onset_sets else ""
        raise ParameterError(f"grid.{name}", None, f"is required{hint}")
    if onset_sets in g and ONSET_AXIS in g:
        raise ParameterError(
            f"grid.{ONSET_AXIS}", g[ONSET_AXIS],
            f"gives {onset_sets} too: set grid.{onset_sets} or grid.{ONSET_AXIS}",
        )  # fmt: skip
    if ONSET_AXIS in g and model not in ONSET_MODELS:
        raise ParameterError(
            f"grid.{ONSET_AXIS}",
            g[ONSET_AXIS],
            f"needs the onset of the model, known for model {', '.join(ONSET_MODELS)} only "
            f"(model.name is {model}); give grid.{onset_sets}",
        )
    mine = model_axes(model)
    for name in grid_axes(config):
        if name not in mine:
            own = ", ".join(MODEL_AXES.get(model, ())) or "none"
            raise ParameterError(
                f"grid.{name}",
                g[name],
                f"is a parameter of model {', '.join(axis_owners(name))}, not of model "
                f"{model} (model.name); the model axes of {model}: {own}",
            )
    for p in cls.parameters:
        if not p.runs and p.name in g and any(v != p.default for v in _spec_values(g[p.name])):
            raise ParameterError(
                f"grid.{p.name}", g[p.name],
                f"model {model} does not take {p.name}: its studies hold {p.name} = "
                f"{p.default:g} on their point paths",
            )  # fmt: skip
    for axis, target in cls.derived_axes().items():
        if axis in g and target in g:
            raise ParameterError(
                f"grid.{axis}", g[axis],
                f"sets {target} ({axis_param(axis, model).long_name}): drop grid.{target}",
            )  # fmt: skip
    extra = set(grid_axes(config)) - set(AXES)
    for key in ("points", "point_files"):
        if extra and config.get(key):
            raise ParameterError(
                key,
                f"{len(config[key])} entries",
                f"extra points hold the axes {', '.join(AXES)}; this grid has "
                f"{', '.join(sorted(extra))}",
            )
    hyst = config.get("hysteresis", {})
    if hyst.get("enabled") and hyst["axis"] not in grid_axes(config):
        raise ParameterError(
            "hysteresis.axis",
            hyst["axis"],
            f"is not an axis of the grid ({', '.join(grid_axes(config))})",
        )


def run_values(config: Mapping[str, Any], point: Mapping[str, Any]) -> dict[str, Any]:
    """The run parameters a point's axes set (:data:`ALL_AXES` keys of ``point``).

    Each axis as itself, except the derived ones (:data:`DERIVED_AXES`): ``K`` sets
    ζ = Kβ/ρ0 (eq0b, K = ζρ0/β: :func:`pglsolver.theory.density.zeta_at`) and ``epsilon``
    sets γ = (1 + ε) γ_c(ω, b, ρ0) (eq0a: :func:`pglsolver.theory.density.forcing_at`), with
    β, ρ0 the point's own where they are axes, else the config's ``model:`` values.
    """
    d = {a: plain(point[a]) for a in ALL_AXES if a in point and a not in DERIVED_AXES}
    derived = [a for a in DERIVED_AXES if a in point]
    if not derived:
        return d
    from pglsolver.theory._common import TheoryError

    model = MODELS[config["model"]["name"]]
    par = {**config["model"], **d}
    for axis in derived:
        value = float(point[axis])
        try:
            if axis == ONSET_AXIS:
                d["gamma"] = model.onset_gamma(value, float(d["omega"]), float(d["b"]), par)
            else:
                d[DERIVED_AXES[axis]] = model.derived_value(axis, value, par)
        except TheoryError as exc:
            shown = value if axis == ONSET_AXIS else plain(point[axis])
            raise ParameterError(f"grid.{axis}", shown, str(exc)) from None
    return d


def typed(df: pd.DataFrame) -> pd.DataFrame:
    """A point table with the canonical dtypes: float axes float64, init object, seed int64."""
    return df.astype({k: v for k, v in _DTYPES.items() if k in df.columns})


def plain(v: Any) -> Any:
    """A numpy scalar as the Python value (YAML, JSON and netCDF attributes take those)."""
    return v.item() if isinstance(v, np.generic) else v


def point_table(points: Iterable[Mapping[str, Any]]) -> pd.DataFrame:
    """A typed point table (columns :data:`AXES`) of mappings holding at least those keys."""
    return typed(pd.DataFrame([{a: p[a] for a in AXES} for p in points], columns=list(AXES)))


def canonical(values: Any, digits: int = CANONICAL_DIGITS) -> np.ndarray:
    """Round an axis to ``digits`` significant digits of its largest magnitude; -0.0 -> 0.0.

    So ``linspace`` noise such as ``0.30000000000000004`` or ``1e-17`` never becomes a path.
    """
    v = np.asarray(values, dtype=float)
    scale = float(np.max(np.abs(v))) if v.size else 0.0
    if scale == 0.0:
        return np.zeros_like(v)
    decimals = digits - 1 - math.floor(math.log10(scale))
    return np.round(v, decimals) + 0.0


def round_like(values: Any, axis: Any) -> np.ndarray:
    """``values`` rounded as :func:`canonical` rounds the ``axis`` they join (the decimals of
    the largest magnitude of both), so a new point on an axis gets the axis's paths."""
    axis = np.asarray(axis, dtype=float)
    return canonical(np.concatenate([axis, np.asarray(values, dtype=float)]))[axis.size :]


def paramspace(points: pd.DataFrame) -> Paramspace:
    """The Paramspace of a point table: one directory level ``name~value`` per axis."""
    return Paramspace(typed(points[list(point_axes(points.columns))]), filename_params=None)


def point_paths(points: pd.DataFrame) -> list[str]:
    """``omega~1.2/gamma~2.0/.../seed~1`` for every row (``sweep~up/`` first in a hysteresis
    study): Paramspace's instance patterns, the paths of the workflow's wildcards."""
    return list(paramspace(points).instance_patterns)


def point_path(point: Mapping[str, Any]) -> str:
    """:func:`point_paths` of one point."""
    axes = point_axes(point.keys())
    return point_paths(pd.DataFrame([{a: point[a] for a in axes}]))[0]


def parse_point_path(path: str | os.PathLike) -> dict[str, Any]:
    """Inverse of :func:`point_path` (accepts a longer path holding the ``name~value`` parts):
    the parts must hold every axis of a study of some model (:func:`~.axes.base_axes`)."""
    found = {}
    for part in Path(path).parts:
        name, sep, value = part.partition("~")
        if sep and name in (SWEEP, *ALL_AXES):
            found[name] = value
    onset_sets = DERIVED_AXES[ONSET_AXIS]
    given = {*found, *([onset_sets] if ONSET_AXIS in found else [])}
    missing = min(([a for a in base_axes(m) if a not in given] for m in STUDY_MODELS), key=len)
    if missing:
        raise ParameterError("path", str(path), f"lacks the axes {', '.join(missing)}")
    empty = pd.DataFrame({a: pd.Series(dtype=_DTYPES.get(a, "object")) for a in point_axes(found)})
    point = paramspace(empty).instance(found)  # Paramspace's own str -> dtype conversion
    return {a: plain(point[a]) for a in point_axes(found)}


def read_fragment(path: str | os.PathLike) -> pd.DataFrame:
    """The points of a fragment as a point table (columns :data:`AXES`, as ``grid``), each
    point checked as a config's (:func:`pglsolver.study.schema.validate_points`)."""
    pts = read_yaml_mapping(path, "point_files").get("points")
    if not isinstance(pts, list):
        raise ParameterError("point_files", str(path), "needs a top-level list 'points'")
    for i, p in enumerate(pts):
        missing = [a for a in AXES if not isinstance(p, dict) or a not in p]
        if missing:
            reason = f"points[{i}] lacks {', '.join(missing)}"
            raise ParameterError("point_files", str(path), reason)
    validate_points(pts, f"point_files {path}: ")
    return point_table(pts)


def write_fragment(
    points: pd.DataFrame,
    path: str | os.PathLike,
    *,
    source: str = "",
    levels: int | None = None,
) -> Path:
    """Write the point-list fragment ``points: [{omega, gamma, b, q, Phi, init, seed}, ...]``.

    YAML, one flow mapping per point, keys in :data:`AXES` order; a comment header names the
    cube and levels of the ``pgl refine`` round. Written atomically.
    """
    recs = [
        {a: (str(r[a]) if a == "init" else int(r[a]) if a == "seed" else float(r[a])) for a in AXES}
        for r in points.to_dict("records")
    ]
    head = f"# pgl refine: {len(recs)} new points at pattern-class boundaries in (omega, gamma)"
    if source:
        head += f"\n# cube: {source}"
    if levels is not None:
        n_edge = 2**levels - 1
        head += (
            f"\n# levels: {levels} ({n_edge} point{'s' if n_edge > 1 else ''} per boundary edge)"
        )
    body = yaml.safe_dump(
        {"points": [{k: plain(v) for k, v in r.items()} for r in recs]},
        sort_keys=False,
        default_flow_style=None,
        width=1000,
    )
    return write_text_atomic(head + "\n" + body, path)


def extra_points(config: Mapping[str, Any]) -> pd.DataFrame:
    """The points of ``points:`` and of every ``point_files`` fragment (a point table)."""
    frames = [point_table(config["points"])] if config.get("points") else []
    frames += [read_fragment(path) for path in config.get("point_files", [])]
    return typed(pd.concat(frames, ignore_index=True)) if frames else point_table([])
