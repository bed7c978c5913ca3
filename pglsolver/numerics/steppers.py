"""Time steppers for ∂t X = L X + N(X) + F, generic over the models, registered as data.

Both schemes treat the linear part exactly through matrix functions of the per-k symbol blocks
(:mod:`pglsolver.numerics.matfuncs`) and the constant forcing F exactly through φ1.

- ``split``: Strang splitting e^{hL/2} e^{hN} e^{hL/2} with the exact linear propagator and the
  model's nonlinear flow (exact for eq1 and sh1), second order. Consecutive half steps are
  fused, so a step costs one forward and one inverse transform of the state.
- ``etdrk4``: the exponential time-differencing Runge–Kutta scheme of Cox & Matthews
  (J. Comput. Phys. 176, 430, 2002) with the φ-functions of Kassam & Trefethen (2005) evaluated
  as matrix functions of the 2×2 blocks by contour integrals, fourth order.

Both run in the model's precision (float64, or float32 fields with complex64 spectra: the
matrix functions are computed in float64 and rounded once) and with the model's kernels: the
numpy passes (the reference; the block products: :mod:`pglsolver.numerics.operators`) or the
compiled single passes of :mod:`pglsolver.numerics.kernels` (the same operations in the same
order, to round-off).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pglsolver.numerics._fft import RealFFT2
from pglsolver.numerics.matfuncs import block_functions
from pglsolver.numerics.models.base import Model
from pglsolver.numerics.operators import CHUNK_DOUBLES as CHUNK_DOUBLES
from pglsolver.numerics.operators import BlockOperator
from pglsolver.numerics.operators import row_chunks as row_chunks


class Stepper:
    """Shared set-up: the transform of the state, distinct k² values, operator builder.

    A scheme states its own stability fact for eq1 (:meth:`max_dt`, :attr:`dt_rule`), which
    :mod:`pglsolver.numerics.stability` asks; a scheme that states none is refused by a study.
    """

    name = ""
    order = 0
    #: :meth:`max_dt` in words, for messages (``0.6/(gamma - 1)``)
    dt_rule = ""

    @classmethod
    def max_dt(cls, gamma: float) -> float | None:
        """The largest dt at which the scheme is safe for eq1 (the PGLE) at forcing ``gamma``
        (inf: no limit; None: none known)."""
        return None

    def __init__(
        self,
        model: Model,
        dt: float,
        contour_points: int = 32,
    ) -> None:
        self.model = model
        self.dt = dt
        self.npts = contour_points
        grid = model.grid
        #: the fields' real dtype and the kernels (None: numpy), both the model's
        self.dtype, self.kern = model.dtype, model.kern
        self.fft = RealFFT2(grid.shape, model.ncomp, model.threads, model.planner, self.dtype)
        self.k2u, inverse = np.unique(grid.k2, return_inverse=True)
        self._inverse = inverse.reshape(grid.k2.shape)
        self.symbol = model.linear_blocks(self.k2u)
        self.forcing = model.forcing()
        self.L = self._operator(self.symbol)
        rows = max(r.stop - r.start for r in self.L.chunks)
        self._tmp = np.empty((4, rows, 2 * grid.spectral_shape[-1]), self.dtype)

    def _operator(self, blocks) -> BlockOperator:
        return BlockOperator(blocks, self._inverse, self.dtype, self.kern)

    def _functions(self, funcs, scale: float = 1.0, h: float | None = None) -> list[BlockOperator]:
        """BlockOperators of f(h L) for each f, coefficients multiplied by ``scale``."""
        h = self.dt if h is None else h
        per_block = [block_functions(h * M, funcs, self.npts) for _, M in self.symbol]
        ops = []
        for n in range(len(funcs)):
            blocks = [(idx, scale * per_block[b][n]) for b, (idx, _) in enumerate(self.symbol)]
            ops.append(self._operator(blocks))
        return ops

    def _k0_function(self, f, h: float) -> np.ndarray:
        """f(h L) at k = 0 as a dense (ncomp, ncomp) matrix."""
        out = np.zeros((self.model.ncomp, self.model.ncomp))
        for idx, M in self.symbol:
            (val,) = block_functions(h * M[:1], [f], self.npts)
            out[np.ix_(idx, idx)] = val[0]
        return out

    @staticmethod
    def fview(a: np.ndarray) -> np.ndarray:
        """Float view of a complex spectrum (…, Nkx) → (…, 2 Nkx)."""
        return a.view(a.real.dtype)

    def time_derivative(self, X: np.ndarray) -> np.ndarray:
        """∂t X = L X + N(X) + F at the state X (ncomp, Ny, Nx), for diagnostics."""
        f = self.fft
        f.real[...] = X
        spec = self.fview(f.forward())
        self.L.apply(spec, spec, self._tmp)
        dX = f.backward() * f.scale
        N = self.model.nonlinear(X, np.empty_like(X))
        dX += N
        dX += self.forcing[:, None, None]
        return dX

    def advance(self, X: np.ndarray, nsteps: int) -> None:
        """Advance X (ncomp, Ny, Nx) in place by ``nsteps`` steps of ``dt``."""
        raise NotImplementedError


def _phi1(z):
    return np.expm1(z) / z


class SplitStep(Stepper):
    """Strang split-step (second order): exact linear propagator, model's nonlinear flow."""

    name = "split"
    order = 2
    dt_rule = "no limit"

    @classmethod
    def max_dt(cls, gamma: float) -> float:
        """inf: the linear part and the cubic term of eq1 are both advanced exactly, so no dt
        makes it unstable (its error grows smoothly with dt)."""
        return math.inf

    def __init__(self, model: Model, dt: float, **kw) -> None:
        super().__init__(model, dt, **kw)
        s = self.fft.scale
        self.E_half, self.E_full = self._functions([lambda z: np.exp(z / 2), np.exp], scale=s)
        # φ1 parts of the affine linear flow at k = 0 (normalised spectrum = mean value).
        self.g_half = self._k0_function(_phi1, dt / 2) @ self.forcing * (dt / 2)
        self.g_full = self._k0_function(_phi1, dt) @ self.forcing * dt
        self._forced = bool(np.any(self.forcing))

    def _linear(self, op: BlockOperator, g: np.ndarray) -> None:
        f = self.fft
        spec = f.forward()
        op.apply(self.fview(spec), self.fview(spec), self._tmp)
        if self._forced:
            spec[:, 0, 0] += g
        f.backward()

    def advance(self, X: np.ndarray, nsteps: int) -> None:
        """Strang steps with fused half steps: one transform pair per step."""
        f = self.fft
        f.real[...] = X
        self._linear(self.E_half, self.g_half)
        for n in range(nsteps):
            self.model.nonlinear_flow(f.real, self.dt)
            last = n == nsteps - 1
            if last:
                self._linear(self.E_half, self.g_half)
            else:
                self._linear(self.E_full, self.g_full)
        X[...] = f.real


