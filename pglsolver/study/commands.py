"""The ``pgl run`` flags and the ``pgl run`` line of a study point.

Every key of :meth:`~pglsolver.numerics.params.RunSpec.from_dict` has a flag, its key with
dashes (``t_end``: ``--t-end``). The models' parameters get theirs from their declarations
(:attr:`~pglsolver.numerics.models.base.Model.parameters`: the help says what the parameter
is, its paper label, its default, and REQUIRED with the models that need it); the box, the
numerics and the initial state from :data:`RUN_FLAGS`, the one table of those flags.
:func:`run_command` writes the line that solves a study point as its solve job does (``pgl
query --as-command``, the explorer page).
"""

from __future__ import annotations

import shlex
from collections.abc import Mapping
from typing import Any, NamedTuple

from pglsolver.errors import ParameterError
from pglsolver.numerics._fft import PLANNERS, PRECISIONS
from pglsolver.numerics.kernels import AUTO_MIN_POINTS, KERNELS
from pglsolver.numerics.kernels import ENV as KERNELS_ENV
from pglsolver.numerics.models import DEFAULT_MODEL, MODELS
from pglsolver.numerics.models.parameters import Param
from pglsolver.numerics.params import INIT_KINDS, InitSpec, Numerics, RunSpec
from pglsolver.numerics.steppers import DEFAULT_STEPPER, SCHEMES


class Flag(NamedTuple):
    """One ``pgl run`` flag: its name, the RunSpec key it sets, the value's type, its help."""

    flag: str
    key: str
    type: type
    help: str


def flag_of(key: str) -> str:
    """The flag of RunSpec key ``key``: ``--`` and the key with dashes (``--t-end``)."""
    return "--" + key.replace("_", "-")


_STEPPER_HELP = "; ".join(f"{s.name}: order {s.order}, {s.citation}" for s in SCHEMES.values())

#: The flags of the box, the numerics and the initial state: (key, type, help).
RUN_FLAGS: tuple[tuple[str, type, str], ...] = (
    ("L", float, "REQUIRED (or --Lx and --Ly): side of the square periodic box"),
    ("Lx", float, "box side along x"),
    ("Ly", float, "box side along y"),
    ("N", int, "REQUIRED (or --Nx and --Ny): mesh points per side, even, >= 8"),
    ("Nx", int, "mesh points along x"),
    ("Ny", int, "mesh points along y"),
    ("dt", float, "REQUIRED: time step"),
    ("t_end", float, "REQUIRED: final time (the cap with --label-every)"),
    ("stepper", str,
     f"time stepper: {', '.join(SCHEMES)} (default {DEFAULT_STEPPER}; {_STEPPER_HELP})"),
    ("precision", str,
     f"dtype of the fields while stepping: {', '.join(PRECISIONS)} (default "
     f"{Numerics.precision}; float32 uses single-precision FFTW)"),
    ("kernels", str,
     f"pointwise work: {', '.join(KERNELS)} (default {Numerics.kernels}: compiled with numba "
     f"where installed on meshes of at least {AUTO_MIN_POINTS} points (N = "
     f"{round(AUTO_MIN_POINTS ** 0.5)}), numpy below, unless {KERNELS_ENV}=numpy; equal to "
     "round-off)"),
    ("diag_every", float, "time between diagnostics samples (default 1)"),
    ("steady_tol", float, "stop once ||d_t psi||/||psi|| < tol (default: off)"),
    ("steady_window", float,
     f"time the rate must stay below tol (default {Numerics.steady_window:g})"),
    ("label_every", float,
     "label-stability stop: classify every T time units and stop once the label settled; "
     "t_end stays the cap, status provisional if reached first (default off)"),
    ("label_window", float, "least time the label must hold (default 50)"),
    ("label_window_factor", float,
     "the label must hold this many linear time scales 1/|sigma| too (default 10)"),
    ("label_tol", float, "allowed spread of the deciding features (default 0.1)"),
    ("snapshot_every", float, "time between stored snapshots (default off)"),
    ("checkpoint_every", float, "time between checkpoints (default off)"),
    ("max_amplitude", float, "blow-up bound on |psi| (default 1e3)"),
    ("threads", int, "FFTW threads (default 1)"),
    ("planner", str,
     f"FFTW planning: {', '.join(PLANNERS)} (default {Numerics.planner}: reproducible)"),
    ("init", str, f"initial state: {', '.join(INIT_KINDS)} or a run file to continue"),
    ("seed", int, f"seed of the initial noise (default {InitSpec.seed}, as a study)"),
    ("noise", float, f"amplitude of the initial noise (default {InitSpec.noise:g})"),
    ("perturb", float,
     "amplitude of that seeded noise added to a continued --init file "
     f"(default {InitSpec.perturb:g}: an exact continuation)"),
    ("sign", int, "which flat state, 1 or -1 (default 1)"),
    ("radius", float, "spot radius for --init spot (default 10)"),
    ("hex_k", float, "hexagon wavenumber for --init hexagons (default: fastest)"),
)  # fmt: skip


