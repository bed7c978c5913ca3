"""The steppers' and models' pointwise work as single compiled passes (numba, cached on disk).

Imported only through :func:`pglsolver.numerics.kernels.compiled` (which sets the cache folder
first). Each function does, per point and in the same order, the operations of its numpy
reference, so results agree with it to round-off; it reads every operand once instead of once
per numpy pass. Spectra are passed as float views (…, Ny, 2 Nkx) (re, im interleaved) and the
real per-k coefficients of a block as planes (m·m, Ny, Nkx), not repeated: each coefficient
multiplies the re and im parts of its mode. Scalars come in the fields' dtype, so float32 fields
are computed in float32 (as numpy does with a Python scalar).

Names: ``op1``/``op2`` apply a 1×1 / 2×2 block (of a
:class:`~pglsolver.numerics.operators.BlockOperator`); ``etd_*`` are the stage combinations of
ETDRK4 (Cox & Matthews 2002); the rest are the models' real-space pointwise work (eq1's cubic
flow and N, sh1's, eq0a/eq0b's local part).
"""

from __future__ import annotations

import numpy as np
from numba import njit

_JIT = {"cache": True, "nogil": True, "error_model": "numpy", "boundscheck": False}


# --------------------------------------------------------------------------------------------
# block products on spectra: out = C x or out = src + C x (out may be x, src may be out)


@njit(**_JIT)
def op2(C, x, out, src, add):
    """2×2 block on the pair x (2, Ny, 2Nkx): y0 = C00 x0 + C01 x1, y1 = C11 x1 + C10 x0
    (diagonal term first, as the numpy path); out = y or src + y."""
    ny, nk = C.shape[1], C.shape[2]
    for i in range(ny):
        for k in range(nk):
            c00, c01, c10, c11 = C[0, i, k], C[1, i, k], C[2, i, k], C[3, i, k]
            for j in range(2 * k, 2 * k + 2):
                x0, x1 = x[0, i, j], x[1, i, j]
                y0 = c00 * x0 + c01 * x1
                y1 = c11 * x1 + c10 * x0
                if add:
                    y0 = src[0, i, j] + y0
                    y1 = src[1, i, j] + y1
                out[0, i, j] = y0
                out[1, i, j] = y1


@njit(**_JIT)
def op1(C, x, out, src, add):
    """1×1 block on x (1, Ny, 2Nkx): out = C x or src + C x."""
    ny, nk = C.shape[1], C.shape[2]
    for i in range(ny):
        for k in range(nk):
            c = C[0, i, k]
            for j in range(2 * k, 2 * k + 2):
                y = c * x[0, i, j]
                if add:
                    y = src[0, i, j] + y
                out[0, i, j] = y


# --------------------------------------------------------------------------------------------
# ETDRK4 stage combinations, per block (Cox & Matthews 2002, eqs. (26); Kassam & Trefethen 2005)


@njit(**_JIT)
def etd_a2(E2, Q, v, Nv, e2v, a):
    """e2v = E2 v, a = e2v + Q N(v) (2×2 block)."""
    ny, nk = E2.shape[1], E2.shape[2]
    for i in range(ny):
        for k in range(nk):
            e00, e01, e10, e11 = E2[0, i, k], E2[1, i, k], E2[2, i, k], E2[3, i, k]
            q00, q01, q10, q11 = Q[0, i, k], Q[1, i, k], Q[2, i, k], Q[3, i, k]
            for j in range(2 * k, 2 * k + 2):
                v0, v1, n0, n1 = v[0, i, j], v[1, i, j], Nv[0, i, j], Nv[1, i, j]
                w0 = e00 * v0 + e01 * v1
                w1 = e11 * v1 + e10 * v0
                e2v[0, i, j] = w0
                e2v[1, i, j] = w1
                a[0, i, j] = w0 + (q00 * n0 + q01 * n1)
                a[1, i, j] = w1 + (q11 * n1 + q10 * n0)


