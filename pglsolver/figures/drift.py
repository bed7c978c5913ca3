"""Figures of the interface drift (speed, Fig. interf_speed) and of the eq2_1 fits to lab data.

* :func:`drift_figure`: drift.png of a drift cube (the study's figure), drawn by
  :func:`plot_velocity` for the best-covered (ω, γ, b, init, seed).
* :func:`plot_velocity`: measured v against q at one Φ (main panel) and against Φ at one q
  (inset), with the theory ``v = q α sin(Φ − Φ0)`` over them, like the paper's Fig. interf_speed.
  Data: a list of :class:`pglsolver.analysis.drift.Measurement` or an xarray Dataset with dims
  ``(q, Phi)``, variable ``v`` (optional ``stderr``) and attributes ``omega, gamma, b``.
* :func:`plot_fit` / :func:`plot_csv_fit`: measured stationary positions X(Φ), relaxation μ(t)
  or response X_m(Δf) with the curve of the fitted eq2_1 model; fitted values ± standard
  errors in the legend.
"""

from __future__ import annotations

import itertools
import logging
import math
import os
from collections.abc import Sequence
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import xarray as xr

from pglsolver.analysis.drift import DriftDataError, Measurement, theory_drift
from pglsolver.analysis.lab_fits import CSV_KINDS, fit_csv
from pglsolver.io import savefig_atomic
from pglsolver.theory import experiment as ex

__all__ = [
    "drift_figure",
    "format_pm",
    "plot_csv_fit",
    "plot_fit",
    "plot_velocity",
    "velocity_table",
]

log = logging.getLogger(__name__)

_TOL = 1e-9


def velocity_table(data: Sequence[Measurement] | xr.Dataset) -> tuple[pd.DataFrame, tuple]:
    """Measurements as a table (columns q, Phi, v, stderr) and their common (ω, γ, b)."""
    if isinstance(data, xr.Dataset):
        if "v" not in data or set(data["v"].dims) != {"q", "Phi"}:
            raise DriftDataError("dataset: needs a variable 'v' with dims (q, Phi)")
        missing = [k for k in ("omega", "gamma", "b") if k not in data.attrs]
        if missing:
            raise DriftDataError(f"dataset: lacks the attributes {', '.join(missing)}")
        names = ["v"] + (["stderr"] if "stderr" in data else [])
        df = data[names].to_dataframe().reset_index()
        if "stderr" not in df:
            df["stderr"] = 0.0
        df = df.dropna(subset=["v"])
        params = tuple(float(data.attrs[k]) for k in ("omega", "gamma", "b"))
    else:
        rows = list(data)
        if not rows:
            raise DriftDataError("measurements: empty list")
        df = pd.DataFrame(
            {
                "q": [m.q for m in rows],
                "Phi": [m.Phi for m in rows],
                "v": [m.v for m in rows],
                "stderr": [m.stderr for m in rows],
            }
        )
        ps = {(m.omega, m.gamma, m.b) for m in rows}
        if len(ps) != 1:
            raise DriftDataError(
                f"measurements: mixed (omega, gamma, b) {sorted(ps)}; plot one set at a time"
            )
        params = ps.pop()
    return df[["q", "Phi", "v", "stderr"]].reset_index(drop=True), params


def _wrap(phi: Any) -> Any:
    return np.angle(np.exp(1j * np.asarray(phi, float)))


def _pick(values: np.ndarray, target: float | None, counts: pd.Series, periodic: bool) -> float:
    """The data value equal to ``target`` (mod 2π if periodic), else the best-covered one."""
    if target is not None:
        d = np.abs(_wrap(values - target)) if periodic else np.abs(values - target)
        if d.size and d.min() < 1e-6:
            return float(values[int(np.argmin(d))])
    best = counts[counts == counts.max()]
    return float(max(best.index))


