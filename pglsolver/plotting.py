"""Figures of a result cube: the phase diagram with the theory lines, and a gallery of Re ψ.

Both take the cube alone (plus, optionally, the theory lines per ``b``), so they can be redrawn
without any solve (``snakemake phase_diagram`` or ``pgl plot cube.nc``).
"""

from __future__ import annotations

import itertools
import logging
import os
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.patches import Patch

from pglsolver.patterns import PATTERN_FLAGS

log = logging.getLogger(__name__)

#: One colour per pattern class (same order as PATTERN_FLAGS).
PATTERN_COLORS: dict[str, str] = {
    "not_run": "#d9d9d9",
    "none": "#ffffff",
    "flat": "#9ecae1",
    "stripes": "#fdae6b",
    "hexagons": "#74c476",
    "squares": "#bcbddc",
    "interface": "#3182bd",
    "decorated_interface": "#e377c2",
    "labyrinth": "#ffd92f",
    "super_oscillons": "#d62728",
    "mixed": "#8c6d31",
}
_LINE_STYLES = {
    1: "-",
    2: "--",
    3: "-.",
    4: ":",
    5: (0, (5, 1, 1, 1)),
    6: (0, (3, 1, 1, 1, 1, 1)),
    7: (0, (8, 2)),
}
_LINE_COLORS = {
    1: "k",
    2: "#1f3a93",
    3: "#2ca02c",
    4: "#8c564b",
    5: "#9467bd",
    6: "#17becf",
    7: "#d62728",
}
_LINE_NAMES = {
    1: "onset (eq. cond1)",
    2: "s = 1",
    3: "s = s_c",
    4: "s_c - eps_R",
    5: "s_c - eps_B",
    6: "s_c - eps_A",
    7: "sigma = 0",
}
_OTHER_AXES = ("b", "q", "Phi", "init", "seed")
_FAILED = 2  # status flag of a failed solve (pglsolver.cube.STATUS_FLAGS)


def _edges(c: np.ndarray) -> np.ndarray:
    """Cell edges around (possibly non-uniform) centres."""
    c = np.asarray(c, dtype=float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])


def panels(ds: xr.Dataset) -> list[dict[str, Any]]:
    """One selection per panel: every b, and every value of another axis that varies."""
    axes = [a for a in _OTHER_AXES if a in ds.dims and (a == "b" or ds.sizes[a] > 1)]
    fixed = {a: ds[a].values[0] for a in _OTHER_AXES if a in ds.dims and a not in axes}
    combos = itertools.product(*(ds[a].values for a in axes))
    return [{**fixed, **dict(zip(axes, vals, strict=True))} for vals in combos]


def _title(sel: Mapping[str, Any], ds: xr.Dataset) -> str:
    parts = [f"b = {float(sel['b']):g}"]
    for a in ("q", "Phi", "init", "seed"):
        if a in sel and ds.sizes.get(a, 1) > 1:
            v = sel[a]
            parts.append(f"{a} = {v:g}" if isinstance(v, (float, np.floating)) else f"{a} = {v}")
    return ", ".join(parts)


def _theory_lines(b_values: Sequence[float], omega: np.ndarray) -> dict[float, xr.Dataset]:
    """Lines 1–7 from pglsolver.theory (used when no theory files are given)."""
    from pglsolver.pipeline import sampled_phase_lines

    return {float(b): sampled_phase_lines(omega, float(b)) for b in b_values}


