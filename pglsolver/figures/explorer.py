"""The explorer page of a result cube: one self-contained HTML file to look at every point.

The page (:func:`explorer_html`, :func:`write_explorer`) draws the phase diagram of every panel
of the cube (one per b, start and any other axis off the plane,
:func:`pglsolver.cube.shape.panels`) as cells coloured by class, with the theory lines over
them on the (ω, γ) plane of a pgle cube. Hovering over a cell shows that point, clicking pins
it: its final Re ψ (a small embedded PNG), class, confidence, status, stop reason, the time it
reached, the rule that decided its class with the features it names
(:func:`pglsolver.analysis.rules.decide` on the cube's features, which gives the cube's label
again), all its features, and the ``pgl run`` line that solves it again. Check boxes filter
by class and by status. Everything is inline (data, images, script, style): the page works
offline from a local file and fetches nothing.

Size: about 1–3 kB a point with the default :data:`THUMB` (64 px thumbnails); the paper_b4
study (2,046 points) gives a page of a few MB (docs/figures.md has the measured size and load
time).
"""

from __future__ import annotations

import base64
import html
import io
import json
import os
import re
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from pglsolver.analysis.patterns import NOT_RUN, PATTERN_FLAGS, pattern_name
from pglsolver.cube.read import point_form
from pglsolver.cube.shape import figure_axes, is_point_form, panels, plane_axes, select
from pglsolver.figures.style import (
    FADE,
    LINE_COLORS,
    LINE_NAMES,
    LOW_CONFIDENCE,
    NOT_APPLICABLE_COLOR,
    NOT_APPLICABLE_LABEL,
    PATTERN_COLORS,
    edges,
    panel_title,
    status_names,
)
from pglsolver.io import STATUS_FLAGS, Status, study_config_of, write_text_atomic
from pglsolver.study.layout import StudyLayout
from pglsolver.study.points import ONSET_AXIS
from pglsolver.study.schema import has_eq1_lines

__all__ = ["THUMB", "explorer_data", "explorer_html", "thumbnail_png", "write_explorer"]

#: Largest side, in pixels, of a point's embedded field image (larger fields are block-averaged).
THUMB = 64
#: Samples of each theory line drawn on the page.
_LINE_SAMPLES = 121
#: SVG dash pattern of theory line k (the figures' LINE_STYLES, in pixels).
_DASHES = {1: "", 2: "6 3", 3: "6 2 1 2", 4: "1.5 2", 5: "5 1 1 1", 6: "3 1 1 1 1 1", 7: "8 2"}
#: How the page marks a cell of each status (the JavaScript reads these, never status names):
#: "hatch" and "dots" overlays, a "cross", "na" the plain NOT_APPLICABLE_COLOR fill; a status
#: without a mark is drawn in its class colour. "fade": low confidence may fade the cell.
STATUS_MARKS: dict[str, str] = {
    Status.PROVISIONAL: "hatch",
    Status.NOT_CONVERGED: "dots",
    Status.FAILED: "cross",
    Status.NOT_APPLICABLE: "na",
}
_FADED = tuple(s.value for s in Status if STATUS_MARKS.get(s) not in ("cross", "na"))
_MARK_WORDS = {"hatch": "hatched", "dots": "dotted", "cross": "\u00d7"}
_PLANE_LABELS = {"omega": "detuning ω", "gamma": "forcing amplitude γ",
                 ONSET_AXIS: "ε = γ/γ_c − 1", "K": "K = ζρ0/β"}  # fmt: skip


def _rdbu() -> np.ndarray:
    """The 256-colour RdBu_r palette (the gallery's colour map) as uint8 RGB."""
    from matplotlib import colormaps

    return (colormaps["RdBu_r"](np.linspace(0, 1, 256))[:, :3] * 255).round().astype(np.uint8)


