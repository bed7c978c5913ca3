"""Chance above line 7: each cell's class fractions over its seeds against γ − line 7.

:func:`chance_figure` draws a :func:`pglsolver.cube.seeds.chance_table` as one panel per
(b, ω): a stacked bar per cell, at its γ − line 7, split into the fractions of its seeds that
end in each class (colours of :data:`~pglsolver.figures.style.PATTERN_COLORS`), a dashed line at
line 7, and a small open circle over the bars whose seeds still changed at their end by more
than the stop's tolerance (``changing`` > 0: the class at the cap is not yet the final one).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from pglsolver.analysis.patterns import pattern_code
from pglsolver.figures.style import LINE_COLORS, MARK_COLOR, PATTERN_COLORS, pattern_handles, save

__all__ = ["chance_figure"]


def chance_figure(
    table: pd.DataFrame, out: str | os.PathLike | Sequence[str | os.PathLike], *,
    title: str = "", dpi: int = 150, meta: Mapping[str, str] | None = None,
) -> plt.Figure:  # fmt: skip
    """The class fractions of ``table`` (:func:`~pglsolver.cube.seeds.chance_table`) per cell
    against γ − line 7, one panel per (b, ω); saved to every path in ``out`` (a PNG stamped
    with ``meta``: :func:`~pglsolver.figures.style.provenance` of the cube)."""
    classes = [c.removeprefix("fraction_") for c in table.columns if c.startswith("fraction_")]
    classes.sort(key=pattern_code)
    groups = list(table.groupby(["b", "omega"], sort=True))
    ncol = min(len(groups), 4)
    nrow = -(-len(groups) // ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(3.3 * ncol + 1.8, 3.1 * nrow), squeeze=False,
                            sharey=True, constrained_layout=True)  # fmt: skip
    for ax, ((b, om), cells) in zip(axs.flat, groups, strict=False):
        cells = cells.sort_values("gamma")
        x = cells["gamma_minus_line7"].to_numpy(float)
        width = 0.8 * float(np.min(np.diff(x))) if len(x) > 1 else 0.04
        bottom = np.zeros(len(cells))
        for c in classes:
            f = np.nan_to_num(cells[f"fraction_{c}"].to_numpy(float))
            ax.bar(x, f, width, bottom=bottom, color=PATTERN_COLORS[c], edgecolor="0.4", lw=0.3)
            bottom += f
        moving = cells["changing"].to_numpy(float) > 0
        ax.scatter(x[moving], np.full(moving.sum(), 1.06), s=14, facecolors="none",
                   edgecolors=MARK_COLOR, linewidths=1.0, clip_on=False)  # fmt: skip
        ax.axvline(0.0, color=LINE_COLORS[7], ls="--", lw=1.2)
        ax.set_title(f"b = {b:g}, ω = {om:g} (line 7: γ = {cells['line7'].iloc[0]:.3f})",
                     fontsize="medium")  # fmt: skip
        ax.set_xlabel("γ − line 7")
        ax.set_ylim(0, 1.1)
    for ax in axs[:, 0]:
        ax.set_ylabel("fraction of seeds")
    for ax in list(axs.flat)[len(groups) :]:
        ax.set_visible(False)
    n = int(table["n_seeds"].max()) if len(table) else 0
    handles = pattern_handles({pattern_code(c) for c in classes})
    handles.append(plt.Line2D([], [], ls="", marker="o", mfc="none", mec=MARK_COLOR,
                              label="a seed still changing at its end"))  # fmt: skip
    handles.append(plt.Line2D([], [], color=LINE_COLORS[7], ls="--", label="line 7"))
    fig.legend(handles=handles, loc="outside right center", fontsize="small")
    fig.suptitle(f"Final class over {n} seeds per cell{title}")
    save(fig, out, dpi, meta)
    return fig
