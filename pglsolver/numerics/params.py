"""Validated, frozen run parameters: numerics, initial state, and :class:`RunSpec` bundling them.

Every object checks itself on construction and raises :class:`~pglsolver.errors.ParameterError`
naming the field and the value. :class:`RunSpec` bundles a model's coefficients (the class each
model module owns, see :data:`pglsolver.numerics.models.MODELS`), the box
(:class:`~pglsolver.numerics.grid.Domain`), :class:`Numerics` and :class:`InitSpec`, and
reads/writes the flat mapping used by the CLI, YAML files, the workflow and run-file attributes
(one naming scheme everywhere: ``omega, gamma, b, q, Phi, ...``). Model, stepper and planner
names come from their registries. The dataclass defaults are the one set of run defaults: ``pgl
run`` uses them and a study config's schema gets its defaults from them
(``pglsolver.study.schema.RUN_DEFAULTS``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import MISSING, asdict, dataclass, field, fields
from typing import Any

from pglsolver.errors import ParameterError
from pglsolver.numerics._fft import PLANNERS, PRECISIONS
from pglsolver.numerics.grid import Domain
from pglsolver.numerics.kernels import KERNELS
from pglsolver.numerics.models import DEFAULT_MODEL, MODELS, FieldSetup, ModelParams
from pglsolver.numerics.steppers import DEFAULT_STEPPER, SCHEMES
from pglsolver.numerics.validate import choice, integer, nonneg, positive, set_field

INIT_KINDS = ("noise", "flat", "interface", "spot", "hexagons")
#: The largest seed: 2^63 - 1, the largest int64 (a run file's attribute, a study's seed axis).
MAX_SEED = 2**63 - 1


@dataclass(frozen=True)
class Numerics:
    """Time stepping and run control.

    ``diag_every``: time between diagnostics samples (also the granularity of steady-state and
    blow-up checks); ``steady_tol``: stop once ‖∂tψ‖/‖ψ‖ < tol for ``steady_window`` time units
    (None: run to ``t_end``); ``snapshot_every``/``checkpoint_every``: None to disable.
    ``t_end`` is the time this run integrates at most (a run continued from a run file starts
    its clock at the file's ``t_reached`` and ends by ``t_reached + t_end``).

    ``precision``: the dtype of the fields while stepping (a key of
    :data:`~pglsolver.numerics._fft.PRECISIONS`: float64, or float32 with single-precision
    FFTW; it changes the results, so it identifies a solve as ``dt`` does). ``kernels``: the
    implementation of the pointwise work (:data:`~pglsolver.numerics.kernels.KERNELS`: ``auto``
    takes the compiled one where numba is installed; it changes results only at round-off).

    ``label_every`` (None: off) switches on the label-stability stop: the field is classified
    every ``label_every`` and the run stops once its label and deciding features stayed within
    ``label_tol`` for a window of max(``label_window``, ``label_window_factor`` / |σ|), σ the
    point's slowest linear rate. The classifier is above numerics: the tracker that does it is
    :class:`pglsolver.analysis.convergence.LabelStability` (``solver.run`` refuses a spec with
    ``label_every`` unless it is passed in).
    """

    dt: float
    t_end: float
    stepper: str = DEFAULT_STEPPER
    precision: str = "float64"
    kernels: str = "auto"
    diag_every: float = 1.0
    steady_tol: float | None = None
    steady_window: float = 30.0
    snapshot_every: float | None = None
    checkpoint_every: float | None = None
    max_amplitude: float = 1e3
    threads: int = 1
    planner: str = "estimate"
    contour_points: int = 32
    label_every: float | None = None
    label_window: float = 50.0
    label_window_factor: float = 10.0
    label_tol: float = 0.1

    def __post_init__(self) -> None:
        set_field(self, "dt", positive("dt", self.dt))
        set_field(self, "t_end", positive("t_end", self.t_end))
        choice("stepper", self.stepper, tuple(SCHEMES))
        choice("precision", self.precision, tuple(PRECISIONS))
        choice("kernels", self.kernels, KERNELS)
        set_field(self, "diag_every", positive("diag_every", self.diag_every))
        for name in ("steady_tol", "snapshot_every", "checkpoint_every", "label_every"):
            if getattr(self, name) is not None:
                set_field(self, name, positive(name, getattr(self, name)))
        for name in ("steady_window", "label_window", "label_window_factor", "label_tol"):
            set_field(self, name, positive(name, getattr(self, name)))
        set_field(self, "max_amplitude", positive("max_amplitude", self.max_amplitude))
        set_field(self, "threads", integer("threads", self.threads, minimum=1))
        choice("planner", self.planner, PLANNERS)
        set_field(self, "contour_points", integer("contour_points", self.contour_points, minimum=8))
        if self.dt > self.t_end:
            raise ParameterError("dt", self.dt, f"must not exceed t_end={self.t_end}")

    @property
    def field_setup(self) -> FieldSetup:
        """How the run's model and stepper hold their fields (threads, planner, precision,
        kernels: :class:`~pglsolver.numerics.models.base.FieldSetup`)."""
        return FieldSetup(self.threads, self.planner, self.precision, self.kernels)

    def steps(self, interval: float) -> int:
        """Number of steps ``dt`` in a time interval (at least 1)."""
        return max(1, round(interval / self.dt))


@dataclass(frozen=True)
class InitSpec:
    """Initial condition: a kind from :data:`INIT_KINDS` or the path of a run file to continue.

    ``noise`` is the amplitude of the seeded noise (added to every kind except a file);
    ``perturb`` that of the same seeded noise added to a continued file's state (ψ units, RMS;
    the default 0 continues exactly; a hysteresis sweep sets it, ``pglsolver.study.config``);
    ``sign`` picks the flat state ±√(s−1); ``radius`` is the spot radius; ``hex_k`` the hexagon
    wavenumber (None: the most unstable one of the flat state).
    """

    kind: str = "noise"
    seed: int = 0
    noise: float = 0.01
    perturb: float = 0.0
    sign: int = 1
    radius: float = 10.0
    hex_k: float | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.kind, str) or not self.kind:
            raise ParameterError("init", self.kind, "must be a name or a file path")
        set_field(self, "seed", integer("seed", self.seed, minimum=0))
        if self.seed > MAX_SEED:  # a netCDF attribute and a study's int64 axis hold it
            raise ParameterError("seed", self.seed, f"must be at most {MAX_SEED} (2^63 - 1)")
        set_field(self, "noise", nonneg("noise", self.noise))
        set_field(self, "perturb", nonneg("perturb", self.perturb))
        if self.sign not in (1, -1):
            raise ParameterError("sign", self.sign, "must be 1 or -1")
        set_field(self, "radius", positive("radius", self.radius))
        if self.hex_k is not None:
            set_field(self, "hex_k", positive("hex_k", self.hex_k))

    @property
    def is_file(self) -> bool:
        """True when ``kind`` names a run file to continue from."""
        return self.kind not in INIT_KINDS


_INIT_KEYS = {
    "init": "kind",
    "seed": "seed",
    "noise": "noise",
    "perturb": "perturb",
    "sign": "sign",
    "radius": "radius",
    "hex_k": "hex_k",
}


@dataclass(frozen=True)
class RunSpec:
    """Everything one run needs; built from the flat mapping by :meth:`from_dict`."""

    model: str
    params: ModelParams
    domain: Domain
    numerics: Numerics
    init: InitSpec = field(default_factory=InitSpec)

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> RunSpec:
        """Build from flat keys (``model, omega, gamma, …, L, N, dt, t_end, init, seed, …``).

        ``L``/``N`` set a square box; ``Lx, Ly``/``Nx, Ny`` override either side. Unknown keys
        and missing required keys raise :class:`ParameterError` naming them.
        """
        d = {k: v for k, v in dict(d).items() if v is not None}
        model = choice("model", d.pop("model", DEFAULT_MODEL), tuple(MODELS))
        pcls = MODELS[model].params_class
        known = {f.name for f in fields(pcls)} | {f.name for f in fields(Numerics)}
        known |= set(_INIT_KEYS) | {"L", "N", "Lx", "Ly", "Nx", "Ny"}
        for key in d:
            if key not in known:
                raise ParameterError(key, d[key], f"unknown key for model {model!r}")

        def take(names: Any) -> dict[str, Any]:
            return {n: d[n] for n in names if n in d}

        pnames = [f.name for f in fields(pcls)]
        missing = cls.missing({"model": model, **d})
        if missing:
            key, more = missing[0], ", ".join(missing[1:])
            reason = (f"is required for model {model!r}" if key in pnames else
                      "is required (or both of its x and y forms)" if key in ("L", "N") else
                      "is required")  # fmt: skip
            raise ParameterError(key, None, reason + (f" (also missing: {more})" if more else ""))
        params = pcls(**take(pnames))
        if "L" in d:  # name the key the user gave, not the derived Lx/Ly
            positive("L", d["L"])
        if "N" in d and (integer("N", d["N"], minimum=8) % 2):
            raise ParameterError("N", d["N"], "must be even")
        try:
            domain = Domain(
                Lx=d.get("Lx", d.get("L")),
                Ly=d.get("Ly", d.get("L")),
                Nx=d.get("Nx", d.get("N")),
                Ny=d.get("Ny", d.get("N")),
            )
        except ParameterError as exc:  # name the key the user gave: L for a side it sets
            if exc.field in ("Lx", "Ly") and exc.field not in d and "L" in d:
                raise ParameterError("L", d["L"], exc.reason) from None
            raise
        numerics = Numerics(**take(f.name for f in fields(Numerics)))
        init = InitSpec(**{v: d[k] for k, v in _INIT_KEYS.items() if k in d})
        for name in ("noise", "perturb"):  # a start above the blow-up bound has blown up
            if getattr(init, name) >= numerics.max_amplitude:
                raise ParameterError(name, getattr(init, name), "must be below max_amplitude="
                                     f"{numerics.max_amplitude:g}, the blow-up bound on |psi|")
        if not init.is_file:  # a start the model is known to blow up (eq. w from noise)
            MODELS[model].check_start(params, domain.Lx * domain.Ly, init.kind)
        return cls(model, params, domain, numerics, init)

    @staticmethod
    def missing(d: Mapping[str, Any]) -> list[str]:
        """The required keys the flat mapping ``d`` lacks (None counts as absent), every one:
        the coefficients of its model without a default (its parameters declared
        ``required``), ``L`` unless ``Lx`` and ``Ly``, ``N`` unless ``Nx`` and ``Ny``, ``dt``,
        ``t_end``."""
        d = {k: v for k, v in d.items() if v is not None}
        model = MODELS.get(d.get("model", DEFAULT_MODEL))
        out = [] if model is None else [
            f.name for f in fields(model.params_class)
            if f.default is MISSING and f.default_factory is MISSING and f.name not in d
        ]  # fmt: skip
        out += [k for k in ("L", "N") if k not in d and (k + "x" not in d or k + "y" not in d)]
        return out + [k for k in ("dt", "t_end") if k not in d]

    def to_dict(self) -> dict[str, Any]:
        """Flat mapping that :meth:`from_dict` reads back (None values dropped)."""
        out: dict[str, Any] = {"model": self.model}
        out.update(asdict(self.params))
        out.update(asdict(self.domain))
        out.update(asdict(self.numerics))
        init = asdict(self.init)
        out.update({k: init[v] for k, v in _INIT_KEYS.items()})
        return {k: v for k, v in out.items() if v is not None}
