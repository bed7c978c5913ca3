"""The phase atlas of a study over (ω, γ, b): how the class boundaries move with b.

Draws :func:`boundary_shift_figure` (one panel per boundary family of :data:`FAMILIES`: the
numerical boundary of every b as an error bar from ``gamma_lo`` to ``gamma_hi`` at its ω, the
family's theory lines at that b in the same colour) and :func:`collapse_figure` (one panel per
b: every solved point at the theory variables (ω b, s) of :func:`theory_coordinates`, coloured
by class, with s = s_c and s = 1). :func:`boundary_families` reduces a boundary table
(:func:`pglsolver.cube.boundaries.boundary_table`) to the families' first boundaries;
:func:`collapse_overlap` says in one number per pair of b whether the classes collapse in (ω b, s).
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.analysis.patterns import CLASS_FAMILIES, class_names, pattern_classes
from pglsolver.cube.boundaries import BOUNDARY_COLUMNS, lines_at
from pglsolver.figures.style import (
    LINE_COLORS,
    LINE_NAMES,
    LINE_STYLES,
    line_handle,
    pattern_handles,
    provenance,
    save,
    study_suffix,
)
from pglsolver.status import SOLVED_STATUSES, Status
from pglsolver.theory._common import s_of
from pglsolver.theory.linear import s_c

__all__ = [
    "FAMILIES",
    "BoundaryFamily",
    "boundary_families",
    "boundary_shift_figure",
    "collapse_figure",
    "collapse_overlap",
    "plain_coordinates",
    "theory_coordinates",
]

_ALL = frozenset(CLASS_FAMILIES)
_PATTERN = _ALL - {"zero", "flat_states"}  # a pattern: neither psi = 0 nor the flat states
_Edge = tuple[frozenset[str], frozenset[str]]


@dataclass(frozen=True)
class BoundaryFamily:
    """A kind of class boundary: the theory lines 1–7 it is compared with (the first is
    ``gamma_theory`` of :func:`boundary_families`) and, per edge ("enter"; "leave" for a range
    of classes), the class families (:data:`~pglsolver.analysis.patterns.CLASS_FAMILIES`) below
    and above it. A class is in the family its declaration names."""

    lines: tuple[int, ...]
    edges: Mapping[str, _Edge]

    def classes(self) -> dict[str, _Edge]:
        """Edge -> (registered classes below, above)."""
        return {e: (_names(lo), _names(hi)) for e, (lo, hi) in self.edges.items()}

    def title(self) -> str:
        """The family in words: classes below → above ("pattern": all but ψ = 0 and the
        flat states), or the classes that enter and leave."""
        lo, hi = self.edges["enter"]
        if "leave" in self.edges:
            return "/".join(n.replace("_", "-") for n in class_names(*sorted(hi))) + (
                " enter / leave")  # fmt: skip
        return f"{_words(lo)} → {_words(hi)}"


def _names(families: frozenset[str]) -> frozenset[str]:
    return frozenset(class_names(*sorted(families)))


def _words(families: frozenset[str]) -> str:
    if families in (_ALL - {"zero"}, _PATTERN):
        return "pattern"
    return "/".join(class_names(*sorted(families)))


def _one(family: str) -> frozenset[str]:
    return frozenset({family})


#: The boundary families of the atlas, by name.
FAMILIES: dict[str, BoundaryFamily] = {
    "onset": BoundaryFamily((1,), {"enter": (_one("zero"), _ALL - {"zero"})}),
    "stripes_to_labyrinth": BoundaryFamily((3, 6),
                                           {"enter": (_one("ordered"), _one("disordered"))}),
    "to_flat": BoundaryFamily((7,), {"enter": (_PATTERN, _one("flat_states"))}),
    "super_oscillons": BoundaryFamily((7,), {"enter": (_ALL - {"localised"}, _one("localised")),
                                             "leave": (_one("localised"), _ALL - {"localised"})}),
}  # fmt: skip
_EDGE_MARKERS = {"enter": "o", "leave": "v"}
_SOLVED = [Status(s).flag for s in SOLVED_STATUSES]


_Theory = Mapping[float, xr.Dataset]


def _theory_gamma(theory: _Theory | None, b: float, fam: str, om: float) -> float:
    """γ of the family's first line at (ω, b); NaN without that b or line."""
    t = (theory or {}).get(float(b))
    return np.nan if t is None else lines_at(t, float(om)).get(FAMILIES[fam].lines[0], np.nan)