def _shrink(f: np.ndarray, most: int) -> np.ndarray:
    """Means of k × k blocks of ``f``, the least integer k that leaves no side above ``most``
    pixels (one k for both sides keeps the box's aspect; a partial last block is dropped)."""
    k = max(1, *(-(-n // most) for n in f.shape))
    ny, nx = f.shape[0] // k * k, f.shape[1] // k * k
    return f[:ny, :nx].reshape(ny // k, k, nx // k, k).mean(axis=(1, 3))


def thumbnail_png(field: np.ndarray, vmax: float, most: int = THUMB) -> bytes:
    """Re ψ on (y, x) as a palette PNG (RdBu_r on ±vmax, y upwards), at most ``most`` px a side."""
    from PIL import Image

    f = _shrink(np.asarray(field, dtype=float), most)[::-1]  # row 0 on top: y upwards
    idx = np.clip(np.round((f / (vmax or 1.0) + 1.0) * 127.5), 0, 255).astype(np.uint8)
    img = Image.fromarray(idx, mode="P")
    img.putpalette(_rdbu().ravel().tolist())
    buf = io.BytesIO()
    img.save(buf, format="PNG", optimize=True)
    return buf.getvalue()


def _number(v: Any) -> Any:
    """A JSON-safe scalar: finite floats rounded to 4 significant digits, NaN as None."""
    v = np.asarray(v).item()
    if isinstance(v, float):
        return float(f"{v:.4g}") if np.isfinite(v) else None
    return v


def _reasons(cube_dir: Path | None, points: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each point's ``stop_reason`` (its state.nc) and ``label_reason`` (its label.nc), read from
    the study's run directory beside the cube where it exists (empty dicts otherwise): for a
    cube merged before it held them as variables."""
    out: list[dict[str, Any]] = [{} for _ in points]
    runs = StudyLayout(cube_dir).runs if cube_dir is not None else None
    if runs is None or not runs.is_dir() or not points:
        return out
    import netCDF4
    import pandas as pd

    from pglsolver.study.points import point_paths

    try:
        paths = point_paths(pd.DataFrame(points))
    except (KeyError, ValueError):
        return out
    for rec, where in zip(out, paths, strict=True):
        for name, key in (("state.nc", "stop_reason"), ("label.nc", "label_reason")):
            f = runs / where / name
            if f.is_file():
                try:
                    with netCDF4.Dataset(f) as nc:
                        if key in nc.ncattrs():
                            rec[key] = str(nc.getncattr(key))
                except OSError:
                    pass
    return out


def _decider(ds: xr.Dataset) -> Callable[[Mapping[str, float]], tuple[str, str] | None]:
    """(class, reason) of the decision rules on a point's features, with the study's classifier
    settings and box (None where the cube's config or features do not allow it)."""
    from pglsolver.analysis.rules import ClassifierSettings, decide

    cfg = study_config_of(ds.attrs) or {}
    try:
        st = ClassifierSettings(**dict(cfg.get("classifier") or {}))
    except TypeError:
        return lambda f: None
    mesh = cfg.get("mesh") or {}
    lx = mesh.get("Lx", mesh.get("L"))
    ly = mesh.get("Ly", lx)
    if lx is None:
        return lambda f: None

    def run(f: Mapping[str, float]) -> tuple[str, str] | None:
        if not f:
            return None
        try:
            with np.errstate(all="ignore"):
                label = decide(dict(f), (float(lx), float(ly)), st)
        except (KeyError, ValueError, ZeroDivisionError, FloatingPointError, TypeError):
            return None
        return label.pattern, label.reason

    return run


def _lines(
    b: float, xlim: tuple[float, float], theory: Mapping[float, xr.Dataset] | None
) -> list[dict[str, Any]]:
    """Theory lines 1–7 at ``b`` for the page: from ``theory`` (b -> a theory file's Dataset,
    ``gamma(line, omega)``) where it has ``b``, else computed over ω in ``xlim``
    (pglsolver.theory; line 7 takes seconds)."""
    t = (theory or {}).get(float(b))
    if t is None:
        from pglsolver.theory.sampling import sampled_phase_lines

        t = sampled_phase_lines(np.linspace(*xlim, _LINE_SAMPLES), b)
    omega = t["omega"].values.astype(float)
    out = []
    for k in t["line"].values:
        g = t["gamma"].sel(line=k).values
        out.append(
            {
                "k": int(k),
                "name": LINE_NAMES.get(int(k), ""),
                "x": omega.round(4).tolist(),
                "y": [None if not np.isfinite(v) else round(float(v), 4) for v in g],
                "color": _css(LINE_COLORS.get(int(k), "k")),
                "dash": _DASHES.get(int(k), ""),
            }
        )
    return out


def _css(color: str) -> str:
    from matplotlib.colors import to_hex

    return to_hex(color)


#: the per-cell variables a point's record reads besides the features
_CELL_VARS = ("pattern", "status", "confidence", "t_reached", "failure_reason")
#: the run and label files' reasons, as the cube holds them (else read from the files)
_REASONS = ("stop_reason", "label_reason")


def _cell_columns(
    sub: xr.Dataset, n: int, coords: list[str], plane: tuple[str, str], names: list[str]
) -> dict[str, np.ndarray]:
    """Each coordinate of ``coords`` (the plane's two ``plane`` among them), each variable of
    ``names`` and the reasons that ``sub`` holds, as an array over its ``n`` cells in the
    order (y, x) or point, and the field ``psi_re`` as (n, Ny, Nx): one read of each
    variable, not one per cell."""
    like = sub["status"]
    out = {}
    for name in [*coords, *plane, *names, *_REASONS]:
        if name not in out and name in sub.variables:
            arr = sub[name].broadcast_like(like).transpose(*like.dims).values
            out[name] = np.asarray(arr).reshape(n)
    if "psi_re" in sub:
        arr = sub["psi_re"].transpose(*like.dims, ...).values
        out["psi_re"] = arr.reshape(n, *arr.shape[like.ndim :])
    return out


def explorer_data(
    ds: xr.Dataset,
    *,
    command: Callable[[Mapping[str, Any]], str] | None = None,
    cube_dir: str | os.PathLike | None = None,
    thumb: int = THUMB,
    lines: bool = True,
    theory: Mapping[float, xr.Dataset] | None = None,
) -> dict[str, Any]:
    """The page's data: panels of cells, each point with its image, label, status and command.

    ``command(point)`` gives a point's ``pgl run`` line
    (:func:`pglsolver.study.commands.run_command` with the study's config); ``cube_dir`` is
    where ``runs/`` lies (stop and label reasons); ``lines`` draws lines 1–7 on the (ω, γ)
    plane of a pgle cube, from ``theory`` (b -> theory file Dataset) where given, else
    computed.
    """
    points = is_point_form(ds)
    if points and "point" not in ds.dims:
        ds = point_form(ds, solved_only=True)
    x, y = plane_axes(ds)
    axes = figure_axes(ds)
    has_field = "psi_re" in ds
    vmax = 1.0
    if has_field:
        amax = np.abs(ds["psi_re"]).max(skipna=True).values
        vmax = float(amax) if np.isfinite(amax) and amax > 0 else 1.0
    features = sorted(v for v in ds.data_vars if v.startswith("feature_"))
    decide = _decider(ds)
    eq1 = lines and has_eq1_lines(ds.attrs.get("model")) and (x, y) == ("omega", "gamma")
    from pglsolver.figures.gallery import _NO_STATE, WEAK_FLOOR, WEAK_FRACTION

    out_panels = []
    for sel in panels(ds):
        sub = select(ds, sel)
        if points:
            cells = [{"point": i} for i in range(sub.sizes["point"])]
            xe = ye = None
            xv, yv = sub[x].values.astype(float), sub[y].values.astype(float)
        else:
            sub = sub.transpose(*[d for d in (y, x) if d in sub.dims], ...)
            xv, yv = sub[x].values.astype(float), sub[y].values.astype(float)
            xe, ye = edges(xv).tolist(), edges(yv).tolist()
            cells = [{y: i, x: j} for i in range(len(yv)) for j in range(len(xv))]
        col = _cell_columns(sub, len(cells), [a for a in axes if a in sub.coords], (x, y),
                            [*features, *_CELL_VARS])  # fmt: skip
        pts = []
        for k, where in enumerate(cells):
            point = {a: _plain(col[a][k]) for a in axes if a in col}
            pat = pattern_name(int(col["pattern"][k]))
            st = int(col["status"][k])
            rec: dict[str, Any] = {
                "x": float(col[x][k]), "y": float(col[y][k]),
                "point": point,
                "pattern": pat,
                "status": str(status_names(np.asarray(st))),
                "conf": _number(col["confidence"][k]) if "confidence" in col else None,
                "t": _number(col["t_reached"][k]) if "t_reached" in col else None,
                "failure": str(col["failure_reason"][k]) if "failure_reason" in col else "",
            }  # fmt: skip
            if not points:
                rec["i"], rec["j"] = where[y], where[x]
            feats = {f[8:]: float(col[f][k]) for f in features}
            rec["features"] = {k: _number(v) for k, v in feats.items() if np.isfinite(v)}
            feats = feats if any(np.isfinite(v) for v in feats.values()) else {}
            if pat != NOT_RUN and feats:
                got = decide(feats)
                if got is not None:
                    rec["rule_class"], rec["rule"] = got
            if command is not None and st != Status.NOT_RUN.flag:
                try:
                    rec["cmd"] = command(point)
                except Exception as exc:  # a page with a note beats no page
                    rec["cmd"] = f"(no command: {' '.join(str(exc).split())})"
            if has_field and st not in _NO_STATE:
                f = np.asarray(col["psi_re"][k], dtype=float)
                if np.isfinite(f).all():
                    own = float(np.max(np.abs(f))) or 1.0
                    mine = WEAK_FLOOR <= own < WEAK_FRACTION * vmax
                    v = own if mine else vmax
                    png = thumbnail_png(f, v, thumb)
                    rec["img"] = "data:image/png;base64," + base64.b64encode(png).decode()
                    rec["scale"] = (f"own scale ±{own:.2g} (weak field)" if mine
                                    else f"shared scale ±{vmax:.2g}")  # fmt: skip
                    rec["shape"], rec["vmax"] = list(f.shape), v
            for key in _REASONS:
                if key in col and col[key][k]:
                    rec[key] = str(col[key][k])
            pts.append(rec)
        panel: dict[str, Any] = {"title": panel_title(sel, ds), "points": pts,
                                 "xe": xe, "ye": ye}  # fmt: skip
        if points:
            panel["xlim"] = [float(np.min(ds[x])), float(np.max(ds[x]))]
            panel["ylim"] = [float(np.min(ds[y])), float(np.max(ds[y]))]
        if eq1:
            lo, hi = float(np.min(ds[x])), float(np.max(ds[x]))
            panel["lines"] = _lines(float(sel["b"]), (lo, hi), theory) if hi > lo else []
        out_panels.append(panel)
    if not set(_REASONS) <= set(ds.data_vars):  # a cube merged before it held them
        recs = [p for panel in out_panels for p in panel["points"]]
        reasons = _reasons(cube_dir and Path(cube_dir), [r["point"] for r in recs])
        for rec, extra in zip(recs, reasons, strict=True):
            rec.update(extra)
    return {
        "study": str(ds.attrs.get("study", "")),
        "source": str(ds.attrs.get("source", "")),
        "x": x, "y": y,
        "xlabel": _PLANE_LABELS.get(x, x), "ylabel": _PLANE_LABELS.get(y, y),
        "points_form": points,
        "classes": [{"name": n, "color": _css(PATTERN_COLORS[n])} for n in PATTERN_FLAGS],
        "statuses": list(STATUS_FLAGS),
        "marks": {str(k): v for k, v in STATUS_MARKS.items()},
        "faded": list(_FADED),
        "mark_legend": _mark_legend(),
        "low_confidence": LOW_CONFIDENCE, "fade": FADE,
        "na_color": _css(NOT_APPLICABLE_COLOR),
        "panels": out_panels,
    }  # fmt: skip


def _mark_legend() -> str:
    """The page's key to its status marks, e.g. "hatched: provisional; ...; plain light grey:
    no start state (s ≤ 1)"."""
    words = [f"{_MARK_WORDS[m]}: {str(s).replace('_', ' ')}"
             for s, m in STATUS_MARKS.items() if m in _MARK_WORDS]  # fmt: skip
    return "; ".join([*words, f"plain light grey: {NOT_APPLICABLE_LABEL}"])


def _plain(v: Any) -> Any:
    v = np.asarray(v).item()
    return v.decode() if isinstance(v, bytes) else v


#: Characters of the page's JSON written as JSON escapes, so that no string of a cube can end
#: the script element or open a comment in it (``</script``, ``<!--<script``), nor be read as
#: markup or an entity, nor a line end by JavaScript (U+2028, U+2029).
_JSON_IN_HTML = {ord(c): f"\\u{ord(c):04x}" for c in "<>&\u2028\u2029"}


def explorer_html(data: Mapping[str, Any]) -> str:
    """The self-contained page of :func:`explorer_data` (inline style, script and data)."""
    blob = json.dumps(data, separators=(",", ":"), allow_nan=False).translate(_JSON_IN_HTML)
    title = "pglsolver explorer" + (f" — {data['study']}" if data.get("study") else "")
    page = (Path(__file__).with_name("explorer.html")).read_text(encoding="utf-8")
    fill = {"@@TITLE@@": html.escape(title), "@@DATA@@": blob}
    return re.sub("@@TITLE@@|@@DATA@@", lambda m: fill[m.group(0)], page)  # one pass


def write_explorer(
    cube: str | os.PathLike,
    out: str | os.PathLike,
    *,
    command: Callable[[Mapping[str, Any]], str] | None = None,
    thumb: int = THUMB,
    theory: Mapping[float, xr.Dataset] | None = None,
) -> Path:
    """Write the explorer page of the cube file ``cube`` to ``out`` (atomically); returns it."""
    with xr.open_dataset(cube, engine="netcdf4") as ds:
        data = explorer_data(ds.load(), command=command, cube_dir=Path(cube).parent, thumb=thumb,
                             theory=theory)  # fmt: skip
    return write_text_atomic(explorer_html(data), out)
