"""Runs as sequences: a study kind whose points are single runs with given snapshot times.

A sequence is a flat run mapping (the keys of :meth:`pglsolver.numerics.params.RunSpec.from_dict`)
plus the times at which the field is kept (the paper's panels, e.g. Fig. interf_fig at
t = 1000, 1600, 2300, 4640) and a time step for a series of simple measures taken during the
run: the classifier's label, the wall length (``interface_length`` times the box area) and
the minority fraction (``frac_minor``). The run file keeps the snapshots on ``t_snap``
(``psi_re_snap``, ``psi_im_snap``, as ``--snapshot-every`` does) and the series on
``t_series`` (``series_pattern``, ``series_wall_length``, ``series_frac_minor``).

The snapshots are taken by :class:`SnapshotTimes` and the series by :class:`MeasureSeries`,
trackers handed to :func:`pglsolver.numerics.solver.run` (observers, not code in its loop).
The workflow's paper rules (workflow/rules/paper.smk) run one job per sequence.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

from pglsolver.errors import ParameterError
from pglsolver.numerics.models import is_eq1
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.runfile import fields
from pglsolver.numerics.trackers import RunState, Tracker

__all__ = [
    "MeasureSeries",
    "SnapshotTimes",
    "run_sequence",
    "sequence_spec",
]

#: Series variables of a sequence's run file (name: (long_name, units)).
SERIES_VARS = {
    "series_pattern": ("classifier label (pglsolver.analysis.patterns flag value)", "1"),
    "series_confidence": ("classifier confidence", "1"),
    "series_wall_length": ("length of the A = 0 lines (interface_length x box area)", "1"),
    "series_frac_minor": ("area fraction of the minority phase", "1"),
}


class SnapshotTimes(Tracker):
    """Stores the fields at the given run times (absolute, on the run's clock): the run file's
    ``t_snap``. A time between steps is taken at the nearest step."""

    def __init__(self, times: Sequence[float]) -> None:
        self.times = sorted(float(t) for t in times)
        self.steps: list[int] = []

    def start(self, step: int, run: RunState) -> None:
        dt = run.spec.numerics.dt
        self.steps = sorted({round((t - run.t0) / dt) for t in self.times})

    def next_step(self, step: int) -> int | None:
        return next((s for s in self.steps if s > step), None)

    def handle(self, step: int, run: RunState) -> None:
        snaps = run.history.snaps
        snaps["t_snap"].append(run.time(step))
        for k, v in fields(run.spec, run.X).items():
            snaps.setdefault(k, []).append(v.copy())


class MeasureSeries(Tracker):
    """Every ``every`` steps: the classifier's label of the field and its wall length and
    minority fraction (:func:`pglsolver.analysis.classify.classify`; eq1's flat-state
    amplitude is used for a pgle run)."""

    def __init__(self, every: int) -> None:
        self.every = every
        self.rows: list[tuple[float, int, float, float, float]] = []

    def next_step(self, step: int) -> int | None:
        return (step // self.every + 1) * self.every

    def handle(self, step: int, run: RunState) -> None:
        from pglsolver.analysis.classify import classify
        from pglsolver.analysis.patterns import pattern_code

        spec = run.spec
        f = fields(spec, run.X)
        psi = f["psi_re"] + 1j * f["psi_im"]
        box = (spec.domain.Lx, spec.domain.Ly)
        eq1 = {}
        if is_eq1(spec.model):
            p = spec.params
            eq1 = {"omega": p.omega, "gamma": p.gamma, "b": p.b}
        lab = classify(psi, box, **eq1)
        area = box[0] * box[1]
        self.rows.append((run.time(step), pattern_code(lab.pattern), lab.confidence,
                          lab.features["interface_length"] * area,
                          lab.features["frac_minor"]))  # fmt: skip


def sequence_spec(run: Mapping[str, Any], times: Sequence[float]) -> RunSpec:
    """The RunSpec of a sequence: ``run`` with ``t_end`` = the last snapshot time unless given
    (a run continued from a run file, ``init: PATH``, must give ``t_end``: its clock starts at
    the file's ``t_reached``).

    Raises :class:`ParameterError` (field ``snapshot_times``) for no times, a time that is not
    positive or one beyond ``t_end``."""
    times = [float(t) for t in times]
    if not times:
        raise ParameterError("snapshot_times", times, "must list at least one time")
    bad = [t for t in times if not np.isfinite(t) or t <= 0]
    if bad:
        raise ParameterError("snapshot_times", bad[0], "must be a positive time")
    flat = dict(run)
    flat.setdefault("t_end", max(times))
    spec = RunSpec.from_dict(flat)
    # a run continued from a file starts its clock at the file's t_reached: run_sequence checks
    if not spec.init.is_file and max(times) > spec.numerics.t_end + 1e-9:
        raise ParameterError("snapshot_times", max(times),
                             f"must not exceed t_end={spec.numerics.t_end}")  # fmt: skip
    return spec


def run_sequence(
    run: Mapping[str, Any],
    times: Sequence[float],
    out: str | os.PathLike | None = None,
    *,
    series_every: float | None = None,
) -> xr.Dataset:
    """Solve the sequence (``run`` with snapshots at ``times``; a series of label, wall length
    and minority fraction every ``series_every``, None: none) and write its run file ``out``
    atomically. Returns the run Dataset."""
    from pglsolver.io import write_atomic
    from pglsolver.numerics.solver import run as solve

    spec = sequence_spec(run, times)
    trackers: list[Tracker] = [SnapshotTimes(times)]
    series = None
    if series_every is not None:
        if not series_every > 0:
            raise ParameterError("series_every", series_every, "must be positive")
        series = MeasureSeries(spec.numerics.steps(series_every))
        trackers.append(series)
    ds = solve(spec, trackers=trackers)
    if ds.sizes.get("t_snap", 0) != len(set(times)):
        raise ParameterError("snapshot_times", sorted(times), f"not all within the run, "
                             f"t = {ds.attrs['t_start']:g} to {ds.attrs['t_reached']:g}")
    ds.attrs["snapshot_times"] = np.asarray(sorted(float(t) for t in times))
    if series is not None:
        rows = np.array(series.rows, dtype=float).reshape(-1, 5)
        ds = ds.assign_coords(t_series=("t_series", rows[:, 0], {"long_name": "time",
                                                                 "units": "1"}))  # fmt: skip
        for j, (name, (long_name, units)) in enumerate(SERIES_VARS.items(), start=1):
            ds[name] = ("t_series", rows[:, j], {"long_name": long_name, "units": units})
    if out is not None:
        write_atomic(ds, out)
    return ds
