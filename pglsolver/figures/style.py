"""What every figure shares: class colours, theory-line styles, panels of a cube, titles.

The pattern colours and legend texts are the classes' own
(:data:`pglsolver.analysis.patterns.PATTERN_CLASSES`; :data:`PATTERN_COLORS` is re-exported
here); the lines are numbered 1–7 as in :func:`pglsolver.theory.phase_lines`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.colors import BoundaryNorm, ListedColormap, to_rgb
from matplotlib.patches import Patch, Rectangle
from matplotlib.path import Path

from pglsolver.analysis.patterns import PATTERN_CLASSES, PATTERN_COLORS, PATTERN_FLAGS
from pglsolver.cube.shape import axis_values, figure_axes
from pglsolver.io import STATUS_FLAGS, Status, study_config_of

#: Line style, colour and legend name of theory line k = 1..7.
LINE_STYLES: dict[int, Any] = {
    1: "-",
    2: "--",
    3: "-.",
    4: ":",
    5: (0, (5, 1, 1, 1)),
    6: (0, (3, 1, 1, 1, 1, 1)),
    7: (0, (8, 2)),
}
LINE_COLORS: dict[int, str] = {
    1: "k",
    2: "#1f3a93",
    3: "#2ca02c",
    4: "#8c564b",
    5: "#9467bd",
    6: "#17becf",
    7: "#d62728",
}
LINE_NAMES: dict[int, str] = {
    1: "onset (eq. cond1)",
    2: "s = 1",
    3: "s = s_c",
    4: "s_c - eps_R",
    5: "s_c - eps_B",
    6: "s_c - eps_A",
    7: "sigma = 0",
}
#: Points whose classifier confidence is below this are drawn faded (0.5: a feature sits on
#: its rule's threshold, :mod:`pglsolver.analysis.rules`; disordered patterns get at most 0.5).
LOW_CONFIDENCE = 0.6
#: The share of a faded cell's colour replaced by white.
FADE = 0.6
#: Hatch of the cells of a solved status other than ok drawn as a hatch (failed cells are
#: crossed; provisional ones get :data:`PROVISIONAL_STROKE`).
STATUS_HATCH: dict[str, str] = {Status.NOT_CONVERGED: ".."}
#: The mark of a provisional cell: one stroke "/" over the middle of the cell (from
#: :data:`STROKE_INSET` to 1 − it of its width and height). A hatch is tiled in the figure's
#: pixels, so the hatches of neighbouring cells joined into long diagonals that read as
#: theory lines, and its legend swatch could show no line at all; a stroke per cell keeps
#: its neighbours' apart and its legend entry is the same stroke.
PROVISIONAL_STROKE = Path([(-1.0, -1.0), (1.0, 1.0)], [Path.MOVETO, Path.LINETO])
STROKE_INSET = 0.25
STATUS_LABELS: dict[str, str] = {
    Status.PROVISIONAL: "provisional: class still changing at t_end",
    Status.NOT_CONVERGED: "not converged: steady_tol not reached",
}
#: Colour of hatches and open markers.
MARK_COLOR = "0.15"
#: Fill of a ``not_applicable`` cell (its start does not exist there, s ≤ 1): a plain light
#: grey, lighter than ``not_run``'s, no mark; and its legend entry.
NOT_APPLICABLE_COLOR = "#efefef"
NOT_APPLICABLE_LABEL = "no start state (s ≤ 1)"
#: The mark of a cell whose seeds end in different classes (a cube with a seed axis, drawn as
#: each cell's majority class, :func:`pglsolver.cube.seeds.collapse_seeds`): an open ring at
#: its centre, and its legend entry.
SEED_MARK = {"marker": "o", "s": 34, "facecolors": "none", "edgecolors": MARK_COLOR,
             "linewidths": 1.2}  # fmt: skip
SEED_LABEL = "seeds disagree (majority class shown)"


def edges(c: np.ndarray) -> np.ndarray:
    """Cell edges of (possibly non-uniform) centres, clipped to the grid's range.

    Inner edges lie halfway between neighbours; the outer cells end at the first and last
    value (half cells), so an axis starts at the grid's first value (ω = 0 draws nothing
    below 0). A single value gets the cell ±5 % of its magnitude (±0.05 at 0).
    """
    c = np.asarray(c, dtype=float)
    if c.size == 1:
        h = 0.05 * max(abs(c[0]), 1.0)
        return np.array([c[0] - h, c[0] + h])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0]], mid, [c[-1]]])


def mark_cells(
    ax: plt.Axes,
    xe: np.ndarray,
    ye: np.ndarray,
    status: np.ndarray,
    confidence: np.ndarray,
    centres: tuple[np.ndarray, np.ndarray] | None = None,
) -> set[str]:
    """Fade the low-confidence cells, hatch the provisional / not converged ones, cross the
    failed ones (at ``centres`` = the points' (x, y), else mid-cell) and fill the
    not_applicable ones plain :data:`NOT_APPLICABLE_COLOR` of a (len(ye) − 1, len(xe) − 1)
    grid; returns the marks drawn (legend keys)."""
    marks: set[str] = set()
    conf = np.nan_to_num(np.asarray(confidence, float), nan=1.0)
    for (i, j), st in np.ndenumerate(np.asarray(status)):
        xy, w, h = (xe[j], ye[i]), xe[j + 1] - xe[j], ye[i + 1] - ye[i]
        if st == Status.NOT_APPLICABLE.flag:
            ax.add_patch(Rectangle(xy, w, h, fc=NOT_APPLICABLE_COLOR, ec="0.6", lw=0.3,
                                   zorder=1.5))  # fmt: skip
            marks.add(Status.NOT_APPLICABLE)
            continue
        if conf[i, j] < LOW_CONFIDENCE and st != Status.FAILED.flag:
            ax.add_patch(Rectangle(xy, w, h, fc=(1, 1, 1, FADE), ec="none", zorder=1.5))
            marks.add("low_confidence")
        for name, hatch in STATUS_HATCH.items():
            if st == Status(name).flag:
                ax.add_patch(Rectangle(xy, w, h, fill=False, hatch=hatch, ec=MARK_COLOR, lw=0,
                                       zorder=1.6))  # fmt: skip
                marks.add(name)
        if st == Status.PROVISIONAL.flag:
            a, z = STROKE_INSET, 1 - STROKE_INSET
            ax.plot([xy[0] + a * w, xy[0] + z * w], [xy[1] + a * h, xy[1] + z * h],
                    color=MARK_COLOR, lw=1.0, solid_capstyle="butt", zorder=1.6,
                    gid=Status.PROVISIONAL)  # fmt: skip
            marks.add(Status.PROVISIONAL)
        if st == Status.FAILED.flag:
            cx, cy = (xy[0] + w / 2, xy[1] + h / 2) if centres is None else \
                (centres[0][j], centres[1][i])  # fmt: skip
            ax.plot(cx, cy, "kx", ms=8, mew=1.5, zorder=3)
            marks.add(Status.FAILED)
    return marks


#: the band between the onset line and a grid's first value (drawn, not computed)
BELOW_GRID_COLOR = "0.6"
BELOW_GRID_LABEL = "below the grid: not computed"


def provisional_handle() -> plt.Line2D:
    """The legend entry of a provisional cell: its stroke (:data:`PROVISIONAL_STROKE`)."""
    return plt.Line2D([], [], ls="", marker=PROVISIONAL_STROKE, ms=9, mew=1.2, mec=MARK_COLOR,
                      label=STATUS_LABELS[Status.PROVISIONAL])  # fmt: skip


def mark_handles(marks: set[str]) -> list[Any]:
    """Legend entries of the marks of :func:`mark_cells` (in a fixed order)."""
    out: list[Any] = []
    if "low_confidence" in marks:  # a faded class colour, unlike the grey of "no start state"
        faded = tuple(c + FADE * (1 - c) for c in to_rgb(PATTERN_COLORS["stripes"]))
        out.append(Patch(fc=faded, ec="0.5",
                         label=f"faded colour: confidence < {LOW_CONFIDENCE:g}"))  # fmt: skip
    if Status.PROVISIONAL in marks:
        out.append(provisional_handle())
    for name, hatch in STATUS_HATCH.items():
        if name in marks:
            out.append(Patch(fc="w", ec=MARK_COLOR, hatch=hatch, label=STATUS_LABELS[name]))
    if Status.FAILED in marks:
        out.append(plt.Line2D([], [], color="k", marker="x", ls="", label="failed solve"))
    if Status.NOT_APPLICABLE in marks:
        out.append(Patch(fc=NOT_APPLICABLE_COLOR, ec="0.5", label=NOT_APPLICABLE_LABEL))
    if "below_grid" in marks:
        out.append(Patch(fc="w", ec=BELOW_GRID_COLOR, hatch="..", label=BELOW_GRID_LABEL))
    if "seed_dependent" in marks:
        out.append(plt.Line2D([], [], ls="", marker="o", ms=7, mfc="none", mec=MARK_COLOR,
                              mew=1.2, label=SEED_LABEL))  # fmt: skip
    return out


def legend_patterns(pattern: np.ndarray, status: np.ndarray) -> set[int]:
    """The pattern codes of the legend: those of the cells, less the ``not_run`` of
    not_applicable cells (they have their own entry, :func:`mark_handles`)."""
    shown = np.asarray(status) != Status.NOT_APPLICABLE.flag
    return set(np.unique(np.asarray(pattern)[shown]).tolist())


def status_names(status: np.ndarray) -> np.ndarray:
    """Status flag values as names."""
    names = {v: k for k, v in STATUS_FLAGS.items()}
    return np.vectorize(lambda v: names.get(int(v), "?"), otypes=[object])(status)


def panel_title(sel: Mapping[str, Any], ds: xr.Dataset) -> str:
    """``b = …`` (a cube with a b axis) and the other axes of a panel that vary in the cube."""
    parts = [f"b = {float(sel['b']):g}"] if "b" in sel else []
    for a in (a for a in figure_axes(ds) if a != "b"):
        if a in sel and len(axis_values(ds, a)) > 1:
            v = sel[a]
            parts.append(f"{a} = {v:g}" if isinstance(v, (float, np.floating)) else f"{a} = {v}")
    return ", ".join(parts)


def study_suffix(ds: xr.Dataset) -> str:
    """`` — <study>`` for a figure title, or nothing when the cube names no study."""
    return " — " + ds.attrs["study"] if "study" in ds.attrs else ""


def pattern_cmap() -> tuple[ListedColormap, BoundaryNorm]:
    """Colour map and norm that draw each pattern code in its PATTERN_COLORS colour."""
    codes = np.array(list(PATTERN_FLAGS.values()))
    cmap = ListedColormap([PATTERN_COLORS[n] for n in PATTERN_FLAGS])
    return cmap, BoundaryNorm(np.append(codes - 0.5, codes[-1] + 0.5), cmap.N)


def pattern_handles(present: set[int]) -> list[Patch]:
    """Legend patches of the pattern classes whose codes are in ``present``."""
    return [
        Patch(facecolor=c.color, edgecolor="0.5", label=c.legend)
        for c in PATTERN_CLASSES.values()
        if c.flag in present
    ]


def line_handle(k: int, label: str) -> plt.Line2D:
    """Legend entry of theory line ``k``."""
    return plt.Line2D([], [], color=LINE_COLORS[k], ls=LINE_STYLES[k], lw=1.4, label=label)


def line_number_bbox(color: str, round: bool = False) -> dict[str, Any]:
    """The circled box around a theory line's number (``round``: a rounded box, for a label
    shared by several lines)."""
    style = "round,pad=0.15" if round else "circle,pad=0.12"
    return {"boxstyle": style, "fc": "w", "ec": color, "lw": 0.6}


#: The PNG text keys of :func:`provenance` (tests/docs check committed pictures against them).
PROVENANCE_KEYS = ("Software", "numerics_version", "classifier_version", "study", "config_hash")


def config_hash(config: Mapping[str, Any] | None) -> str:
    """First 12 hex digits of the SHA-256 of a validated study config's settings that differ
    from the schema's defaults (:func:`~pglsolver.study.schema.non_default`, keys sorted; not
    ``results``, the folder they are written to), "none" for no config: the same config file
    gives the same hash on every machine, and a key added to the schema with a default does not
    change it."""
    import hashlib
    import json

    from pglsolver.study.schema import non_default

    if not config:
        return "none"
    # where the results go is not what they are: a study moved (``results:``) draws the same
    settings = {k: v for k, v in non_default(config).items() if k != "results"}
    text = json.dumps(settings, sort_keys=True, default=str, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def provenance(ds: xr.Dataset | None = None) -> dict[str, str]:
    """What a picture was made with, for its PNG metadata: the pglsolver version, the
    ``numerics_version`` of the data (the cube's; this package's without data), the
    classifier version, the study and the :func:`config_hash` of its config."""
    from pglsolver import NUMERICS_VERSION, __version__
    from pglsolver.analysis.settings import CLASSIFIER_VERSION

    attrs = ds.attrs if ds is not None else {}
    cfg = study_config_of(attrs)
    return {
        "Software": f"pglsolver {__version__}",
        "numerics_version": str(attrs.get("numerics_version", NUMERICS_VERSION)),
        "classifier_version": str(attrs.get("classifier_version", CLASSIFIER_VERSION)),
        "study": str(attrs.get("study", "none")),
        "config_hash": config_hash(cfg),
    }


def save(
    fig: plt.Figure,
    out: str | os.PathLike | Sequence[str | os.PathLike],
    dpi: int,
    meta: Mapping[str, str] | None = None,
) -> None:
    """Save ``fig`` to ``out`` (one path or several; format from each suffix) and close it; a
    PNG carries ``meta`` (:func:`provenance`) as text chunks. Each file is written atomically:
    a kill mid-write leaves the old picture."""
    from pglsolver.io import savefig_atomic

    for p in [out] if isinstance(out, (str, os.PathLike)) else out:
        png = str(p).lower().endswith(".png")
        savefig_atomic(fig, p, dpi=dpi, metadata=dict(meta) if meta and png else None)
    plt.close(fig)
