"""The parametric Ginzburg–Landau equation (eq1), subharmonic forcing (eq_11), non-local w (w)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pglsolver.errors import InapplicableStart, ParameterError
from pglsolver.numerics.models.base import DEFAULT_SETUP, Block, FieldSetup, Model
from pglsolver.numerics.models.parameters import FIXED_KEY, KEY, Param, check_fields
from pglsolver.theory._common import has_flat_states, s_of


def _fview(a: np.ndarray) -> np.ndarray:
    """Float view (…, 2 Nkx) of a complex spectrum (…, Nkx), for the compiled kernels."""
    return a.view(a.real.dtype)


#: normalisations of the non-local coupling w (eq. w): "area" divides by S, "none" does not
W_NORMS = ("area", "none")


#: The parameters of eq1 itself (the density model's ψ obeys it too).
EQ1_PARAMS: tuple[Param, ...] = (
    Param("omega", "detuning omega of eq1",
          "frequency detuning omega, the term i omega psi of the parametric Ginzburg-Landau "
          "equation d_t psi = gamma psi* - (1 - i omega) psi + (1 + i b) lap psi - |psi|^2 psi",
          label="eq1", required=True),
    Param("gamma", "forcing amplitude gamma of eq1",
          "forcing amplitude gamma >= 0, the term gamma psi* (gamma0 with the non-local term)",
          label="eq1", required=True, minimum=0.0),
    Param("b", "dispersion coefficient b of eq1",
          "dispersion/diffusion ratio b, the term (1 + i b) lap psi", label="eq1",
          default=4.0, required=True),
)  # fmt: skip
#: The subharmonic forcing q e^{iΦ} (eq_11).
FORCING_PARAMS: tuple[Param, ...] = (
    Param("q", "subharmonic forcing amplitude q (eq_11)",
          "amplitude q >= 0 of the added subharmonic forcing q exp(i Phi)", label="eq_11",
          default=0.0, minimum=0.0),
    Param("Phi", "subharmonic forcing phase Phi",
          "phase Phi of the subharmonic forcing q exp(i Phi), in radians, in the frame of psi",
          label="eq_11", units="radian", default=0.0),
)  # fmt: skip
#: The non-local coupling w (eq. w).
NONLOCAL_PARAMS: tuple[Param, ...] = (
    Param("eps", "non-local coupling amplitude eps (eq. w)",
          "amplitude epsilon of the non-local coupling w = (epsilon/S) int exp(-|r-r'|^2/r0^2) "
          "|grad psi|^2 dr' (0: off)", label="w", default=0.0, role=KEY),
    Param("r0", "range r0 of the non-local coupling (eq. w)",
          "range r0 > 0 of the non-local coupling w", label="w", default=40.0,
          exclusive_minimum=0.0, role=KEY),
    Param("w_norm", "normalisation of the non-local kernel (eq. w)",
          "normalisation of the non-local coupling w: area divides by the box area S as eq. w "
          "prints, none omits 1/S; where eps' pi r0^2 omega/b >= 3/2 (eps' = eps/S or eps) w "
          "blows a pattern grown from noise up in finite time, and init noise is refused",
          label="w", units=None, default="area", choices=W_NORMS,
          role=FIXED_KEY),
)  # fmt: skip
PGLE_PARAMS = (*EQ1_PARAMS, *FORCING_PARAMS, *NONLOCAL_PARAMS)
_P = {p.name: p for p in PGLE_PARAMS}


@dataclass(frozen=True)
class PGLEParams:
    """Coefficients of the PGLE (eq1) with subharmonic forcing (eq_11) and non-local w (eq. w).

    ``gamma`` is γ (γ0 when ``eps`` > 0), ``q``/``Phi`` the subharmonic amplitude and phase
    (Φ in the frame of eq1, radians), ``eps``/``r0`` the non-local coupling's amplitude and range,
    ``w_norm`` its normalisation: ``"area"`` divides by the box area S as eq. w prints, ``"none"``
    omits 1/S (see :class:`PGLE`). All dimensionless; declared in :data:`PGLE_PARAMS`.
    """

    omega: float
    gamma: float
    b: float
    q: float = _P["q"].default  # type: ignore[assignment]
    Phi: float = _P["Phi"].default  # type: ignore[assignment]
    eps: float = _P["eps"].default  # type: ignore[assignment]
    r0: float = _P["r0"].default  # type: ignore[assignment]
    w_norm: str = _P["w_norm"].default  # type: ignore[assignment]

    def __post_init__(self) -> None:
        check_fields(self, PGLE_PARAMS)

    @property
    def s(self) -> float:
        """s with s² = γ² − ω² (eq2a); NaN where γ² < ω²."""
        return s_of(self.omega, self.gamma)


#: The gain :func:`nonlocal_gain` at and above which eq. w blows up stripes grown from noise.
NONLOCAL_BLOWUP_GAIN = 1.5


def pattern_k2(p) -> float:
    """k_c² = ω/b of eq1's pattern wavenumber (ω − b k² = 0: ψ = 0's fastest band, line 1's
    onset for bω > 1); 0 where ω/b ≤ 0 or b = 0 (no finite-k band)."""
    return max(p.omega / p.b, 0.0) if p.b != 0 else 0.0


def nonlocal_gain(p, area: float) -> float:
    """G = ε' π r0² k_c² of eq. w (ε' = ε/S with ``w_norm="area"``, S = ``area``; ε with
    ``"none"``), k_c² of :func:`pattern_k2`.

    A stripe ψ = A cos(k_c x) keeps Im ψ = 0 (ω − b k_c² = 0); for r0 ≫ 2π/k_c, w is uniform,
    w = ε' π r0² ⟨|∇ψ|²⟩ = G A²/2, and eq1 projected on cos(k_c x) gives
    dA/dt = (γ − 1 − k_c²) A − (3/4 − G/2) A³. For G > 3/2 (:data:`NONLOCAL_BLOWUP_GAIN`)
    the cubic term drives A to infinity in finite time: a blow-up of the model, not of the
    time step. At ε = 0.002, r0 = 40, ω = 1.2, b = 4, ``"none"`` (Fig. supos): G = 3.02.
    """
    norm = p.eps / area if p.w_norm == "area" else p.eps
    return float(norm * np.pi * p.r0**2 * pattern_k2(p))


def nonlocal_blowup(p, area: float) -> str | None:
    """Why ψ blows up from noise under eq. w at ``p`` in a box of ``area`` (None where it
    does not): the trivial state grows stripes at k_c (γ > 1 + k_c²) and
    :func:`nonlocal_gain` ≥ :data:`NONLOCAL_BLOWUP_GAIN`."""
    if p.eps == 0.0:
        return None
    k2 = pattern_k2(p)
    gain = nonlocal_gain(p, area)
    if p.gamma - 1.0 - k2 <= 0.0 or gain < NONLOCAL_BLOWUP_GAIN:
        return None
    strength = "eps/S" if p.w_norm == "area" else "eps"
    return (f"with eps={p.eps:g}, r0={p.r0:g}, w_norm={p.w_norm}: eq. w's gain on stripes of "
            f"eq1's wavenumber k_c = sqrt(omega/b) = {np.sqrt(k2):.3g}, {strength}*pi*r0^2*k_c^2 "
            f"= {gain:.3g}, is at least {NONLOCAL_BLOWUP_GAIN:g}, where it outgrows their cubic "
            "saturation: a pattern grown from noise blows up in finite time (the model's "
            "blow-up, not the time step's); start from an interface or a spot, or make "
            "eps*r0^2 smaller (w_norm: area divides it by the box area)")  # fmt: skip


def pgle_symbol(p, k2: np.ndarray) -> np.ndarray:
    """Linear symbol of eq1 in (Re ψ, Im ψ) at wavenumbers² k2 (K,) → (K, 2, 2).

    ``p`` has attributes omega, gamma, b: [[γ − 1 − k², −ω + b k²], [ω − b k², −γ − 1 − k²]].
    :func:`pglsolver.theory.linear.trivial_matrix` writes the same matrix on purpose: it is
    kept as an independent oracle (the theory never imports numerics), and the tests compare
    the two.
    """
    k2 = np.asarray(k2, dtype=float)
    M = np.empty((*k2.shape, 2, 2))
    M[..., 0, 0] = p.gamma - 1 - k2
    M[..., 0, 1] = -p.omega + p.b * k2
    M[..., 1, 0] = p.omega - p.b * k2
    M[..., 1, 1] = -p.gamma - 1 - k2
    return M


def eq1_flat_frame(p) -> tuple[float, float]:
    """(R, θ) of the flat states ψ = ±R e^{iθ} of eq1 at ``p.omega``, ``p.gamma``
    (:func:`pglsolver.theory.linear.flat_state`); :class:`InapplicableStart` naming ``gamma``
    where s ≤ 1 (no flat states), with that function's reason."""
    from pglsolver.theory import TheoryError
    from pglsolver.theory.linear import flat_state

    try:
        return flat_state(p.omega, p.gamma)
    except TheoryError as exc:
        reason = str(exc).removeprefix(f"gamma={p.gamma!r}: ")
        raise InapplicableStart("gamma", p.gamma, reason) from None