def boundary_families(
    table: pd.DataFrame, theory: Mapping[float, xr.Dataset] | None = None
) -> pd.DataFrame:
    """The first boundary (lowest ``gamma_lo``) of each family of :data:`FAMILIES` per (b, ω)
    and per every other axis of the table (init, seed, sweep, …).

    ``table`` is a :func:`~pglsolver.cube.boundaries.boundary_table`. A row may belong to two
    families (super_oscillons → flat: ``to_flat`` and the ``leave`` edge of
    ``super_oscillons``). ``edge`` is "enter" (class_hi starts), for super_oscillons also
    "leave" (class_lo ends: the range's upper edge). ``gamma_theory`` is the family's first
    line at (ω, b) from ``theory`` (b -> ``gamma(line, omega)`` of
    :func:`pglsolver.theory.phase_lines`), NaN where absent; ``offset = gamma_mid −
    gamma_theory`` (units 1).
    """
    keys = [c for c in table.columns if c not in BOUNDARY_COLUMNS]
    parts = [
        table.loc[table["class_lo"].isin(lo) & table["class_hi"].isin(hi),
                  [*keys, "omega", "gamma_lo", "gamma_hi"]].assign(family=fam, edge=edge)
        for fam, f in FAMILIES.items() for edge, (lo, hi) in f.classes().items()
    ]  # fmt: skip
    df = pd.concat(parts, ignore_index=True).sort_values("gamma_lo", kind="stable")
    df = df.groupby([*keys, "omega", "family", "edge"], sort=False, dropna=False).head(1)
    if "b" not in df:  # b does not vary: the theory's one b, if it has one
        df.insert(0, "b", float(next(iter(theory))) if theory and len(theory) == 1 else np.nan)
    df["gamma_mid"] = 0.5 * (df["gamma_lo"] + df["gamma_hi"])
    df["gamma_theory"] = [
        _theory_gamma(theory, b, f, om)
        for b, f, om in zip(df["b"], df["family"], df["omega"], strict=True)
    ]
    df["offset"] = df["gamma_mid"] - df["gamma_theory"]
    order = {f: i for i, f in enumerate(FAMILIES)}
    by = ["b", *(k for k in keys if k != "b"), "omega", "family", "edge"]
    df = df.sort_values(by, key=lambda c: c.map(order) if c.name == "family" else c)
    cols = [*by, "gamma_lo", "gamma_hi", "gamma_mid", "gamma_theory", "offset"]
    return df[cols].reset_index(drop=True)


def _b_colors(bs: np.ndarray) -> dict[float, tuple]:
    """One distinct colour per b, in the order of b: tab10's (tab20's beyond ten values). A
    sequential map over log b gave b = 3-8 four near-identical greens."""
    values = sorted({float(b) for b in bs})
    cmap = plt.get_cmap("tab10" if len(values) <= 10 else "tab20")
    return {b: cmap(i % cmap.N) for i, b in enumerate(values)}