def phase_diagram(
    ds: xr.Dataset,
    out: str | os.PathLike | Sequence[str | os.PathLike],
    *,
    theory: Mapping[float, xr.Dataset] | None = None,
    dpi: int = 150,
) -> plt.Figure:
    """Classes of a cube on the (ω, γ) plane as coloured cells, theory lines 1–7 over them.

    ``theory`` maps b to a Dataset with ``gamma(line, omega)`` (see
    :func:`pglsolver.theory.phase_lines`); None computes it. Failed solves are crossed.
    Saved to every path in ``out`` (the format from the suffix).
    """
    sels = panels(ds)
    om, ga = ds["omega"].values.astype(float), ds["gamma"].values.astype(float)
    oe, ge = _edges(om), _edges(ga)
    if theory is None:
        dense = np.linspace(oe[0], oe[-1], 301)
        theory = _theory_lines(sorted({float(s["b"]) for s in sels}), dense)
    names = list(PATTERN_FLAGS)
    codes = np.array(list(PATTERN_FLAGS.values()))
    cmap = ListedColormap([PATTERN_COLORS[n] for n in names])
    norm = BoundaryNorm(np.append(codes - 0.5, codes[-1] + 0.5), cmap.N)
    ncol = min(len(sels), 3)
    nrow = -(-len(sels) // ncol)
    fig, axs = plt.subplots(
        nrow, ncol, figsize=(5.2 * ncol + 2.2, 4.6 * nrow), squeeze=False, constrained_layout=True
    )
    present: set[int] = set()
    any_failed = False
    for ax, sel in zip(axs.flat, sels, strict=False):
        sub = ds.sel(sel)
        pat = sub["pattern"].transpose("gamma", "omega").values.astype(int)
        present |= set(np.unique(pat).tolist())
        ax.pcolormesh(oe, ge, pat, cmap=cmap, norm=norm, edgecolors="0.6", linewidth=0.3)
        failed = sub["status"].transpose("gamma", "omega").values == _FAILED
        if failed.any():
            any_failed = True
            gg, oo = np.nonzero(failed)
            ax.plot(om[oo], ga[gg], "kx", ms=8, mew=1.5)
        t = theory.get(float(sel["b"])) if theory else None
        if t is not None:
            _draw_lines(ax, t, (oe[0], oe[-1]), (ge[0], ge[-1]))
        ax.set_xlim(oe[0], oe[-1])
        ax.set_ylim(ge[0], ge[-1])
        ax.set_xlabel(r"detuning $\omega$")
        ax.set_ylabel(r"forcing amplitude $\gamma$")
        ax.set_title(_title(sel, ds))
    for ax in list(axs.flat)[len(sels) :]:
        ax.set_visible(False)
    handles = [
        Patch(facecolor=PATTERN_COLORS[n], edgecolor="0.5", label=n.replace("_", " "))
        for n, c in PATTERN_FLAGS.items()
        if c in present
    ]
    if any_failed:
        handles.append(plt.Line2D([], [], color="k", marker="x", ls="", label="failed solve"))
    if theory:
        handles += [
            plt.Line2D(
                [],
                [],
                color=_LINE_COLORS[k],
                ls=_LINE_STYLES[k],
                lw=1.4,
                label=f"{k}: {_LINE_NAMES[k]}",
            )
            for k in range(1, 8)
        ]
    fig.legend(
        handles=handles, loc="outside right center", title="class / theory", fontsize="small"
    )
    fig.suptitle(f"Phase diagram{' — ' + ds.attrs['study'] if 'study' in ds.attrs else ''}")
    for p in [out] if isinstance(out, (str, os.PathLike)) else out:
        fig.savefig(p, dpi=dpi)
    plt.close(fig)
    return fig


def _draw_lines(ax: plt.Axes, t: xr.Dataset, xlim: tuple, ylim: tuple) -> None:
    """Theory lines, each numbered where it leaves the window (numbers kept apart)."""
    omega = t["omega"].values
    anchors = []
    for k in t["line"].values:
        k = int(k)
        g = t["gamma"].sel(line=k).values
        ax.plot(omega, g, color=_LINE_COLORS.get(k, "k"), ls=_LINE_STYLES.get(k, "-"), lw=1.4)
        inside = np.isfinite(g) & (g >= ylim[0]) & (g <= ylim[1])
        inside &= (omega >= xlim[0]) & (omega <= xlim[1])
        if inside.any():
            i = np.flatnonzero(inside)[-1]
            anchors.append([float(g[i]), float(omega[i]), k])
    # spread the numbers vertically so that close lines stay readable
    gap = 0.045 * (ylim[1] - ylim[0])
    anchors.sort()
    for j in range(1, len(anchors)):
        anchors[j][0] = max(anchors[j][0], anchors[j - 1][0] + gap)
    for y, x, k in anchors:
        c = _LINE_COLORS.get(k, "k")
        ax.annotate(
            str(k),
            (x, min(y, ylim[1])),
            xytext=(4, 0),
            textcoords="offset points",
            fontsize=8,
            fontweight="bold",
            va="center",
            color=c,
            annotation_clip=False,
            bbox={"boxstyle": "circle,pad=0.12", "fc": "w", "ec": c, "lw": 0.6},
        )


def gallery(ds: xr.Dataset, out: str | os.PathLike, *, dpi: int = 150) -> plt.Figure:
    """Final Re ψ of every point, tiles on the (ω, γ) grid (γ upwards), one block per panel."""
    sels = panels(ds)
    om, ga = ds["omega"].values, ds["gamma"].values
    no, ng = len(om), len(ga)
    tile = 1.1
    fig = plt.figure(
        figsize=(len(sels) * no * tile + 1.5, ng * tile + 1.0), constrained_layout=True
    )
    subfigs = np.atleast_1d(fig.subfigures(1, len(sels)))
    if "psi_re" not in ds:
        fig.text(0.5, 0.5, "the cube holds no fields (cube.fields: false)", ha="center")
        fig.savefig(out, dpi=dpi)
        plt.close(fig)
        return fig
    vmax = float(np.nanmax(np.abs(ds["psi_re"].values))) if np.isfinite(ds["psi_re"]).any() else 1
    names = {v: k for k, v in PATTERN_FLAGS.items()}
    im = None
    for sf, sel in zip(subfigs, sels, strict=True):
        sub = ds.sel(sel)
        axs = sf.subplots(ng, no, squeeze=False)
        for i, j in itertools.product(range(ng), range(no)):
            ax = axs[ng - 1 - i, j]
            p = sub.isel(gamma=i, omega=j)
            ax.set_xticks([])
            ax.set_yticks([])
            field = p["psi_re"].values
            if np.isfinite(field).all():
                im = ax.imshow(field, cmap="RdBu_r", vmin=-vmax, vmax=vmax, origin="lower")
            else:
                ax.set_facecolor(PATTERN_COLORS["not_run"])
            ax.set_title(names.get(int(p["pattern"]), "?").replace("_", " "), fontsize=6, pad=1)
            if j == 0:
                ax.set_ylabel(f"γ={float(ga[i]):g}", fontsize=7)
            if i == 0:
                ax.set_xlabel(f"ω={float(om[j]):g}", fontsize=7)
        sf.suptitle(f"Re ψ at the end of each run — {_title(sel, ds)}", fontsize=10)
    if im is not None:
        fig.colorbar(im, ax=fig.axes, shrink=0.6, label=r"Re $\psi$")
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return fig
