"""The JSON Schema of a study config and its validation with defaults filled in.

:func:`schema` is the shipped ``pglsolver/data/config.schema.yaml`` (the sections that are no
model's: study, mesh, numerics, ...) completed from the registries: the steppers, models and
init kinds by name, each studied model's ``model:`` keys and grid axes from its parameters'
declarations (:attr:`~pglsolver.numerics.models.base.Model.parameters`: bounds, defaults,
descriptions), and per model the defaults of its grid (``if model.name is M then grid.<axis>
defaults to [default]``, an ``allOf`` that ``snakemake.utils.validate`` fills like any default).
:func:`validate_schema` runs ``snakemake.utils.validate`` with it and turns a ``jsonschema``
error into a :class:`~pglsolver.errors.ParameterError` naming the key path and the value.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import hashlib
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

from pglsolver.errors import ParameterError, finite_number
from pglsolver.io import write_text_atomic
from pglsolver.numerics._fft import PRECISIONS
from pglsolver.numerics.kernels import KERNELS
from pglsolver.numerics.models import DEFAULT_MODEL, MODELS, is_eq1
from pglsolver.numerics.models.parameters import AXIS, Param
from pglsolver.numerics.params import INIT_KINDS, InitSpec, Numerics
from pglsolver.numerics.steppers import DEFAULT_STEPPER, SCHEMES
from pglsolver.study.axes import (
    ALL_AXES,
    AXES,
    LAST_AXES,
    STUDY_AXES,
    STUDY_MODELS,
    axis_owners,
    axis_param,
)

#: The models a study can run -> their keys under ``model:`` (a view of the registry: each
#: model's :meth:`~pglsolver.numerics.models.base.Model.config_keys`; ``sh`` is not studied).
MODEL_KEYS: dict[str, tuple[str, ...]] = {n: m.config_keys() for n, m in STUDY_MODELS.items()}
#: The models whose phase diagram gets the theory lines 1–7 of eq1 (Fig. phase,
#: :func:`pglsolver.theory.phase_lines`; :attr:`~pglsolver.numerics.models.base.Model.eq1`); a
#: study of another model gets no theory files, and its figures draw that model's own theory
#: (density: :mod:`pglsolver.theory.density`).
EQ1_LINE_MODELS: tuple[str, ...] = tuple(m.name for m in MODELS.values() if m.eq1)


def has_eq1_lines(model: str | None) -> bool:
    """Whether lines 1–7 of eq1 belong on the phase diagram of a ``model`` study (None: pgle,
    a cube that names no model): :func:`pglsolver.numerics.models.is_eq1`."""
    return is_eq1(model or None)


#: Schema keys whose default is the run default of :mod:`pglsolver.numerics.params` (the one
#: registry, shared with ``pgl run``): section -> (dataclass, {schema key: dataclass field}).
RUN_DEFAULTS: dict[str, tuple[type, dict[str, str]]] = {
    "numerics": (
        Numerics,
        {k: k for k in ("steady_tol", "steady_window", "diag_every", "max_amplitude")},
    ),
    "convergence": (Numerics, {k: k for k in ("label_window", "label_window_factor", "label_tol")}),
    "initial": (InitSpec, {k: k for k in ("noise", "sign", "radius", "hex_k")}),
}


def _axis_schema(p: Param) -> dict[str, Any]:
    """The grid axis of parameter ``p``: a list or a range of numbers within its bounds."""
    bounds = p.bounds()
    models = ", ".join(axis_owners(p.name))
    if p.name in STUDY_AXES:
        what = "Grid axis"
    elif p.role == AXIS:
        what = f"Grid axis of every study of model {models}"
    else:
        what = f"Grid axis of a model parameter (model {models} only; else model.{p.name})"
    if p.sets is not None:
        what = f"Grid axis (model {models} only) that sets {p.sets}"
    return {
        "description": f"{what}: {p.text}.",
        "oneOf": [
            {"type": "array", "items": {"type": "number", **bounds}, "minItems": 1},
            {"allOf": [{"$ref": "#/$defs/range"},
                       {"properties": {"start": bounds, "stop": bounds}}]},
        ],
    }  # fmt: skip


def grid_defaults(model: str) -> dict[str, list[Any]]:
    """The grid of a ``model`` study where it names no value: each of its
    :data:`~pglsolver.numerics.models.parameters.AXIS` parameters at ``[default]`` (those
    without one must be given), then ``init`` and ``seed`` (the run defaults)."""
    out = {p.name: [p.default] for p in MODELS[model].parameters
           if p.role == AXIS and p.default is not None}  # fmt: skip
    out["init"] = [run_default(InitSpec, "kind")]
    out["seed"] = [run_default(InitSpec, "seed")]
    return out


def _model_grid_defaults() -> list[dict[str, Any]]:
    """``allOf`` entries: if ``model.name`` is M, the grid's defaults are M's."""
    return [
        {"if": {"properties": {"model": {"properties": {"name": {"const": name}}}}},
         "then": {"properties": {"grid": {"properties": {
             a: {"default": v} for a, v in grid_defaults(name).items()}}}}}
        for name in STUDY_MODELS
    ]  # fmt: skip


def run_default(cls: type, name: str) -> Any:
    """The default of dataclass field ``name`` of ``cls`` (a run default)."""
    return {f.name: f.default for f in dataclasses.fields(cls)}[name]


#: The JSON Schema of a study config (YAML), shipped with the workflow.
# In the package (not workflow/schemas/): the CLI and an installed wheel validate with it too.
SCHEMA_PATH = Path(__file__).resolve().parents[1] / "data" / "config.schema.yaml"


def _key_path(parts: Any) -> str:
    return ".".join(str(p) for p in parts) or "<top level>"


def _schema_error(err: Any) -> ParameterError:
    """Turn a jsonschema ValidationError into a ParameterError naming key path and value."""
    from jsonschema.exceptions import best_match

    while err.validator in ("oneOf", "anyOf", "allOf") and err.context:
        # descend into the branch that came closest, so the message names the real problem
        # a branch whose type does not even match the value says nothing useful
        useful = [e for e in err.context if not (e.validator == "type" and not e.relative_path)]
        deeper = best_match(useful or err.context)
        if deeper is None:
            break
        err = deeper
    parts = list(err.absolute_path)
    if err.validator == "additionalProperties" and isinstance(err.instance, Mapping):
        allowed = set(err.schema.get("properties", {}))
        extra = sorted(k for k in err.instance if k not in allowed)
        if extra:
            key = extra[0]
            return ParameterError(
                _key_path([*parts, key]),
                err.instance[key],
                f"unknown key; allowed here: {', '.join(sorted(allowed))}",
            )
    if err.validator == "required":
        missing = [k for k in err.validator_value if k not in err.instance]
        return ParameterError(_key_path([*parts, missing[0]]), None, "is required")
    reason = err.message
    value_repr = repr(err.instance)
    if reason.startswith(value_repr):
        reason = reason[len(value_repr) :].strip()
    return ParameterError(_key_path(parts), err.instance, reason)


@functools.cache
def schema() -> dict[str, Any]:
    """The study schema: the shipped file completed from the registries.

    ``numerics.stepper`` takes the schemes of :data:`~pglsolver.numerics.steppers.SCHEMES`
    (default ``DEFAULT_STEPPER``), ``model.name`` the studied models, ``model:`` the keys of
    each (:data:`MODEL_KEYS`, from its parameters' declarations), the grid an axis per
    parameter that a study may vary (and ``epsilon``, :data:`~pglsolver.study.axes.STUDY_AXES`),
    the defaults of a model's grid by model (:func:`grid_defaults`), a fragment's ``point`` the
    default model's axes, the init kinds those of
    :data:`~pglsolver.numerics.params.INIT_KINDS`; the run defaults of :data:`RUN_DEFAULTS`
    from the dataclasses, so a study point and a lone ``pgl run`` share them."""
    sch = yaml.safe_load(SCHEMA_PATH.read_text())
    props = sch["properties"]
    for section, (cls, keys) in RUN_DEFAULTS.items():
        for key, name in keys.items():
            props[section]["properties"][key]["default"] = run_default(cls, name)
    props["numerics"]["properties"]["stepper"].update(enum=list(SCHEMES), default=DEFAULT_STEPPER)
    for key, names in (("precision", list(PRECISIONS)), ("kernels", list(KERNELS))):
        props["numerics"]["properties"][key].update(enum=names, default=run_default(Numerics, key))
    point = sch["$defs"]["point"]
    point["properties"] = {
        **{a: axis_param(a).value_schema() for a in AXES if a not in LAST_AXES},
        **point["properties"],
    }
    point["required"] = list(AXES)
    point["properties"]["init"]["enum"] = list(INIT_KINDS)
    grid = props["grid"]["properties"]
    grid["init"]["items"]["enum"] = list(INIT_KINDS)
    fixed = {a: grid.pop(a) for a in LAST_AXES}  # the shipped init, seed: after the axes
    for a in ALL_AXES:
        if a in fixed:
            grid[a] = fixed[a]
            continue
        p = axis_param(a)
        for name in axis_owners(a):  # every model with this axis declares it alike
            if _axis_schema(axis_param(a, name)) != _axis_schema(p):
                raise ValueError(f"model {name}: grid axis {a} differs from another model's")
        grid[a] = _axis_schema(p)
    props["hysteresis"]["properties"]["axis"]["enum"] = list(dict.fromkeys(
        p.name for m in STUDY_MODELS.values() for p in m.parameters
        if p.role == AXIS and p.kind is float))  # fmt: skip
    props["hysteresis"]["properties"]["down_start"]["enum"] = ["continue", *INIT_KINDS]
    props["model"]["properties"]["name"]["enum"] = list(STUDY_MODELS)
    model_keys = props["model"]["properties"]
    for m in STUDY_MODELS.values():
        for key in m.config_keys():
            p = m.param(key)
            key_schema = {**p.value_schema(), "default": p.default, "description": p.text}
            if model_keys.setdefault(key, key_schema) != key_schema:
                raise ValueError(f"model {m.name}: key model.{key} differs from another model's")
    sch["allOf"] = _model_grid_defaults()
    return sch


class _PlainDumper(yaml.SafeDumper):
    def ignore_aliases(self, data: Any) -> bool:  # every default its own object, no &anchors
        return True


@functools.cache
def _schema_file() -> str:
    """:func:`schema` as a file (``snakemake.utils.validate`` takes a path), named by its
    content's hash in the temporary directory, so one file serves every process. YAML, as the
    shipped schema: Snakemake reads a JSON schema with OrderedDicts, which would then stand in
    the validated config as its defaults."""
    text = yaml.dump(schema(), Dumper=_PlainDumper, sort_keys=False, allow_unicode=True)
    digest = hashlib.sha1(text.encode()).hexdigest()[:16]
    path = Path(tempfile.gettempdir()) / f"pglsolver-config-schema-{digest}.yaml"
    if not path.is_file():
        write_text_atomic(text, path)
    return str(path)


def validate_points(points: Any, where: str) -> None:
    """Check a list of points (a ``pgl refine`` fragment, ``points:``) against the schema's
    ``point``, as a config is checked: every axis present, the right types and ranges (γ ≥ 0,
    seed a non-negative integer, init a known kind) and finite numbers. Raises
    :class:`ParameterError` naming ``where``, the point and the key (``points[3].gamma``)."""
    import jsonschema

    sch = schema()
    validator = jsonschema.Draft202012Validator({"$defs": sch["$defs"], "$ref": "#/$defs/point"})
    for i, p in enumerate(points):
        errors = sorted(validator.iter_errors(p), key=lambda e: list(e.absolute_path))
        if errors:
            err = _schema_error(errors[0])
            raise ParameterError(f"{where}points[{i}].{err.field}".replace(".<top level>", ""),
                                 err.value, err.reason)  # fmt: skip
        for key, v in p.items():
            if isinstance(v, float):
                finite_number(f"{where}points[{i}].{key}", v)


def validate_schema(cfg: dict[str, Any]) -> dict[str, Any]:
    """snakemake.utils.validate with defaults filled in; errors re-raised with the key path."""
    import jsonschema
    from snakemake.exceptions import WorkflowError
    from snakemake.utils import validate

    try:
        validate(cfg, _schema_file(), set_default=True)
    except WorkflowError as exc:
        cause = exc.__cause__ or exc.__context__
        if isinstance(cause, jsonschema.exceptions.ValidationError):
            raise _schema_error(cause) from None
        raise
    return cfg


def non_default(cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The settings of a validated config that differ from the schema's defaults (its
    model's grid defaults among them; nested sections kept only where something in them
    differs). A key added to the schema later, with a default, leaves this unchanged for every
    existing config."""

    def strip(value: Any, node: Mapping[str, Any]) -> Any:
        props = node.get("properties")
        if not isinstance(value, Mapping) or not props:
            return value
        out = {}
        for key, v in value.items():
            sub = props.get(key, {})
            if "default" in sub and v == sub["default"]:
                continue
            v = strip(v, sub)
            if isinstance(v, Mapping) and not v and key in props:
                continue
            out[key] = v
        return out

    sch = copy.deepcopy(schema())
    model = (cfg.get("model") or {}).get("name", DEFAULT_MODEL)
    grid = sch["properties"]["grid"]["properties"]
    for key, default in (grid_defaults(model) if model in STUDY_MODELS else {}).items():
        grid[key]["default"] = default
    return strip(cfg, sch)
