"""What every model provides to the steppers: a linear symbol per |k|² in blocks, N(X), forcing.

The state X has shape (ncomp, Ny, Nx) (real components). The linear part is block diagonal in
components, each block a real (m × m) matrix function of k² (m ≤ 2), evaluated only on the
distinct values of k²; the nonlinear part N(X) is evaluated in real space; a constant forcing F
(ncomp,) acts on the k = 0 mode and is handled exactly by the steppers.

A model class is also the one home of what differs between models for the rest of the package
(the initial states, the run file, the study's config and grid, the theory that applies): its
state's file form (:attr:`Model.file_fields`, :meth:`Model.file_form`, :meth:`Model.from_file`),
its flat state (:meth:`Model.flat_frame`), its parameters (:attr:`Model.parameters`, each declared
once: the config schema, the ``pgl run`` flags and the cube's axis attributes are built from
them; its config keys and grid axes are views of them), whether eq1's theory applies
(:attr:`Model.eq1`) and its onset (:meth:`Model.onset_gamma`). These are class-level facts
(classmethods): callers hold a spec, not a built model. Nothing outside
:mod:`pglsolver.numerics.models` switches on a model's name.

A model works in one precision (``precision``: the dtype of the fields its steppers hold,
float64 or float32) and with one implementation of its pointwise work (``kern``: None for the
numpy reference, else the compiled kernels of :mod:`pglsolver.numerics.kernels`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from pglsolver.errors import InapplicableStart
from pglsolver.numerics._fft import RealFFT2
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.kernels import load as load_kernels
from pglsolver.numerics.models.parameters import AXIS, KEY, Param

Block = tuple[tuple[int, ...], np.ndarray]


@dataclass(frozen=True)
class FieldSetup:
    """How a model holds and transforms its fields, for the model and its stepper alike: FFTW
    ``threads`` and ``planner``, the fields' ``precision`` (float64 or float32) and the
    ``kernels`` of the pointwise work (:data:`pglsolver.numerics.kernels.KERNELS`). A run's
    is :attr:`pglsolver.numerics.params.Numerics.field_setup`."""

    threads: int = 1
    planner: str = "estimate"
    precision: str = "float64"
    kernels: str = "auto"


#: the setup of a model built without one: one thread, FFTW_ESTIMATE, float64, auto kernels
DEFAULT_SETUP = FieldSetup()


class Model:
    """Base class; subclasses set the class attributes and implement the three methods below."""

    #: registry name (``RunSpec.model``, ``--model``)
    name: str = ""
    #: the frozen, validated coefficients of the equation (a dataclass)
    params_class: type = object
    #: names of the real components of the state X
    components: tuple[str, ...] = ()
    #: True when :meth:`nonlinear_flow` solves the nonlinear sub-problem exactly.
    exact_flow: bool = False
    #: the fields of its run file, in order (:meth:`file_form`): ψ as ``psi_re``, ``psi_im``
    #: always (a real ψ has ``psi_im`` = 0), then the model's other components
    file_fields: tuple[str, ...] = ("psi_re", "psi_im")
    #: its parameters, each declared once (:class:`~.parameters.Param`): the fields of
    #: ``params_class``, and the axes of its studies in their path order (derived axes, and
    #: axes its equation does not take, among them)
    parameters: ClassVar[tuple[Param, ...]] = ()
    #: whether a study may run it (False: ``pgl run`` only)
    studied: ClassVar[bool] = True
    #: whether the theory of eq1 applies to its runs: the phase-diagram lines 1–7, the flat
    #: states' features and growth rates, the interface drift, the steppers' stability rule
    eq1: bool = False
    #: the module of :mod:`pglsolver.theory` with its own phase-diagram lines (drawn by the
    #: figures on its studies' planes), None: none
    own_theory: str | None = None
    #: whether :meth:`onset_gamma` knows the onset γ_c of its trivial state (the ``epsilon``
    #: grid axis of a study, γ = (1 + ε) γ_c)
    has_onset: bool = False

    def __init__(self, params: object, grid: Grid, setup: FieldSetup = DEFAULT_SETUP):
        self.params = params
        self.grid = grid
        #: threads, planner, precision and kernels (its stepper's transforms use the same)
        self.setup = setup
        self.threads = setup.threads
        self.planner = setup.planner
        #: real dtype of the fields (float64 or float32); spectra are the matching complex
        self.dtype = np.dtype(setup.precision)
        #: the compiled kernels, or None: the numpy reference (:func:`kernels.load`)
        self.kern = load_kernels(setup.kernels, int(np.prod(grid.shape)))
        self._ffts: dict[int, RealFFT2] = {}

    @classmethod
    def param(cls, name: str) -> Param:
        """The declaration of its parameter ``name`` (KeyError: none)."""
        for p in cls.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    @classmethod
    def config_keys(cls) -> tuple[str, ...]:
        """The keys of a study config's ``model:`` section (beside ``name``)."""
        return tuple(p.name for p in cls.parameters if p.role != AXIS and p.sets is None)

    @classmethod
    def grid_axes(cls) -> tuple[str, ...]:
        """Every grid axis a study of it may have, in path order (the ``epsilon`` axis of
        :attr:`has_onset` aside): its :data:`~.parameters.AXIS` parameters always, its
        :data:`~.parameters.KEY` ones and derived ones where the grid names them."""
        return tuple(p.name for p in cls.parameters if p.is_axis)

    @classmethod
    def optional_axes(cls) -> tuple[str, ...]:
        """The grid axes a study of it has only where its grid names them."""
        return tuple(p.name for p in cls.parameters if p.role == KEY)

    @classmethod
    def derived_axes(cls) -> dict[str, str]:
        """Derived grid axes -> the parameter each one sets (:meth:`derived_value`)."""
        return {p.name: p.sets for p in cls.parameters if p.sets is not None}

    @classmethod
    def psi_components(cls) -> int:
        """How many of the state's first components are ψ (``psi_re``, ``psi_im``): 1 or 2."""
        return sum(c in ("psi_re", "psi_im") for c in cls.components)

    @classmethod
    def file_form(cls, X: np.ndarray) -> dict[str, np.ndarray]:
        """The named fields of the state X for its run file (:attr:`file_fields`); a field
        that is no component (``psi_im`` of a real ψ) is zeros."""
        return {
            n: X[cls.components.index(n)] if n in cls.components else np.zeros_like(X[0])
            for n in cls.file_fields
        }

    @classmethod
    def uniform_values(cls, params: object) -> dict[str, float]:
        """The uniform value of each component that is not ψ, in a fresh start (none here)."""
        return {}

    @classmethod
    def from_file(
        cls, psi: np.ndarray, others: Mapping[str, np.ndarray], params: object
    ) -> np.ndarray:
        """The state X from a file's complex ψ and its other fields ``others`` (name -> array);
        a component the file lacks takes its :meth:`uniform_values`."""
        uniform = cls.uniform_values(params)
        parts = {"psi_re": psi.real, "psi_im": psi.imag}
        return np.array([
            parts[c] if c in parts else others[c] if c in others else np.full(psi.shape, uniform[c])
            for c in cls.components
        ])  # fmt: skip

    @classmethod
    def compose(cls, params: object, A: np.ndarray, theta: float) -> np.ndarray:
        """The state ψ = A e^{iθ} of a phase-locked real profile A (the others uniform)."""
        uniform = cls.uniform_values(params)
        X = np.empty((len(cls.components), *A.shape))
        for i, c in enumerate(cls.components):
            if c == "psi_re":
                X[i] = A * math.cos(theta)
            elif c == "psi_im":
                X[i] = A * math.sin(theta)
            else:
                X[i] = uniform[c]
        return X

    @classmethod
    def flat_frame(cls, params: object) -> tuple[float, float]:
        """(R, θ) of its flat states ψ = ±R e^{iθ}; :class:`InapplicableStart` where there are
        none (here: none known)."""
        raise InapplicableStart("model", cls.name, "has no flat states known to the package")

    @classmethod
    def check_start(cls, params: object, area: float, init: str) -> None:
        """Refuse a start ``init`` (a kind of :data:`~pglsolver.numerics.params.INIT_KINDS` or
        a file) from which the model's solution is known to blow up in a box of ``area``
        (:class:`~pglsolver.errors.ParameterError` naming the parameter and the reason); here:
        none is."""

    @classmethod
    def most_unstable_k(cls, params: object, kmax: float = 4.0) -> float:
        """The wavenumber of fastest growth of its base state (the hexagon start's)."""
        raise InapplicableStart("init", "hexagons", f"model {cls.name} knows no unstable k")

    @classmethod
    def derived_value(cls, axis: str, value: float, params: Mapping[str, float]) -> float:
        """The parameter value derived axis ``axis`` = ``value`` sets, with the model's other
        parameters ``params`` (:meth:`derived_axes`); TheoryError where none exists."""
        raise KeyError(axis)

    @classmethod
    def onset_gamma(cls, eps: float, omega: float, b: float, params: Mapping[str, float]) -> float:
        """γ = (1 + ε) γ_c(ω, b, …): ``eps`` above the onset (:attr:`has_onset`)."""
        raise NotImplementedError(f"model {cls.name} knows no onset")

    @property
    def ncomp(self) -> int:
        """Number of real components of the state."""
        return len(self.components)

    def fft(self, batch: int) -> RealFFT2:
        """A model-private transform of ``batch`` fields (plans made once, on first use)."""
        if batch not in self._ffts:
            self._ffts[batch] = RealFFT2(
                self.grid.shape, batch, self.threads, self.planner, self.dtype
            )
        return self._ffts[batch]

    def derivative_wavenumbers(self) -> tuple[np.ndarray, np.ndarray]:
        """kx, ky for odd derivatives: the Nyquist modes are zeroed (they have no sign)."""
        kx = self.grid.kx.astype(self.dtype)
        ky = self.grid.ky.astype(self.dtype)
        kx[..., -1] = 0.0
        ky[self.grid.domain.Ny // 2, ...] = 0.0
        return kx, ky

    def linear_blocks(self, k2: np.ndarray) -> list[Block]:
        """Blocks (component indices, symbol (K, m, m)) of the linear operator at values k2 (K,)."""
        raise NotImplementedError

    def forcing(self) -> np.ndarray:
        """Constant forcing (ncomp,) added to ∂t X (zero by default)."""
        return np.zeros(self.ncomp)

    def nonlinear(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """N(X) (without the constant forcing) into ``out``; both (ncomp, Ny, Nx).

        ``out`` may be ``X`` itself (ETDRK4 evaluates N in place): implementations read every
        component they need before overwriting it.
        """
        raise NotImplementedError

    def nonlinear_flow(self, X: np.ndarray, h: float) -> None:
        """Advance ∂t X = N(X) by h in place, to second order at least (Strang splitting).

        Default: the explicit midpoint rule. Models with an exact flow override this.
        """
        k = np.empty_like(X)
        self.nonlinear(X, k)
        mid = X + 0.5 * h * k
        self.nonlinear(mid, k)
        X += h * k
