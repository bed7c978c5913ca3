"""The grid axes of a study: its model's own (declared on the model) and the few that are no
model parameter (declared here, :data:`STUDY_AXES`).

A study of model M has M's :data:`~pglsolver.numerics.models.parameters.AXIS` parameters as
axes always (pgle: omega, gamma, b, q, Phi), its :data:`~pglsolver.numerics.models.parameters.KEY`
ones and derived ones where its grid names them (pgle: eps, r0; density: zeta, beta, rho0,
K), ``epsilon`` in place of ``gamma`` where M knows its onset, and ``init`` and ``seed``
(:func:`model_axes`). A hysteresis study adds ``sweep``. Every axis's declaration (cube
attributes, bounds, description) is :func:`axis_param`.
"""

from __future__ import annotations

from collections.abc import Iterable

from pglsolver.numerics.models import DEFAULT_MODEL, MODELS, Model
from pglsolver.numerics.models.parameters import AXIS, Param

#: The grid axis that gives γ as ε = γ/γ_c − 1, its relative distance above the onset γ_c of
#: the trivial state (in place of ``gamma``, for a model that knows its onset).
ONSET_AXIS = "epsilon"
#: The extra axis of a hysteresis study (``hysteresis.enabled``): the direction of the sweep.
SWEEP = "sweep"
SWEEPS: tuple[str, ...] = ("up", "down")

#: The grid axes that are no model parameter: the onset axis, the start, the seed, the sweep.
STUDY_AXES: dict[str, Param] = {p.name: p for p in (
    Param(ONSET_AXIS, "relative distance gamma/gamma_c - 1 above the onset",
          "in place of gamma (a model that knows its onset, e.g. density): gamma as its "
          "relative distance above the onset, epsilon = gamma/gamma_c(omega, b, rho0) - 1 "
          "(pglsolver.theory.density.onset_gamma); the cube's dim is epsilon and its "
          "coordinate gamma the gamma of each solve", minimum=-1.0, sets="gamma"),
    Param("init", "initial condition", "start of the run (noise, interface, flat, ...)",
          units=None, kind=str),
    Param("seed", "random seed of the initial condition", "seed of the initial noise",
          units=None, kind=int),
    Param(SWEEP, "direction of the continuation sweep (hysteresis study)",
          "branch of a hysteresis cube (up, down)", units=None, kind=str),
)}  # fmt: skip
#: The axes of every study, after its model's.
LAST_AXES: tuple[str, ...] = ("init", "seed")

#: The models a study may run (:attr:`~pglsolver.numerics.models.base.Model.studied`).
STUDY_MODELS: dict[str, type[Model]] = {n: m for n, m in MODELS.items() if m.studied}
#: The models whose onset the package knows (the ``epsilon`` axis).
ONSET_MODELS: tuple[str, ...] = tuple(n for n, m in STUDY_MODELS.items() if m.has_onset)
#: The axes a study of each model has only where its grid names them (its model keys and
#: derived axes: pgle eps, r0; density zeta, beta, rho0, K).
MODEL_AXES: dict[str, tuple[str, ...]] = {
    n: m.optional_axes() for n, m in STUDY_MODELS.items() if m.optional_axes()
}
#: Axes that are not run parameters themselves -> the run parameter each one sets: the
#: models' derived axes (K = ζρ0/β sets ζ), ε sets γ.
DERIVED_AXES: dict[str, str] = {
    **{a: p for m in STUDY_MODELS.values() for a, p in m.derived_axes().items()},
    ONSET_AXIS: str(STUDY_AXES[ONSET_AXIS].sets),
}


def model_axes(model: str) -> tuple[str, ...]:
    """Every grid axis a study of ``model`` may have, in path order: its parameters' axes
    (:meth:`~pglsolver.numerics.models.base.Model.grid_axes`), ``epsilon`` after the one it
    replaces where the model knows its onset, then ``init`` and ``seed``."""
    cls = MODELS[model]
    axes: list[str] = []
    for a in cls.grid_axes():
        axes.append(a)
        if cls.has_onset and a == DERIVED_AXES[ONSET_AXIS]:
            axes.append(ONSET_AXIS)
    return (*axes, *LAST_AXES)


def base_axes(model: str) -> tuple[str, ...]:
    """The axes every study of ``model`` has (``epsilon`` may stand for ``gamma``): its
    :data:`~pglsolver.numerics.models.parameters.AXIS` parameters, ``init`` and ``seed``."""
    return (*(p.name for p in MODELS[model].parameters if p.role == AXIS), *LAST_AXES)


def _merged(orders: Iterable[tuple[str, ...]]) -> tuple[str, ...]:
    """One order holding every name of ``orders``, each order kept (a new name goes before
    the next name of its own order already placed); ValueError where two orders disagree."""
    out: list[str] = []
    orders = list(orders)
    for order in orders:
        for i, a in enumerate(order):
            if a not in out:
                nxt = next((b for b in order[i + 1 :] if b in out), None)
                out.insert(out.index(nxt) if nxt is not None else len(out), a)
    for order in orders:
        if sorted(order, key=out.index) != list(order):
            raise ValueError(f"grid axes {order} are ordered against another model's: {out}")
    return tuple(out)


#: Every axis a study of a registered model may have, in path/dimension order (each model's
#: order kept): omega, gamma, epsilon, b, q, Phi, the model axes, init, seed.
ALL_AXES: tuple[str, ...] = _merged(model_axes(m) for m in STUDY_MODELS)
#: The axes of a study of the default model (pgle) without model axes: the axes of a
#: refinement fragment's points.
AXES: tuple[str, ...] = base_axes(DEFAULT_MODEL)
FLOAT_AXES: tuple[str, ...] = tuple(a for a in AXES if a not in LAST_AXES)
#: Axes whose values are text (matched exactly by a query).
TEXT_AXES: tuple[str, ...] = ("init", SWEEP)


def axis_param(name: str, model: str | None = None) -> Param:
    """The declaration of grid axis ``name``: the parameter of ``model`` (None: the default
    model; else any studied model's) or one of :data:`STUDY_AXES`; KeyError for none."""
    if name in STUDY_AXES:
        return STUDY_AXES[name]
    first = MODELS.get(model or DEFAULT_MODEL)
    for cls in (first, *STUDY_MODELS.values()):
        if cls is not None and name in cls.grid_axes():
            return cls.param(name)
    raise KeyError(name)


def axis_owners(name: str) -> tuple[str, ...]:
    """The studied models with grid axis ``name``."""
    return tuple(n for n in STUDY_MODELS if name in model_axes(n))