@njit(**_JIT)
def etd_a1(E2, Q, v, Nv, e2v, a):
    """e2v = E2 v, a = e2v + Q N(v) (1×1 block)."""
    ny, nk = E2.shape[1], E2.shape[2]
    for i in range(ny):
        for k in range(nk):
            e, q = E2[0, i, k], Q[0, i, k]
            for j in range(2 * k, 2 * k + 2):
                w = e * v[0, i, j]
                e2v[0, i, j] = w
                a[0, i, j] = w + q * Nv[0, i, j]


@njit(**_JIT)
def etd_c2(E2, Q, a, Nb, Nv, Nc, out, two):
    """Nc = 2 N(b) − N(v), out = E2 a + Q Nc (2×2 block)."""
    ny, nk = E2.shape[1], E2.shape[2]
    for i in range(ny):
        for k in range(nk):
            e00, e01, e10, e11 = E2[0, i, k], E2[1, i, k], E2[2, i, k], E2[3, i, k]
            q00, q01, q10, q11 = Q[0, i, k], Q[1, i, k], Q[2, i, k], Q[3, i, k]
            for j in range(2 * k, 2 * k + 2):
                a0, a1 = a[0, i, j], a[1, i, j]
                c0 = Nb[0, i, j] * two - Nv[0, i, j]
                c1 = Nb[1, i, j] * two - Nv[1, i, j]
                Nc[0, i, j] = c0
                Nc[1, i, j] = c1
                out[0, i, j] = (e00 * a0 + e01 * a1) + (q00 * c0 + q01 * c1)
                out[1, i, j] = (e11 * a1 + e10 * a0) + (q11 * c1 + q10 * c0)


@njit(**_JIT)
def etd_c1(E2, Q, a, Nb, Nv, Nc, out, two):
    """Nc = 2 N(b) − N(v), out = E2 a + Q Nc (1×1 block)."""
    ny, nk = E2.shape[1], E2.shape[2]
    for i in range(ny):
        for k in range(nk):
            e, q = E2[0, i, k], Q[0, i, k]
            for j in range(2 * k, 2 * k + 2):
                c = Nb[0, i, j] * two - Nv[0, i, j]
                Nc[0, i, j] = c
                out[0, i, j] = e * a[0, i, j] + q * c


@njit(**_JIT)
def etd_v2(E, F1, F2, F3, v, Nv, Na, Nb, Nc):
    """v ← E v + f1 N(v) + (2 f2)(N(a) + N(b)) + f3 N(c) (2×2 block), summed in that order."""
    ny, nk = E.shape[1], E.shape[2]
    for i in range(ny):
        for k in range(nk):
            e00, e01, e10, e11 = E[0, i, k], E[1, i, k], E[2, i, k], E[3, i, k]
            f00, f01, f10, f11 = F1[0, i, k], F1[1, i, k], F1[2, i, k], F1[3, i, k]
            g00, g01, g10, g11 = F2[0, i, k], F2[1, i, k], F2[2, i, k], F2[3, i, k]
            h00, h01, h10, h11 = F3[0, i, k], F3[1, i, k], F3[2, i, k], F3[3, i, k]
            for j in range(2 * k, 2 * k + 2):
                v0, v1 = v[0, i, j], v[1, i, j]
                n0, n1 = Nv[0, i, j], Nv[1, i, j]
                s0, s1 = Na[0, i, j] + Nb[0, i, j], Na[1, i, j] + Nb[1, i, j]
                c0, c1 = Nc[0, i, j], Nc[1, i, j]
                y0 = e00 * v0 + e01 * v1
                y1 = e11 * v1 + e10 * v0
                y0 = y0 + (f00 * n0 + f01 * n1)
                y1 = y1 + (f11 * n1 + f10 * n0)
                y0 = y0 + (g00 * s0 + g01 * s1)
                y1 = y1 + (g11 * s1 + g10 * s0)
                v[0, i, j] = y0 + (h00 * c0 + h01 * c1)
                v[1, i, j] = y1 + (h11 * c1 + h10 * c0)