def plot_velocity(
    data: Sequence[Measurement] | xr.Dataset,
    *,
    Phi: float | None = 0.0,
    q: float | None = None,
    path: str | os.PathLike | None = None,
) -> plt.Figure:
    """v against q at forcing phase ``Phi`` (main) and against Φ at amplitude ``q`` (inset).

    Theory lines: ``q α sin(Φ − Φ0)`` (speed) with α, Φ0 of
    :func:`pglsolver.analysis.drift.theory_drift`.
    If ``Phi`` is not among the data (mod 2π), the Φ with the most q values is shown; ``q``
    defaults to the amplitude with the most Φ values (the largest on a tie). The inset is left
    out when fewer than two Φ values share one q. Returns the Figure (saved to ``path``).
    """
    df, (omega, gamma, b) = velocity_table(data)
    d = theory_drift(omega, gamma, b)
    phis = df["Phi"].to_numpy()
    phi_counts = df.groupby(df["Phi"].round(9))["q"].nunique()
    phi_main = _pick(phis, Phi, phi_counts, periodic=True)
    main = df[np.abs(_wrap(phis - phi_main)) < 1e-6].sort_values("q")
    q_counts = df.groupby(df["q"].round(12))["Phi"].nunique()
    q_in = _pick(df["q"].to_numpy(), q, q_counts, periodic=False)
    inset = df[np.abs(df["q"] - q_in) < 1e-12 * max(1.0, abs(q_in))].copy()
    inset["Phi_w"] = _wrap(inset["Phi"].to_numpy())
    inset = inset.sort_values("Phi_w")

    fig, ax = plt.subplots(figsize=(7.0, 5.0))
    qmax = float(max(df["q"].max(), 1e-12))
    qq = np.linspace(0.0, 1.1 * qmax, 200)
    ax.plot(qq, d.velocity(qq, phi_main), "-", color="C0", lw=1.5,
            label=rf"theory $q\alpha\sin(\Phi-\Phi_0)$, $\alpha$={d.alpha:.4g}, "
            rf"$\Phi_0$={d.Phi0:.4g}")  # fmt: skip
    ax.errorbar(main["q"], main["v"], yerr=main["stderr"], fmt="o", color="C1", ms=7,
                capsize=3, label="simulation (eq_11)")  # fmt: skip
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.set_xlabel("subharmonic amplitude $q$")
    ax.set_ylabel("interface velocity $v$")
    ax.set_title(
        rf"interface drift, $\omega$={omega:g}, $\gamma$={gamma:g}, $b$={b:g}, "
        rf"$\Phi$={phi_main:.3g}"
    )
    ax.set_xlim(0.0, 1.1 * qmax)
    vmain = d.velocity(qq, phi_main)
    lo = min(0.0, float(np.min(vmain)), float(main["v"].min()) if len(main) else 0.0)
    hi = max(0.0, float(np.max(vmain)), float(main["v"].max()) if len(main) else 0.0)
    span = hi - lo or 1.0
    inset_up = abs(hi) < abs(lo)  # the line runs downwards: put the inset in the upper part
    ax.set_ylim(lo - 0.05 * span, hi + 0.05 * span)
    ax.legend(loc="lower left" if inset_up else "upper left", fontsize=9, frameon=False)
    if inset["Phi"].nunique() >= 2:
        box = [0.52, 0.56, 0.45, 0.38] if inset_up else [0.52, 0.08, 0.45, 0.38]
        ins = ax.inset_axes(box)
        pp = np.linspace(-math.pi, math.pi, 300)
        ins.plot(pp, d.velocity(q_in, pp), "-", color="C0", lw=1.2)
        ins.errorbar(inset["Phi_w"], inset["v"], yerr=inset["stderr"], fmt="o", color="C1",
                     ms=5, capsize=2)  # fmt: skip
        ins.axhline(0.0, color="0.6", lw=0.5)
        ins.axvline(d.Phi0, color="0.4", lw=0.8, ls=":")
        ins.set_xlim(-math.pi, math.pi)
        ins.set_xticks([-math.pi, -math.pi / 2, 0, math.pi / 2, math.pi])
        ins.set_xticklabels([r"$-\pi$", r"$-\pi/2$", "0", r"$\pi/2$", r"$\pi$"], fontsize=8)
        ins.tick_params(labelsize=8)
        ins.set_xlabel(r"$\Phi$", fontsize=9, labelpad=1)
        ins.set_ylabel("$v$", fontsize=9, labelpad=1)
        ins.set_title(f"v vs Φ at q = {q_in:g}", fontsize=9, pad=3)
    fig.tight_layout()
    if path is not None:
        savefig_atomic(fig, path, dpi=120)
    return fig


def drift_figure(ds: xr.Dataset, out: str | os.PathLike, *, dpi: int = 150) -> plt.Figure:
    """drift.png of a drift cube: v vs q and vs Φ with the theory q α sin(Φ − Φ0).

    Drawn by :func:`plot_velocity` for one (ω, γ, b, init, seed): the first combination with
    the most measured velocities (the others are logged).
    """
    if "v" not in ds:
        raise ValueError("drift_figure: the cube has no variable v (analysis.drift is off)")
    others = [a for a in ("omega", "gamma", "b", "init", "seed", "sweep") if a in ds.dims]
    best, best_n = None, -1
    for combo in itertools.product(*(ds[a].values for a in others)):
        sel = dict(zip(others, combo, strict=True))
        n = int(np.isfinite(ds["v"].sel(sel).values).sum())
        if n > best_n:
            best, best_n = sel, n
    if best_n <= 0:
        raise ValueError("drift_figure: no point of the cube has a measured velocity")
    if len(list(itertools.product(*(ds[a].values for a in others)))) > 1:
        log.info("drift.png shows %s (%d velocities); other combinations left out", best, best_n)
    sub = ds.sel(best)
    data = xr.Dataset(
        {"v": sub["v"].transpose("q", "Phi"), "stderr": sub["v_stderr"].transpose("q", "Phi")},
        attrs={k: float(best[k]) for k in ("omega", "gamma", "b")},
    )
    fig = plot_velocity(data)
    savefig_atomic(fig, out, dpi=dpi)
    plt.close(fig)
    return fig