def param_help(p: Param, required_by: list[str]) -> str:
    """The help of a model parameter's flag, from its declaration: REQUIRED with the models
    that need it, what it is (with its paper label), its choices and its default."""
    head = f"REQUIRED ({', '.join(required_by)}): " if required_by else ""
    notes = [f"paper label {p.label}"] if p.label else []
    if p.choices:
        notes.append(f"one of {', '.join(p.choices)}")
    if p.default is not None and not required_by:
        notes.append(f"default {p.default:g}" if isinstance(p.default, float) else
                     f"default {p.default}")  # fmt: skip
    return head + p.description + (f" ({'; '.join(notes)})" if notes else "")


def _model_flags() -> list[Flag]:
    """A flag per coefficient of every registered model (in the registry's order)."""
    decl: dict[str, Param] = {}
    required: dict[str, list[str]] = {}
    for m in MODELS.values():
        for p in m.parameters:
            if not p.coefficient:
                continue
            if decl.setdefault(p.name, p) != p:
                raise ValueError(f"model {m.name}: parameter {p.name} differs from another's")
            required.setdefault(p.name, [])
            if p.required:
                required[p.name].append(m.name)
    return [Flag(flag_of(n), n, p.kind, param_help(p, required[n])) for n, p in decl.items()]


def required_flags() -> str:
    """Each model's REQUIRED parameter flags, in words: ``pgle: --omega --gamma --b; ...``."""
    return "; ".join(
        f"{m.name}: " + " ".join(flag_of(p.name) for p in m.parameters if p.required)
        for m in MODELS.values()
    )


def run_flags() -> list[Flag]:
    """Every ``pgl run`` flag in its help's order: ``--model``, the models' parameters (each
    from its declaration), then :data:`RUN_FLAGS`."""
    model = Flag("--model", "model", str,
                 f"equation: {', '.join(MODELS)} (default {DEFAULT_MODEL})")  # fmt: skip
    return [model, *_model_flags(), *(Flag(flag_of(k), k, t, h) for k, t, h in RUN_FLAGS)]


def missing_flags(params: Mapping[str, Any]) -> list[str]:
    """The flags of the required keys that the run parameters ``params`` lack, every one
    (:meth:`RunSpec.missing <pglsolver.numerics.params.RunSpec.missing>`)."""
    named = {"L": "--L (or --Lx and --Ly)", "N": "--N (or --Nx and --Ny)"}
    return [named.get(k, flag_of(k)) for k in RunSpec.missing(params)]


def run_command(config: Mapping[str, Any], point: Mapping[str, Any], out: str = "run.nc") -> str:
    """The ``pgl run`` line that solves ``point`` of the validated study ``config`` as the
    study's solve job does (the same :class:`~pglsolver.numerics.params.RunSpec`): every value
    that differs from the run defaults, floats in their round-trip form."""
    from pglsolver.study.config import solve_params

    spec = RunSpec.from_dict(solve_params(config, point))
    d = spec.to_dict()
    for long, short in (("L", "L"), ("N", "N")):
        if d[f"{long}x"] == d[f"{long}y"]:
            d[short] = d.pop(f"{long}x")
            del d[f"{long}y"]
    flags = {f.key: f.flag for f in run_flags()}
    for key in [k for k in d if k not in ("model", "L", "N")]:
        rest = {k: v for k, v in d.items() if k != key}
        try:
            if RunSpec.from_dict(rest) == spec:
                d = rest  # the run default: no flag needed
        except ParameterError:
            pass  # required
    words = ["pgl", "run"]
    order = {key: i for i, key in enumerate(flags)}
    for key, value in sorted(d.items(), key=lambda kv: order.get(kv[0], -1)):
        if key not in flags:
            raise ParameterError(key, value, "has no `pgl run` flag")
        words += [flags[key], repr(value) if isinstance(value, float) else str(value)]
    return shlex.join([*words, "-o", out])
