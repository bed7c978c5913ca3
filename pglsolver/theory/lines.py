"""The phase-diagram lines 1-7 (Fig. phase) as an xarray Dataset, and its atomic netCDF write."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from pglsolver import __version__
from pglsolver.cf import CONVENTIONS
from pglsolver.theory._common import TheoryError, finite_array, finite_scalar
from pglsolver.theory.amplitude import line4, line5, line6
from pglsolver.theory.interface import line7
from pglsolver.theory.linear import line1, line2, line3

__all__ = ["LINE_DESCRIPTIONS", "parse_range", "phase_lines", "write_phase_lines"]

#: What each line of Fig. phase is (index 1-7).
LINE_DESCRIPTIONS: dict[int, str] = {
    1: "onset of patterns from psi=0 (cond1; s=1 where b*omega<=1)",
    2: "s=1: flat states appear (eq2a/eq2b)",
    3: "s=s_c: flat states stable above (sc, kc)",
    4: "s=s_c-eps_R: stripes stable below (eq14, coef, improved estimate)",
    5: "s=s_c-eps_B: hexagons stable above (eq14, coef, improved estimate)",
    6: "s=s_c-eps_A: hexagons exist below (eq14, coef, improved estimate)",
    7: "sigma=0 of the single straight wall: interfaces unstable below (coef3); near line 3 "
    "int_s also has bound states of three or more walls, unstable in 1-D, not used here",
}


def phase_lines(omega, b: float, lines: tuple[int, ...] = (1, 2, 3, 4, 5, 6, 7)) -> xr.Dataset:
    """Dataset with ``gamma(line, omega)`` of the lines of Fig. phase at dispersion ratio b.

    ``gamma`` is NaN where a line does not exist. Lines 4-6 use the improved estimate of
    :func:`pglsolver.theory.amplitude.hexagon_line`; line 7 is the zero of coef3's sigma on the
    single straight wall (:func:`pglsolver.theory.interface.line7`).
    CF attributes (:data:`pglsolver.cf.CONVENTIONS`); a string coordinate ``line_description``
    names each line.
    """
    om = finite_array("omega", omega)
    if om.ndim != 1 or om.size == 0:
        raise TheoryError(f"omega={omega!r}: must be a non-empty 1-D array")
    b = finite_scalar("b", b)
    for ln in lines:
        if ln not in LINE_DESCRIPTIONS:
            raise TheoryError(f"lines={lines!r}: line {ln!r} is not one of 1..7")
    funcs = {1: line1, 2: line2, 3: line3, 4: line4, 5: line5, 6: line6, 7: line7}
    gamma = np.vstack([np.asarray(funcs[ln](om, b), dtype=float) for ln in lines])
    ds = xr.Dataset(
        {
            "gamma": (
                ("line", "omega"),
                gamma,
                {
                    "long_name": "forcing amplitude gamma on phase-diagram line",
                    "units": "1",
                    "comment": "NaN where the line does not exist",
                },
            )
        },
        coords={
            "line": ("line", np.asarray(lines, dtype=np.int32), {"long_name": "line number"}),
            "omega": ("omega", om, {"long_name": "detuning omega", "units": "1"}),
            "line_description": (
                "line",
                np.array([LINE_DESCRIPTIONS[ln] for ln in lines], dtype=object),
                {"long_name": "meaning of each phase-diagram line"},
            ),
        },
        attrs={
            "Conventions": CONVENTIONS,
            "title": "Phase-diagram lines of the parametric Ginzburg-Landau equation (Fig. phase)",
            "source": f"pglsolver.theory.phase_lines, pglsolver {__version__}",
            "b": b,
            "references": "Blair, Aranson et al., High-acceleration patterns in thin vibrated "
            "granular layers; corrections in docs/theory.md",
        },
    )
    return ds


def write_phase_lines(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write :func:`phase_lines` output atomically (temp file in the target dir, os.replace)."""
    from pglsolver.io import history_line, write_atomic

    ds = ds.copy()
    ds.attrs["history"] = history_line("pgl theory")
    return write_atomic(ds, path, encoding={"line_description": {"dtype": str}})


def parse_range(text: str) -> np.ndarray:
    """``"start:stop:count"`` -> ``numpy.linspace(start, stop, count)``; a single number -> [x]."""
    parts = str(text).split(":")
    try:
        if len(parts) == 1:
            vals = np.array([float(parts[0])])
        elif len(parts) == 3:
            n = int(parts[2])
            if n < 1:
                raise ValueError
            vals = np.linspace(float(parts[0]), float(parts[1]), n)
        else:
            raise ValueError
    except ValueError as exc:
        raise TheoryError(f"omega={text!r}: expected start:stop:count or a number") from exc
    return finite_array("omega", vals)