def boundary_shift_figure(
    table: pd.DataFrame,
    theory: Mapping[float, xr.Dataset],
    out: str | os.PathLike,
    init: str = "noise",
    *,
    dpi: int = 150,
) -> Path:
    """One panel per family of :data:`FAMILIES` on the (ω, γ) plane: per b, the family's first
    boundaries (:func:`boundary_families`) of start ``init`` (where the table has several) as
    error bars gamma_lo–gamma_hi with a marker at the midpoint (○ enter, ▽ leave), and its
    lines from ``theory[b]`` in the same colour (first solid, second dashed). Saved atomically
    to ``out``; returns its path."""
    fam = boundary_families(table, theory)
    starts = sorted(set(fam["init"])) if "init" in fam else []
    if len(starts) > 1:
        if init not in starts:
            raise ValueError(f"init={init!r}: not in the boundary table ({starts})")
        fam = fam[fam["init"] == init]
    bs = np.unique(fam["b"].to_numpy(float))
    colors = _b_colors(bs) if bs.size else {}
    fig, axs = plt.subplots(2, 2, figsize=(11.5, 8.4), sharex=True, sharey=True,
                            constrained_layout=True)  # fmt: skip
    for ax, (name, family) in zip(axs.flat, FAMILIES.items(), strict=True):
        lines = family.lines
        for b, c in colors.items():
            t = theory.get(b)
            for k, ls in zip(lines, ("-", "--"), strict=False):
                if t is not None and k in t["line"].values:
                    g = t["gamma"].sel(line=k)
                    ax.plot(g["omega"].values, g.values, color=c, ls=ls, lw=1.1)
            for edge, rows in fam[(fam["family"] == name) & (fam["b"] == b)].groupby("edge"):
                lo, mid, hi = (rows[f"gamma_{v}"].to_numpy(float) for v in ("lo", "mid", "hi"))
                tag = "" if edge == "enter" else f" ({edge})"
                ax.errorbar(rows["omega"], mid, yerr=[mid - lo, hi - mid], fmt=_EDGE_MARKERS[edge],
                            color=c, ms=4, capsize=2, lw=1, label=f"b = {b:g}{tag}")  # fmt: skip
        nums = ", ".join(str(k) for k in lines)
        ax.set_title(f"{family.title()} vs line{'s' * (len(lines) > 1)} {nums}", fontsize=10)
    for ax in axs[1]:
        ax.set_xlabel(r"detuning $\omega$")
    for ax in axs[:, 0]:
        ax.set_ylabel(r"forcing amplitude $\gamma$")
    handles = [plt.Line2D([], [], color=c, marker="o", label=f"b = {b:g}")
               for b, c in colors.items()]  # fmt: skip
    handles += [plt.Line2D([], [], color="0.3", ls=ls, label=f"{w} theory line")
                for ls, w in (("-", "first"), ("--", "second"))]  # fmt: skip
    handles.append(plt.Line2D([], [], color="0.3", marker="v", ls="", label="leave (super-osc.)"))
    fig.legend(handles=handles, loc="outside right center", fontsize="small")
    title = "Class boundaries against the theory lines, by dispersion ratio b"
    fig.suptitle(title + (f", init = {init}" if len(starts) > 1 else ""))
    save(fig, out, dpi, provenance())
    return Path(out)


def theory_coordinates(omega, gamma, b) -> tuple[np.ndarray, np.ndarray]:
    """The theory's variables (x, y) = (ω b, s) of points (ω, γ, b), broadcast (units 1).

    s = √(γ² − ω²) (eq2a) where γ ≥ |ω|, signed s = −√(ω² − γ²) below (no flat states there, so
    those points lie below 0); ω b is what line 1 (cond1: pattern onset at finite k where
    ω b > 1) and s_c (sc) depend on besides b.
    """
    omega, gamma, b = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (omega, gamma, b)))
    s = s_of(omega, gamma)  # NaN below γ = |ω|: there −√(ω² − γ²)
    return omega * b, np.where(np.isnan(s), -s_of(gamma, omega), s)


def _solved_points(cube: xr.Dataset, init: str) -> pd.DataFrame:
    """The solved points (:attr:`~pglsolver.status.Status.solved`) of start ``init`` of a cube
    or point form: columns b, omega, gamma, pattern, x = ω b, s."""
    df = cube[["pattern", "status"]].to_dataframe().reset_index()
    if "init" in df:
        if not (df["init"] == init).any():
            raise ValueError(f"init={init!r}: not in the cube ({sorted(set(df['init']))})")
        df = df[df["init"] == init]
    df = df[df["status"].isin(_SOLVED)]
    x, s = theory_coordinates(df["omega"], df["gamma"], df["b"])
    return df[["b", "omega", "gamma", "pattern"]].assign(x=x, s=s).reset_index(drop=True)


#: What the points below s = 0 of :func:`collapse_figure` are (its second title line).
NEGATIVE_S = ("s < 0: γ < |ω|, no flat states (eq2a), drawn at s = −√(ω² − γ²); "
              "0 ≤ s < 1: none either (they need s > 1, line 2)")


