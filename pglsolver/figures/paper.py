"""The paper's theory figures, each named by the paper's label, drawn from what they are given.

* :func:`int_num_figure`: Fig. int_num, the interface A (solid), B (dashed);
* :func:`int_spec_figure`: Fig. int_spec, lambda(k) of several interfaces in one panel;
* :func:`adj_figure`: Fig. adj, the adjoint mode A+ (solid), B+ (dashed);
* :func:`interf_speed_figure`: Fig. interf_speed, v against q at one Phi, inset v against Phi at
  one q (theory line, numerical points where given);
* :func:`phase_theory_figure`: Fig. phase's lines 1-7 alone;
* :func:`profile_figure`, :func:`eigenfunction_figure`: Fig. sup_osc (a) and (b).

The numbers are computed in :mod:`pglsolver.paper.numbers`; these functions only draw. Each
returns its (closed) Figure, saved through :func:`pglsolver.figures.style.save`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from pglsolver.figures.style import save

__all__ = [
    "adj_figure",
    "eigenfunction_figure",
    "int_num_figure",
    "int_spec_figure",
    "interf_speed_figure",
    "phase_theory_figure",
    "profile_figure",
]

Path_ = str | os.PathLike


def _pair_figure(x, solid, dashed, labels: tuple[str, str], title: str, out: Path_, *,
                 dpi: int, meta: Mapping[str, str] | None, xlim) -> plt.Figure:
    """Two profiles on x, the first solid, the second dashed, the zero line drawn."""
    fig, ax = plt.subplots(figsize=(5.5, 3.6), constrained_layout=True)
    ax.plot(x, solid, "-", color="k", label=labels[0])
    ax.plot(x, dashed, "--", color="k", label=labels[1])
    ax.axhline(0, color="0.8", lw=0.6)
    ax.set_xlim(*xlim)
    ax.set_xlabel("x")
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=10)
    save(fig, out, dpi, meta)
    return fig


def int_num_figure(x, A, B, params: Mapping[str, float], out: Path_, *, dpi: int = 90,
                   meta: Mapping[str, str] | None = None, xlim=(-20.0, 20.0)) -> plt.Figure:
    """Fig. int_num: the interface (eqs. int_s) A(x) solid, B(x) dashed."""
    return _pair_figure(x, A, B, ("A", "B"), _ptitle("interface", params), out, dpi=dpi,
                        meta=meta, xlim=xlim)


def int_spec_figure(curves: Sequence[Mapping], out: Path_, *, dpi: int = 90,
                    meta: Mapping[str, str] | None = None,
                    zoom: tuple[float, float] | None = None) -> plt.Figure:  # fmt: skip
    """Fig. int_spec: lambda(k) of each curve (mapping with ``k``, ``lam``, ``omega``,
    ``gamma``, ``b`` and ``style``) in one panel, the zero line drawn; ``zoom = (k, l)``: an
    inset of k' <= k, |lambda| <= l."""
    fig, ax = plt.subplots(figsize=(5.5, 3.8), constrained_layout=True)
    for c in curves:
        ax.plot(c["k"], c["lam"], c.get("style", "-"), color="k",
                label=_ptitle("", c).strip(", "))  # fmt: skip
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel("k")
    ax.set_ylabel(r"$\lambda(k)$")
    ax.set_xlim(float(np.min(curves[0]["k"])), float(np.max(curves[0]["k"])))
    ax.legend(fontsize=8, loc="lower left")
    ax.set_title("transverse spectrum of the interface (eq16, corrected sign)", fontsize=10)
    if zoom is not None:  # the unstable band is a few 1e-3 high: an inset near k = 0
        kz, lz = zoom
        ins = ax.inset_axes([0.1, 0.3, 0.4, 0.38])
        for c in curves:
            keep = np.asarray(c["k"]) <= kz
            ins.plot(np.asarray(c["k"])[keep], np.asarray(c["lam"])[keep], c.get("style", "-"),
                     color="k")  # fmt: skip
        ins.axhline(0, color="0.6", lw=0.5)
        ins.set_xlim(0, kz)
        ins.set_ylim(-lz, lz)
        ins.tick_params(labelsize=7)
        ins.set_title("zoom", fontsize=7)
    save(fig, out, dpi, meta)
    return fig


def adj_figure(x, ap, bp, params: Mapping[str, float], out: Path_, *, dpi: int = 90,
               meta: Mapping[str, str] | None = None, xlim=(-20.0, 20.0)) -> plt.Figure:
    """Fig. adj: the adjoint null mode A+ solid, B+ dashed (normalised as
    :func:`pglsolver.theory.interface.adjoint_mode`)."""
    return _pair_figure(x, ap, bp, ("$A^+$", "$B^+$"), _ptitle("adjoint mode", params), out,
                        dpi=dpi, meta=meta, xlim=xlim)


