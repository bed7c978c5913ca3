"""Interface drift under subharmonic forcing (eq_11, speed): measured from runs, and theory.

Measurement (:func:`interface_velocity`). A run started from ``init: interface`` holds two
straight interfaces along y in a periodic box: one rising from A = −R to +R, one falling,
R = √(s−1), A = Re(ψ e^{−iθ}) the phase-locked part (θ = ½ atan2(ω, s)). Under the forcing
q e^{iΦ} the rising interface moves at v along +x and its mirror image at −v, so the length
l₊ of the + domain changes at −2v and the spatial mean of A,
``<A> = R (2 l₊ − Lx) / Lx``, changes at ``d<A>/dt = −4 R v / Lx``. Hence

    v = −Lx / (4R) · d<A>/dt,

with the slope of the diagnostic ``mean_locked(t)`` fitted by least squares over the late part
of the run (after the initial tanh profile has relaxed to the interface of int_s). The constant
O(q) shift of the flat states is the same for both and cancels in the slope; A₊ − A₋ = 2R + O(q²).

Geometry assumption: two flat domains separated by two straight interfaces along y (quasi-1D
box), no other structure. Runs that do not fit are rejected with :class:`GeometryError`:
``frac_plus + frac_minus`` (the area where |A| > R/2) far from 1, a domain that (nearly)
vanished in the fit window, or — where the final field is stored — not exactly two sign changes
of A along x in every row, or interfaces that are not straight along y.

Theory (:func:`theory_velocity`): ``v = q α sin(Φ − Φ0)`` (speed) with α, Φ0 from
:func:`pglsolver.theory.interface.drift` (Φ and Φ0 in the ψ frame of eq1/eq_11).

Fits of measured lab data (eq2_1, CSV files): :mod:`pglsolver.analysis.lab_fits`.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import xarray as xr

from pglsolver.errors import PglError
from pglsolver.numerics.models import DEFAULT_MODEL, is_eq1
from pglsolver.theory.interface import drift, interface_fd
from pglsolver.theory.linear import flat_state

__all__ = [
    "DriftDataError",
    "GeometryError",
    "Measurement",
    "Velocity",
    "interface_velocity",
    "measure",
    "theory_drift",
    "theory_velocity",
]


class DriftDataError(PglError, ValueError):
    """A run file or data file that cannot give a drift measurement or fit; names the file."""


class GeometryError(DriftDataError):
    """A run whose state is not two flat domains separated by two straight interfaces along y."""


class Velocity(NamedTuple):
    """Measured interface velocity and its least-squares standard error."""

    v: float
    stderr: float


@dataclass(frozen=True)
class Measurement:
    """One measured velocity with the run's parameters (ψ frame of eq_11) and the fit window."""

    v: float
    stderr: float
    omega: float
    gamma: float
    b: float
    q: float
    Phi: float
    t_min: float
    n_samples: int
    source: str = ""

    @property
    def theory(self) -> float:
        """q α sin(Φ − Φ0) of the theory at this run's parameters (speed)."""
        return float(theory_velocity(self.omega, self.gamma, self.b, self.q, self.Phi))


_REQUIRED_DIAG = ("mean_locked", "frac_plus", "frac_minus")
_REQUIRED_ATTRS = ("omega", "gamma", "b", "q", "Phi", "Lx")


