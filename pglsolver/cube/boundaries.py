"""The boundary table: every numerical class boundary along γ against the nearest theory line.

On every line of constant ω (and b, q, Φ, init, seed, and sweep in a hysteresis cube) the
solved points are walked upward in γ (:func:`pglsolver.cube.refine.boundary_edges`: consecutive
solved points, no edge across a failed or a not_applicable one: a point whose start does not
exist, s ≤ 1, is no class and bounds none). At each change of class the table gives the γ of
the last point of one class (``gamma_lo``) and of the first point of the next (``gamma_hi``),
the class pair, and the theory line k = 1–7 of Fig. phase (:func:`pglsolver.theory.phase_lines`)
whose γ_k(ω, b) lies nearest the midpoint of the two, with γ_k, the distance
``γ_k − (gamma_lo + gamma_hi)/2`` and whether γ_k lies inside [gamma_lo, gamma_hi].
With several seeds the table is that of the cube's cells, each its seeds' majority class
(:func:`pglsolver.cube.seeds.collapse_seeds`), and a cell whose seeds disagree bounds nothing:
its class is chance, not the phase.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.analysis.patterns import pattern_name
from pglsolver.cube.refine import boundary_edges
from pglsolver.cube.seeds import collapse_seeds, has_seeds
from pglsolver.io import write_text_atomic
from pglsolver.study.points import AXES, SWEEP
from pglsolver.theory.sampling import sampled_phase_lines

__all__ = [
    "BOUNDARY_COLUMNS",
    "boundary_table",
    "lines_at",
    "markdown_table",
    "read_theory_files",
    "write_boundaries",
    "write_boundary_files",
]

#: Columns of the table after the axes that vary in the cube.
BOUNDARY_COLUMNS = (
    "omega", "gamma_lo", "gamma_hi", "class_lo", "class_hi",
    "line", "gamma_line", "distance", "inside",
)  # fmt: skip
#: Line 7 samples per ω range when the lines are computed here (no theory files given).
_LINE7_POINTS = 9


def lines_at(theory: xr.Dataset, omega: float) -> dict[int, float]:
    """γ_k of every line k of ``theory`` (``gamma(line, omega)``) at ``omega``.

    Linear interpolation between the finite samples; NaN outside them (the line does not
    exist there, or the samples do not reach that ω).
    """
    om = theory["omega"].values.astype(float)
    out: dict[int, float] = {}
    for k in theory["line"].values:
        g = theory["gamma"].sel(line=k).values.astype(float)
        ok = np.isfinite(g)
        inside = ok.any() and om[ok].min() - 1e-12 <= omega <= om[ok].max() + 1e-12
        out[int(k)] = float(np.interp(omega, om[ok], g[ok])) if inside else float("nan")
    return out


def _nearest(lines: Mapping[int, float], gamma: float) -> tuple[float, float]:
    """(k, γ_k) of the finite line nearest ``gamma``; (NaN, NaN) when there is none."""
    finite = {k: g for k, g in lines.items() if np.isfinite(g)}
    if not finite:
        return float("nan"), float("nan")
    k = min(finite, key=lambda j: (abs(finite[j] - gamma), j))
    return float(k), finite[k]


def _edges(cube: xr.Dataset) -> pd.DataFrame:
    """The γ boundary edges of the cube (per sweep branch in a hysteresis cube)."""
    if SWEEP not in cube.dims:
        return boundary_edges(cube, ("gamma",))
    parts = [
        boundary_edges(cube.sel({SWEEP: s}), ("gamma",)).assign(**{SWEEP: str(s)})
        for s in cube[SWEEP].values
    ]
    return pd.concat(parts, ignore_index=True)


def boundary_table(
    cube: xr.Dataset, theory: Mapping[float, xr.Dataset] | None = None
) -> pd.DataFrame:
    """One row per class change along γ: :data:`BOUNDARY_COLUMNS` after the varying axes.

    ``theory`` maps b to a Dataset ``gamma(line, omega)`` (the workflow's theory files);
    without it the lines are computed at the cube's ω values
    (:func:`pglsolver.theory.sampling.sampled_phase_lines`). Several seeds: one row per class
    change of the collapsed cells, none at a seed-dependent one. Lines 1–7 are eq1's: a cube of
    another model (density) or without a γ axis (an ε axis) gets an empty table whose
    ``attrs["note"]`` says why.
    """
    from pglsolver.study.schema import has_eq1_lines

    model = cube.attrs.get("model")
    if not has_eq1_lines(model) or "gamma" not in cube.dims:
        df = pd.DataFrame(columns=list(BOUNDARY_COLUMNS))
        df.attrs["note"] = (
            f"No boundary table: the theory lines 1–7 are eq1's, and this cube "
            f"({'model ' + str(model) if model else 'no model'}, axes "
            f"{', '.join(str(d) for d in cube.dims)}) has no (ω, γ) plane of eq1.\n"
        )
        return df
    if has_seeds(cube):
        cube = collapse_seeds(cube)
    e = _edges(cube)
    keys = [a for a in (*AXES, SWEEP) if a in cube.dims and a not in ("omega", "gamma")]
    keys = [a for a in keys if a == "b" or cube.sizes[a] > 1]
    rows = []
    cache: dict[float, xr.Dataset] = dict(theory or {})
    for r in e.to_dict("records"):
        b, om = float(r["b"]), float(r["omega"])
        if b not in cache:
            cache[b] = sampled_phase_lines(
                np.unique(e["omega"].to_numpy(float)), b, line7_points=_LINE7_POINTS
            )
        lo, hi = float(r["gamma"]), float(r["hi"])
        k, g = _nearest(lines_at(cache[b], om), 0.5 * (lo + hi))
        rows.append(
            {
                **{a: r[a] for a in keys},
                "omega": om,
                "gamma_lo": lo,
                "gamma_hi": hi,
                "class_lo": pattern_name(r["pattern_lo"]),
                "class_hi": pattern_name(r["pattern_hi"]),
                "line": k,
                "gamma_line": g,
                "distance": g - 0.5 * (lo + hi),
                "inside": bool(lo <= g <= hi),
            }
        )
    df = pd.DataFrame(rows, columns=[*keys, *BOUNDARY_COLUMNS])
    df["line"] = df["line"].astype("Int64")
    return df.sort_values([*keys, "omega", "gamma_lo"], kind="stable").reset_index(drop=True)


def _cell(v: object) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (float, np.floating)):
        return "–" if not np.isfinite(v) else f"{v:.4g}"
    return "–" if v is pd.NA else str(v)


def markdown_table(df: pd.DataFrame) -> str:
    """The table as GitHub Markdown (numbers to 4 significant digits; no boundary: a line)."""
    if df.empty:
        return df.attrs.get("note", "No class boundary along γ (every γ line holds one class).\n")
    head = "| " + " | ".join(df.columns) + " |"
    rule = "|" + "|".join("---" for _ in df.columns) + "|"
    body = ["| " + " | ".join(_cell(v) for v in row) + " |" for row in df.itertuples(False)]
    return "\n".join([head, rule, *body]) + "\n"


def write_boundaries(
    cube: xr.Dataset,
    csv: str | os.PathLike,
    md: str | os.PathLike | None = None,
    *,
    theory: Mapping[float, xr.Dataset] | None = None,
) -> pd.DataFrame:
    """:func:`boundary_table` to ``csv`` (and Markdown to ``md``), each written atomically."""
    df = boundary_table(cube, theory)
    write_text_atomic(df.to_csv(index=False), csv)
    if md is not None:
        title = f"# Class boundaries along γ against the theory lines{_study(cube)}\n\n"
        note = (
            "\n`gamma_lo`/`gamma_hi`: the last point of `class_lo` and the first of `class_hi` "
            "walking γ upward; `line`: the nearest theory line (1–7) at that ω, `gamma_line` its "
            "γ, `distance` = gamma_line − (gamma_lo + gamma_hi)/2, `inside`: the line lies "
            "between the two points.\n"
        )
        write_text_atomic(title + markdown_table(df) + note, md)
    return df


def _study(cube: xr.Dataset) -> str:
    return f" — {cube.attrs['study']}" if "study" in cube.attrs else ""


def read_theory_files(paths: Sequence[str | os.PathLike] | None) -> dict[float, xr.Dataset]:
    """The workflow's theory files (``theory/b~<b>.nc``, :func:`pglsolver.theory.phase_lines`
    written by ``pgl theory``) keyed by their attribute ``b``; empty without paths."""
    out: dict[float, xr.Dataset] = {}
    for p in paths or ():
        with xr.open_dataset(p, engine="netcdf4") as t:
            out[float(t.attrs["b"])] = t.load()
    return out


def write_boundary_files(
    cube: str | os.PathLike,
    theory: Sequence[str | os.PathLike] | None,
    csv: str | os.PathLike,
    md: str | os.PathLike | None = None,
) -> pd.DataFrame:
    """:func:`write_boundaries` of the cube file ``cube`` with the lines of the ``theory``
    files (computed when there are none)."""
    with xr.open_dataset(cube, engine="netcdf4") as ds:
        cols = [v for v in ("pattern", "status") if v in ds]
        sub = ds[cols].load()
    return write_boundaries(sub, csv, md, theory=read_theory_files(theory) or None)
