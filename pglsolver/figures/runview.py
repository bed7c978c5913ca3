"""One run drawn: its final field, its snapshots, its diagnostics over time and its label history.

:func:`run_figure` takes a run file's Dataset (``pgl run``, a study's ``state.nc``; see
:func:`pglsolver.io.run_dataset`) and draws, in one figure:

- top row: the final Re ψ and |ψ| and up to :data:`MAX_SNAPSHOTS` stored snapshots of Re ψ
  (``psi_re_snap`` on ``t_snap``, written with ``--snapshot-every``; evenly picked when there
  are more), all on one symmetric colour scale;
- bottom row: the diagnostics on ``time`` (mean |ψ|², the relative rate ‖∂_t ψ‖/‖ψ‖ on a log
  scale, the area fractions of the two flat phases) and the label history of the
  label-stability stop (``label_pattern`` on ``label_time``: the class at each in-run
  classification, in the class colours, with its confidence).

The title carries the parameters, the status, the stop reason, the time reached and the final
label (from the label file, or the classifier run on the final field).
"""

from __future__ import annotations

import os
import textwrap
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_CLASSES, pattern_name
from pglsolver.figures.style import PATTERN_COLORS, provenance, save

__all__ = ["MAX_SNAPSHOTS", "run_figure"]

#: Most snapshots drawn (evenly picked from those stored, the last one always among them).
MAX_SNAPSHOTS = 4
#: Parameters named in the title, in this order (those the run file has).
_TITLE_KEYS = ("model", "omega", "gamma", "b", "q", "Phi", "K", "epsilon", "init", "seed")
_SYMBOLS = {"omega": "ω", "gamma": "γ", "Phi": "Φ", "epsilon": "ε"}
#: Longest line of the title, in characters (longer ones wrap).
_TITLE_WIDTH = 130


def _pick(n: int, most: int) -> list[int]:
    """``most`` indices spread evenly over range(n), the last one included."""
    if n <= most:
        return list(range(n))
    return sorted({round(float(v)) for v in np.linspace(0, n - 1, most)})


def _title(attrs: Mapping[str, Any], label: Mapping[str, Any] | None, where: str) -> str:
    par = ", ".join(
        f"{_SYMBOLS.get(k, k)} = {attrs[k]:g}" if isinstance(attrs[k], (float, np.floating))
        else f"{_SYMBOLS.get(k, k)} = {attrs[k]}"
        for k in _TITLE_KEYS if k in attrs
    )  # fmt: skip
    box = f"L = {attrs['Lx']:g}" if "Lx" in attrs else ""
    if "Nx" in attrs:
        box += f", N = {attrs['Nx']}"
    num = f"{box}, {attrs.get('stepper', '?')} dt = {attrs.get('dt', '?')}" if box else ""
    run = (f"status {attrs.get('status', '?')}, stop reason {attrs.get('stop_reason', '?')}, "
           f"t reached {attrs.get('t_reached', float('nan')):g} of t_end "
           f"{attrs.get('t_end', float('nan')):g}")  # fmt: skip
    lab = ""
    if label:
        lab = f"class {label['pattern'].replace('_', ' ')}, confidence {label['confidence']:.2f}"
        if label.get("reason"):
            lab += f" ({label['reason']})"
    lines = [where, par, "; ".join(s for s in (num, run) if s), lab]
    return "\n".join(textwrap.fill(s, _TITLE_WIDTH) for s in lines if s)


def run_figure(
    ds: xr.Dataset,
    out: str | os.PathLike | Sequence[str | os.PathLike] | None = None,
    *,
    label: Mapping[str, Any] | None = None,
    where: str = "",
    dpi: int = 100,
) -> plt.Figure:
    """The figure of one run (module docs); ``label`` = {pattern, confidence, reason} of its
    final state, ``where`` a first title line (the file). Saved to ``out`` unless None."""
    re, im = ds["psi_re"].values, ds["psi_im"].values
    absv = np.hypot(re, im)
    snaps = ds.get("psi_re_snap")
    picks = _pick(snaps.sizes["t_snap"], MAX_SNAPSHOTS) if snaps is not None else []
    vmax = float(np.nanmax(np.abs(re))) or 1.0
    if snaps is not None and picks:
        vmax = max(vmax, float(np.nanmax(np.abs(snaps.isel(t_snap=picks).values))))
    ntop = 2 + max(len(picks), 1)
    fig = plt.figure(figsize=(max(2.6 * ntop, 10.5), 7.4), constrained_layout=True)
    top, bottom = fig.subfigures(2, 1, height_ratios=[1.15, 1])
    axs = top.subplots(1, ntop)
    extent = _extent(ds)
    kw = {"origin": "lower", "extent": extent, "cmap": "RdBu_r", "vmin": -vmax, "vmax": vmax}
    im0 = axs[0].imshow(re, **kw)
    t_final = ds.attrs.get("t_reached", float("nan"))
    axs[0].set_title(f"final Re ψ (t = {t_final:g})", fontsize=10)
    im1 = axs[1].imshow(absv, origin="lower", extent=extent, cmap="viridis", vmin=0)
    axs[1].set_title("final |ψ|", fontsize=10)
    top.colorbar(im1, ax=axs[1], shrink=0.75, pad=0.02)
    if picks:
        for ax, k in zip(axs[2:], picks, strict=True):
            ax.imshow(snaps.isel(t_snap=k).values, **kw)
            ax.set_title(f"Re ψ at t = {float(ds['t_snap'][k]):g}", fontsize=10)
        more = f" ({len(picks)} of {snaps.sizes['t_snap']} snapshots)" if \
            snaps.sizes["t_snap"] > len(picks) else ""  # fmt: skip
        axs[-1].set_title(axs[-1].get_title() + more, fontsize=10)
    else:
        axs[2].set_axis_off()
        axs[2].text(0.5, 0.5, "no snapshots stored\n(pgl run --snapshot-every T)",
                    ha="center", va="center", fontsize=10, transform=axs[2].transAxes)  # fmt: skip
    for ax in axs[: 2 + len(picks)]:
        ax.set_xlabel("x", fontsize=9)
        ax.tick_params(labelsize=8)
    axs[0].set_ylabel("y", fontsize=9)
    top.colorbar(im0, ax=[axs[0], *axs[2 : 2 + len(picks)]], shrink=0.75, pad=0.02,
                 label="Re ψ")  # fmt: skip
    _series(bottom, ds)
    fig.suptitle(_title(ds.attrs, label, where), fontsize=10)
    if out is not None:
        save(fig, out, dpi, provenance(ds))
    return fig


