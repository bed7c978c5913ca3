"""A run's file: the fields of the state, the diagnostics and snapshots gathered, provenance.

:func:`make_dataset` builds the run file (and a checkpoint, which is a run file with a
``checkpoint_step``) through :func:`pglsolver.io.run_dataset`, plus the time series that
trackers keep on their own dimension (:class:`Series`, e.g. the label history on
``label_time``); :func:`load_checkpoint` reads a checkpoint back, :func:`load_field` the state
(and the clock) of a run file to continue from (``--init PATH``). Both refuse, with a
:class:`ParameterError` naming the field, a file that is not what it should be.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pglsolver import NUMERICS_VERSION, __version__
from pglsolver._lazy import lazy_import
from pglsolver.errors import ParameterError, RunFileError
from pglsolver.io import read_psi, run_dataset
from pglsolver.numerics.diagnostics import DIAGNOSTICS
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import add_noise
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.params import INIT_KINDS, RunSpec
from pglsolver.numerics.steppers import SCHEMES

xr = lazy_import("xarray")  # imported on first use: runs step before it loads


@dataclass
class Series:
    """A time series a tracker keeps on its own dimension ``dim``: ``data[dim]`` holds the
    times, the other entries the variables (one value per time); ``attrs`` their CF attributes."""

    dim: str
    data: dict[str, list] = field(default_factory=dict)
    attrs: dict[str, dict] = field(default_factory=dict)


@dataclass
class History:
    """Diagnostics, snapshots and trackers' series so far (what a checkpoint stores besides the
    field)."""

    diag: dict[str, list[float]] = field(default_factory=lambda: {"time": []})
    snaps: dict[str, list[np.ndarray]] = field(default_factory=lambda: {"t_snap": []})
    series: dict[str, Series] = field(default_factory=dict)


def fields(spec: RunSpec, X: np.ndarray) -> dict[str, np.ndarray]:
    """The named fields of the state X in the run file (the model's
    :meth:`~pglsolver.numerics.models.base.Model.file_form`: ``psi_re``, ``psi_im`` (zero for
    sh1), then its other components, e.g. ``rho``)."""
    return MODELS[spec.model].file_form(X)


def spec_json(spec: RunSpec) -> str:
    """Canonical JSON of the spec: what a checkpoint must match to be resumed."""
    return json.dumps(spec.to_dict(), sort_keys=True)


def make_dataset(spec: RunSpec, X: np.ndarray, hist: History, attrs: dict) -> xr.Dataset:
    """The run file of state X with the history ``hist`` and extra attributes ``attrs``."""
    snaps = None
    if hist.snaps["t_snap"]:
        snaps = {k: np.array(v) for k, v in hist.snaps.items()}
    diag = {k: np.array(v) for k, v in hist.diag.items()} if hist.diag["time"] else None
    base = {
        "title": f"pglsolver run ({spec.model})",
        "source": f"pglsolver {__version__}",
        **spec.to_dict(),
        "stepper_citation": SCHEMES[spec.numerics.stepper].citation,
        "pglsolver_version": __version__,
        "numerics_version": NUMERICS_VERSION,
        "spec_json": spec_json(spec),
    }
    series = [(s.dim, s.data, s.attrs) for s in hist.series.values() if s.data.get(s.dim)]
    return run_dataset(
        fields(spec, X), (spec.domain.Lx, spec.domain.Ly), {**base, **attrs}, diag, snaps, series
    )


#: Dimensions of a run file that are not a tracker's series.
_OWN_DIMS = ("x", "y", "time", "t_snap")


def _check_box_attrs(path: str) -> None:
    """Refuse an init file whose box attributes ``Lx``/``Ly`` are not numbers (a file that
    cannot be opened is left to :func:`pglsolver.io.read_psi`, which says why)."""
    try:
        with xr.open_dataset(path, engine="netcdf4") as head:
            attrs = dict(head.attrs)
    except (OSError, ValueError):
        return
    for name in ("Lx", "Ly"):
        v = attrs.get(name)
        if v is None:
            continue
        if isinstance(v, (str, bytes)) or np.ndim(v) != 0 or not np.isfinite(v):
            raise ParameterError("init", path, f"attribute {name}={v!r} is not a number")


def load_field(path: str | os.PathLike, spec: RunSpec, grid: Grid) -> tuple[np.ndarray, float]:
    """(state, clock) from a run file (``--init PATH``): its mesh and box must be the run's.

    The clock is the file's ``t_reached`` (0 for a plain psi file): a continued run goes on
    from there. The spec's ``init.perturb`` > 0 adds that amplitude of its seeded noise
    (:func:`pglsolver.numerics.initial.add_noise`): a continued unstable state then leaves.
    The box comes from the numeric attributes ``Lx``/``Ly`` (else the coordinates); a string
    attribute is refused.
    """
    path = str(path)
    if not Path(path).exists():
        raise ParameterError(
            "init", path, f"is neither one of {', '.join(INIT_KINDS)} nor an existing run file"
        )
    _check_box_attrs(path)
    try:
        ds, psi, box = read_psi(path)
    except RunFileError as exc:
        raise ParameterError("init", path, f"cannot continue from it: {exc}") from None
    if psi.shape != grid.shape:
        raise ParameterError(
            "init",
            path,
            f"mesh {psi.shape[1]}x{psi.shape[0]} differs "
            f"from the run's {grid.shape[1]}x{grid.shape[0]}",
        )
    own = (spec.domain.Lx, spec.domain.Ly)
    if not np.allclose(box, own, rtol=1e-9, atol=0):
        raise ParameterError(
            "init", path, f"box {box[0]:g}x{box[1]:g} differs from the run's {own[0]:g}x{own[1]:g}"
        )
    t0 = _clock(ds.attrs.get("t_reached", 0.0), path)
    return add_noise(spec, grid, _state(spec, grid, ds, psi), spec.init.perturb), t0


def _clock(value: object, path: str) -> float:
    try:
        t0 = float(value)
    except (TypeError, ValueError):
        t0 = float("nan")
    if not np.isfinite(t0) or t0 < 0:
        raise ParameterError("init", path, f"attribute t_reached={value!r} is not a time >= 0")
    return t0


def _state(spec: RunSpec, grid: Grid, ds: xr.Dataset, psi: np.ndarray) -> np.ndarray:
    """The model's state X from the complex ψ of a file (its other components from the file,
    else uniform: ρ0 for ρ)."""
    model = MODELS[spec.model]
    own = [n for n in model.components if n not in ("psi_re", "psi_im")]
    others = {n: ds[n].values for n in own if n in ds}
    return model.from_file(psi, others, spec.params)


@dataclass
class Checkpoint:
    """What a checkpoint restores: the step, the state, the history, the clock and wall time."""

    step: int
    X: np.ndarray
    history: History
    t0: float
    wall_time: float


def load_checkpoint(path: Path, spec: RunSpec) -> Checkpoint:
    """The checkpoint at ``path``; refused (:class:`ParameterError` naming ``checkpoint``)
    unless it is a readable, complete checkpoint written by the same spec."""

    def refuse(reason: str) -> ParameterError:
        return ParameterError("checkpoint", str(path), f"{reason}; delete it or use another path")

    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except (OSError, ValueError, RuntimeError) as exc:
        raise refuse(f"is not a readable netCDF file ({exc})") from None
    if "checkpoint_step" not in ds.attrs:
        raise refuse("is not a checkpoint (no checkpoint_step): a finished run file?")
    if ds.attrs.get("spec_json") != spec_json(spec):
        raise refuse("was written by a run with other parameters")
    model = MODELS[spec.model]
    names = list(model.file_fields)
    try:
        X = np.array([ds[n].values for n in names])
        hist = History()
        if "time" in ds.coords:
            hist.diag = {"time": list(ds["time"].values)}
            hist.diag.update({k: list(ds[k].values) for k in DIAGNOSTICS})
        if "t_snap" in ds.coords:
            hist.snaps = {"t_snap": list(ds["t_snap"].values)}
            hist.snaps.update({n: list(ds[f"{n}_snap"].values) for n in names if f"{n}_snap" in ds})
        for dim in (d for d in ds.dims if d not in _OWN_DIMS):
            ser = Series(dim, attrs={dim: dict(ds[dim].attrs)})
            for name in (dim, *(v for v in ds.data_vars if ds[v].dims == (dim,))):
                ser.data[name] = list(ds[name].values)
                ser.attrs[name] = dict(ds[name].attrs)
            hist.series[dim] = ser
        step = int(ds.attrs["checkpoint_step"])
        t0, wall = float(ds.attrs.get("t_start", 0.0)), float(ds.attrs.get("wall_time", 0.0))
    except (KeyError, TypeError, ValueError) as exc:
        raise refuse(f"is incomplete ({type(exc).__name__}: {exc})") from None
    if X.shape[1:] != (spec.domain.Ny, spec.domain.Nx) or not np.all(np.isfinite(X)):
        raise refuse("holds no finite field of the run's mesh")
    X = X[[names.index(c) for c in model.components]]
    return Checkpoint(step, X, hist, t0, wall)