def _etd_f1(z):
    return (-4 - z + np.exp(z) * (4 - 3 * z + z**2)) / z**3


def _etd_f2(z):
    return (2 + z + np.exp(z) * (z - 2)) / z**3


def _etd_f3(z):
    return (-4 - 3 * z - z**2 + np.exp(z) * (4 - z)) / z**3


#: dt·(γ − 1) that ETDRK4 keeps below for eq1 (75 % of the lowest measured edge, 0.78:
#: :mod:`pglsolver.numerics.stability`).
ETDRK4_EDGE_SAFE = 0.6


class ETDRK4(Stepper):
    """ETDRK4 (Cox & Matthews 2002) with matrix φ-functions by contour integrals (4th order).

    Spectra of the state are kept normalised (FFT/(Nx·Ny)), so an inverse transform gives the
    field directly; spectra of N are raw FFTs, and the 1/(Nx·Ny) is folded into Q, f1, f2, f3.
    Each N evaluation transforms in place and writes its forward transform straight into its
    own buffer (one FFTW plan per buffer), so no spectrum is copied that need not be.
    """

    name = "etdrk4"
    order = 4
    dt_rule = f"{ETDRK4_EDGE_SAFE:g}/(gamma - 1)"

    @classmethod
    def max_dt(cls, gamma: float) -> float:
        """:data:`ETDRK4_EDGE_SAFE` / (γ − 1) for γ > 1 (the cubic term of eq1 is explicit: its
        stiffness ~|ψ|² ≤ γ − 1 sets the edge); inf for γ ≤ 1 (patterns there are weak)."""
        return ETDRK4_EDGE_SAFE / (gamma - 1.0) if gamma > 1.0 else math.inf

    def __init__(self, model: Model, dt: float, **kw) -> None:
        super().__init__(model, dt, **kw)
        s = self.fft.scale
        self.E, self.E2 = self._functions([np.exp, lambda z: np.exp(z / 2)])
        self.Q, self.f1, f2, self.f3 = self._functions(
            [lambda z: np.expm1(z / 2) / z, _etd_f1, _etd_f2, _etd_f3], scale=dt * s
        )
        f2.double()  # an exact doubling: 2f2·(Na + Nb) is f2·2(Na + Nb) bit for bit
        self.f2x2 = f2
        shape = (model.ncomp, *model.grid.spectral_shape)
        self._v, self._a, self._e2v = (np.empty(shape, self.fft.cdtype) for _ in range(3))
        self._Nv, self._Na, self._Nb, self._Nc = (self.fft.spectrum_buffer() for _ in range(4))
        self._fwd = {
            id(b): self.fft.forward_plan(b) for b in (self._Nv, self._Na, self._Nb, self._Nc)
        }
        self._neg_ky = (-np.arange(model.grid.domain.Ny)) % model.grid.domain.Ny
        self._F0 = self.forcing * model.grid.npoints  # forcing in raw-spectrum units
        self._forced = bool(np.any(self.forcing))

    def _N(self, out: np.ndarray) -> None:
        """out ← FFT(N(x) + F) where x = inverse FFT of ``fft.spec`` (which is destroyed)."""
        f = self.fft
        x = f.backward()
        self.model.nonlinear(x, x)
        self._fwd[id(out)]()
        if self._forced:
            out[:, 0, 0] += self._F0

    def _hermitian(self, v: np.ndarray) -> None:
        """Restore the symmetry v(−ky) = v(ky)* of the columns kx = 0 and kx = Nx/2 in place.

        The half spectrum of a real field stores those two columns in full; rounding breaks
        their symmetry, and the inverse transform ignores the broken part, so it is never
        saturated by N: in an unstable mode (k = 0 grows at s − 1 from ψ = 0) it grows
        exponentially and overflows a long chunk. One projection per step keeps it at zero.
        """
        for col in (0, -1):
            c = v[:, :, col]
            c[...] = 0.5 * (c + np.conj(c[:, self._neg_ky]))

    def advance(self, X: np.ndarray, nsteps: int) -> None:
        """ETDRK4 steps in spectral space; one transform pair at each end of the chunk."""
        if self.kern is not None:
            self._advance_compiled(X, nsteps)
            return
        tmp = self._tmp
        v, a, e2v = self._v, self._a, self._e2v
        Nv, Na, Nb, Nc = self._Nv, self._Na, self._Nb, self._Nc
        fv, fa, fe2v, fNv, fNa, fNc = (self.fview(b) for b in (v, a, e2v, Nv, Na, Nc))
        E, E2, Q, f1, f2x2, f3 = self.E, self.E2, self.Q, self.f1, self.f2x2, self.f3
        f = self.fft
        spec = f.spec
        fspec = self.fview(spec)
        f.real[...] = X
        np.multiply(f.forward(), f.scale, out=v)
        for _ in range(nsteps):
            spec[...] = v
            self._N(Nv)
            E2.apply(fv, fe2v, tmp)
            Q.apply(fNv, fa, tmp, base=fe2v)
            spec[...] = a
            self._N(Na)
            Q.apply(fNa, fspec, tmp, base=fe2v)
            self._N(Nb)
            E2.apply(fa, fspec, tmp)
            np.multiply(Nb, 2, out=Nc)  # Nc is free until N(c) below
            Nc -= Nv
            Q.apply(fNc, fspec, tmp, accumulate=True)
            self._N(Nc)
            E.apply(fv, fv, tmp)
            f1.apply(fNv, fv, tmp, accumulate=True)
            Na += Nb
            f2x2.apply(fNa, fv, tmp, accumulate=True)  # f2 · 2(N(a) + N(b))
            f3.apply(fNc, fv, tmp, accumulate=True)
            self._hermitian(v)
        spec[...] = v
        X[...] = f.backward()

    def _advance_compiled(self, X: np.ndarray, nsteps: int) -> None:
        """:meth:`advance` with the stage combinations fused per block (compiled kernels):
        a = E2 v + Q N(v); b = E2 v + Q N(a); c = E2 a + Q (2N(b) − N(v));
        v ← E v + f1 N(v) + 2 f2 (N(a) + N(b)) + f3 N(c), each one pass."""
        k = self.kern
        v, a, e2v = self._v, self._a, self._e2v
        Nv, Na, Nb, Nc = self._Nv, self._Na, self._Nb, self._Nc
        fv, fa, fe2v, fNv, fNa, fNb, fNc = map(self.fview, (v, a, e2v, Nv, Na, Nb, Nc))
        f = self.fft
        spec = f.spec
        fspec = self.fview(spec)
        two = self.dtype.type(2)
        parts = list(zip(*(op.planes for op in (self.E, self.E2, self.Q, self.f1, self.f2x2,
                                                 self.f3)), strict=True))  # fmt: skip
        f.real[...] = X
        np.multiply(f.forward(), f.scale, out=v)
        for _ in range(nsteps):
            spec[...] = v
            self._N(Nv)
            for (i, m, _), (_, _, E2), (_, _, Q), *_ in parts:
                s = slice(i, i + m)
                (k.etd_a2 if m == 2 else k.etd_a1)(E2, Q, fv[s], fNv[s], fe2v[s], fa[s])
            spec[...] = a
            self._N(Na)
            self.Q.apply(fNa, fspec, self._tmp, base=fe2v)
            self._N(Nb)
            for (i, m, _), (_, _, E2), (_, _, Q), *_ in parts:
                s = slice(i, i + m)
                etd_c = k.etd_c2 if m == 2 else k.etd_c1
                etd_c(E2, Q, fa[s], fNb[s], fNv[s], fNc[s], fspec[s], two)
            self._N(Nc)
            for (i, m, E), _, _, (_, _, F1), (_, _, F2), (_, _, F3) in parts:
                s = slice(i, i + m)
                etd_v = k.etd_v2 if m == 2 else k.etd_v1
                etd_v(E, F1, F2, F3, fv[s], fNv[s], fNa[s], fNb[s], fNc[s])
            self._hermitian(v)
        spec[...] = v
        X[...] = f.backward()


