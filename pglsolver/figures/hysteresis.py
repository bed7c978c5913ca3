"""The hysteresis figure: classes of the up- and down-sweep of a hysteresis cube side by side."""

from __future__ import annotations

import itertools
import os
from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.patches import Patch

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.figures.style import (
    LINE_NAMES,
    edges,
    line_handle,
    pattern_cmap,
    pattern_handles,
    study_suffix,
)
from pglsolver.figures.sweep import draw_theory
from pglsolver.io import savefig_atomic


def hysteresis_plot(
    ds: xr.Dataset,
    out: str | os.PathLike,
    *,
    axis: str = "gamma",
    dpi: int = 150,
    theory: Mapping[float, xr.Dataset] | None = None,
) -> plt.Figure:
    """Classes of the up- and down-sweep of a hysteresis cube along the swept ``axis``.

    One pair of rows (up, down) per combination of the other axes; the cells where the two
    branches differ are outlined in black and listed in the title of their pair. With
    ``axis = gamma`` or ``omega`` the theory lines crossing it at the pair's (γ or ω, b) are
    vertical lines (:func:`pglsolver.figures.sweep.draw_theory`, as on the sweep figure;
    ``theory``: the study's sampled lines by b, else sampled here). Each row is labelled
    with the start of its branch's first point (the cube's ``start``).
    """
    if "sweep" not in ds.dims:
        raise ValueError("hysteresis_plot: the cube has no sweep dim (not a hysteresis study)")
    others = [a for a in ("omega", "gamma", "b", "q", "Phi", "init", "seed") if a != axis]
    combos = list(itertools.product(*(ds[a].values for a in others)))
    x = ds[axis].values.astype(float)
    xe = edges(x)
    names = list(PATTERN_FLAGS)
    codes = np.array(list(PATTERN_FLAGS.values()))
    cmap, norm = pattern_cmap()
    fig, axs = plt.subplots(
        len(combos), 1, figsize=(8.5, 1.7 * len(combos) + 1.2), squeeze=False,
        constrained_layout=True,
    )  # fmt: skip
    present: set[int] = set()
    shown: set[int] = set()
    for ax, combo in zip(axs[:, 0], combos, strict=True):
        sel = dict(zip(others, combo, strict=True))
        sub = ds.sel(sel).sel(sweep=["up", "down"])
        pat = sub["pattern"].transpose("sweep", axis).values.astype(int)
        present |= set(np.unique(pat).tolist())
        ax.pcolormesh(xe, [0, 1, 2], pat, cmap=cmap, norm=norm, edgecolors="0.6", lw=0.5)
        differ = np.flatnonzero(pat[0] != pat[1])
        for i in differ:
            ax.add_patch(
                plt.Rectangle((xe[i], 0), xe[i + 1] - xe[i], 2, fill=False, ec="k", lw=2.0)
            )
        for k in range(2):
            for i in range(len(x)):
                ax.text((xe[i] + xe[i + 1]) / 2, k + 0.5,  # the half cells at the ends too
                        names[list(codes).index(pat[k, i])].replace("_", "\n"),
                        ha="center", va="center", fontsize=7)  # fmt: skip
        shown |= set(draw_theory([ax], axis, (xe[0], xe[-1]), sel, theory, label_y=0.5))
        ax.set_yticks([0.5, 1.5], [_branch_label(sub, b) for b in ("up", "down")], fontsize=8)
        ax.set_xlim(xe[0], xe[-1])
        ax.set_ylim(0, 2)
        label = ", ".join(
            f"{a} = {v:g}" if isinstance(v, (float, np.floating)) else f"{a} = {v}"
            for a, v in sel.items()
            if ds.sizes[a] > 1 or a in ("omega", "b")
        )
        diff = ", ".join(f"{x[i]:g}" for i in differ) or "none"
        ax.set_title(f"{label} — branches differ at {axis} = {diff}", fontsize=9)
    axs[-1, 0].set_xlabel(axis)
    handles = pattern_handles(present)
    handles.append(Patch(facecolor="none", edgecolor="k", lw=2, label="branches differ"))
    handles += [line_handle(k, f"{k}: {LINE_NAMES[k]}") for k in sorted(shown)]
    fig.legend(handles=handles, loc="outside right center", fontsize="small")
    fig.suptitle(
        f"Hysteresis: each sweep's later points started from the previous one's final state "
        f"plus seeded noise{study_suffix(ds)}",
        fontsize=9,
    )
    savefig_atomic(fig, out, dpi=dpi)
    plt.close(fig)
    return fig


def _branch_label(sub: xr.Dataset, sweep: str) -> str:
    """``up``/``down`` and the start of its first point as the cube's ``start`` records it."""
    if "start" not in sub:  # a cube from before pglsolver recorded the start
        return sweep
    first = str(sub["start"].sel(sweep=sweep).values[0 if sweep == "up" else -1])
    if first.startswith("continued:"):
        first = "up-sweep's end"  # the down-sweep of down_start: continue
    return f"{sweep}\nfrom {first}" if first not in ("", "nan") else sweep  # nan: a filler cell
