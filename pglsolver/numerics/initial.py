"""Initial conditions: seeded noise, flat states, straight interfaces, spots, hexagons, run files.

All return the state X of shape (ncomp, Ny, Nx) in the model's real components. The flat states
of eq1 are ψ = ±√(s−1) e^{iθ} with s² = γ² − ω² and θ = ½ atan2(ω, s)
(:func:`pglsolver.theory.linear.flat_state`). Where s ≤ 1 there are none: the starts built
from them (``flat``, ``interface``, ``spot``; ``hexagons`` take their phase θ) raise
:class:`~pglsolver.errors.InapplicableStart` (a study's point is then ``not_applicable``, not
failed); ``noise`` exists everywhere.
"""

from __future__ import annotations

import math

import numpy as np

from pglsolver.errors import ParameterError
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.params import InitSpec, RunSpec


def locked_frame(spec: RunSpec) -> tuple[float, float]:
    """(R, θ) of the flat states ψ = ±R e^{iθ} of the run's model (its
    :meth:`~pglsolver.numerics.models.base.Model.flat_frame`: eq1's, A = ±1 for SH).

    :class:`~pglsolver.errors.InapplicableStart` (a :class:`ParameterError`) naming ``gamma``
    where s ≤ 1 (no flat states), with the message of :func:`pglsolver.theory.linear.flat_state`:
    the starts built from them (``flat``, ``interface``, ``spot``, ``hexagons``) do not exist
    there.
    """
    return MODELS[spec.model].flat_frame(spec.params)


def _compose(spec: RunSpec, grid: Grid, A: np.ndarray) -> np.ndarray:
    """State from the phase-locked real profile A: ψ = A e^{iθ}, the other components uniform."""
    _, theta = locked_frame(spec)
    return MODELS[spec.model].compose(spec.params, A, theta)


def _interface_width(R: float) -> float:
    """1/κ of the b = 0 interface A = R tanh(κ x), κ = R/√2 (see pglsolver.theory)."""
    return math.sqrt(2) / R


def make_initial(spec: RunSpec, grid: Grid) -> np.ndarray:
    """The initial state of ``spec`` (not for file continuation: see
    :func:`pglsolver.numerics.runfile.load_field`)."""
    init: InitSpec = spec.init
    model = MODELS[spec.model]
    X_, Y_ = grid.mesh()
    Lx, Ly = grid.domain.Lx, grid.domain.Ly
    kind = init.kind
    if kind == "noise":
        X = model.compose(spec.params, np.zeros(grid.shape), 0.0)
    elif kind == "flat":
        R, _ = locked_frame(spec)
        X = _compose(spec, grid, np.full(grid.shape, init.sign * R))
    elif kind == "interface":
        # Two straight interfaces along y (a periodic box holds an even number), at Lx/4, 3Lx/4.
        R, _ = locked_frame(spec)
        w = _interface_width(R)
        A = -init.sign * R * np.tanh((X_ - Lx / 4) / w) * np.tanh((X_ - 3 * Lx / 4) / w)
        X = _compose(spec, grid, A)
    elif kind == "spot":
        R, _ = locked_frame(spec)
        w = _interface_width(R)
        r = np.hypot(X_ - Lx / 2, Y_ - Ly / 2)
        if init.radius >= min(Lx, Ly) / 2:
            raise ParameterError(
                "radius", init.radius, f"must be < half the box ({min(Lx, Ly) / 2})"
            )
        X = _compose(spec, grid, init.sign * R * np.tanh((r - init.radius) / w))
    elif kind == "hexagons":
        X = _compose(spec, grid, _hexagon_profile(spec, grid, X_, Y_))
    else:  # pragma: no cover - RunSpec validation lets only known kinds and file paths through
        raise ParameterError("init", kind, "unknown initial condition")
    return add_noise(spec, grid, X, init.noise)


def add_noise(spec: RunSpec, grid: Grid, X: np.ndarray, amplitude: float) -> np.ndarray:
    """X with ``amplitude`` × the seeded noise of ``spec.init.seed`` (:func:`smooth_noise`,
    one field per ψ component, ρ untouched) added in place: the noise of a fresh start
    (``noise``) and of a continued file (``perturb``) alike."""
    if amplitude > 0:
        rng = np.random.default_rng(spec.init.seed)
        for c in range(MODELS[spec.model].psi_components()):
            X[c] += amplitude * smooth_noise(grid, rng)
    return X


#: Largest wavenumber in the seeded noise: above every pattern wavenumber of eq1 at O(1)
#: parameters, low enough that the field does not depend on the mesh.
NOISE_KMAX = 2.0


def smooth_noise(grid: Grid, rng: np.random.Generator, kmax: float = NOISE_KMAX) -> np.ndarray:
    """Gaussian random field with unit RMS made of the box modes with |k| ≤ kmax.

    The random coefficients are drawn per lattice mode in an order fixed by the box and kmax
    alone, so the same seed gives the same field on any mesh fine enough to hold the modes.
    """
    d = grid.domain
    Mx = min(int(kmax * d.Lx / (2 * math.pi)), d.Nx // 2 - 1)
    My = min(int(kmax * d.Ly / (2 * math.pi)), d.Ny // 2 - 1)
    mx, my = np.meshgrid(np.arange(-Mx, Mx + 1), np.arange(-My, My + 1))
    coef = rng.standard_normal(mx.shape) + 1j * rng.standard_normal(mx.shape)
    coef[(2 * math.pi * mx / d.Lx) ** 2 + (2 * math.pi * my / d.Ly) ** 2 > kmax**2] = 0
    C = np.zeros(grid.shape, complex)
    C[my % d.Ny, mx % d.Nx] = coef
    f = np.fft.ifft2(C).real
    rms = float(np.sqrt(np.mean(f**2)))
    return f / rms if rms > 0 else f


def most_unstable_k(spec: RunSpec, kmax: float = 4.0) -> float:
    """Wavenumber of fastest growth of the base state of the run's model (its
    :meth:`~pglsolver.numerics.models.base.Model.most_unstable_k`).

    eq1: the maximum of :func:`pglsolver.theory.linear.flat_growth_rate` (eq4), or
    ``trivial_growth_rate`` (cond1) where there are no flat states, on a fine k grid; sh1: the
    maximum of −2 + δk² − k⁴ at k² = δ/2.
    """
    return MODELS[spec.model].most_unstable_k(spec.params, kmax)


def _hexagon_profile(spec: RunSpec, grid: Grid, X_: np.ndarray, Y_: np.ndarray) -> np.ndarray:
    """Flat state (or 0) plus three cosines at 120°, wavevectors snapped to the box's lattice."""
    try:
        R, _ = locked_frame(spec)
    except ParameterError:
        R = 0.0
    k = spec.init.hex_k or most_unstable_k(spec)
    Lx, Ly = grid.domain.Lx, grid.domain.Ly
    kx = 4 * math.pi / Lx * max(1, round(k * Lx / (4 * math.pi)))  # kx/2 on the lattice too
    ky = 2 * math.pi / Ly * max(1, round(k * math.sqrt(3) / 2 * Ly / (2 * math.pi)))
    amp = 0.3 * R if R > 0 else 0.3
    hexes = np.cos(kx * X_) + np.cos(kx / 2 * X_ + ky * Y_) + np.cos(kx / 2 * X_ - ky * Y_)
    return spec.init.sign * (R + amp * hexes) if R > 0 else amp * hexes