def _extent(ds: xr.Dataset) -> list[float] | None:
    if "x" not in ds.coords or "y" not in ds.coords or ds.sizes.get("x", 0) < 2:
        return None
    x, y = ds["x"].values, ds["y"].values
    dx, dy = x[1] - x[0], y[1] - y[0]
    return [x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2]


def _series(sf: Any, ds: xr.Dataset) -> None:
    """The diagnostics on ``time`` and the label history on ``label_time``, one panel each."""
    axs = sf.subplots(1, 4)
    if "time" in ds.coords and ds.sizes.get("time", 0):
        t = ds["time"].values
        if "mean_abs2" in ds:
            axs[0].plot(t, ds["mean_abs2"].values, color="k", label="mean |ψ|²")
        if "mean_locked" in ds:
            axs[0].plot(t, ds["mean_locked"].values, color="0.5", ls="--",
                        label="mean locked part A")  # fmt: skip
        axs[0].legend(fontsize=8)
        if "rate" in ds:
            r = np.asarray(ds["rate"].values, dtype=float)
            ok = np.isfinite(r) & (r > 0)
            axs[1].semilogy(t[ok], r[ok], color="C0")
        drawn = False
        for name, c, lab in (("frac_plus", "C3", "+ phase"), ("frac_minus", "C0", "− phase")):
            if name in ds and np.isfinite(ds[name].values).any():
                axs[2].plot(t, ds[name].values, color=c, label=f"area of the {lab}")
                drawn = True
        axs[2].set_ylim(-0.03, 1.03)
        if drawn:
            axs[2].legend(fontsize=8)
        else:
            axs[2].text(0.5, 0.5, "no flat states here (s ≤ 1)", ha="center",
                        transform=axs[2].transAxes, fontsize=9)  # fmt: skip
    else:
        axs[0].text(0.5, 0.5, "no diagnostics stored", ha="center", transform=axs[0].transAxes)
    axs[0].set_title("mean |ψ|² and its locked part", fontsize=10)
    axs[1].set_title("relative rate ‖∂ₜψ‖ / ‖ψ‖", fontsize=10)
    axs[2].set_title("areas of the two flat phases", fontsize=10)
    for ax in axs:
        ax.set_xlabel("t", fontsize=9)
        ax.tick_params(labelsize=8)
    ax = axs[3]
    if "label_pattern" in ds and ds.sizes.get("label_time", 0):
        lt = ds["label_time"].values
        codes = ds["label_pattern"].values.astype(int)
        conf = ds["label_confidence"].values if "label_confidence" in ds else np.ones(len(lt))
        names = [pattern_name(c) for c in dict.fromkeys(codes.tolist())]
        row = {n: k for k, n in enumerate(names)}
        y = np.array([row[pattern_name(c)] for c in codes])
        ax.step(lt, y, where="post", color="0.6", lw=0.8, zorder=1)
        ax.scatter(lt, y, s=12 + 40 * np.nan_to_num(conf), zorder=3, edgecolor="0.3", lw=0.5,
                   c=[PATTERN_COLORS[pattern_name(c)] for c in codes])  # fmt: skip
        ax.set_yticks(range(len(names)), [PATTERN_CLASSES[n].legend for n in names], fontsize=8)
        ax.set_ylim(-0.6, len(names) - 0.4)
        ax.set_title("in-run labels (size: confidence)", fontsize=10)
    else:
        ax.set_yticks([])
        ax.set_title("in-run labels: none (no --label-every)", fontsize=10)


def label_of(ds: xr.Dataset) -> dict[str, Any]:
    """{pattern, confidence, reason} of a label file's Dataset."""
    return {
        "pattern": pattern_name(int(ds["pattern"])),
        "confidence": float(ds["confidence"]),
        "reason": str(ds.attrs.get("label_reason", "")),
    }
