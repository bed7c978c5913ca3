"""The phase diagram of a study whose (ω, γ) plane is a line or a point: line plots and a band.

A 1-D sweep (one ω or one γ), a hysteresis sweep or a drift study (one (ω, γ), q and Φ varying)
has no plane to colour. :func:`sweep_figure` draws along its swept axis ``x`` (γ, else ω, else
the other axis with most values) one line per combination of the remaining axes that vary
(the rows: sweep branch, q, b, …): on top a measured quantity — the interface velocity ``v``
of a drift study, else the rms amplitude √⟨|ψ|²⟩ (feature ``mean_abs2``, cube variable
``feature_mean_abs2``), else the confidence
— and below it the class of every point as a colour band, one row per line, faded / hatched /
crossed like the cells of the phase diagram. On a γ axis the theory lines 1–7 at the row's
(ω, b) are vertical lines; on an ω axis, where they cross the row's γ.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from pglsolver.analysis.patterns import NOT_RUN, PATTERN_FLAGS
from pglsolver.cube.boundaries import lines_at
from pglsolver.figures.style import (
    LINE_COLORS,
    LINE_NAMES,
    LINE_STYLES,
    edges,
    legend_patterns,
    line_handle,
    line_number_bbox,
    mark_cells,
    mark_handles,
    pattern_cmap,
    pattern_handles,
    provenance,
    save,
    study_suffix,
)
from pglsolver.io import Status
from pglsolver.study.points import AXES, SWEEP
from pglsolver.theory.sampling import sampled_phase_lines

#: Order of preference of the swept axis (the first with more than one value).
_X_ORDER = ("gamma", "omega", "Phi", "q", "b", "seed")
#: Class names are written into the band's cells up to this many cells per row.
_NAMED_CELLS = 16
_AXIS_LABEL = {"gamma": r"forcing amplitude $\gamma$", "omega": r"detuning $\omega$",
               "Phi": r"forcing phase $\Phi$", "q": "subharmonic amplitude $q$"}  # fmt: skip


def grid_form(ds: xr.Dataset) -> xr.Dataset:
    """A point form (dim ``point``) unstacked into the axes; a cube is returned as it is."""
    if "point" not in ds.dims:
        return ds
    axes = [a for a in (*AXES, SWEEP) if a in ds.coords]
    fill = {"pattern": PATTERN_FLAGS[NOT_RUN], "status": Status.NOT_RUN.flag}
    return ds.set_index(point=axes).unstack("point", fill_value=fill)


def swept_axis(ds: xr.Dataset) -> str:
    """The axis a sweep figure runs along: the first of γ, ω, Φ, q, b, seed with > 1 value."""
    return next((a for a in _X_ORDER if a in ds.dims and ds.sizes[a] > 1), "gamma")


def _quantity(sub: xr.Dataset) -> tuple[np.ndarray, str]:
    """The values plotted on top along the row ``sub`` and their axis label."""
    if "v" in sub:
        return sub["v"].values.astype(float), "interface velocity $v$"
    for name in ("feature_mean_abs2", "mean_abs2"):  # cube variable names of the feature
        if name in sub:
            rms = np.sqrt(sub[name].values.astype(float))
            return rms, r"rms amplitude $\sqrt{\langle|\psi|^2\rangle}$"
    return sub["confidence"].values.astype(float), "classifier confidence"


def _label(sel: Mapping[str, Any]) -> str:
    return ", ".join(
        f"{a} = {v:g}" if isinstance(v, (float, np.floating)) else f"{a} = {v}"
        for a, v in sel.items()
    )


def sweep_figure(
    ds: xr.Dataset,
    out: str | os.PathLike | Sequence[str | os.PathLike],
    *,
    theory: Mapping[float, xr.Dataset] | None = None,
    dpi: int = 150,
) -> plt.Figure:
    """Line plots along the swept axis and the class band (module docstring); saved to ``out``."""
    ds = grid_form(ds)
    x_axis = swept_axis(ds)
    rows_axes = [a for a in (*AXES, SWEEP) if a in ds.dims and a != x_axis and ds.sizes[a] > 1]
    fixed = {a: ds[a].values[0] for a in (*AXES, SWEEP) if a in ds.dims and a not in rows_axes}
    fixed.pop(x_axis, None)
    rows = [dict(zip(rows_axes, c, strict=True))
            for c in itertools.product(*(ds[a].values for a in rows_axes))]  # fmt: skip
    x = ds[x_axis].values.astype(float)
    xe = edges(x)
    fig, (top, band) = plt.subplots(
        2, 1, sharex=True, constrained_layout=True, figsize=(8.5, 4.2 + 0.32 * len(rows)),
        gridspec_kw={"height_ratios": [3.0, 0.6 + 0.3 * len(rows)]},
    )  # fmt: skip
    cmap, norm = pattern_cmap()
    pat = np.empty((len(rows), x.size), int)
    status = np.empty_like(pat)
    conf = np.ones((len(rows), x.size))
    ylabel = ""
    for i, row in enumerate(rows):
        sub = ds.sel({**fixed, **row}).transpose(x_axis, ...)
        y, ylabel = _quantity(sub)
        top.plot(x, y, "o-", color=f"C{i % 10}", ms=4, label=_label(row) or None)
        pat[i] = sub["pattern"].values.astype(int)
        status[i] = sub["status"].values.astype(int)
        if "confidence" in sub:
            conf[i] = np.nan_to_num(sub["confidence"].values.astype(float), nan=1.0)
    band.pcolormesh(xe, np.arange(len(rows) + 1), pat, cmap=cmap, norm=norm,
                    edgecolors="0.6", linewidth=0.3)  # fmt: skip
    rows_y = np.arange(len(rows) + 1)
    marks = mark_cells(band, xe, rows_y, status, conf, (x, rows_y[:-1] + 0.5))
    if x.size <= _NAMED_CELLS:
        names = {v: k for k, v in PATTERN_FLAGS.items()}
        for (i, j), c in np.ndenumerate(pat):
            band.text((xe[j] + xe[j + 1]) / 2, i + 0.5, names[c].replace("_", "\n"),
                      ha="center", va="center", fontsize=6, zorder=4)  # fmt: skip
    band.set_yticks(np.arange(len(rows)) + 0.5, [_label(r) or "" for r in rows], fontsize=7)
    band.set_ylim(len(rows), 0)  # the first row on top, in the order of the top legend
    band.set_xlim(xe[0], xe[-1])
    band.set_xlabel(_AXIS_LABEL.get(x_axis, x_axis))
    top.set_ylabel(ylabel)
    if "v" in ds:
        top.axhline(0.0, color="0.6", lw=0.6)
    span = (float(ds[x_axis].min()), float(ds[x_axis].max()))
    shown = draw_theory((top, band), x_axis, span, {**fixed, **(rows[0] if rows else {})}, theory)
    handles = pattern_handles(legend_patterns(pat, status)) + mark_handles(marks)
    handles += [line_handle(k, f"{k}: {LINE_NAMES[k]}") for k in shown]
    if len(rows) > 1:
        top.legend(fontsize="small", title=", ".join(rows_axes), title_fontsize="small")
    fig.legend(handles=handles, loc="outside right center", title="class / theory",
               fontsize="small")  # fmt: skip
    at = _label({a: v for a, v in fixed.items() if a in ("omega", "gamma", "b")})
    fig.suptitle(f"Phase diagram along {x_axis} at {at}{study_suffix(ds)}", fontsize=10)
    save(fig, out, dpi, provenance(ds))
    return fig


def draw_theory(
    axes: Sequence[plt.Axes],
    x_axis: str,
    span: tuple[float, float],
    at: Mapping[str, Any],
    theory: Mapping[float, xr.Dataset] | None = None,
    *,
    label_y: float = 1.0,
) -> list[int]:
    """Theory lines 1–7 crossing a γ or ω axis within ``span``, at the (ω or γ, b) of ``at``:
    a vertical line on each of ``axes``, its number on the first at height ``label_y`` (axes
    fraction: 1 above the axes, 0.5 across its middle). ``theory``: sampled lines by b (else
    sampled here). Returns the lines drawn (the sweep and the hysteresis figures share it)."""
    if x_axis not in ("gamma", "omega"):
        return []
    b = float(at["b"])
    lo, hi = float(span[0]), float(span[1])
    t = (theory or {}).get(b)
    if x_axis == "gamma":
        om = float(at["omega"])
        t = t if t is not None else sampled_phase_lines(np.array([om]), b, line7_points=1)
        where = {k: [g] for k, g in lines_at(t, om).items()}
    else:
        t = t if t is not None else sampled_phase_lines(np.linspace(lo, hi, 121), b)
        where = _crossings(t, float(at["gamma"]))
    shown = []
    for k, xs in where.items():
        for xv in xs:
            if np.isfinite(xv) and lo <= xv <= hi:
                for ax in axes:
                    ax.axvline(xv, color=LINE_COLORS[k], ls=LINE_STYLES[k], lw=1.4, zorder=5)
                axes[0].annotate(str(k), (xv, label_y), xycoords=("data", "axes fraction"),
                                 ha="center", va="bottom" if label_y >= 1 else "center",
                                 fontsize=8, fontweight="bold", color=LINE_COLORS[k],
                                 bbox=line_number_bbox(LINE_COLORS[k]), annotation_clip=False,
                                 zorder=6)  # fmt: skip
                shown.append(k)
    return sorted(set(shown))


def _crossings(t: xr.Dataset, gamma: float) -> dict[int, list[float]]:
    """The ω where each line γ_k(ω) of ``t`` crosses ``gamma`` (linear between samples)."""
    om = t["omega"].values.astype(float)
    out: dict[int, list[float]] = {}
    for k in t["line"].values:
        d = t["gamma"].sel(line=k).values.astype(float) - gamma
        i = np.flatnonzero(np.isfinite(d[:-1] + d[1:]) & (np.sign(d[:-1]) != np.sign(d[1:])))
        out[int(k)] = [float(om[j] - d[j] * (om[j + 1] - om[j]) / (d[j + 1] - d[j])) for j in i]
    return out