def interf_speed_figure(
    q, v_q, Phi, v_Phi, params: Mapping[str, float], out: Path_, *,
    q_inset: float, Phi_main: float = 0.0, points_q=None, points_Phi=None, dpi: int = 90,
    meta: Mapping[str, str] | None = None,
) -> plt.Figure:  # fmt: skip
    """Fig. interf_speed: v against q at Phi = ``Phi_main`` (main panel) and v against Phi at
    q = ``q_inset`` (inset); theory lines (``v_q``, ``v_Phi``), numerical points as
    ``(x, v)`` pairs where given."""
    fig, ax = plt.subplots(figsize=(5.5, 4.0), constrained_layout=True)
    ax.plot(q, v_q, "-", color="k", label="theory (speed)")
    if points_q is not None and len(points_q[0]):
        ax.plot(*points_q, "ko", ms=4, label="numerical")
    ax.set_xlabel("q")
    ax.set_ylabel("v")
    ax.set_title(_ptitle(f"interface velocity, $\\Phi$ = {Phi_main:g}", params), fontsize=10)
    ax.legend(fontsize=8, loc="upper right")
    ins = ax.inset_axes([0.1, 0.1, 0.4, 0.36])
    ins.plot(Phi, v_Phi, "-", color="k")
    if points_Phi is not None and len(points_Phi[0]):
        ins.plot(*points_Phi, "ko", ms=3)
    ins.axhline(0, color="0.8", lw=0.5)
    ins.set_xlim(float(np.min(Phi)), float(np.max(Phi)))
    ins.set_title(f"v vs $\\Phi$ at q = {q_inset:g}", fontsize=8)
    ins.tick_params(labelsize=7)
    save(fig, out, dpi, meta)
    return fig


def phase_theory_figure(lines: xr.Dataset, out: Path_, *, ylim=(0.0, 4.0), dpi: int = 90,
                        meta: Mapping[str, str] | None = None) -> plt.Figure:  # fmt: skip
    """Fig. phase without a study: lines 1-7 of ``lines`` (``gamma(line, omega)``, as
    :func:`pglsolver.theory.phase_lines`), each numbered."""
    from pglsolver.figures.diagram import _draw_lines

    fig, ax = plt.subplots(figsize=(5.5, 4.6), constrained_layout=True)
    om = lines["omega"].values
    xlim = (float(om.min()), float(om.max()))
    _draw_lines(ax, lines, xlim, ylim)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel(r"$\omega$")
    ax.set_ylabel(r"$\gamma$")
    ax.set_title(f"Fig. phase, theory only: lines 1-7 at b = {lines.attrs['b']:g}", fontsize=10)
    ax.legend(fontsize=7, loc="lower right")
    save(fig, out, dpi, meta)
    return fig


def profile_figure(states: Sequence[Mapping], out: Path_, *, rmax: float = 20.0, dpi: int = 90,
                   meta: Mapping[str, str] | None = None) -> plt.Figure:  # fmt: skip
    """Fig. sup_osc (a): one panel per state (mapping with ``r``, ``A``, ``B``, ``A0``,
    ``lam``, ``omega``, ``gamma``, ``b``): A solid, B dashed."""
    return _radial_panels(states, ("A", "B"), ("A", "B"), out, rmax, dpi, meta,
                          lambda s: f"A(0) = {s['A0']:.3f}, $\\lambda_0$ = {s['lam']:.5f}")


def eigenfunction_figure(states: Sequence[Mapping], out: Path_, *, rmax: float = 20.0,
                         dpi: int = 90, meta: Mapping[str, str] | None = None) -> plt.Figure:
    """Fig. sup_osc (b): the eigenfunction (``vA`` solid, ``vB`` dashed) of the largest
    eigenvalue ``lam`` (m = 0) of each state."""
    return _radial_panels(states, ("vA", "vB"), (r"$\delta A$", r"$\delta B$"), out, rmax, dpi,
                          meta, lambda s: f"eigenfunction, $\\lambda$ = {s['lam']:.5f}")


def _radial_panels(states, keys, labels, out, rmax, dpi, meta, title) -> plt.Figure:
    n = len(states)
    fig, axes = plt.subplots(1, n, figsize=(4.4 * n, 3.6), constrained_layout=True,
                             squeeze=False)  # fmt: skip
    for ax, s in zip(axes[0], states, strict=True):
        r = np.asarray(s["r"])
        keep = r <= rmax
        for key, lab, ls in zip(keys, labels, ("-", "--"), strict=True):
            ax.plot(r[keep], np.asarray(s[key])[keep], ls, color="k", label=lab)
        ax.axhline(0, color="0.8", lw=0.6)
        ax.set_xlim(0, rmax)
        ax.set_xlabel("r")
        ax.set_title(title(s), fontsize=9)
        ax.legend(fontsize=8)
    s0 = states[0]
    fig.suptitle(f"stable super-oscillons, $\\omega$ = {s0['omega']:g}, "
                 f"$\\gamma$ = {s0['gamma']:g}, b = {s0['b']:g}", fontsize=10)  # fmt: skip
    save(fig, out, dpi, meta)
    return fig


def _ptitle(what: str, p: Mapping[str, float]) -> str:
    return f"{what}, $\\omega$ = {p['omega']:g}, $\\gamma$ = {p['gamma']:g}, b = {p['b']:g}"
