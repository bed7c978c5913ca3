"""The phase diagram of a result cube: classes on the (ω, γ) plane with the theory lines 1–7.

It takes the cube alone (plus, optionally, the theory lines per ``b``), so it can be redrawn
without any solve (``snakemake phase_diagram`` or ``pgl plot cube.nc``). The plane is
:func:`pglsolver.cube.shape.plane_axes`: (ω, γ), or e.g. (K, ε) in a study over model
parameters. Lines 1–7 are eq1's and drawn on the (ω, γ) plane of a pgle cube only; a density
cube gets the density theory's lines instead (:func:`density_lines`: K = 1 rolls | squares,
K = 9/5 squares subcritical, the onset ε = 0 or γ = γ_c), any other plane none. The study's
shape picks the drawing: a regular grid as cells (:func:`pglsolver.figures.style.edges`); a refined,
irregular study (or a point form, ``points.nc``) as the Voronoi cells of its points with a
marker on each point; a 1-D sweep or a drift study (one ω or one γ) as line plots with a class
band (:func:`pglsolver.figures.sweep.sweep_figure`). Every form fades low-confidence points,
hatches provisional / not converged ones, crosses failed ones and draws the points whose start
does not exist (``not_applicable``: an interface or flat start where s ≤ 1) as plain light-grey
cells with one legend entry (:func:`pglsolver.figures.style.mark_cells`). A cube with several
seeds is drawn as one cell per point of the other axes, in the class most of its seeds end in,
with a ring where they disagree (:func:`pglsolver.cube.seeds.collapse_seeds`; every seed's own
field is on the explorer page). One panel per b and
per value of every other axis that varies (``init: [noise, interface]``: two panels side by side,
each titled with its init).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.colors import to_rgba
from scipy.spatial import cKDTree

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.cube.read import point_form
from pglsolver.cube.seeds import collapse_seeds, has_seeds
from pglsolver.cube.shape import is_point_form, is_sweep, panels, plane_axes, select
from pglsolver.figures.style import (
    BELOW_GRID_COLOR,
    FADE,
    LINE_COLORS,
    LINE_NAMES,
    LINE_STYLES,
    LOW_CONFIDENCE,
    MARK_COLOR,
    NOT_APPLICABLE_COLOR,
    PATTERN_COLORS,
    PROVISIONAL_STROKE,
    SEED_MARK,
    STATUS_HATCH,
    edges,
    legend_patterns,
    line_handle,
    line_number_bbox,
    mark_cells,
    mark_handles,
    panel_title,
    pattern_cmap,
    pattern_handles,
    provenance,
    save,
    study_suffix,
)
from pglsolver.figures.sweep import sweep_figure
from pglsolver.io import STATUS_FLAGS, Status
from pglsolver.numerics.models import model_class
from pglsolver.study.points import ONSET_AXIS, axis_param
from pglsolver.study.schema import has_eq1_lines
from pglsolver.theory import density as density_theory
from pglsolver.theory.sampling import sampled_phase_lines

#: Number of ω samples of the theory lines when no theory files are given.
_THEORY_SAMPLES = 301
#: Smallest vertical distance between two line numbers, as a fraction of the γ window.
_NUMBER_GAP = 0.045
#: Pixels per side of the Voronoi raster of a point-form panel.
_RASTER = 400
_NOT_RUN = Status.NOT_RUN.flag
_FAILED = Status.FAILED.flag
_NOT_APPLICABLE = Status.NOT_APPLICABLE.flag
#: Axis labels of the plane (others: :func:`axis_label`).
AXIS_LABELS = {
    "omega": r"detuning $\omega$",
    "gamma": r"forcing amplitude $\gamma$",
    "epsilon": r"distance above onset $\varepsilon = \gamma/\gamma_c - 1$",
    "K": r"coupling $K = \zeta\rho_0/\beta$",
    "zeta": r"coupling $\zeta$",
    "beta": r"diffusion $\beta$",
    "rho0": r"mean thickness $\rho_0$",
    "eps": r"non-local amplitude $\epsilon$",
    "r0": r"non-local range $r_0$",
}
#: Style of the density theory's lines: onset, K = 1, K = 9/5, K = 3 (:func:`density_lines`).
DENSITY_LINE_STYLES: dict[float | str, dict[str, str]] = {
    "onset": {"color": "k", "ls": "-"},
    density_theory.K_SQUARES: {"color": "#1f3a93", "ls": "--"},
    density_theory.K_SUBCRITICAL_SQUARES: {"color": "#d62728", "ls": "-."},
    density_theory.K_SUBCRITICAL_ROLLS: {"color": "#8c564b", "ls": ":"},
}


def axis_label(axis: str, model: str | None) -> str:
    """The label of a plane's axis: :data:`AXIS_LABELS`, else the long name of its
    declaration (:func:`~pglsolver.study.axes.axis_param`: a new model's axes)."""
    return AXIS_LABELS.get(axis) or axis_param(axis, model).long_name


def _theory_lines(b_values: Sequence[float], omega: np.ndarray) -> dict[float, xr.Dataset]:
    """Lines 1–7 from pglsolver.theory (used when no theory files are given)."""
    return {float(b): sampled_phase_lines(omega, float(b)) for b in b_values}


def phase_diagram(
    ds: xr.Dataset,
    out: str | os.PathLike | Sequence[str | os.PathLike],
    *,
    theory: Mapping[float, xr.Dataset] | None = None,
    dpi: int = 150,
) -> plt.Figure:
    """Classes of a cube (or point form) on its plane, theory lines over them.

    The plane is :func:`~pglsolver.cube.shape.plane_axes` ((ω, γ); (K, ε) in a density
    study). On the (ω, γ) plane of a pgle cube the lines are 1–7: ``theory`` maps b to a Dataset
    with ``gamma(line, omega)`` (see :func:`pglsolver.theory.phase_lines`), None computes it. A
    density cube (attribute ``model``) gets :func:`density_lines` and never lines 1–7 (``theory``
    is not used). Failed solves are crossed, points with confidence < LOW_CONFIDENCE faded,
    provisional ones hatched, not_applicable ones plain light grey. A pgle cube with one ω or
    one γ goes to :func:`pglsolver.figures.sweep.sweep_figure`. Saved to every path in ``out``
    (the format from the suffix).
    """
    model = ds.attrs.get("model")
    meta = provenance(ds)
    x, y = plane_axes(ds)
    eq1 = has_eq1_lines(model) and (x, y) == ("omega", "gamma")
    if eq1 and is_sweep(ds):
        return sweep_figure(ds, out, theory=theory, dpi=dpi)
    points = is_point_form(ds)
    if points and "point" not in ds.dims:
        ds = point_form(ds, solved_only=True)
    seeds = "" if points or not has_seeds(ds) else f", majority of {ds.sizes['seed']} seeds"
    if seeds:
        ds = collapse_seeds(ds)
    sels = panels(ds)
    xv, yv = ds[x].values.astype(float), ds[y].values.astype(float)
    xlim, ylim = (xv.min(), xv.max()), (yv.min(), yv.max())
    if xlim[0] == xlim[1]:  # one value: its cell (pglsolver.figures.style.edges)
        xlim = tuple(edges(xv[:1]))
    if ylim[0] == ylim[1]:
        ylim = tuple(edges(yv[:1]))
    cls = model_class(model)
    own_lines = _OWN_THEORY_LINES.get(cls.own_theory) if cls is not None else None
    if y == ONSET_AXIS and ylim[0] > 0:  # show the onset ε = 0 below the grid
        ylim = (-0.08 * ylim[1], ylim[1])
    if not eq1:
        theory = None
    elif theory is None:
        dense = np.linspace(*xlim, _THEORY_SAMPLES)
        theory = _theory_lines(sorted({float(s["b"]) for s in sels}), dense)
    ncol = min(len(sels), 3)
    nrow = -(-len(sels) // ncol)
    fig, axs = plt.subplots(
        nrow, ncol, figsize=(5.2 * ncol + 2.2, 4.6 * nrow), squeeze=False, constrained_layout=True
    )
    present: set[int] = set()
    marks: set[str] = set()
    drawn: dict[str, plt.Line2D] = {}
    for ax, sel in zip(axs.flat, sels, strict=False):
        sub = select(ds, sel)
        draw = _draw_points if points else _draw_cells
        p, m = draw(ax, sub, xlim, ylim, (x, y))
        present |= p
        marks |= m
        t = theory.get(float(sel["b"])) if theory else None
        if t is not None:
            _draw_lines(ax, t, xlim, ylim)
        if own_lines is not None:
            drawn.update(own_lines(ax, ds, sel, (x, y), xlim))
        if y == ONSET_AXIS and ylim[0] < yv.min():  # between the onset and the first ε
            ax.axhspan(ylim[0], yv.min(), fc="none", ec=BELOW_GRID_COLOR, hatch="..", lw=0)
            marks.add("below_grid")
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_xlabel(axis_label(x, model))
        ax.set_ylabel(axis_label(y, model))
        ax.set_title(panel_title(sel, ds))
    for ax in list(axs.flat)[len(sels) :]:
        ax.set_visible(False)
    handles = pattern_handles(present) + mark_handles(marks)
    if points:
        handles.append(plt.Line2D([], [], color=MARK_COLOR, marker="o", ls="", mfc="w",
                                  label="point (open: not ok)"))  # fmt: skip
    if theory:
        handles += [line_handle(k, f"{k}: {LINE_NAMES[k]}") for k in range(1, 8)]
    handles += [plt.Line2D([], [], lw=1.4, label=k, color=ln.get_color(), ls=ln.get_linestyle())
                for k, ln in drawn.items()]  # fmt: skip
    fig.legend(
        handles=handles, loc="outside right center", title="class / theory", fontsize="small"
    )
    kind = " (refined: Voronoi cells of the points)" if points else ""
    fig.suptitle(f"Phase diagram{kind}{seeds}{study_suffix(ds)}")
    save(fig, out, dpi, meta)
    return fig


def _model_value(ds: xr.Dataset, sel: Mapping[str, object], name: str) -> float | None:
    """A model parameter at a panel: its axis value there, else the cube's attribute."""
    if name in sel:
        return float(sel[name])  # type: ignore[arg-type]
    v = ds.attrs.get(name)
    return None if v is None else float(v)


def density_lines(
    ax: plt.Axes, ds: xr.Dataset, sel: Mapping[str, object], plane: tuple[str, str], xlim: tuple
) -> dict[str, plt.Line2D]:
    """The density theory's lines on one panel (:mod:`pglsolver.theory.density`, eq0a/eq0b).

    On a K (or ζ: K = ζρ0/β) axis the lines K = 1 (rolls | squares), K = 9/5 (squares
    subcritical) and K = 3 (rolls subcritical) where they fall in ``xlim``; on an ε axis the
    onset ε = 0, on a γ axis γ = γ_c(ω, b, ρ0) (a curve over an ω axis). Returns label -> line
    (each artist's label is its legend label: ``K = 1: rolls | squares``, ``onset ...``).
    """
    x, y = plane
    rho0, beta = _model_value(ds, sel, "rho0"), _model_value(ds, sel, "beta")
    out: dict[str, plt.Line2D] = {}
    to_x = {"K": 1.0}
    if rho0 and beta:
        to_x["zeta"] = beta / rho0  # zeta of K = 1
    if x in to_x:
        for K, label in density_theory.K_LINES.items():
            xv = K * to_x[x]
            if xlim[0] <= xv <= xlim[1]:
                out[label] = ax.axvline(xv, lw=1.4, zorder=4, label=label,
                                        **DENSITY_LINE_STYLES[K])  # fmt: skip
    label = "onset " + ("ε = 0 (γ = γ_c)" if y == ONSET_AXIS else "γ = γ_c(ω, b, ρ0)")
    style = DENSITY_LINE_STYLES["onset"]
    if y == ONSET_AXIS:
        out[label] = ax.axhline(0.0, lw=1.4, zorder=4, label=label, **style)
    elif y == "gamma" and rho0 is not None:
        b = float(sel["b"])  # type: ignore[arg-type]
        if x == "omega":
            om = np.linspace(*xlim, _THEORY_SAMPLES)
            (out[label],) = ax.plot(om, density_theory.onset_gamma(om, b, rho0), lw=1.4,
                                    zorder=4, label=label, **style)  # fmt: skip
        else:
            om = _model_value(ds, sel, "omega")
            if om is None:
                om = float(np.asarray(ds["omega"].values).ravel()[0])
            gc = float(density_theory.onset_gamma(om, b, rho0))
            out[label] = ax.axhline(gc, lw=1.4, zorder=4, label=label, **style)
    return out


#: A model's own theory (:attr:`~pglsolver.numerics.models.base.Model.own_theory`, a module of
#: :mod:`pglsolver.theory`) -> what draws its lines on a panel.
_OWN_THEORY_LINES = {"density": density_lines}


def _draw_cells(
    ax: plt.Axes, sub: xr.Dataset, xlim: tuple, ylim: tuple, plane: tuple[str, str]
) -> tuple[set[int], set[str]]:
    """A regular grid: one cell per point, centred on it, clipped to the grid's range."""
    x, y = plane
    om, ga = sub[x].values.astype(float), sub[y].values.astype(float)
    oe, ge = edges(om), edges(ga)
    pat = sub["pattern"].transpose(y, x).values.astype(int)
    cmap, norm = pattern_cmap()
    ax.pcolormesh(oe, ge, pat, cmap=cmap, norm=norm, edgecolors="0.6", linewidth=0.3)
    status = sub["status"].transpose(y, x).values
    conf = _confidence(sub, (y, x))
    marks = mark_cells(ax, oe, ge, status, conf, (om, ga))
    if "seed_dependent" in sub:  # a collapsed cube: ring the cells whose seeds disagree
        i, j = np.nonzero(sub["seed_dependent"].transpose(y, x).values == 1)
        if i.size:
            ax.scatter(om[j], ga[i], zorder=3, gid="seed_dependent", **SEED_MARK)
            marks.add("seed_dependent")
    return legend_patterns(pat, status), marks


def _confidence(sub: xr.Dataset, dims: tuple[str, ...]) -> np.ndarray:
    if "confidence" not in sub:
        return np.ones([sub.sizes[d] for d in dims])
    return sub["confidence"].transpose(*dims).values.astype(float)


def _draw_points(
    ax: plt.Axes, sub: xr.Dataset, xlim: tuple, ylim: tuple, plane: tuple[str, str]
) -> tuple[set[int], set[str]]:
    """Irregular points: the Voronoi cell of each classified point (nearest point in the
    plane, scaled by the plot's ranges), faded / hatched like grid cells, a marker on every
    point."""
    x, y = plane
    st = sub["status"].values.astype(int)
    keep = st != _NOT_RUN
    om, ga = sub[x].values[keep].astype(float), sub[y].values[keep].astype(float)
    pat, st = sub["pattern"].values[keep].astype(int), st[keep]
    conf = np.nan_to_num(sub["confidence"].values[keep].astype(float), nan=1.0) \
        if "confidence" in sub else np.ones(om.size)  # fmt: skip
    na = st == _NOT_APPLICABLE  # plain light-grey cells, no marker
    classed = (st != _FAILED) & ~na
    marks: set[str] = {Status.FAILED} if (~classed & ~na).any() else set()
    marks |= {Status.NOT_APPLICABLE} if na.any() else set()
    scale = np.array([max(xlim[1] - xlim[0], 1e-12), max(ylim[1] - ylim[0], 1e-12)])
    cells = classed | na
    if cells.any():
        x = np.linspace(*xlim, _RASTER)
        y = np.linspace(*ylim, _RASTER)
        X, Y = np.meshgrid(x, y)
        pts = np.column_stack([om[cells], ga[cells]]) / scale
        _, idx = cKDTree(pts).query(np.column_stack([X.ravel(), Y.ravel()]) / scale)
        idx = idx.reshape(X.shape)
        colors = {c: to_rgba(PATTERN_COLORS[n]) for n, c in PATTERN_FLAGS.items()}
        rgba = np.array([colors[c] for c in pat[cells]])
        faded = (conf[cells] < LOW_CONFIDENCE) & ~na[cells]
        rgba[faded, :3] = (1 - FADE) * rgba[faded, :3] + FADE
        rgba[na[cells]] = to_rgba(NOT_APPLICABLE_COLOR)
        ax.imshow(rgba[idx], origin="lower", extent=(*xlim, *ylim), aspect="auto",
                  interpolation="nearest")  # fmt: skip
        marks |= {"low_confidence"} if faded.any() else set()
        for name, hatch in STATUS_HATCH.items():
            mask = (st[cells] == STATUS_FLAGS[name])[idx]
            if mask.any():
                ax.contourf(X, Y, mask.astype(float), levels=[0.5, 1.5], colors="none",
                            hatches=[hatch])  # fmt: skip
                marks.add(name)
    ok = classed & (st == Status.OK.flag)
    ax.scatter(om[ok], ga[ok], s=12, c=MARK_COLOR, zorder=3)
    prov = classed & (st == Status.PROVISIONAL.flag)  # its stroke, not a hatch (style.py)
    ax.scatter(om[prov], ga[prov], s=60, marker=PROVISIONAL_STROKE, c=MARK_COLOR,
               linewidths=1.2, zorder=3, gid=Status.PROVISIONAL)  # fmt: skip
    marks |= {Status.PROVISIONAL} if prov.any() else set()
    other = classed & ~ok & ~prov
    ax.scatter(om[other], ga[other], s=16, facecolors="w", edgecolors=MARK_COLOR, zorder=3)
    failed = ~classed & ~na
    ax.plot(om[failed], ga[failed], "kx", ms=8, mew=1.5, zorder=3)
    return set(pat[classed].tolist()), marks


def _number_slots(
    anchors: list[list], ylim: tuple
) -> list[tuple[float, float, float, tuple[int, ...]]]:
    """Where the lines' numbers go, right of the window: ``anchors`` are [γ, ω, k] where each
    line leaves it. Lines ending closer than a third of a label apart share one label ("2=4=5":
    at the figure's size they are one line); labels are then pushed apart by at least
    :data:`_NUMBER_GAP` of the γ range (and down from the top), each joined to its line's end
    by a leader.
    Returns (label γ, line γ, line ω, numbers)."""
    gap = _NUMBER_GAP * (ylim[1] - ylim[0])
    groups: list[list] = []
    for y, x, k in sorted(anchors):
        if groups and y - groups[-1][0][0] < gap / 3 and abs(x - groups[-1][0][1]) < 1e-9:
            groups[-1].append([y, x, k])
        else:
            groups.append([[y, x, k]])
    slots = []
    prev = -np.inf
    for grp in groups:
        y_line = float(np.mean([a[0] for a in grp]))
        y_text = max(y_line, prev + gap)
        prev = y_text
        slots.append([y_text, y_line, grp[0][1], tuple(sorted(a[2] for a in grp))])
    top = ylim[1]  # pushed past the top: move the highest labels down, keeping the gaps
    for slot in reversed(slots):
        slot[0] = min(slot[0], top)
        top = slot[0] - gap
    return [tuple(slot) for slot in slots]


def _number_at_top(ax: plt.Axes, k: int, om: np.ndarray, g: np.ndarray, top: float) -> None:
    """Line ``k``'s number just above the window where it leaves through the top (between the
    samples ``om``, ``g``), without a leader: one right of the window ran along the top frame
    and read as the line bending flat."""
    x = float(np.interp(top, g, om))
    c = LINE_COLORS.get(k, "k")
    ax.annotate(str(k), (x, top), xytext=(0, 3), textcoords="offset points", ha="center",
                va="bottom", fontsize=8, fontweight="bold", color=c, annotation_clip=False,
                bbox=line_number_bbox(c, round=False))  # fmt: skip


def _draw_lines(ax: plt.Axes, t: xr.Dataset, xlim: tuple, ylim: tuple) -> None:
    """Theory lines, each numbered right of the window with a leader to where it leaves it
    (coincident lines share a number, numbers kept apart)."""
    omega = t["omega"].values
    anchors = []
    for k in t["line"].values:
        k = int(k)
        g = t["gamma"].sel(line=k).values
        ax.plot(omega, g, color=LINE_COLORS.get(k, "k"), ls=LINE_STYLES.get(k, "-"), lw=1.4,
                label=f"eq1: line {k}")  # fmt: skip
        inside = np.isfinite(g) & (g >= ylim[0]) & (g <= ylim[1])
        inside &= (omega >= xlim[0]) & (omega <= xlim[1])
        if inside.any():
            i = np.flatnonzero(inside)[-1]
            if i + 1 < g.size and np.isfinite(g[i + 1]) and g[i + 1] > ylim[1]:
                _number_at_top(ax, k, omega[i : i + 2], g[i : i + 2], ylim[1])
                continue
            anchors.append([float(g[i]), float(omega[i]), k])
    for y_text, y_line, x, ks in _number_slots(anchors, ylim):
        c = LINE_COLORS.get(ks[0], "k") if len(ks) == 1 else "k"
        ax.annotate(
            "=".join(str(k) for k in ks),
            (x, min(y_line, ylim[1])),
            xytext=(xlim[1] + 0.015 * (xlim[1] - xlim[0]), y_text),
            textcoords="data",
            fontsize=8,
            fontweight="bold",
            va="center",
            color=c,
            annotation_clip=False,
            bbox=line_number_bbox(c, round=len(ks) > 1),
            arrowprops={"arrowstyle": "-", "color": c, "lw": 0.6, "shrinkA": 0, "shrinkB": 0},
        )
