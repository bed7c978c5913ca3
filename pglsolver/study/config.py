"""Study configuration: validation against the JSON Schema and expansion into grid points.

The workflow (``workflow/rules/common.smk``), the CLI and the tests call the same two functions:
:func:`load_config` (schema validation with defaults filled in, then cross-field checks) and
:func:`grid` (the Cartesian product of the axes, canonically rounded, as a point table whose
columns are the Paramspace columns, the wildcards and the cube's dimensions; points, their
paths and point-list files: :mod:`pglsolver.study.points`). :func:`run_params` is the solve of
one point, :func:`chain_previous` its predecessor in a hysteresis sweep.
"""

from __future__ import annotations

import copy
import itertools
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from pglsolver.errors import ParameterError, finite_number
from pglsolver.io import read_yaml_mapping
from pglsolver.numerics.models import MODELS, is_eq1
from pglsolver.numerics.models.base import Model
from pglsolver.numerics.params import MAX_SEED, RunSpec
from pglsolver.study.layout import StudyLayout
from pglsolver.study.limits import (
    MAX_GRID_POINTS,
    MAX_LINE7_POINTS,
    MAX_MESH_POINTS,
    MAX_SAMPLES,
    check_size,
    run_sizes,
)
from pglsolver.study.numerics_rule import box_scale, point_numerics, rule_enabled
from pglsolver.study.points import (
    AXES,
    FLOAT_AXES,
    SWEEP,
    SWEEPS,
    canonical,
    check_grid_axes,
    extra_points,
    grid_axes,
    round_like,
    run_values,
    typed,
)
from pglsolver.study.schema import MODEL_KEYS as MODEL_KEYS
from pglsolver.study.schema import SCHEMA_PATH as SCHEMA_PATH
from pglsolver.study.schema import schema as schema
from pglsolver.study.schema import validate_schema

#: A study config: a mapping, a YAML file, or several YAML files merged in order.
ConfigSource = str | os.PathLike | Mapping[str, Any] | Sequence[str | os.PathLike]

# RunSpec field -> config key path, for messages about values the schema cannot check.
_FIELD_PATHS = {
    **{k: f"numerics.{k}" for k in ("dt", "t_end", "stepper", "steady_tol", "steady_window",
                                    "diag_every", "max_amplitude")},
    **{k: f"initial.{k}" for k in ("noise", "sign", "radius", "hex_k")},
    **{k: f"convergence.{k}" for k in ("label_every", "label_window", "label_window_factor",
                                       "label_tol")},
    **{k: f"model.{k}" for keys in MODEL_KEYS.values() for k in keys},
    **{k: f"mesh.{k}" for k in ("L", "N", "Lx", "Ly", "Nx", "Ny")},
}  # fmt: skip


def axis_values(config: Mapping[str, Any], name: str) -> list[Any]:
    """The values of one grid axis (list as given, or linspace of a range), canonically rounded."""
    spec = config["grid"][name]
    if isinstance(spec, Mapping):
        for key in ("start", "stop"):
            finite_number(f"grid.{name}.{key}", spec[key])
        check_size(
            f"grid.{name}.num",
            spec["num"],
            spec["num"],
            MAX_SAMPLES,
            allow_large=bool(config.get("allow_large")),
            override="allow_large: true",
        )
        vals = np.linspace(spec["start"], spec["stop"], spec["num"])
    else:
        vals = list(spec)
        for i, v in enumerate(vals):
            if isinstance(v, float):
                finite_number(f"grid.{name}[{i}]", v)
    if name == "init":
        return [str(v) for v in vals]
    if name == "seed":
        out = []
        for v in vals:
            v = v if isinstance(v, int) else float(v)
            if v > MAX_SEED:
                raise ParameterError(f"grid.{name}", v, f"is above the largest seed {MAX_SEED} "
                                     "(2^63 - 1)")  # fmt: skip
            if not float(v).is_integer():
                raise ParameterError(
                    f"grid.{name}",
                    dict(spec) if isinstance(spec, Mapping) else spec,
                    f"gives a non-integer seed {float(v)!r}",
                )
            out.append(round(float(v)))
    else:
        out = [float(v) for v in canonical(vals)]
    if len(set(out)) != len(out):
        raise ParameterError(
            f"grid.{name}",
            spec if not isinstance(spec, Mapping) else dict(spec),
            "has repeated values (after canonical rounding)",
        )
    return out


