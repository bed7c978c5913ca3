"""Figures of the super-oscillon branch (files of ``pgl theory superoscillon-branch``).

* :func:`branch_figure`: A(0) and the spot's radius against gamma, stable parts solid and
  unstable ones dashed, folds marked, line 7 drawn; a zoom near line 7;
* :func:`profiles_figure`: A(r), B(r) at each fold;
* :func:`omega_figure`: branches at several omega against gamma - line 7, and the folds and the
  large-spot limit against omega;
* :func:`sup_osc_figure`: Fig. sup_osc: profile (A solid, B dashed) and the eigenfunction of the
  largest eigenvalue of given states.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from pglsolver.figures.style import provenance, save

__all__ = ["branch_figure", "omega_figure", "profiles_figure", "stability_runs", "sup_osc_figure"]


def stability_runs(ds: xr.Dataset) -> list[tuple[int, int, bool]]:
    """(start, stop, stable) index ranges of equal stability along the branch; points whose
    eigenvalues were not computed (NaN) take the stability of the previous computed point."""
    lam = ds["lam"].values
    st = ds["stable"].values.astype(bool)
    known = np.all(np.isfinite(lam), axis=1)
    cur = bool(st[np.argmax(known)]) if known.any() else False
    flags = []
    for k, s in zip(known, st, strict=True):
        cur = bool(s) if k else cur
        flags.append(cur)
    runs, start = [], 0
    for i in range(1, len(flags) + 1):
        if i == len(flags) or flags[i] != flags[start]:
            runs.append((start, min(i + 1, len(flags)), flags[start]))
            start = i
    return runs


def through_folds(ds: xr.Dataset, x: np.ndarray, y: np.ndarray, fx: np.ndarray,
                  fy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """The branch's samples (x, y) with the sample at each fold (``fold_point``) moved onto the
    fold's refined position (fx, fy): the drawn curve then ends at the fold's dot instead of
    a sample step short of it (~2e-4 in gamma, wide on a symlog axis)."""
    x, y = np.array(x, float), np.array(y, float)
    for j, i in enumerate(np.asarray(ds["fold_point"].values, int)):
        x[i], y[i] = fx[j], fy[j]
    return x, y


def _branch_lines(ax, ds, x, y, color="C0", label=None):
    for a, b, stable in stability_runs(ds):
        ax.plot(x[a:b], y[a:b], "-" if stable else "--", color=color, lw=1.4 if stable else 1.0,
                label=label if stable and label else None)  # fmt: skip
        label = None if stable else label


def branch_figure(ds: xr.Dataset, path: str | os.PathLike, zoom: float = 0.02) -> None:
    """A(0) and spot radius against gamma (solid: stable, dashed: unstable), folds (dots),
    line 7 (grey); right: the spot radius near line 7 (``zoom`` wide in gamma) with the fit
    gamma = gamma_inf + c / R^2 to the large spots when ``ds.attrs`` holds it."""
    g, g7 = ds["gamma"].values, float(ds.attrs["line7_gamma"])
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    for ax, var, lab in ((axes[0], "A0", "A(0)"), (axes[1], "spot_radius", "spot radius R"),
                         (axes[2], "spot_radius", "spot radius R")):  # fmt: skip
        _branch_lines(ax, ds, g, ds[var].values)
        fv = ds["A0"].values if var == "A0" else ds["spot_radius"].values
        fy = fv[ds["fold_point"].values] if ds.sizes["fold"] else []
        if var == "A0" and ds.sizes["fold"]:
            fA = ds["fold_A"].values
            fy = (9 * fA[:, 0] - fA[:, 1]) / 8
        elif ds.sizes["fold"]:
            fy = ds["fold_spot_radius"].values
        ax.plot(ds["fold_gamma"].values, fy, "o", color="C3", ms=5, label="folds")
        ax.axvline(g7, color="0.5", lw=1, label=f"line 7 ($\\gamma$ = {g7:.5f})")
        ax.set_xlabel(r"$\gamma$")
        ax.set_ylabel(lab)
    axes[2].set_xlim(g7 - 0.15 * zoom, g7 + zoom)
    near = (g > g7 - 0.15 * zoom) & (g < g7 + zoom)
    if near.any():
        axes[2].set_ylim(0, np.nanmax(ds["spot_radius"].values[near]) * 1.05)
    if "fit_c" in ds.attrs:
        R = np.linspace(4, np.nanmax(ds["spot_radius"].values), 300)
        axes[2].plot(ds.attrs["fit_gamma_inf"] + ds.attrs["fit_c"] / R**2, R, ":", color="C2",
                     label=rf"$\gamma_\infty + c/R^2$, $\gamma_\infty$ = "
                     rf"{ds.attrs['fit_gamma_inf']:.5f}")  # fmt: skip
    axes[2].set_title("near line 7")
    axes[0].plot([], [], "-", color="C0", label="stable")
    axes[0].plot([], [], "--", color="C0", label="unstable")
    axes[0].legend(fontsize=8)
    axes[2].legend(fontsize=8, loc="upper right")
    fig.suptitle(f"super-oscillon branch, $\\omega$ = {ds.attrs['omega']:g}, "
                 f"b = {ds.attrs['b']:g} (domain R = {ds.attrs['radius']:g})")  # fmt: skip
    save(fig, path, 90, provenance())


def _fold_name(ds: xr.Dataset, j: int) -> str:
    """"saddle-node" for a first fold of kind max (the branch's largest gamma), else "fold k"
    counting the folds after it, as docs/theory.md names them."""
    first_sn = ds.sizes["fold"] and str(ds["fold_kind"].values[0]) == "max"
    if first_sn and j == 0:
        return "saddle-node"
    return f"fold {j if first_sn else j + 1}"


def profiles_figure(ds: xr.Dataset, path: str | os.PathLike, rmax: float = 25.0) -> None:
    """A(r) (solid) and B(r) (dashed) at each fold of the branch, one panel per fold."""
    nf = max(ds.sizes["fold"], 1)
    fig, axes = plt.subplots(1, nf, figsize=(3.6 * nf, 3.2), constrained_layout=True,
                             squeeze=False)  # fmt: skip
    r = ds["r"].values
    keep = r <= rmax
    for j in range(ds.sizes["fold"]):
        ax = axes[0, j]
        ax.plot(r[keep], ds["fold_A"].values[j, keep], "-", color="C0", label="A")
        ax.plot(r[keep], ds["fold_B"].values[j, keep], "--", color="C1", label="B")
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_title(f"{_fold_name(ds, j)}: $\\gamma$ = {ds['fold_gamma'].values[j]:.5f} "
                     f"({ds['fold_kind'].values[j]})", fontsize=9)  # fmt: skip
        ax.set_xlabel("r")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(f"profiles at the folds, $\\omega$ = {ds.attrs['omega']:g}, b = {ds.attrs['b']:g}")
    save(fig, path, 90, provenance())


def omega_figure(
    branches: Sequence[xr.Dataset], table: Sequence[dict], path: str | os.PathLike
) -> None:
    """Left: spot radius against gamma - line 7 for each branch (one colour per omega). Right:
    the fold positions and the large-spot limit gamma_inf against omega, minus line 7.

    ``table`` rows: ``omega``, ``line7``, ``folds`` (gammas of the folds going down, in
    order), ``saddle`` (the saddle-node), ``gamma_inf``.
    """
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    for k, ds in enumerate(branches):
        g7 = float(ds.attrs["line7_gamma"])
        fx, fy = ds["fold_gamma"].values - g7, ds["fold_spot_radius"].values
        x, y = through_folds(ds, ds["gamma"].values - g7, ds["spot_radius"].values, fx, fy)
        _branch_lines(ax, ds, x, y, color=f"C{k}", label=f"$\\omega$ = {ds.attrs['omega']:g}")
        ax.plot(fx, fy, "o", color=f"C{k}", ms=4)
    ax.plot([], [], "o", color="0.3", ms=4, label="folds (in the branch's colour)")
    if branches and "fit_c" in branches[0].attrs:
        R = np.linspace(12, 80, 100)
        c = float(branches[0].attrs["fit_c"])
        ax.plot(c / R**2, R, ":", color="0.3", label=f"$\\gamma - \\gamma_7 = {c:.2f}/R^2$")
    ax.axvline(0, color="0.5", lw=1)
    ax.set_xscale("symlog", linthresh=1e-5)
    ax.set_xlabel(r"$\gamma - \gamma_7(\omega)$ (symlog, linear within $10^{-5}$)")
    ax.set_ylabel("spot radius R")
    ax.legend(fontsize=8)
    ax.set_title("branches (solid stable, dashed unstable)", fontsize=10)
    om = np.array([row["omega"] for row in table])
    nmax = max(len(row["folds"]) for row in table)
    for j in range(nmax):
        y = [row["folds"][j] - row["line7"] if len(row["folds"]) > j else np.nan for row in table]
        bx.plot(om, y, "o-", color=f"C{j}", label=f"fold {j + 1}")
    bx.plot(om, [row["gamma_inf"] - row["line7"] for row in table], "s-", color="k",
            label=r"large spots: $\gamma_\infty$")  # fmt: skip
    bx.axhline(0, color="0.5", lw=1, label="line 7")
    bx.set_yscale("symlog", linthresh=1e-5)
    bx.set_xlabel(r"$\omega$")
    bx.set_ylabel(r"$\gamma - \gamma_7(\omega)$ (symlog, linear within $10^{-5}$)")
    bx.legend(fontsize=8)
    bx.set_title("folds against line 7", fontsize=10)
    save(fig, path, 90, provenance())


def sup_osc_figure(states, modes, path: str | os.PathLike, rmax: float = 20.0) -> None:
    """Fig. sup_osc: for each state (a :class:`~pglsolver.theory.superoscillon.RadialSolution`)
    its profile (A solid, B dashed; top) and the eigenfunction of its largest eigenvalue
    (a :class:`~pglsolver.theory.superoscillon.RadialMode`; bottom)."""
    n = len(states)
    fig, axes = plt.subplots(2, n, figsize=(4.2 * n, 5.6), constrained_layout=True,
                             squeeze=False)  # fmt: skip
    for j, (sol, mode) in enumerate(zip(states, modes, strict=True)):
        keep = sol.r <= rmax
        a0 = (9 * sol.A[0] - sol.A[1]) / 8
        ax = axes[0, j]
        ax.plot(sol.r[keep], sol.A[keep], "-", color="C0", label="A")
        ax.plot(sol.r[keep], sol.B[keep], "--", color="C1", label="B")
        ax.axhline(0, color="0.7", lw=0.6)
        ax.set_title(f"$\\gamma$ = {sol.gamma:g}: A(0) = {a0:.3f}", fontsize=10)
        bx = axes[1, j]
        bx.plot(mode.r[keep], mode.vA[keep], "-", color="C0", label=r"$\delta A$")
        bx.plot(mode.r[keep], mode.vB[keep], "--", color="C1", label=r"$\delta B$")
        bx.axhline(0, color="0.7", lw=0.6)
        bx.set_title(f"eigenfunction, m = {mode.m}, $\\lambda$ = {mode.lam.real:.5f}",
                     fontsize=10)  # fmt: skip
        bx.set_xlabel("r")
    axes[0, 0].legend(fontsize=8)
    axes[1, 0].legend(fontsize=8)
    fig.suptitle(f"stable super-oscillons, $\\omega$ = {states[0].omega:g}, "
                 f"b = {states[0].b:g} (Fig. sup_osc)")  # fmt: skip
    save(fig, path, 90, provenance())
