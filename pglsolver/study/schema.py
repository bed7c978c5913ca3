"""The JSON Schema of a study config and its validation with defaults filled in.

:func:`schema` is the shipped ``pglsolver/data/config.schema.yaml`` with the registries' names
injected (steppers, models, init kinds); :func:`validate_schema` runs
``snakemake.utils.validate`` with it and turns a ``jsonschema`` error into a
:class:`~pglsolver.errors.ParameterError` naming the key path and the value.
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

from pglsolver.errors import ParameterError
from pglsolver.io import write_text_atomic
from pglsolver.numerics._fft import PRECISIONS
from pglsolver.numerics.kernels import KERNELS
from pglsolver.numerics.models import MODELS, is_eq1
from pglsolver.numerics.params import INIT_KINDS, InitSpec, Numerics
from pglsolver.numerics.steppers import DEFAULT_STEPPER, SCHEMES

#: The models a study can run -> their keys under ``model:`` (a view of the registry: each
#: model's :attr:`~pglsolver.numerics.models.base.Model.config_schema`; ``sh`` has none, so a
#: study does not run it).
MODEL_KEYS: dict[str, tuple[str, ...]] = {
    m.name: tuple(m.config_schema) for m in MODELS.values() if m.config_schema is not None
}
#: Model parameters a study may vary as grid axes, per model (a view of the registry: each
#: model's :attr:`~pglsolver.numerics.models.base.Model.grid_axes`): keys of its ``model:``
#: section and derived ones (:data:`pglsolver.study.points.DERIVED_AXES`).
MODEL_AXES: dict[str, tuple[str, ...]] = {
    m.name: m.grid_axes for m in MODELS.values() if m.grid_axes
}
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


#: Descriptions of the model axes that are no key of ``model:`` (derived axes: each model's
#: :attr:`~pglsolver.numerics.models.base.Model.axis_descriptions`).
_DERIVED_AXIS_TEXT = {a: t for m in MODELS.values() for a, t in m.axis_descriptions.items()}
_BOUNDS = ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum")


def _model_axis_schema(name: str, key: Mapping[str, Any] | None) -> dict[str, Any]:
    """The grid axis of model parameter ``name``: a list or a range of numbers within the bounds
    of its ``model:`` key ``key`` (None: a derived axis, any number)."""
    bounds = {k: v for k, v in (key or {}).items() if k in _BOUNDS}
    models = ", ".join(m for m, axes in MODEL_AXES.items() if name in axes)
    text = _DERIVED_AXIS_TEXT.get(name) or f"{(key or {}).get('description', name)}"
    return {
        "description": f"Grid axis of a model parameter (model {models} only): {text}.",
        "oneOf": [
            {"type": "array", "items": {"type": "number", **bounds}, "minItems": 1},
            {"allOf": [{"$ref": "#/$defs/range"},
                       {"properties": {"start": bounds, "stop": bounds}}]},
        ],
    }  # fmt: skip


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
    """The study schema with the registries' names injected: ``numerics.stepper`` takes the
    schemes of :data:`~pglsolver.numerics.steppers.SCHEMES` (default ``DEFAULT_STEPPER``),
    ``model.name`` those of ``MODELS`` with keys in :data:`MODEL_KEYS` (each key's schema the
    model's ``config_schema``), the init
    kinds those of :data:`~pglsolver.numerics.params.INIT_KINDS`, a grid axis per model
    parameter of the models' ``grid_axes``; the run defaults of
    :data:`RUN_DEFAULTS` and ``grid.init``/``grid.seed`` ([InitSpec.kind], [InitSpec.seed])
    from the dataclasses, so a study point and a lone ``pgl run`` share them."""
    sch = yaml.safe_load(SCHEMA_PATH.read_text())
    props = sch["properties"]
    for section, (cls, keys) in RUN_DEFAULTS.items():
        for key, name in keys.items():
            props[section]["properties"][key]["default"] = run_default(cls, name)
    props["grid"]["properties"]["init"]["default"] = [run_default(InitSpec, "kind")]
    props["grid"]["properties"]["seed"]["default"] = [run_default(InitSpec, "seed")]
    props["numerics"]["properties"]["stepper"].update(enum=list(SCHEMES), default=DEFAULT_STEPPER)
    for key, names in (("precision", list(PRECISIONS)), ("kernels", list(KERNELS))):
        props["numerics"]["properties"][key].update(enum=names, default=run_default(Numerics, key))
    sch["$defs"]["point"]["properties"]["init"]["enum"] = list(INIT_KINDS)
    props["grid"]["properties"]["init"]["items"]["enum"] = list(INIT_KINDS)
    props["hysteresis"]["properties"]["down_start"]["enum"] = ["continue", *INIT_KINDS]
    props["model"]["properties"]["name"]["enum"] = [m for m in MODELS if m in MODEL_KEYS]
    model_keys = props["model"]["properties"]
    for m in MODELS.values():
        for key, key_schema in (m.config_schema or {}).items():
            if model_keys.setdefault(key, copy.deepcopy(dict(key_schema))) != key_schema:
                raise ValueError(f"model {m.name}: key model.{key} differs from another model's")
    for name in dict.fromkeys(a for axes in MODEL_AXES.values() for a in axes):
        props["grid"]["properties"][name] = _model_axis_schema(name, model_keys.get(name))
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
    import math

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
            if isinstance(v, float) and not math.isfinite(v):
                raise ParameterError(f"{where}points[{i}].{key}", v, "must be a finite number")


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
    """The settings of a validated config that differ from the schema's defaults (nested
    sections kept only where something in them differs). A key added to the schema later,
    with a default, leaves this unchanged for every existing config."""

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

    return strip(cfg, schema())