def read_config(source: ConfigSource) -> dict[str, Any]:
    """The raw study config of a mapping, a YAML path or several (merged in order as
    Snakemake merges ``--configfile A B``: nested mappings key by key, lists replaced).

    A study config is read alone: it is *not* merged over config/config.yaml; keys it leaves
    out take the schema's defaults (the workflow reads ``--configfile`` the same way,
    workflow/rules/common.smk).
    """
    if isinstance(source, Mapping):
        return copy.deepcopy(dict(source))
    if isinstance(source, (str, os.PathLike)):
        return read_yaml_mapping(source, "configfile")
    from snakemake.utils import update_config

    cfg: dict[str, Any] = {}
    for s in source:
        update_config(cfg, read_config(s))
    return cfg


def _check_results(results: str) -> None:
    """``results`` must be ``results`` or a folder inside it: relative, without ``..``."""
    p = Path(results)
    if p.is_absolute() or ".." in p.parts or not p.parts or p.parts[0] != "results":
        raise ParameterError(
            "results", results, "must be results or a folder inside it (relative, no '..')"
        )


def _check_sizes(cfg: Mapping[str, Any]) -> None:
    """Grid points of the study, mesh points of a run and the theory's samples within
    :mod:`.limits` (a run's steps and snapshots: :func:`load_config`)."""
    allow = bool(cfg.get("allow_large"))
    n = 1
    for name in grid_axes(cfg):
        n *= len(axis_values(cfg, name))
    n_axes = " x ".join(str(len(axis_values(cfg, a))) for a in grid_axes(cfg))
    check_size("grid", n_axes, n, MAX_GRID_POINTS, allow_large=allow, override="allow_large: true")
    mesh = cfg["mesh"]
    nx = mesh.get("Nx") or mesh.get("N") or 0
    ny = mesh.get("Ny") or mesh.get("N") or 0
    check_size(
        "mesh.N", mesh.get("N"), nx * ny, MAX_MESH_POINTS, allow_large=allow,
        override="allow_large: true",
    )  # fmt: skip
    theory = cfg["theory"]
    for key, limit in (("omega_points", MAX_SAMPLES), ("line7_points", MAX_LINE7_POINTS)):
        check_size(f"theory.{key}", theory[key], theory[key], limit, allow_large=allow,
                   override="allow_large: true")  # fmt: skip


def load_config(source: ConfigSource) -> dict[str, Any]:
    """Validated study config (a new dict, defaults filled in) from a mapping, a YAML path or
    several paths (:func:`read_config`).

    Raises :class:`~pglsolver.errors.ParameterError` whose message starts with the key path and
    the value (``grid.omega.num=0: ...``) on a wrong key, type or value.
    """
    cfg = read_config(source)
    cfg = validate_schema(cfg)
    _check_finite(cfg, "")
    _check_results(cfg["results"])
    check_grid_axes(cfg)  # gamma or epsilon, model axes of the model only
    for name in grid_axes(cfg):
        axis_values(cfg, name)
    _check_sizes(cfg)
    _check_points(cfg)
    _check_classifier(cfg["classifier"])
    _check_rule(cfg)
    # cross-field checks (dt <= t_end, ...) through the same object a solve builds
    first = {name: axis_values(cfg, name)[0] for name in grid_axes(cfg)}
    try:
        spec = RunSpec.from_dict(run_params(cfg, first))
    except ParameterError as exc:
        raise _config_error(cfg, first, exc) from None
    allow = bool(cfg.get("allow_large"))
    if rule_enabled(cfg):  # each point's own box, step and cap
        _check_rule_points(cfg)
    else:
        for key, value, n, limit in run_sizes(spec):  # every point's: the study's numerics
            check_size(f"numerics.{key}", value, n, limit, allow_large=allow,
                       override="allow_large: true")  # fmt: skip
    _check_dt(cfg)
    _check_starts(cfg)
    return cfg


def _check_starts(cfg: Mapping[str, Any]) -> None:
    """Every fresh start of the grid one its model does not blow up
    (:meth:`~pglsolver.numerics.models.base.Model.check_start`: eq. w from noise), checked
    once per point without its seed; refused with the key path (``model.w_norm='none': ...``)
    and the point."""
    check = MODELS[cfg["model"]["name"]].check_start
    if check.__func__ is Model.check_start.__func__:  # type: ignore[attr-defined]
        return  # the model refuses no start: no point to build
    seen: set[tuple] = set()
    for point in grid(cfg).to_dict("records"):
        key = tuple(sorted((k, v) for k, v in point.items() if k != "seed"))
        if key not in seen:
            seen.add(key)
            try:
                RunSpec.from_dict(run_params(cfg, point))
            except ParameterError as exc:
                err = _config_error(cfg, point, exc)
                raise ParameterError(err.field, err.value,
                                     f"{err.reason} (at {_rule_point(point)})") from None


