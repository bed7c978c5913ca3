"""Several points of a study advanced together: the split step with a leading batch axis.

:class:`BatchSplitStep` advances B points of the PGLE (eq1 with the forcing of eq_11, ε = 0)
that share a mesh and a step dt, each with its own ω, γ, b, q, Φ, by the scheme of
:class:`~pglsolver.numerics.steppers.SplitStep`: Strang splitting with the exact linear
propagator of each point's 2×2 symbol and the exact cubic flow, consecutive half steps fused.
The stacked state (B, 2, Ny, Nx) is stepped in chunks of points: a chunk goes through one
:class:`~pglsolver.numerics._fft.RealFFT2` of 2·chunk fields (its leading axis is the batch, so
pyFFTW is still used only by ``_fft``; one pair of plans per chunk shape), and the per-k
propagators, the forcing and the cubic flow act on the whole chunk in a few numpy calls per
step, so the Python cost of a step is paid once per chunk. The default chunk keeps a chunk's
arrays within ~1 MiB (in cache): at N = 128 that is one point at a time, because pointwise
work on arrays spilled out of cache costs more than the Python it saves
(``benchmarks/bench_batch.py`` measures both).

Each point stops after its own number of steps, and a point whose field becomes non-finite or
whose |ψ| exceeds its ``max_amplitude`` is frozen (its field at detection is handed back) and
reported as failed, while the others go on. The transforms act on each field separately and
every other operation is pointwise in the batch, so nothing leaks from one point into another.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pglsolver.errors import ParameterError
from pglsolver.numerics._fft import RealFFT2
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.matfuncs import block_functions
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.models.pgle import PGLE, PGLEParams
from pglsolver.numerics.operators import BlockOperator
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.steppers import _phi1


def _forcing_step(M0: np.ndarray, F: np.ndarray, h: float, npts: int) -> np.ndarray:
    """h φ1(h L(0)) F of each point (B, 2): the exact k = 0 increment of a constant forcing."""
    return h * np.einsum("bij,bj->bi", block_functions(h * M0, [_phi1], npts)[0], F)


class _Propagator:
    """e^{hL} of every point on the half spectrum, as diagonal and off-diagonal parts.

    ``diag`` (B, 2, Ny, 2 Nkx) holds (E00, E11) and ``off`` holds (E01, E10), repeated for the
    float view of the spectra (see :class:`~pglsolver.numerics.steppers.BlockOperator`), times
    the transform's 1/(Nx·Ny); ``g`` (B, 2) is the exact forcing increment h φ1(hL(0)) F of the
    k = 0 mode (in mean-value units).
    """

    def __init__(self, E: np.ndarray, inverse: np.ndarray, g: np.ndarray) -> None:
        full = [BlockOperator([((0, 1), E_i)], inverse).blocks[0][1] for E_i in E]
        self.diag = np.ascontiguousarray([[c[0, 0], c[1, 1]] for c in full])
        self.off = np.ascontiguousarray([[c[0, 1], c[1, 0]] for c in full])
        self.g = g

    def apply(self, x: np.ndarray, tmp: np.ndarray, sel=slice(None)) -> None:
        """x ← E x in place on float views (b, 2, Ny, 2 Nkx) of points ``sel``; tmp like x."""
        np.multiply(self.off[sel], x[:, ::-1], out=tmp)
        x *= self.diag[sel]
        x += tmp


@dataclass
class BatchStatus:
    """Outcome of each point: steps taken so far, and whether (and why) it failed."""

    steps: np.ndarray
    failed: np.ndarray
    reason: list[str]


class _Work:
    """The transform and work arrays of a chunk of ``c`` points (one pair of plans per shape)."""

    def __init__(self, grid: Grid, c: int, threads: int, planner: str) -> None:
        ny, nx = grid.shape
        self.fft = RealFFT2(grid.shape, 2 * c, threads, planner)
        self.real = self.fft.real.reshape(c, 2, ny, nx)
        self.spec = self.fft.spec.reshape(c, 2, ny, nx // 2 + 1)
        self.fspec = self.spec.view(np.float64)
        self.tmp = np.empty_like(self.fspec)
        self.r = np.empty((c, ny, nx))


class BatchSplitStep:
    """Strang split step of eq1/eq_11 for B points at once (same mesh and dt, own parameters).

    ``params``: one :class:`PGLEParams` per point (ε = 0); ``max_amplitude``: the bound on |ψ|
    of each point (a number or one per point), checked every ``check_every`` steps on the field
    between two linear steps (half a linear step ahead of the state) and on the final field;
    a point whose propagator overflows (γ·dt too large for float64) fails before any step.
    ``chunk``: points stepped together through all their steps before the next chunk starts
    (default: as many as keep a chunk's arrays within ~1 MiB, so they stay in cache; at
    least 1). Internally the state is ``sqrt(2 dt)·X``, which makes the cubic flow
    Y / sqrt(1 + |Y|²) one multiplication shorter.
    """

    name = "split"

    def __init__(
        self,
        params: Sequence[PGLEParams],
        grid: Grid,
        dt: float,
        *,
        max_amplitude: float | Sequence[float] = 1e3,
        check_every: int = 10,
        chunk: int | None = None,
        threads: int = 1,
        planner: str = "estimate",
        contour_points: int = 32,
    ) -> None:
        if not params:
            raise ParameterError("params", list(params), "a batch needs at least one point")
        for p in params:
            if p.eps != 0.0:
                raise ParameterError("eps", p.eps, "the batched split step has ε = 0 only")
        if check_every < 1:
            raise ParameterError("check_every", check_every, "must be >= 1")
        if chunk is not None and chunk < 1:
            raise ParameterError("chunk", chunk, "must be >= 1")
        B = self.batch = len(params)
        self.grid, self.dt, self.check_every = grid, dt, int(check_every)
        per_point = 11 * 8 * grid.npoints  # bytes: fields, spectra, work, 4 coefficient planes
        self.chunk = min(B, chunk or max(1, 2**20 // per_point))
        self._threads, self._planner = threads, planner
        self._sigma = np.sqrt(2 * dt)
        amp = np.broadcast_to(np.asarray(max_amplitude, dtype=float), (B,))
        self._limit = 1.0 + 2 * dt * amp**2  # bound on 1 + |Y|² = 1 + 2 dt |ψ|²
        models = [PGLE(p, grid) for p in params]
        k2u, inverse = np.unique(grid.k2, return_inverse=True)
        inverse = inverse.reshape(grid.k2.shape)
        M = np.stack([m.linear_blocks(k2u)[0][1] for m in models])  # (B, K, 2, 2)
        F = np.stack([m.forcing() for m in models])  # (B, 2)
        self._forced = bool(np.any(F))
        s = 1.0 / grid.npoints  # the inverse transform is unnormalised
        with np.errstate(over="ignore", invalid="ignore"):  # overflow: that point fails below
            Eh, Ef = block_functions(
                (dt * M).reshape(-1, 2, 2), [lambda z: np.exp(z / 2), np.exp], contour_points
            )
            gh, gf = (_forcing_step(M[:, 0], F, h, contour_points) for h in (dt / 2, dt))
        Eh, Ef = (s * E.reshape(B, len(k2u), 2, 2) for E in (Eh, Ef))
        bad = ~(np.isfinite(Ef).all(axis=(1, 2, 3)) & np.isfinite(Eh).all(axis=(1, 2, 3)))
        bad |= ~(np.isfinite(gh).all(axis=1) & np.isfinite(gf).all(axis=1))
        for E in (Eh, Ef, gh, gf):  # a failed point gets a zero propagator: no inf·0 later
            E[bad] = 0.0
        self.half = _Propagator(Eh, inverse, self._sigma * gh)
        self.full = _Propagator(Ef, inverse, self._sigma * gf)
        self.status = BatchStatus(np.zeros(B, int), bad.copy(), [""] * B)
        for i in np.flatnonzero(bad):
            self.status.reason[i] = f"propagator overflows at gamma={params[i].gamma}, dt={dt}"
        self._work: dict[int, _Work] = {}

    @property
    def failed(self) -> np.ndarray:
        """Boolean mask (B,) of the points that failed."""
        return self.status.failed

    def advance(self, X: np.ndarray, nsteps: int | Sequence[int]) -> np.ndarray:
        """Advance the stacked state X (B, 2, Ny, Nx) in place, point i by ``nsteps[i]`` steps.

        Points that failed (now or before) and points given 0 steps keep the field they have
        (a point failing now: its field at detection, mid-step). Returns the failed mask.
        """
        B = self.batch
        n = np.broadcast_to(np.asarray(nsteps), (B,))
        shape = (B, 2, *self.grid.shape)
        if X.shape != shape:
            raise ParameterError("X", X.shape, f"must have shape {shape}")
        if n.dtype.kind not in "iu" or (n < 0).any():
            raise ParameterError("nsteps", n.tolist(), "must be integers >= 0")
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            for lo in range(0, B, self.chunk):
                sl = slice(lo, min(lo + self.chunk, B))
                live = (n[sl] > 0) & ~self.status.failed[sl]
                if live.any():
                    self._advance_chunk(X, n[sl], sl, live)
        return self.failed.copy()

    def _advance_chunk(self, X: np.ndarray, n: np.ndarray, sl: slice, live: np.ndarray) -> None:
        """Strang steps with fused half steps for the points ``sl``; ``live`` is updated."""
        w = self._work.get(sl.stop - sl.start)
        if w is None:
            w = self._work[sl.stop - sl.start] = _Work(
                self.grid, sl.stop - sl.start, self._threads, self._planner
            )
        np.multiply(X[sl], self._sigma, out=w.real)
        w.real[~live] = 0.0
        self._linear(w, sl, self.half, ~live)
        ends = set(n[live].tolist())
        dead = None if live.all() else ~live
        for step in range(1, max(ends) + 1):
            if step % self.check_every == 0:
                self._cubic(w, sl, step - 1, True, live, X)
                dead = None if live.all() else ~live
            else:
                self._cubic(w, sl, step - 1, False, live, X)
            if step not in ends:
                self._linear(w, sl, self.full, dead)
                continue
            ending = live & (n == step)
            if np.array_equal(ending, live):  # the rest ends here: all take the half step
                self._linear(w, sl, self.half, dead)
            else:
                self._linear(w, sl, self.full, dead, ending if ending.any() else None)
            for j in np.flatnonzero(ending):
                self._finish(w, sl.start + j, j, X, step)
            live &= ~ending
            if not live.any():
                break
            dead = ~live

    def _linear(self, w: _Work, sl: slice, prop: _Propagator, dead, ending=None) -> None:
        """real ← inverse FFT of e^{hL} FFT(real); ``dead`` points (a mask or None) zeroed,
        ``ending`` points get the half step."""
        w.fft.forward()
        fs, g = w.fspec, prop.g[sl]
        if ending is not None:  # the last half step of these points, the full one of the others
            saved = fs[ending]
            self.half.apply(saved, np.empty_like(saved), sl.start + np.flatnonzero(ending))
        prop.apply(fs, w.tmp, sl)
        if ending is not None:
            fs[ending] = saved
            g = np.where(ending[:, None], self.half.g[sl], g)
        if self._forced:
            w.spec[:, :, 0, 0] += g
        if dead is not None:
            w.spec[dead] = 0.0
        w.fft.backward()

    def _cubic(self, w: _Work, sl: slice, done: int, check: bool, live, X: np.ndarray) -> None:
        """Exact flow of ∂tψ = −|ψ|²ψ over dt, Y / sqrt(1 + |Y|²); freezes blown-up points."""
        x, r = w.real, w.r
        np.einsum("bijk,bijk->bjk", x, x, out=r)
        r += 1.0
        if check:
            peak = r.max(axis=(1, 2))
            blown = live & ~(peak <= self._limit[sl])  # NaN compares false: caught too
            for j in np.flatnonzero(blown):
                X[sl.start + j] = x[j] / self._sigma
                self._fail(sl.start + j, done, np.sqrt(np.abs(peak[j] - 1.0)) / self._sigma)
            live &= ~blown
        np.sqrt(r, out=r)
        np.divide(x, r[:, None], out=x)

    def _finish(self, w: _Work, i: int, j: int, X: np.ndarray, steps: int) -> None:
        """Hand the field of point i (slot j of the chunk) after ``steps`` steps to X; check it."""
        np.divide(w.real[j], self._sigma, out=X[i])
        peak = float(np.einsum("ijk,ijk->jk", X[i], X[i]).max())
        if not 1.0 + 2 * self.dt * peak <= self._limit[i]:
            self._fail(i, steps, np.sqrt(abs(peak)))
        else:
            self.status.steps[i] += steps

    def _fail(self, i: int, steps: int, amp: float) -> None:
        st = self.status
        st.failed[i], st.steps[i] = True, st.steps[i] + steps
        bound = np.sqrt((self._limit[i] - 1) / (2 * self.dt))
        st.reason[i] = f"blew up after {st.steps[i]} steps (max|psi|={amp:.3g} > {bound:g})"


def advance_batch(
    specs: Sequence[RunSpec], X0s: Sequence[np.ndarray], steps: Sequence[int] | None = None
) -> tuple[np.ndarray, BatchStatus]:
    """Advance each spec's state from X0s[i] (2, Ny, Nx) by ``steps[i]`` split steps, together.

    ``steps`` defaults to each spec's own ``t_end`` in steps; the specs must share model
    ``pgle``, box, mesh and dt; each keeps its parameters and ``max_amplitude``. Returns the
    final fields (B, 2, Ny, Nx) (a failed point's at detection) and the per-point status.
    """
    if not specs:
        raise ParameterError("specs", list(specs), "a batch needs at least one point")
    ref = specs[0]
    for s in specs:
        if MODELS[s.model] is not PGLE:
            reason = f"the batched split step is for {PGLE.name!r} only"
            raise ParameterError("model", s.model, reason)
        if s.domain != ref.domain:
            raise ParameterError("domain", s.domain, f"differs from the batch's {ref.domain}")
        if s.numerics.dt != ref.numerics.dt:
            raise ParameterError("dt", s.numerics.dt, f"differs from the batch's {ref.numerics.dt}")
    if steps is None:
        steps = [s.numerics.steps(s.numerics.t_end) for s in specs]
    num = ref.numerics
    stepper = BatchSplitStep(
        [s.params for s in specs],
        Grid(ref.domain),
        num.dt,
        max_amplitude=[s.numerics.max_amplitude for s in specs],
        threads=num.threads,
        planner=num.planner,
        contour_points=num.contour_points,
    )
    X = np.stack([np.asarray(x, dtype=float) for x in X0s])
    stepper.advance(X, steps)
    return X, stepper.status