@njit(**_JIT)
def etd_v1(E, F1, F2, F3, v, Nv, Na, Nb, Nc):
    """v ← E v + f1 N(v) + (2 f2)(N(a) + N(b)) + f3 N(c) (1×1 block)."""
    ny, nk = E.shape[1], E.shape[2]
    for i in range(ny):
        for k in range(nk):
            e, f, g, h = E[0, i, k], F1[0, i, k], F2[0, i, k], F3[0, i, k]
            for j in range(2 * k, 2 * k + 2):
                y = e * v[0, i, j]
                y = y + f * Nv[0, i, j]
                y = y + g * (Na[0, i, j] + Nb[0, i, j])
                v[0, i, j] = y + h * Nc[0, i, j]


# --------------------------------------------------------------------------------------------
# real-space pointwise work of the models


@njit(**_JIT)
def cubic_flow(X, c, one):
    """Exact flow of ∂tψ = −|ψ|²ψ over h (eq1): ψ ← ψ / sqrt(1 + 2h|ψ|²), ``c`` = 2h."""
    ny, nx = X.shape[1], X.shape[2]
    for i in range(ny):
        for j in range(nx):
            u, v = X[0, i, j], X[1, i, j]
            t = one / np.sqrt((u * u + v * v) * c + one)
            X[0, i, j] = u * t
            X[1, i, j] = v * t


@njit(**_JIT)
def frozen_flow(X, w, hh, c, one):
    """Frozen-w flow of the split step with eq. w: u e^{w h/2}, v e^{−w h/2}, the cubic flow
    (``c`` = 2h), then u e^{w h/2}, v e^{−w h/2} again (``hh`` = h/2)."""
    ny, nx = X.shape[1], X.shape[2]
    for i in range(ny):
        for j in range(nx):
            e = np.exp(w[i, j] * hh)
            u, v = X[0, i, j] * e, X[1, i, j] / e
            t = one / np.sqrt((u * u + v * v) * c + one)
            X[0, i, j] = (u * t) * e
            X[1, i, j] = (v * t) / e


@njit(**_JIT)
def pgle_n(X, out):
    """N = −|ψ|²ψ of eq1 (ε = 0); ``out`` may be X."""
    ny, nx = X.shape[1], X.shape[2]
    for i in range(ny):
        for j in range(nx):
            u, v = X[0, i, j], X[1, i, j]
            r = u * u + v * v
            out[0, i, j] = -r * u
            out[1, i, j] = -r * v


@njit(**_JIT)
def pgle_nw(X, w, out):
    """N = w ψ* − |ψ|²ψ of eq1 with eq. w; ``out`` may be X."""
    ny, nx = X.shape[1], X.shape[2]
    for i in range(ny):
        for j in range(nx):
            u, v, ww = X[0, i, j], X[1, i, j], w[i, j]
            r = u * u + v * v
            out[0, i, j] = (ww - r) * u
            out[1, i, j] = (-ww - r) * v


@njit(**_JIT)
def grad_spectra(xh, dkx, dky, out):
    """out[2c] = i kx x̂_c, out[2c+1] = i ky x̂_c of each component c of the float views."""
    ny, nk = dkx.shape[0], dkx.shape[1]
    for c in range(xh.shape[0]):
        for i in range(ny):
            for k in range(nk):
                re, im = xh[c, i, 2 * k], xh[c, i, 2 * k + 1]
                kx, ky = dkx[i, k], dky[i, k]
                out[2 * c, i, 2 * k] = -(kx * im)
                out[2 * c, i, 2 * k + 1] = kx * re
                out[2 * c + 1, i, 2 * k] = -(ky * im)
                out[2 * c + 1, i, 2 * k + 1] = ky * re