def format_pm(value: float, err: float) -> str:
    """``value ± err`` with the error to two significant digits (value to the same place)."""
    if not (math.isfinite(err) and err > 0):
        return f"{value:.4g}"
    digits = max(0, 1 - math.floor(math.log10(err)))
    if digits > 8 or abs(value) >= 1e5 or (value != 0 and abs(value) < 1e-4):
        return f"{value:.3e} ± {err:.2e}"
    return f"{value:.{digits}f} ± {err:.{digits}f}"


_LABELS = {
    "stationary": ("forcing phase Φ [rad]", "stationary position X", "X = X_max sin(Φ − Φ0)"),
    "relaxation": ("time t", "subharmonic acceleration μ", "μ = μ0 exp(−t/τ) + offset"),
    "response": ("detuning Δf", "response amplitude X_m", "X_m = V0 / √(τ⁻² + (2πΔf)²)"),
}
_PARAM_TEX = {"mu0": "μ0", "Phi0": "Φ0", "X_max": "X_max", "tau": "τ", "alpha": "α"}


def plot_fit(
    data: dict[str, np.ndarray],
    result: Any,
    kind: str,
    *,
    title: str | None = None,
    path: str | os.PathLike | None = None,
) -> plt.Figure:
    """Measured data of ``kind`` and the fitted eq2_1 curve; values ± stderr in the legend."""
    if kind not in CSV_KINDS:
        raise DriftDataError(f"kind={kind!r}: one of {', '.join(CSV_KINDS)}")
    xname, yname = CSV_KINDS[kind]
    x, y = np.asarray(data[xname], float), np.asarray(data[yname], float)
    sig = data.get("sigma")
    v = result.values
    lo, hi = float(x.min()), float(x.max())
    if kind == "stationary":
        xx = np.linspace(min(lo, -math.pi), max(hi, math.pi), 300)
        yy = v["X_max"] * np.sin(xx - v["Phi0"])
    elif kind == "relaxation":
        xx = np.linspace(lo, hi, 300)
        yy = ex.relaxation(xx - lo, v["mu0"], v["tau"], v["offset"])
    else:
        pad = 0.05 * (hi - lo or 1.0)
        xx = np.linspace(lo - pad, hi + pad, 300)
        yy = ex.response_amplitude(xx, v["V0"], v["tau"])
    xl, yl, formula = _LABELS[kind]
    fitted = "\n".join(f"{_PARAM_TEX.get(k, k)} = {format_pm(v[k], result.stderr[k])}" for k in v)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax.errorbar(x, y, yerr=sig, fmt="o", color="C1", ms=6, capsize=2, label="measured")
    ax.plot(xx, yy, "-", color="C0", lw=1.5, label=f"fit (eq2_1): {formula}\n{fitted}")
    if kind == "stationary":
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_xticks([-math.pi, -math.pi / 2, 0, math.pi / 2, math.pi])
        ax.set_xticklabels(["−π", "−π/2", "0", "π/2", "π"])
    ax.set_xlabel(xl)
    ax.set_ylabel(yl)
    ax.set_title(title or f"{kind} fit (eq2_1)")
    ax.legend(fontsize=9, loc="best" if kind == "stationary" else "upper right")
    fig.tight_layout()
    if path is not None:
        savefig_atomic(fig, path, dpi=120)
    return fig


def plot_csv_fit(
    csv_path: str | os.PathLike,
    kind: str,
    *,
    q: float | None = None,
    tau: float | None = None,
    path: str | os.PathLike | None = None,
) -> tuple[plt.Figure, Any]:
    """:func:`pglsolver.analysis.lab_fits.fit_csv` then :func:`plot_fit`.

    Returns ``(figure, FitResult)``.
    """
    data, res = fit_csv(csv_path, kind, q=q, tau=tau)
    name = os.path.basename(os.fspath(csv_path))
    fig = plot_fit(data, res, kind, title=f"{kind} fit (eq2_1): {name}", path=path)
    return fig, res