#: The run settings a numerics rule sets point by point (pglsolver.study.numerics_rule).
_RULE_KEYS = ("L", "Lx", "Ly", "dt", "t_end")


def _rule_point(point: Mapping[str, Any]) -> str:
    """A point as a rule's message names it."""
    return ", ".join(f"{a}={point[a]:g}" for a in ("omega", "gamma", "b") if a in point)


def _config_error(
    cfg: Mapping[str, Any], point: Mapping[str, Any], exc: ParameterError
) -> ParameterError:
    """A RunSpec error of a study point, named by its config key (``mesh.L``), or by the
    numerics rule where the rule set the value at that point."""
    if rule_enabled(cfg) and exc.field in _RULE_KEYS:
        return ParameterError(
            "numerics_rule", _rule_point(point), f"gives {exc.field}={exc.value!r} there: "
            f"{exc.reason}",
        )  # fmt: skip
    return ParameterError(_FIELD_PATHS.get(exc.field, exc.field), exc.value, exc.reason)


def _check_finite(value: Any, path: str) -> None:
    """Every number of the config finite (NaN and inf pass the schema's bounds): refused with
    its key path, e.g. ``numerics_rule.cap_growth_times=nan``."""
    if isinstance(value, float):
        finite_number(path, value)
    elif isinstance(value, Mapping):
        for k, v in value.items():
            _check_finite(v, f"{path}.{k}" if path else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _check_finite(v, f"{path}[{i}]")


def _check_rule_points(cfg: Mapping[str, Any]) -> None:
    """Every point of a study under the numerics rule: its box within
    :data:`~pglsolver.study.limits.MAX_RULE_SCALE` of the validated one and a valid run (once
    per plane b), its steps and snapshots within the limits (each point's dt and cap differ)."""
    from pglsolver.errors import SizeLimitError
    from pglsolver.study.limits import MAX_RULE_SCALE, steps_sizes

    allow = bool(cfg.get("allow_large"))
    mesh, rule = cfg["mesh"], cfg["numerics_rule"]
    omega_max = _omega_max(cfg)
    fields = len(MODELS[cfg["model"]["name"]].file_fields)
    nx = mesh.get("Nx") or mesh["N"]
    cells = nx * (mesh.get("Ny") or mesh["N"])
    snap = cfg["numerics"].get("snapshot_every")
    planes: set[float] = set()
    for point in grid(cfg).to_dict("records"):
        num = point_numerics(cfg, point, omega_max)
        if point["b"] not in planes:
            planes.add(point["b"])
            scale = box_scale(float(point["b"]), float(rule["b_ref"]), omega_max)
            if not 1 / MAX_RULE_SCALE <= scale <= MAX_RULE_SCALE and not allow:
                side = "Lx" if mesh.get("Lx") is not None else "L"
                raise SizeLimitError(
                    "numerics_rule", f"b={point['b']:g}", f"gives the box {side}="
                    f"{num[side]:.4g}, {scale:.3g} times the validated mesh.{side}="
                    f"{mesh[side]:g} (mesh spacing {num[side] / nx:.3g}), outside the limits "
                    f"1/{MAX_RULE_SCALE:g} to {MAX_RULE_SCALE:g} times (line 1's onset "
                    "wavelength at the largest omega grows without bound near b omega = 1); "
                    "allow_large: true lifts it",
                )  # fmt: skip
            try:
                RunSpec.from_dict(run_params(cfg, point))
            except ParameterError as exc:
                raise _config_error(cfg, point, exc) from None
        for key, _, n, limit in steps_sizes(num["t_end"], num["dt"], snap, cells, fields):
            if n > limit and not allow:
                what = f"{n:.3g} time steps" if key == "t_end" else f"{n / 1e9:.3g} GB of snapshots"
                most = f"{limit:.3g} time steps" if key == "t_end" else f"{limit / 1e9:.3g} GB"
                raise SizeLimitError(
                    "numerics_rule", _rule_point(point), f"gives dt={num['dt']:.3g} and "
                    f"t_end={num['t_end']:.4g} there: {what}, more than "
                    f"the limit {most}; allow_large: true lifts it",
                )  # fmt: skip


def _check_dt(cfg: Mapping[str, Any]) -> None:
    """The stepper must be stable at the study's largest γ (pglsolver.numerics.stability; the
    rule is eq1's: :attr:`~pglsolver.numerics.models.base.Model.eq1`)."""
    if not is_eq1(cfg["model"]["name"]) or "gamma" not in grid_axes(cfg) or rule_enabled(cfg):
        return  # (the rule takes each point's dt within its stepper's limit)
    from pglsolver.numerics.stability import check_dt

    gammas = [float(g) for g in axis_values(cfg, "gamma")]
    extra = extra_points(cfg)
    if len(extra) and "gamma" in extra:
        gammas += [float(g) for g in extra["gamma"]]
    num = cfg["numerics"]
    check_dt(num["stepper"], float(num["dt"]), max(gammas), field="numerics.dt")


def _check_rule(cfg: Mapping[str, Any]) -> None:
    """The numerics rule's inputs: b > 0 on every point, a finite-k onset at b_ref, and no
    hysteresis sweep along b (consecutive points of such a sweep would have different boxes)."""
    if not rule_enabled(cfg):
        return
    for b in axis_values(cfg, "b"):
        if b <= 0:
            raise ParameterError("grid.b", b, "the numerics rule needs b > 0")
    box_scale(1.0, float(cfg["numerics_rule"]["b_ref"]), _omega_max(cfg))  # refuses a bad b_ref
    hyst = cfg["hysteresis"]
    if hyst["enabled"] and hyst["axis"] == "b":
        raise ParameterError(
            "numerics_rule.enabled", True,
            "a hysteresis sweep along b cannot continue a state into another box; "
            "sweep omega or gamma, or turn the rule off",
        )  # fmt: skip


def _omega_max(config: Mapping[str, Any]) -> float:
    """The largest ω of the grid axis: the numerics rule scales each plane's box from it."""
    return max(float(w) for w in axis_values(config, "omega"))


def _check_classifier(overrides: Mapping[str, Any]) -> None:
    """Each override must be a ClassifierSettings field with an acceptable value."""
    if not overrides:
        return
    # imported here: the classifier (scipy, scikit-image) costs the workflow's DAG build 0.6 s
    from pglsolver.analysis.classify import ClassifierSettings

    for key, value in overrides.items():
        try:
            ClassifierSettings(**{key: value})
        except TypeError:
            raise ParameterError(f"classifier.{key}", value, "unknown classifier setting") from None
        except ValueError as exc:
            raise ParameterError(f"classifier.{key}", value, str(exc)) from None


def _check_points(cfg: Mapping[str, Any]) -> None:
    """``points`` finite, ``point_files`` readable fragments of valid points; hysteresis
    takes no extra points."""
    from pglsolver.study.schema import validate_points

    validate_points(cfg.get("points") or [], "")
    extra = extra_points(cfg)
    if cfg["hysteresis"]["enabled"] and len(extra):
        raise ParameterError(
            "points", f"{len(extra)} points", "a hysteresis study takes no extra points"
        )


def study_axes(config: Mapping[str, Any]) -> tuple[str, ...]:
    """The dims of a study's points: :func:`~.points.grid_axes` (its model's axes:
    :func:`~pglsolver.study.axes.model_axes`), and ``sweep`` first in a hysteresis study."""
    axes = grid_axes(config)
    return (SWEEP, *axes) if config["hysteresis"]["enabled"] else axes


def grid(config: Mapping[str, Any]) -> pd.DataFrame:
    """All points of a validated config: one row per point, columns :func:`study_axes`.

    Rows follow the Cartesian product in axis order (omega slowest, seed fastest), then the
    extra points of ``points:``/``point_files`` that are not on it (deduplicated, in the order
    given; numbers rounded like the axis they join, see :func:`canonical`). A hysteresis study
    holds each point twice, ``sweep`` = ``up`` and ``down``.
    """
    axes = grid_axes(config)
    values = [axis_values(config, name) for name in axes]
    df = typed(pd.DataFrame(list(itertools.product(*values)), columns=list(axes)))
    extra = extra_points(config)
    if len(extra):
        for a in FLOAT_AXES:
            extra[a] = round_like(extra[a].to_numpy(), df[a].to_numpy())
        df = typed(pd.concat([df, extra], ignore_index=True))
        df = df.drop_duplicates(subset=list(AXES), keep="first").reset_index(drop=True)
    if config["hysteresis"]["enabled"]:
        df = pd.concat([df.assign(**{SWEEP: s}) for s in SWEEPS], ignore_index=True)[[SWEEP, *axes]]
    return df


def chain_previous(config: Mapping[str, Any], point: Mapping[str, Any]) -> dict[str, Any] | None:
    """The point whose final state starts ``point`` in a hysteresis study (None: a fresh start).

    Up-sweep: the previous value of ``hysteresis.axis``; its first point starts from the grid's
    init. Down-sweep: the next larger value; its first (largest) point starts from the up-sweep's
    last state when ``down_start`` is ``continue``, otherwise from the init kind ``down_start``.
    A continued state gets the point's seeded noise of amplitude ``initial.noise`` added
    (``perturb``, :func:`run_params`), so that an unstable state does not pass as steady.
    """
    hyst = config["hysteresis"]
    axis = hyst["axis"]
    vals = sorted(axis_values(config, axis))
    v = float(point[axis])
    i = int(np.argmin(np.abs(np.asarray(vals) - v)))
    prev = dict(point)
    if point[SWEEP] == "up":
        if i == 0:
            return None
        prev[axis] = vals[i - 1]
    elif i == len(vals) - 1:
        if hyst["down_start"] != "continue":
            return None
        prev[SWEEP] = "up"
    else:
        prev[axis] = vals[i + 1]
    return prev


def _unused_axes(model: str) -> tuple[str, ...]:
    """The axes of a ``model`` study that its equation does not take (the density model's q,
    Phi: every point has them, its runs do not take them; ``Param.runs``)."""
    return tuple(p.name for p in MODELS[model].parameters if not p.runs)


def run_params(config: Mapping[str, Any], point: Mapping[str, Any]) -> dict[str, Any]:
    """The flat mapping :meth:`~pglsolver.numerics.params.RunSpec.from_dict` of one grid point."""
    model = config["model"]["name"]
    d: dict[str, Any] = {"model": model}
    d.update({k: config["model"][k] for k in MODEL_KEYS[model]})
    d.update(run_values(config, point))  # the axes (K -> zeta, epsilon -> gamma) over those
    for axis in _unused_axes(model):  # q, Phi: the density model has no subharmonic drive
        d.pop(axis, None)
    mesh = config["mesh"]
    d["L"] = mesh["L"]
    d["N"] = mesh["N"]
    d.update({k: mesh[k] for k in ("Lx", "Ly", "Nx", "Ny") if mesh.get(k) is not None})
    if SWEEP in point and chain_previous(config, point) is None and point[SWEEP] == "down":
        d["init"] = config["hysteresis"]["down_start"]
    d.update(config["numerics"])
    if config["convergence"]["enabled"]:
        d.update({k: v for k, v in config["convergence"].items() if k != "enabled"})
    d.update(config["initial"])
    if rule_enabled(config):  # L, dt and t_end of this point (pglsolver.study.numerics_rule)
        d.update(point_numerics(config, point, _omega_max(config)))
    if SWEEP in point and chain_previous(config, point) is not None:
        # a continued state gets the point's seeded noise: an unstable one leaves (issue 13)
        d["perturb"] = d["noise"]
    d["threads"] = config["resources"]["solve"]["threads"]
    return {k: v for k, v in d.items() if v is not None}


def previous_state(config: Mapping[str, Any], point: Mapping[str, Any]) -> str | None:
    """The state file whose final field starts ``point`` (:func:`chain_previous`; None: a
    fresh start, always outside a hysteresis study), relative to the working directory."""
    from pglsolver.io import STATE_FILE

    prev = chain_previous(config, point) if config["hysteresis"]["enabled"] else None
    return None if prev is None else str(StudyLayout.of(config).point_file(prev, STATE_FILE))


def solve_params(config: Mapping[str, Any], point: Mapping[str, Any]) -> dict[str, Any]:
    """The mapping the solve job of ``point`` gets: :func:`run_params`, with the previous
    point's state file as ``init`` in a hysteresis sweep (the workflow's solve rules and
    ``pgl retry`` build it here, so they agree)."""
    d = run_params(config, point)
    prev = previous_state(config, point)
    if prev is not None:
        d["init"] = prev
    return d


def study_dir(config: Mapping[str, Any]) -> Path:
    """``<results>/<study>``: where a study's runs, cube and figures go (the root of its
    :class:`~pglsolver.study.layout.StudyLayout`)."""
    return StudyLayout.of(config).root


def point_files(config: Mapping[str, Any], name: str) -> list[Path]:
    """``<study>/runs/<point>/<name>`` for every grid point, in :func:`grid` order."""
    return StudyLayout.of(config).point_files(grid(config), name)


def theory_omega(config: Mapping[str, Any]) -> np.ndarray:
    """The ω samples of the theory lines: the study's ω range, half a cell wider each side."""
    om = np.asarray(axis_values(config, "omega"), dtype=float)
    pad = 0.5 * (om.max() - om.min()) / max(len(om) - 1, 1) if len(om) > 1 else 0.5
    return np.linspace(om.min() - pad, om.max() + pad, config["theory"]["omega_points"])