@njit(**_JIT)
def sum_squares(g, scale, out):
    """out = (Σ_c g_c²) · scale (the |∇ψ|² of eq. w from its four gradient fields)."""
    ny, nx = g.shape[1], g.shape[2]
    for i in range(ny):
        for j in range(nx):
            s = g[0, i, j] * g[0, i, j]
            for c in range(1, g.shape[0]):
                s = s + g[c, i, j] * g[c, i, j]
            out[i, j] = s * scale


@njit(**_JIT)
def sh_flow(X, c, one):
    """Exact flow of ∂tA = −A³ over h (sh1): A ← A / sqrt(1 + 2h A²), ``c`` = 2h."""
    ny, nx = X.shape[1], X.shape[2]
    for i in range(ny):
        for j in range(nx):
            a = X[0, i, j]
            X[0, i, j] = a / np.sqrt(one + c * (a * a))


@njit(**_JIT)
def sh_n(X, out):
    """N = −A³ (sh1); ``out`` may be X."""
    ny, nx = X.shape[1], X.shape[2]
    for i in range(ny):
        for j in range(nx):
            a = X[0, i, j]
            out[0, i, j] = (-a * a) * a


@njit(**_JIT)
def density_local(X, out, a_out):
    """The local part of eq0a: a = |ψ|² (into ``a_out``), N_ψ = −(a + ρ)ψ; ``out`` may be X
    (ρ = X[2] is left for the flux, which reads it after)."""
    ny, nx = X.shape[1], X.shape[2]
    for i in range(ny):
        for j in range(nx):
            u, v = X[0, i, j], X[1, i, j]
            a = u * u + v * v
            d = -(a + X[2, i, j])
            a_out[i, j] = a
            out[0, i, j] = d * u
            out[1, i, j] = d * v


@njit(**_JIT)
def scale_by_field(F, rho, c):
    """F[k] ← F[k] · (ρ c) for each component k (the flux ζ ρ ∇|ψ|² of eq0b)."""
    ny, nx = F.shape[1], F.shape[2]
    for i in range(ny):
        for j in range(nx):
            r = rho[i, j] * c
            for k in range(F.shape[0]):
                F[k, i, j] = F[k, i, j] * r


@njit(**_JIT)
def divergence_spectrum(fh, dkx, dky, out):
    """out = i kx f̂x + i ky f̂y on float views (the ∇· of eq0b)."""
    ny, nk = dkx.shape[0], dkx.shape[1]
    for i in range(ny):
        for k in range(nk):
            kx, ky = dkx[i, k], dky[i, k]
            out[i, 2 * k] = -(kx * fh[0, i, 2 * k + 1]) + -(ky * fh[1, i, 2 * k + 1])
            out[i, 2 * k + 1] = kx * fh[0, i, 2 * k] + ky * fh[1, i, 2 * k]


# --------------------------------------------------------------------------------------------
# the run's diagnostics (pglsolver.numerics.diagnostics)


@njit(**_JIT)
def diag_sums(X, dX, ncomp, c, s, half):
    """One pass over the ψ components X[:ncomp] and their ∂t dX[:ncomp]: (Σ|ψ|², Σ|∂tψ|², ΣA,
    #{A > half}, #{A < −half}) with the phase-locked A = c X0 (+ s X1 where ncomp = 2),
    computed in the fields' dtype as the numpy reference computes A, summed in float64."""
    ny, nx = X.shape[1], X.shape[2]
    p2, r2, a = 0.0, 0.0, 0.0
    above, below = 0, 0
    for i in range(ny):
        for j in range(nx):
            u = X[0, i, j]
            du = dX[0, i, j]
            q, r = u * u, du * du
            A = u * c
            if ncomp == 2:
                v, dv = X[1, i, j], dX[1, i, j]
                q, r = q + v * v, r + dv * dv
                A = A + v * s
            p2 += q
            r2 += r
            a += A
            if half < A:
                above += 1
            if -half > A:
                below += 1
    return p2, r2, a, above, below