@dataclass(frozen=True)
class StepCost:
    """Measured cost of one step of a scheme (the job model of :mod:`pglsolver.study.resources`)."""

    #: seconds per step, per grid point and per log2(N) (the FFT-bound part)
    seconds_per_point_log: float
    #: bytes per grid point (the stepper's work arrays and the fields)
    bytes_per_point: float


@dataclass(frozen=True)
class Scheme:
    """A registered time-stepping scheme: its class, formal order, source and cost."""

    name: str
    cls: type[Stepper]
    order: int
    citation: str
    #: rounded up from the measurements tabled in :mod:`pglsolver.study.resources`
    cost: StepCost


#: name -> scheme: the one list of steppers (RunSpec, ``pgl run --stepper``, job resources)
SCHEMES: dict[str, Scheme] = {
    s.name: s
    for s in (
        Scheme(
            "split",
            SplitStep,
            2,
            "Strang, SIAM J. Numer. Anal. 5, 506 (1968)",
            StepCost(seconds_per_point_log=10e-9, bytes_per_point=250.0),
        ),
        Scheme(
            "etdrk4",
            ETDRK4,
            4,
            "Cox & Matthews, J. Comput. Phys. 176, 430 (2002); "
            "Kassam & Trefethen, SIAM J. Sci. Comput. 26, 1214 (2005)",
            StepCost(seconds_per_point_log=30e-9, bytes_per_point=450.0),
        ),
    )
}

#: the scheme of the studies (config/config.yaml) and of a RunSpec that names none
DEFAULT_STEPPER = "etdrk4"


def build_stepper(name: str, model: Model, dt: float, **kw) -> Stepper:
    """Instantiate the scheme registered under ``name`` for ``model`` and step ``dt`` (in the
    model's precision, with its kernels)."""
    return SCHEMES[name].cls(model, dt, **kw)
