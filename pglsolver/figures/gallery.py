"""The gallery of a result cube: the final Re ψ of every point, one tile each.

Layout: a regular grid whose panels have at most :data:`MAX_COLUMNS` ω values keeps one block
per panel with the tiles on the (ω, γ) grid (γ upwards; the plane of
:func:`~pglsolver.cube.shape.plane_axes`, e.g. (K, ε) in a density study), the blocks
stacked; any other study
(refined points, 1-D sweeps, drift studies) lists its points in reading order,
wrapped into rows of at most :data:`MAX_COLUMNS` tiles, each titled with its coordinates.
Every tile's title carries the class, the confidence and the status. A regular grid larger
than :data:`MAX_COLUMNS` × :data:`MAX_ROWS` in its plane (the paper's 31 × 33) is thinned to
every k-th value of each plane axis, and the title says exactly which: the values kept, how
many points of how many each panel shows, and where every point is (the explorer page,
``pgl explore``, and ``pgl query``). A grid within those bounds (the default study's 8 × 14)
shows every point.

Colour scale (``scale``): ``"shared"`` one symmetric scale for all tiles (one colour bar);
``"per_panel"`` each tile its own ±max|Re ψ|; ``"auto"`` (the default) the shared scale,
except for weak tiles, whose max|Re ψ| is below :data:`WEAK_FRACTION` of the shared maximum
(and above :data:`WEAK_FLOOR`) — they get their own scale and their title says ``±<max>``
(on the shared scale a weak pattern would look empty); such a tile is framed in
:data:`OWN_SCALE_COLOR`, dashed, so that it does not read as the strongest one under the
shared colour bar.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.analysis.patterns import NOT_RUN, pattern_classes
from pglsolver.cube.read import point_form
from pglsolver.cube.shape import figure_axes, is_point_form, is_sweep, panels, plane_axes, select
from pglsolver.figures.style import (
    NOT_APPLICABLE_COLOR,
    PATTERN_COLORS,
    panel_title,
    provenance,
    save,
    status_names,
    study_suffix,
)
from pglsolver.io import Status

#: Most tiles in one row.
MAX_COLUMNS = 8
#: Most rows of a regular grid's panel (taller grids are thinned, see :func:`_thin`): 14 shows
#: every point of the default study.
MAX_ROWS = 14
#: In ``scale="auto"`` a tile whose max|Re ψ| is below this share of the shared maximum gets
#: its own colour scale.
WEAK_FRACTION = 0.2
#: ... unless it is below this: a decayed field (class none, |ψ| ~ 1e-10) stays blank.
WEAK_FLOOR = 1e-4
SCALES = ("auto", "shared", "per_panel")
#: Longest drawn side ratio of a tile (longer boxes are stretched across).
MAX_ASPECT = 5
#: Edge of one tile in inches.
_TILE = 1.3
#: Font size of a tile's title (points): about 9 px high at the docs' 90 dpi.
TILE_FONT = 7.0
#: Frame of a tile drawn on its own colour scale.
OWN_SCALE_COLOR = "#ff7f0e"
#: How an axis is written in a tile's title.
_SYMBOLS = {"omega": "ω", "gamma": "γ", "Phi": "Φ", "epsilon": "ε", "zeta": "ζ", "beta": "β",
            "rho0": "ρ0"}  # fmt: skip
#: Statuses without a final state to draw (the tile is grey).
_NO_STATE = (Status.NOT_RUN.flag, Status.FAILED.flag, Status.NOT_APPLICABLE.flag)


def _tile_title(p: xr.Dataset, coords: str) -> str:
    """``[coords]\\nclass\\nconf status`` of one point (short lines, readable at a tile's
    width)."""
    legends = {c.flag: c.legend for c in pattern_classes()}
    name = legends.get(int(p["pattern"]), "?")
    conf = float(p["confidence"]) if "confidence" in p else float("nan")
    status = str(status_names(np.asarray(int(p["status"]))))
    c = f"{conf:.2f}" if np.isfinite(conf) else "–"
    return (coords + "\n" if coords else "") + f"{name}\n{c} {status.replace('_', ' ')}"


def _coords(p: xr.Dataset, axes: list[str]) -> str:
    return " ".join(f"{_SYMBOLS.get(a, a)}={_fmt(p[a].values)}" for a in axes)


def _fmt(v: Any) -> str:
    v = np.asarray(v).item()
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def gallery(
    ds: xr.Dataset, out: str | os.PathLike, *, dpi: int = 150, scale: str = "auto"
) -> plt.Figure:
    """Final Re ψ of every point, one titled tile each (layouts and ``scale``: module docs)."""
    if scale not in SCALES:
        raise ValueError(f"scale={scale!r}: one of {', '.join(SCALES)}")
    if "psi_re" not in ds:
        fig = plt.figure(figsize=(6, 2))
        fig.text(0.5, 0.5, "the cube holds no fields (cube.fields: false)", ha="center")
        save(fig, out, dpi, provenance(ds))
        return fig
    full = ds
    ds, thinned = _thin(ds)
    field = ds["psi_re"].values
    vmax = float(np.nanmax(np.abs(field))) if np.isfinite(field).any() else 1.0
    vmax = vmax or 1.0
    sels = panels(ds) if "point" not in ds.dims else []
    as_grid = (not is_point_form(ds) and not is_sweep(ds)
               and ds.sizes[plane_axes(ds)[0]] <= MAX_COLUMNS)  # fmt: skip
    tiles = _grid_tiles(ds, sels) if as_grid else _list_tiles(ds)
    ncol = max(1, *(len(row) for block in tiles for row in block[1]))
    # a quasi-1D box (a drift study's Ny << Nx) is drawn stretched in y, up to 1:MAX_ASPECT
    ny, nx = field.shape[-2:]
    height = _TILE * max(ny / nx, 1 / MAX_ASPECT) if ny < nx else _TILE
    stretched = ny / nx < 1 / MAX_ASPECT
    nrow = sum(len(block[1]) for block in tiles)
    fig = plt.figure(
        figsize=(ncol * _TILE + 1.6, nrow * (height + 0.42) + 0.6 * len(tiles) + 0.6
                 + 0.3 * bool(thinned)),
        constrained_layout=True,
    )
    subfigs = np.atleast_1d(fig.subfigures(len(tiles), 1, height_ratios=[
        len(b[1]) + 0.5 for b in tiles]))  # fmt: skip
    im = None
    for sf, (title, rows) in zip(subfigs, tiles, strict=True):
        axs = sf.subplots(len(rows), ncol, squeeze=False)
        for ax in axs.flat:
            ax.set_axis_off()
        for r, row in enumerate(rows):
            for c, (p, coords, ylabel, xlabel) in enumerate(row):
                ax = axs[r, c]
                im_tile = _draw_tile(ax, p, coords, vmax, scale, "auto" if stretched else "equal")
                im = im if im_tile is None else im_tile
                if ylabel:
                    ax.set_ylabel(ylabel, fontsize=TILE_FONT + 1)
                if xlabel:
                    ax.set_xlabel(xlabel, fontsize=TILE_FONT + 1)
        sf.suptitle(title, fontsize=10)
    if im is not None and scale != "per_panel":
        own = " except framed tiles (own ±max)" if scale == "auto" else ""
        subfigs[-1].colorbar(im, ax=subfigs[-1].axes, shrink=0.8, fraction=0.03, pad=0.02,
                     label=f"Re ψ, shared scale{own}")  # fmt: skip
    note = f" (y stretched: box {nx} × {ny} cells)" if stretched else ""
    shown = _count(ds, sels) if not thinned else ""
    title = f"final Re ψ{note}{shown}{study_suffix(ds)}{thinned}"
    fig.suptitle(_wrap(title, fig.get_figwidth(), 11), fontsize=11)
    save(fig, out, dpi, provenance(full))
    return fig


def _wrap(text: str, width_in: float, fontsize: float) -> str:
    """``text`` broken into lines that fit a figure ``width_in`` inches wide at ``fontsize``
    points (a character is about 0.55 em), its own line breaks kept."""
    import textwrap

    chars = max(20, int(width_in * 72 / (0.55 * fontsize)))
    return "\n".join(textwrap.fill(line, chars) for line in text.split("\n"))


def _count(ds: xr.Dataset, sels: list) -> str:
    """`` of every point (N)`` of a gallery that shows every point."""
    if "point" in ds.dims:
        return f" of every point ({ds.sizes['point']})"
    n = int((ds["status"].values != Status.NOT_RUN.flag).sum()) if is_point_form(ds) \
        else int(ds["status"].size)  # fmt: skip
    return f" of every point ({n})"


def _thin(ds: xr.Dataset) -> tuple[xr.Dataset, str]:
    """A regular grid wider than :data:`MAX_COLUMNS` or taller than :data:`MAX_ROWS` in its
    plane, with every k-th value of each plane axis kept (first and last among them where the
    stride allows); the note says exactly which values, and how many points of how many each
    panel shows. Other cubes are returned as they are."""
    if is_point_form(ds) or is_sweep(ds):
        return ds, ""
    keep, notes = {}, []
    for axis, most in zip(plane_axes(ds), (MAX_COLUMNS, MAX_ROWS), strict=True):
        n = ds.sizes.get(axis, 1)
        if n > most:
            k = -(-(n - 1) // (most - 1))  # ceil: at most `most` values, the first one kept
            # a stride that divides n - 1 keeps the last value too, if one is not much larger
            k = next((j for j in range(k, 2 * k) if (n - 1) % j == 0), k)
            keep[axis] = slice(0, None, k)
            kept = ds[axis].values[::k]
            nth = f"{k}{ {1: 'st', 2: 'nd', 3: 'rd'}.get(k % 10 if k > 20 else k, 'th') }"
            notes.append(f"every {nth} {_SYMBOLS.get(axis, axis)} ({len(kept)} of {n}: "
                         f"{_fmt(kept[0])}, {_fmt(kept[1])}, …, {_fmt(kept[-1])})")  # fmt: skip
    if not keep:
        return ds, ""
    x, y = plane_axes(ds)
    part = ds.isel(keep)
    per = f"{part.sizes[x] * part.sizes[y]} of {ds.sizes[x] * ds.sizes[y]} points a panel"
    return part, (f"\nthinned: {' and '.join(notes)}: {per}; every point is on the explorer "
                  "page (explorer.html, pgl explore) and in pgl query")  # fmt: skip


def _draw_tile(
    ax: plt.Axes, p: xr.Dataset, coords: str, vmax: float, scale: str, aspect: str
) -> Any:
    """One tile; returns its image when drawn on the shared scale (for the colour bar)."""
    ax.set_axis_on()
    ax.set_xticks([])
    ax.set_yticks([])
    title = _tile_title(p, coords)
    f = p["psi_re"].values
    shared = None
    if np.isfinite(f).all() and int(p["status"]) not in _NO_STATE:
        own = float(np.max(np.abs(f))) or 1.0
        weak = WEAK_FLOOR <= own < WEAK_FRACTION * vmax
        mine = scale == "per_panel" or (scale == "auto" and weak)
        v = own if mine else vmax
        im = ax.imshow(f, cmap="RdBu_r", vmin=-v, vmax=v, origin="lower", aspect=aspect)
        if mine:
            title += f" ±{own:.2g}"
            for side in ax.spines.values():
                side.set(color=OWN_SCALE_COLOR, lw=1.6, ls=(0, (3, 1.5)))
        else:
            shared = im
    elif int(p["status"]) == Status.NOT_APPLICABLE.flag:
        ax.set_facecolor(NOT_APPLICABLE_COLOR)  # its start does not exist here (s <= 1)
    else:
        ax.set_facecolor(PATTERN_COLORS[NOT_RUN])
    ax.set_title(title, fontsize=TILE_FONT, pad=1.5, linespacing=1.05)
    return shared


def _grid_tiles(ds: xr.Dataset, sels: list[Mapping[str, Any]]) -> list[tuple[str, list]]:
    """Per panel: (title, rows of (point, coords, ylabel, xlabel)) on the (ω, γ) grid (the
    plane of :func:`~pglsolver.cube.shape.plane_axes`: (K, ε) in a density study)."""
    x, y = plane_axes(ds)
    om, ga = ds[x].values, ds[y].values
    sx, sy = _SYMBOLS.get(x, x), _SYMBOLS.get(y, y)
    blocks = []
    for sel in sels:
        sub = select(ds, sel)
        rows = []
        for i in range(len(ga))[::-1]:
            rows.append([
                (sub.isel({y: i, x: j}), "",
                 f"{sy}={float(ga[i]):g}" if j == 0 else "",
                 f"{sx}={float(om[j]):g}" if i == 0 else "")
                for j in range(len(om))
            ])  # fmt: skip
        blocks.append((panel_title(sel, ds), rows))
    return blocks


def _list_tiles(ds: xr.Dataset) -> list[tuple[str, list]]:
    """Every point with a state file in reading order, rows of at most MAX_COLUMNS.

    A grid cube (a sweep, a drift study) is ordered by its varying axes, the one with fewest
    values slowest, and a row holds one value of the slower axes when the fastest axis has
    at most MAX_COLUMNS values (a hysteresis study: the up-sweep, then the down-sweep).
    """
    pts = ds if "point" in ds.dims else point_form(ds, solved_only=True)
    grid = not is_point_form(ds)  # a sweep or drift cube, not refined points
    pts = pts.isel(point=np.flatnonzero(pts["status"].values != Status.NOT_RUN.flag))
    axes = [a for a in figure_axes(pts) if len(pd.unique(pts[a].values)) > 1]
    fixed = [a for a in ("omega", *plane_axes(pts), "b") if a in pts.coords and a not in axes]
    fixed = list(dict.fromkeys(fixed))
    ncol = MAX_COLUMNS
    if grid and axes:
        axes.sort(key=lambda a: ds.sizes[a])
        order = np.lexsort([_rank(ds, a, pts[a].values) for a in axes[::-1]])
        pts = pts.isel(point=order)
        ncol = ds.sizes[axes[-1]] if ds.sizes[axes[-1]] <= MAX_COLUMNS else MAX_COLUMNS
    cells = [(pts.isel(point=i), _coords(pts.isel(point=i), axes), "", "")
             for i in range(pts.sizes["point"])]  # fmt: skip
    rows = [cells[k : k + ncol] for k in range(0, len(cells), ncol)] or [[]]
    title = _coords(pts.isel(point=0), fixed) if pts.sizes["point"] and fixed else ""
    return [(title, rows)]


def _rank(ds: xr.Dataset, a: str, values: np.ndarray) -> np.ndarray:
    """Position of each value along the cube's axis ``a`` (the cube's order, not sorted)."""
    where = {v: i for i, v in enumerate(ds[a].values.tolist())}
    return np.array([where[v] for v in values.tolist()])