def eq1_most_unstable_k(p, kmax: float = 4.0) -> float:
    """Wavenumber of fastest growth of eq1's flat state (or of ψ = 0 below s = 1).

    Maximises :func:`pglsolver.theory.linear.flat_growth_rate` (eq4), or
    ``trivial_growth_rate`` (cond1) where there are no flat states, on a fine k grid.
    """
    from pglsolver.theory.linear import flat_growth_rate, trivial_growth_rate

    k = np.linspace(1e-3, kmax, 4000)
    flat = has_flat_states(p.omega, p.gamma)
    rate = (flat_growth_rate if flat else trivial_growth_rate)(k, p.omega, p.gamma, p.b)
    return float(k[np.argmax(rate)])


class Eq1States:
    """The facts of a model whose ψ obeys eq1 about its flat states (PGLE, the density model at
    ρ = 0): their frame (:func:`eq1_flat_frame`) and the fastest wavenumber
    (:func:`eq1_most_unstable_k`). Listed before :class:`Model` in the bases."""

    @classmethod
    def flat_frame(cls, params) -> tuple[float, float]:
        """The flat states of eq1 (:func:`eq1_flat_frame`)."""
        return eq1_flat_frame(params)

    @classmethod
    def most_unstable_k(cls, params, kmax: float = 4.0) -> float:
        """eq1's (:func:`eq1_most_unstable_k`)."""
        return eq1_most_unstable_k(params, kmax)