def collapse_figure(
    cube: xr.Dataset, out: str | os.PathLike, init: str = "noise", *, dpi: int = 150
) -> Path:
    """One panel per b (shared axes): every solved point of start ``init`` at (ω b, s) of
    :func:`theory_coordinates`, coloured by class, with line 3 s = s_c(ω, b) (sc) over the
    cube's ω range and line 2 s = 1 (eq2a). Saved atomically to ``out``; returns its path."""
    pts = _solved_points(cube, init)
    colors = {c.flag: c.color for c in pattern_classes()}
    bs = np.unique(np.asarray(cube["b"].values, dtype=float))
    om = np.linspace(float(cube["omega"].min()), float(cube["omega"].max()), 201)
    ncol = min(bs.size, 5)
    nrow = -(-bs.size // ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(3.4 * ncol + 2.0, 3.2 * nrow), squeeze=False,
                            sharex=True, sharey=True, constrained_layout=True)  # fmt: skip
    for ax, b in zip(axs.flat, bs, strict=False):
        p = pts[pts["b"] == b]
        ax.scatter(p["x"], p["s"], s=14, c=[colors[int(v)] for v in p["pattern"]],
                   edgecolors="0.4", linewidths=0.3, zorder=3)  # fmt: skip
        ax.plot(om * b, s_c(om, b), color=LINE_COLORS[3], ls=LINE_STYLES[3], lw=1.4)
        ax.axhline(1.0, color=LINE_COLORS[2], ls=LINE_STYLES[2], lw=1.4)
        ax.axvline(1.0, color="0.6", ls=":", lw=0.8)  # ω b = 1: line 1 leaves s = 1 (cond1)
        ax.set_title(f"b = {b:g}")
        ax.set_xlabel(r"$\omega b$")
        ax.tick_params(labelbottom=True)  # every panel its own ω b (sharex hid the top rows')
        ax.axhline(0.0, color="0.75", lw=0.6)
    for ax in axs[:, 0]:
        ax.set_ylabel(r"$s = \pm\sqrt{|\gamma^2 - \omega^2|}$")
    for ax in list(axs.flat)[bs.size :]:
        ax.set_visible(False)
    handles = pattern_handles(set(pts["pattern"].astype(int).tolist()))
    handles += [line_handle(k, f"{k}: {LINE_NAMES[k]}") for k in (2, 3)]
    fig.legend(handles=handles, loc="outside right center", title="class / theory",
               fontsize="small")  # fmt: skip
    fig.suptitle(f"Classes in the theory's variables (ω b, s), init = {init}{study_suffix(cube)}"
                 f"\n{NEGATIVE_S}", fontsize=11)  # fmt: skip
    save(fig, out, dpi, provenance(cube))
    return Path(out)


def _bin(v: pd.Series, n: int) -> np.ndarray:
    """Index 0..n−1 of ``v`` in n equal bins over its range."""
    e = np.linspace(float(v.min()), float(v.max()), n + 1) if len(v) else np.linspace(0, 1, n + 1)
    return np.clip(np.searchsorted(e, v.to_numpy(float), side="right") - 1, 0, n - 1)


def plain_coordinates(omega, gamma, b) -> tuple[np.ndarray, np.ndarray]:
    """The diagram's own variables (ω, γ), broadcast: :func:`collapse_overlap`'s baseline."""
    omega, gamma, _ = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (omega, gamma, b)))
    return omega, gamma


def collapse_overlap(
    cube: xr.Dataset,
    init: str = "noise",
    bins: tuple[int, int] = (12, 12),
    coordinates: Callable[..., tuple[np.ndarray, np.ndarray]] = theory_coordinates,
) -> pd.DataFrame:
    """Whether the classes collapse in (ω b, s): per pair of b, the share of (ω b, s) bins
    holding solved points of both whose majority classes agree.

    ``bins`` equal bins span the range of all solved points of start ``init`` in ω b and in s
    (``coordinates``: :func:`theory_coordinates`; :func:`plain_coordinates` gives the same
    measure in (ω, γ), the baseline a collapse must beat); a tie for the majority goes to the
    lower class code. Columns b1, b2, shared_bins, agree (NaN where no bin is shared); 1.0: a
    collapse.
    """
    pts = _solved_points(cube, init)
    x, y = coordinates(pts["omega"], pts["gamma"], pts["b"])
    pts = pts.assign(x=x, s=y)
    pts = pts.assign(ix=_bin(pts["x"], bins[0]), iy=_bin(pts["s"], bins[1]))
    n = pts.groupby(["b", "ix", "iy", "pattern"]).size().reset_index(name="n")
    n = n.sort_values(["n", "pattern"], ascending=[False, True], kind="stable")
    major = n.drop_duplicates(["b", "ix", "iy"])
    maj = {float(b): g.set_index(["ix", "iy"])["pattern"] for b, g in major.groupby("b")}
    rows = []
    bs = np.unique(np.asarray(cube["b"].values, dtype=float))
    for b1, b2 in itertools.combinations(bs.tolist(), 2):
        shared = maj[b1].index.intersection(maj[b2].index) if b1 in maj and b2 in maj else []
        agree = float((maj[b1][shared] == maj[b2][shared]).mean()) if len(shared) else np.nan
        rows.append({"b1": b1, "b2": b2, "shared_bins": len(shared), "agree": agree})
    return pd.DataFrame(rows, columns=["b1", "b2", "shared_bins", "agree"])