def _open(ds_or_path: xr.Dataset | str | os.PathLike) -> tuple[xr.Dataset, str]:
    if isinstance(ds_or_path, xr.Dataset):
        return ds_or_path, str(ds_or_path.attrs.get("title", "<dataset>"))
    path = Path(ds_or_path)
    if not path.is_file():
        raise DriftDataError(f"{path}: no such run file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            return ds.load(), str(path)
    except (OSError, ValueError) as exc:
        raise DriftDataError(f"{path}: not a readable netCDF run file ({exc})") from None


def _attrs(ds: xr.Dataset, name: str) -> dict[str, float]:
    if not is_eq1(ds.attrs.get("model", DEFAULT_MODEL)):
        raise DriftDataError(
            f"{name}: model={ds.attrs.get('model')!r}; drift needs a pgle run (eq1 with eq_11)"
        )
    missing = [k for k in _REQUIRED_ATTRS if k not in ds.attrs]
    if missing:
        raise DriftDataError(f"{name}: run file lacks the attributes {', '.join(missing)}")
    return {k: float(ds.attrs[k]) for k in _REQUIRED_ATTRS}


def _check_field(ds: xr.Dataset, name: str, R: float, theta: float) -> None:
    """Final field (if stored): two sign changes of A per row, straight along y."""
    if "psi_re" not in ds or "psi_im" not in ds or ds["psi_re"].dims != ("y", "x"):
        return
    A = ds["psi_re"].values * math.cos(theta) + ds["psi_im"].values * math.sin(theta)
    sgn = np.sign(A)
    sgn[sgn == 0] = 1
    changes = np.sum(sgn != np.roll(sgn, -1, axis=1), axis=1)  # periodic in x
    if np.any(changes != 2):
        raise GeometryError(
            f"{name}: the final field has {int(changes.min())}-{int(changes.max())} sign changes "
            "of A = Re(psi e^-i theta) along x per row; the measurement needs exactly two "
            "straight interfaces along y"
        )
    # straight: each interface sits at the same x in every row (periodic spread of its cell)
    nx = A.shape[1]
    for step, label in ((1, "rising"), (-1, "falling")):
        rows, cols = np.nonzero((sgn == -step) & (np.roll(sgn, -1, axis=1) == step))
        z = np.exp(2j * np.pi * cols / nx)
        spread = np.abs(np.angle(z / np.mean(z))) * nx / (2 * np.pi)
        if rows.size and spread.max() > max(2.0, 0.02 * nx):
            raise GeometryError(
                f"{name}: the interfaces are not straight along y (the {label} one moves by "
                f"{spread.max():.0f} of {nx} cells between rows)"
            )


def _fit_slope(t: np.ndarray, m: np.ndarray) -> tuple[float, float]:
    """Least-squares slope and its standard error (residual variance with n − 2 dof)."""
    tc = t - t.mean()
    sxx = float(np.sum(tc * tc))
    slope = float(np.sum(tc * (m - m.mean())) / sxx)
    resid = m - m.mean() - slope * tc
    var = float(np.sum(resid * resid)) / (t.size - 2)
    return slope, math.sqrt(var / sxx)


def measure(
    ds_or_path: xr.Dataset | str | os.PathLike,
    *,
    t_min: float | None = None,
    late: float = 0.5,
    min_points: int = 5,
    coverage_tol: float = 0.1,
    min_domain: float = 0.05,
) -> Measurement:
    """Interface velocity v of a two-interface run (eq_11, speed) with the run's parameters.

    Parameters
    ----------
    ds_or_path
        A run file written by :func:`pglsolver.numerics.solver.run` (or its Dataset).
    t_min
        Fit ``mean_locked`` for t ≥ t_min; default: the last ``late`` fraction of the record.
    min_points
        Fewer samples in the fit window raise :class:`DriftDataError`.
    coverage_tol
        Reject (:class:`GeometryError`) when ``frac_plus + frac_minus < 1 − coverage_tol``
        anywhere in the window: the box is not two flat domains with thin interfaces.
    min_domain
        Reject when either domain covers less than this fraction of the box in the window
        (the interfaces are about to meet; v is no longer that of a free interface).

    Returns
    -------
    Measurement
        ``v = −Lx/(4R) · slope`` (see the module docstring) and its standard error.
    """
    ds, name = _open(ds_or_path)
    p = _attrs(ds, name)
    missing = [k for k in _REQUIRED_DIAG if k not in ds]
    if "time" not in ds.coords or missing:
        raise DriftDataError(
            f"{name}: run file lacks the diagnostics {', '.join(missing or ['time'])} "
            "(run with diag_every set)"
        )
    try:
        R, theta = flat_state(p["omega"], p["gamma"])  # eq1: R = sqrt(s - 1), theta (TheoryError)
    except PglError as exc:
        raise GeometryError(f"{name}: no flat domains at these parameters ({exc})") from None
    t = np.asarray(ds["time"].values, float)
    if t_min is None:
        if not 0 < late <= 1:
            raise DriftDataError(f"late={late!r}: must be in (0, 1]")
        t_min = float(t[-1] - late * (t[-1] - t[0])) if t.size else 0.0
    sel = t >= t_min - 1e-12
    n = int(sel.sum())
    if n < max(3, min_points):
        raise DriftDataError(
            f"{name}: only {n} diagnostics samples at t >= {t_min:g} (need {max(3, min_points)}); "
            "run longer or sample more often (diag_every)"
        )
    fp = np.asarray(ds["frac_plus"].values, float)[sel]
    fm = np.asarray(ds["frac_minus"].values, float)[sel]
    cover = fp + fm
    if not np.all(np.isfinite(cover)) or np.min(cover) < 1 - coverage_tol:
        raise GeometryError(
            f"{name}: frac_plus + frac_minus = {np.nanmin(cover):.3f} at t >= {t_min:g} "
            f"(< {1 - coverage_tol:g}): not two flat domains separated by thin interfaces"
        )
    if min(fp.min(), fm.min()) < min_domain:
        raise GeometryError(
            f"{name}: a domain shrank to {min(fp.min(), fm.min()):.3f} of the box at "
            f"t >= {t_min:g} (< {min_domain:g}): the interfaces meet; use an earlier window"
        )
    _check_field(ds, name, R, theta)
    m = np.asarray(ds["mean_locked"].values, float)[sel]
    if not np.all(np.isfinite(m)):
        raise DriftDataError(f"{name}: mean_locked is not finite in the fit window")
    slope, se = _fit_slope(t[sel], m)
    scale = p["Lx"] / (4.0 * R)
    return Measurement(
        v=-scale * slope,
        stderr=scale * se,
        omega=p["omega"],
        gamma=p["gamma"],
        b=p["b"],
        q=p["q"],
        Phi=p["Phi"],
        t_min=float(t_min),
        n_samples=n,
        source=name,
    )


def interface_velocity(ds_or_path: xr.Dataset | str | os.PathLike, **kw: Any) -> Velocity:
    """(v, stderr) of the rising interface of a two-interface run, from its diagnostics.

    ``v = −Lx/(4R) d<A>/dt`` (speed; geometry and rejections: module docstring and
    :func:`measure`, which takes the same keywords).
    """
    m = measure(ds_or_path, **kw)
    return Velocity(m.v, m.stderr)


@lru_cache(maxsize=64)
def theory_drift(omega: float, gamma: float, b: float):
    """:class:`pglsolver.theory.interface.Drift` (α, Φ0) at (ω, γ, b), cached (speed)."""
    return drift(interface_fd(float(omega), float(gamma), float(b)))


def theory_velocity(omega: float, gamma: float, b: float, q: Any, Phi: Any) -> Any:
    """Theory drift ``v = q α sin(Φ − Φ0)`` (speed); q, Φ broadcast (Φ in the ψ frame)."""
    d = theory_drift(float(omega), float(gamma), float(b))
    v = d.velocity(q, Phi)
    return float(v) if np.ndim(v) == 0 else v