class PGLE(Eq1States, Model):
    r"""PGLE in the original ψ variables, state X = (Re ψ, Im ψ):

    .. math::
        \partial_t\psi = (\gamma + w)\psi^* - (1 - i\omega)\psi + (1 + ib)\nabla^2\psi
                         - |\psi|^2\psi + q e^{i\Phi}

    (eq1, eq_11), with the non-local coupling (eq. w)

    .. math::
        w(\mathbf r) = \frac{\epsilon}{S}\int e^{-|\mathbf r - \mathbf r'|^2/r_0^2}
                       |\nabla\psi(\mathbf r')|^2\,d\mathbf r'

    on the torus (periodic images included), computed by FFT. ``w_norm="area"`` uses the printed
    1/S (S = Lx·Ly); ``"none"`` drops it. At the caption values of Fig. supos (ε = 0.002,
    r0 = 40, L = 160) the printed 1/S makes w ~ 1e-5, far too weak to change anything.

    In (u, v) = (Re ψ, Im ψ) the linear part is, per Fourier mode k, the real matrix
    [[γ − 1 − k², −ω + b k²], [ω − b k², −γ − 1 − k²]]: γψ* couples ψ̂(k) and ψ̂(−k)*, which in
    real components is a 2×2 matrix acting on (û(k), v̂(k)).
    """

    name = "pgle"
    params_class = PGLEParams
    components = ("psi_re", "psi_im")
    exact_flow = True
    parameters = PGLE_PARAMS
    eq1 = True

    def __init__(self, params: PGLEParams, grid, setup: FieldSetup = DEFAULT_SETUP):
        super().__init__(params, grid, setup)
        p = params
        self._kernel = None
        self._buf = np.empty(grid.shape, self.dtype)
        if p.eps != 0.0:
            norm = p.eps / grid.area if p.w_norm == "area" else p.eps
            kernel = norm * np.pi * p.r0**2 * np.exp(-grid.k2 * p.r0**2 / 4)
            self._kernel = kernel.astype(self.dtype, copy=False)
            self._dkx, self._dky = self.derivative_wavenumbers()
            if self.kern is not None:  # full planes for the compiled gradient
                self._kxy = [np.ascontiguousarray(np.broadcast_to(k, grid.spectral_shape))
                             for k in (self._dkx, self._dky)]  # fmt: skip

    @classmethod
    def check_start(cls, params: PGLEParams, area: float, init: str) -> None:
        """Refuse the ``noise`` start where eq. w blows it up (:func:`nonlocal_blowup`),
        naming ``w_norm`` (``eps`` with ``w_norm="area"``)."""
        reason = nonlocal_blowup(params, area) if init == "noise" else None
        if reason is not None:
            key = "w_norm" if params.w_norm == "none" else "eps"
            raise ParameterError(key, getattr(params, key), reason)

    def linear_blocks(self, k2: np.ndarray) -> list[Block]:
        """The 2×2 symbol of eq1 at each k² (K,) → (K, 2, 2)."""
        return [((0, 1), pgle_symbol(self.params, k2))]

    def forcing(self) -> np.ndarray:
        """q e^{iΦ} of eq_11 as (q cos Φ, q sin Φ)."""
        return np.array(
            [self.params.q * np.cos(self.params.Phi), self.params.q * np.sin(self.params.Phi)]
        )

    def w(self, X: np.ndarray) -> np.ndarray:
        """The non-local forcing increment w(r) of eq. w for the state X; zeros when ε = 0."""
        if self._kernel is None:
            return np.zeros(self.grid.shape)
        f2, f4, f1 = self.fft(2), self.fft(4), self.fft(1)
        f2.real[...] = X
        xh = f2.forward()
        if self.kern is not None:
            self.kern.grad_spectra(_fview(xh), *self._kxy, _fview(f4.spec))
            self.kern.sum_squares(f4.backward(), self.dtype.type(f4.scale**2), f1.real[0])
        else:
            for c in range(2):
                f4.spec[2 * c] = 1j * self._dkx * xh[c]
                f4.spec[2 * c + 1] = 1j * self._dky * xh[c]
            g = f4.backward()
            f1.real[0] = np.einsum("ijk,ijk->jk", g, g) * f4.scale**2
        gh = f1.forward()
        gh[0] *= self._kernel
        return f1.backward()[0] * f1.scale

    def nonlinear(self, X: np.ndarray, out: np.ndarray) -> np.ndarray:
        """N = w ψ* − |ψ|²ψ in real components."""
        if self.kern is not None:
            if self._kernel is None:
                self.kern.pgle_n(X, out)
            else:
                self.kern.pgle_nw(X, self.w(X), out)
            return out
        r = X[0] ** 2 + X[1] ** 2
        if self._kernel is not None:
            w = self.w(X)
            np.multiply(w - r, X[0], out=out[0])
            np.multiply(-w - r, X[1], out=out[1])
        else:
            np.multiply(-r, X[0], out=out[0])
            np.multiply(-r, X[1], out=out[1])
        return out

    def _cubic_flow(self, X: np.ndarray, h: float) -> None:
        """Exact solution of ∂tψ = −|ψ|²ψ: ψ(h) = ψ / sqrt(1 + 2h|ψ|²)."""
        if self.kern is not None:
            one = self.dtype.type(1)
            self.kern.cubic_flow(X, self.dtype.type(2 * h), one)
            return
        t = np.einsum("ijk,ijk->jk", X, X, out=self._buf)
        t *= 2 * h
        t += 1.0
        np.sqrt(t, out=t)
        np.reciprocal(t, out=t)
        X *= t

    @staticmethod
    def _w_flow(X: np.ndarray, w: np.ndarray, h: float) -> None:
        """Exact solution of ∂tψ = w ψ* for frozen w: u e^{wh}, v e^{−wh}."""
        e = np.exp(w * h)
        X[0] *= e
        X[1] /= e

    def nonlinear_flow(self, X: np.ndarray, h: float) -> None:
        """Nonlinear sub-step of the split-step method.

        ε = 0: the exact cubic flow (the paper's method). ε ≠ 0: w frozen at the midpoint value
        (predicted with w(X)), composed symmetrically with the exact cubic flow: second order.
        """
        if self._kernel is None:
            self._cubic_flow(X, h)
            return
        half = X.copy()
        self._frozen_flow(half, self.w(X), h / 2)
        self._frozen_flow(X, self.w(half), h)

    def _frozen_flow(self, X: np.ndarray, w: np.ndarray, h: float) -> None:
        if self.kern is not None:
            t = self.dtype.type
            self.kern.frozen_flow(X, w, t(h / 2), t(2 * h), t(1))
            return
        self._w_flow(X, w, h / 2)
        self._cubic_flow(X, h)
        self._w_flow(X, w, h / 2)
