"""The figure of ``pgl theory interface --plot``: the interface profile and its transverse spectrum.

Left: the interface (A0, B0) of int_s and the adjoint null mode (A+, B+) scaled onto it.
Right: the growth rate λ(k) of transverse modulations (corrected eq16). Below line 7 (σ < 0)
the interface is unstable in a band of small k, where λ > 0 by far less than λ's negative
range: the band is shaded and λ drawn on a symmetric-log axis whose linear part holds the
positive λ, so the band is visible.
"""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np

#: λ counts as positive above this share of max|λ| (λ(0) = 0 is the translation mode).
_ZERO = 1e-6


def unstable_bands(k: np.ndarray, lam: np.ndarray) -> list[tuple[float, float]]:
    """The intervals of k where λ(k) > 0, ends interpolated linearly to λ = 0."""
    k, lam = np.asarray(k, float), np.asarray(lam, float)
    pos = lam > _ZERO * max(float(np.max(np.abs(lam))), 1e-300)
    bands = []
    i = 0
    while i < k.size:
        if not pos[i]:
            i += 1
            continue
        j = i
        while j + 1 < k.size and pos[j + 1]:
            j += 1
        lo = k[i] if i == 0 else _zero(k[i - 1], k[i], lam[i - 1], lam[i])
        hi = k[j] if j == k.size - 1 else _zero(k[j], k[j + 1], lam[j], lam[j + 1])
        bands.append((float(lo) if abs(lo) > 1e-9 else 0.0, float(hi)))
        i = j + 1
    return bands


def _zero(k0: float, k1: float, l0: float, l1: float) -> float:
    """Where the straight line through (k0, l0), (k1, l1) crosses λ = 0 (k0 if flat)."""
    return k0 if l1 == l0 else k0 - l0 * (k1 - k0) / (l1 - l0)


def spectrum_panel(ax: plt.Axes, k: np.ndarray, lam: np.ndarray, sigma: float | None) -> None:
    """λ(k) with the unstable band(s) shaded and the positive part readable (symlog)."""
    bands = unstable_bands(k, lam)
    ax.plot(k, lam, "o-", ms=3, color="C0", label=r"$\lambda(k)$")
    ax.axhline(0, color="k", lw=0.6)
    for n, (lo, hi) in enumerate(bands):
        label = f"unstable: λ > 0 for {lo:.3g} < k < {hi:.3g}" if n == 0 else None
        ax.axvspan(lo, hi, color="C3", alpha=0.25, lw=0, label=label)
    top = float(np.max(lam))
    if top > 0:
        i = int(np.argmax(lam))
        ax.plot(k[i], lam[i], "v", color="C3", ms=7, label=f"max λ = {top:.3g} at k = {k[i]:.3g}")
    linthresh = top if top > 0 else 1e-3 * float(np.max(np.abs(lam)) or 1)
    ax.set_yscale("symlog", linthresh=linthresh)
    lo, hi = ax.get_ylim()
    # ticks at 0 and at the decades outside the linear band: those inside it collide with 0
    decades = 10.0 ** np.arange(np.floor(np.log10(linthresh)) + 1, np.ceil(np.log10(max(
        abs(lo), abs(hi), linthresh))) + 1)  # fmt: skip
    ticks = sorted({0.0, *(d for d in decades if d <= hi), *(-d for d in decades if -d >= lo)})
    ax.set_yticks(ticks)
    ax.yaxis.set_minor_locator(plt.NullLocator())
    ax.set_xlabel("k")
    ax.set_ylabel(r"growth rate $\lambda(k)$ (symlog)")
    state = "stable" if not bands else "unstable"
    s = f", σ = {sigma:.4g}" if sigma is not None else ""
    ax.set_title(f"transverse spectrum (eq16, corrected): {state}{s}", fontsize=10)
    ax.legend(fontsize=8, loc="lower left")


def interface_figure(
    iface, path: str | os.PathLike, *, sigma: float | None = None, k: np.ndarray | None = None
) -> plt.Figure:
    """Profile and adjoint mode of ``iface`` (left), λ(k) with its unstable band (right)."""
    from pglsolver.theory.interface import adjoint_mode, transverse_spectrum

    k = np.linspace(0.0, 1.0, 41) if k is None else np.asarray(k, float)
    lam = np.asarray(transverse_spectrum(k, iface), float)
    ap, bp = adjoint_mode(iface)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    ax1.plot(iface.x, iface.A, "-", label="A0")
    ax1.plot(iface.x, iface.B, "--", label="B0")
    scale = np.max(abs(iface.A)) / max(np.max(abs(ap)), np.max(abs(bp)))
    ax1.plot(iface.x, ap * scale, ":", label="A+ (scaled)")
    ax1.plot(iface.x, bp * scale, "-.", label="B+ (scaled)")
    ax1.set_xlim(-25, 25)
    ax1.set_xlabel("x")
    ax1.legend(fontsize=8)
    ax1.set_title(f"interface, ω = {iface.omega:g}, γ = {iface.gamma:g}, b = {iface.b:g}")
    spectrum_panel(ax2, k, lam, sigma)
    from pglsolver.figures.style import provenance, save

    save(fig, path, 100, provenance())
    return fig
