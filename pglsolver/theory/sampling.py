"""Phase-diagram lines 1-7 sampled for plots and study files (line 7 from fewer samples)."""

from __future__ import annotations

import logging

import numpy as np
import xarray as xr

from pglsolver.theory.lines import LINE_DESCRIPTIONS, phase_lines

log = logging.getLogger(__name__)


def sampled_phase_lines(omega: np.ndarray, b: float, line7_points: int = 9) -> xr.Dataset:
    """:func:`pglsolver.theory.lines.phase_lines` at ``omega``, line 7 from fewer samples.

    Line 7 (σ = 0) follows an interface in γ per ω (under a second each), so it is computed at
    ``line7_points`` values across the range and interpolated linearly onto ``omega``
    (NaN outside its outermost finite samples); lines 1–6 are evaluated at every ``omega``.
    """
    omega = np.asarray(omega, dtype=float)
    ds = phase_lines(omega, float(b), lines=(1, 2, 3, 4, 5, 6))
    coarse = np.linspace(omega.min(), omega.max(), max(2, min(line7_points, omega.size)))
    g7 = np.full(coarse.size, np.nan)
    for i, om in enumerate(coarse):  # one at a time: a failed BVP costs one sample, not the line
        try:
            g7[i] = phase_lines(coarse[i : i + 1], float(b), lines=(7,))["gamma"].values[0, 0]
        except (ArithmeticError, ValueError, RuntimeError) as exc:
            log.warning("line 7 at omega=%g, b=%g failed (%s): left out", om, b, exc)
    ok = np.isfinite(g7)
    fine = np.full(omega.shape, np.nan)
    if ok.sum() >= 2:
        inside = (omega >= coarse[ok].min()) & (omega <= coarse[ok].max())
        fine[inside] = np.interp(omega[inside], coarse[ok], g7[ok])
    ds7 = ds.isel(line=[0]).assign_coords(
        line=np.array([7], dtype=ds["line"].dtype),
        line_description=("line", [LINE_DESCRIPTIONS[7]]),
    )
    ds7["gamma"] = ds7["gamma"].copy(data=fine[None, :])
    out = xr.concat([ds, ds7], dim="line", data_vars="all", coords="different", compat="equals")
    out.attrs = {**ds.attrs, "line7_samples": int(coarse.size)}
    return out
