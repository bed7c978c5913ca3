"""A run drawn as a sequence (the paper's panels) and its series of measures over time.

* :func:`sequence_figure`: Re psi at the stored snapshot times (``t_snap``), one panel each,
  lettered (a), (b), ... with the time in each title, one shared colour scale;
* :func:`series_figure`: the classifier's label, wall length and minority fraction over the run
  (``t_series``, :mod:`pglsolver.study.sequence`), the snapshot times marked;
* :func:`field_rows`: rows of fields from several runs, each row on its own colour scale (the
  paper page's checks of the claims no figure draws).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from pglsolver.figures.style import save

__all__ = ["field_rows", "sequence_figure", "series_figure"]


def sequence_figure(
    ds: xr.Dataset,
    out: str | os.PathLike,
    *,
    times: Sequence[float] | None = None,
    title: str = "",
    field: str = "psi_re",
    dpi: int = 90,
    meta: Mapping[str, str] | None = None,
) -> plt.Figure:
    """Re psi (``field``) of the snapshots of ``ds`` at ``times`` (default all), one panel
    each on one colour scale (symmetric, the largest |value| of the panels)."""
    snaps = ds[f"{field}_snap"]
    tt = ds["t_snap"].values
    times = list(tt) if times is None else list(times)
    idx = [int(np.argmin(abs(tt - t))) for t in times]
    vmax = max(float(np.nanmax(abs(snaps.values[i]))) for i in idx) or 1.0
    lx = float(ds.attrs.get("Lx", ds["x"].values[-1]))
    ly = float(ds.attrs.get("Ly", ds["y"].values[-1]))
    n = len(idx)
    fig, axes = plt.subplots(1, n, figsize=(2.6 * n + 0.8, 3.0), constrained_layout=True,
                             squeeze=False)  # fmt: skip
    im = None
    for j, (ax, i) in enumerate(zip(axes[0], idx, strict=True)):
        im = ax.imshow(snaps.values[i], origin="lower", cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                       extent=(0, lx, 0, ly))  # fmt: skip
        ax.set_title(f"({chr(97 + j)}) t = {tt[i]:g}", fontsize=9)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.colorbar(im, ax=list(axes[0]), shrink=0.8, label="Re ψ")
    if title:
        fig.suptitle(title, fontsize=9)
    save(fig, out, dpi, meta)
    return fig


def series_figure(
    ds: xr.Dataset,
    out: str | os.PathLike,
    *,
    title: str = "",
    dpi: int = 90,
    meta: Mapping[str, str] | None = None,
) -> plt.Figure:
    """Label, wall length and minority fraction against t (``t_series``), the snapshot times
    (``t_snap``) as vertical lines."""
    from pglsolver.analysis.patterns import pattern_name

    t = ds["t_series"].values
    codes = ds["series_pattern"].values.astype(int)
    names = sorted({pattern_name(c) for c in codes}, key=lambda s: [pattern_name(c) for c in
                                                                    codes].index(s))  # fmt: skip
    pos = np.array([names.index(pattern_name(c)) for c in codes])
    fig, axes = plt.subplots(3, 1, figsize=(6.0, 5.2), sharex=True, constrained_layout=True)
    axes[0].plot(t, pos, "k.", ms=3)
    axes[0].set_yticks(range(len(names)), names, fontsize=8)
    axes[0].set_ylim(-0.5, len(names) - 0.5)
    axes[0].set_ylabel("label")
    axes[1].plot(t, ds["series_wall_length"].values, "k-")
    axes[1].set_ylabel("wall length")
    axes[2].plot(t, ds["series_frac_minor"].values, "k-")
    axes[2].set_ylabel("minority fraction")
    axes[2].set_ylim(0, 0.52)
    axes[2].set_xlabel("t")
    axes[2].set_xlim(float(ds.attrs.get("t_start", 0.0)), float(t.max()))
    if "t_snap" in ds.coords:
        for ax in axes:
            for ts in ds["t_snap"].values:
                ax.axvline(ts, color="C3", lw=0.6, ls=":")
    if title:
        fig.suptitle(title, fontsize=9)
    save(fig, out, dpi, meta)
    return fig


#: A panel of :func:`field_rows`: the field (Ny, Nx), its extent (x0, x1, y0, y1), its title.
Panel = tuple[np.ndarray, tuple[float, float, float, float], str]


def field_rows(
    rows: Sequence[tuple[str, Sequence[Panel]]],
    out: str | os.PathLike,
    *,
    title: str = "",
    dpi: int = 90,
    meta: Mapping[str, str] | None = None,
) -> plt.Figure:
    """Rows of panels, each row (its colour bar's label, its panels) on one symmetric colour
    scale (the largest |value| of its panels); panels lettered (a), (b), ... across rows."""
    ncol = max(len(p) for _, p in rows)
    fig, axes = plt.subplots(len(rows), ncol, figsize=(2.1 * ncol + 0.8, 2.3 * len(rows)),
                             constrained_layout=True, squeeze=False)  # fmt: skip
    k = 0
    for r, (label, panels) in enumerate(rows):
        vmax = max(float(np.nanmax(abs(f))) for f, _, _ in panels) or 1.0
        im = None
        for c, ax in enumerate(axes[r]):
            if c >= len(panels):
                ax.set_axis_off()
                continue
            f, extent, name = panels[c]
            im = ax.imshow(f, origin="lower", cmap="RdBu_r", vmin=-vmax, vmax=vmax,
                           extent=extent)  # fmt: skip
            ax.set_title(f"({chr(97 + k)}) {name}", fontsize=8)
            ax.set_xticks([])
            ax.set_yticks([])
            k += 1
        fig.colorbar(im, ax=list(axes[r]), shrink=0.8, label=label)
    if title:
        fig.suptitle(title, fontsize=9)
    save(fig, out, dpi, meta)
    return fig
