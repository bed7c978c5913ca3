"""The run loop: advance the state from one tracker event to the next, then write the run file.

:func:`run` sets up the state (initial, continued or resumed from a checkpoint), the model and
its stepper, and the trackers (:mod:`pglsolver.numerics.trackers`): diagnostics, blow-up,
steady state, progress, snapshots, checkpoints. The loop asks them for their next event step,
advances to the nearest, and lets those that asked act; every event sits at an absolute step
number, so a resumed run takes exactly the steps of an uninterrupted one and ends with an
identical field. Requests that cannot end well are refused before any work
(:func:`check_request`).
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from pglsolver import __version__
from pglsolver._lazy import lazy_import
from pglsolver.errors import ParameterError
from pglsolver.io import history_line, write_atomic
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.models import build_model
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.runfile import History, load_checkpoint, load_field, make_dataset
from pglsolver.numerics.steppers import build_stepper
from pglsolver.numerics.trackers import (
    BlowUp,
    Checkpoints,
    DiagnosticsRecorder,
    Progress,
    RunState,
    Snapshots,
    SteadyState,
    Tracker,
)
from pglsolver.status import Status
from pglsolver.timing import process_age

xr = lazy_import("xarray")  # imported on first use: runs step before it loads

log = logging.getLogger(__name__)


_STARTED = False


def _log_startup() -> None:
    """Log, at the first run of a process, how long after its start the first step begins
    (``benchmarks/bench_resources.py`` and ``benchmarks/bench_solver.py`` read it)."""
    global _STARTED
    if not _STARTED:
        _STARTED = True
        age = process_age()
        if age is not None:
            cpu = time.process_time()  # the load-independent part of it
            log.info("first step %.3f s after the process started (%.3f s CPU)", age, cpu)


def advance(run: RunState, step: int, total: int, trackers: Sequence[Tracker]) -> int:
    """Advance ``run`` from ``step`` to ``total`` (or until a tracker stops it); the last step.

    Each pass asks every tracker for its next event, advances the state to the nearest one (or
    to ``total``), and lets the trackers that asked for it, and those acting at every event,
    handle it in list order.
    """
    while step < total and not any(t.stop for t in trackers):
        asks = [t.next_step(step) for t in trackers]
        nxt = min([total, *(a for a in asks if a is not None)])
        run.stepper.advance(run.X, nxt - step)
        step = nxt
        for tracker, ask in zip(trackers, asks, strict=True):
            if tracker.every_event or ask == step:
                tracker.handle(step, run)
    return step


def _same_file(a: Path, b: Path) -> bool:
    if a.exists() and b.exists():
        return os.path.samefile(a, b)
    return a.resolve() == b.resolve()


def check_request(
    spec: RunSpec, out: Path | None, ckpt: Path | None, trackers: Sequence[Tracker]
) -> None:
    """Refuse, before any work, a request that cannot end well (:class:`ParameterError`).

    Checkpoints without a checkpoint file, a checkpoint that is the output file (the run would
    delete its own result), and a ``label_every`` without the tracker that implements it.
    """
    num = spec.numerics
    if num.checkpoint_every is not None and ckpt is None:
        raise ParameterError(
            "checkpoint_every", num.checkpoint_every, "needs a checkpoint file (--checkpoint)"
        )
    if out is not None and ckpt is not None and _same_file(Path(out), ckpt):
        raise ParameterError(
            "checkpoint",
            str(ckpt),
            f"is the output file {str(out)!r} too: the run would remove its own result once "
            "written; give the checkpoint another path",
        )
    if num.label_every is not None and not any(t.settings_key == "label_every" for t in trackers):
        raise ParameterError(
            "label_every",
            num.label_every,
            "needs the label-stability tracker, which lives above numerics: pass "
            "trackers=pglsolver.analysis.convergence.trackers_for(spec)",
        )


def run(
    spec: RunSpec,
    *,
    out: str | os.PathLike | None = None,
    checkpoint: str | os.PathLike | None = None,
    progress: bool | None = None,
    trackers: Sequence[Tracker] = (),
) -> xr.Dataset:
    """Run ``spec`` to ``t_end`` or until a tracker stops it; return the run Dataset.

    ``out``: run file written atomically at the end. ``checkpoint``: file rewritten atomically
    every ``checkpoint_every``; if it exists when the run starts, the run resumes from it (its
    parameters must match) and ends identical to an uninterrupted run; it is removed once
    ``out`` is written. ``trackers``: more observers (e.g. the label-stability stop of
    :mod:`pglsolver.analysis.convergence`), acting after the built-in ones and before
    snapshots and checkpoints. A run continued from a run file starts its clock at that
    file's ``t_reached``. Raises :class:`ParameterError` on bad input (before any file is made)
    and :class:`BlowUpError` when the solution diverges.

    The run file's ``status`` is ``ok`` when a tracker stopped the run (``stop_reason``:
    its reason) or none has a criterion; else (``stop_reason = "t_end"``) the
    ``unmet_status`` of the last tracker that has one (``not_converged``, ``provisional``).
    """
    wall0 = time.perf_counter()
    num = spec.numerics
    ckpt = Path(checkpoint) if checkpoint is not None else None
    extra = list(trackers)
    check_request(spec, Path(out) if out is not None else None, ckpt, extra)
    grid = Grid(spec.domain)
    step, hist, t0, wall_before = 0, History(), 0.0, 0.0
    if ckpt is not None and ckpt.exists():  # the initial state (or its file) is not needed
        c = load_checkpoint(ckpt, spec)
        step, X, hist, t0, wall_before = c.step, c.X, c.history, c.t0, c.wall_time
        log.info("resuming from %s at t=%g", ckpt, t0 + step * num.dt)
    elif spec.init.is_file:
        X, t0 = load_field(spec.init.kind, spec, grid)
    else:
        X = make_initial(spec, grid)
    model = build_model(spec.model, spec.params, grid, num.field_setup)
    stepper = build_stepper(num.stepper, model, num.dt, contour_points=num.contour_points)
    state = RunState(spec, X, stepper, hist, t0=t0, wall_before=wall_before, wall_start=wall0)

    total = num.steps(num.t_end)
    steady = SteadyState(num, total)
    observers: list[Tracker] = [BlowUp(), DiagnosticsRecorder(spec, total), steady, *extra]
    observers.append(Progress(num, total, progress))
    if num.snapshot_every:
        observers.append(Snapshots(num.steps(num.snapshot_every)))
    if num.checkpoint_every and ckpt is not None:
        observers.append(Checkpoints(num.steps(num.checkpoint_every), total, ckpt))
    try:
        with np.errstate(all="ignore"):  # a blow-up must reach the BlowUp tracker, not raise
            for tracker in observers:
                tracker.start(step, state)
            _log_startup()
            step = advance(state, step, total, observers)
    finally:
        for tracker in observers:
            tracker.close()

    stopper = next((t for t in observers if t.stop), None)
    unmet = [t.unmet_status for t in observers if t.unmet_status is not None]
    attrs: dict[str, object] = {
        "status": Status.OK.value if stopper is not None or not unmet else unmet[-1],
        "stop_reason": stopper.stop_reason if stopper is not None else "t_end",
        "steady": int(steady.reached),
        "t_start": t0,
        "t_reached": state.time(step),
        "steps": step,
        "kernels_used": "numpy" if model.kern is None else "numba",
    }
    for tracker in observers:
        attrs.update(tracker.run_attrs())
    attrs["wall_time"] = state.wall_time()
    attrs["history"] = history_line(f"pglsolver {__version__} run")
    ds = make_dataset(spec, state.X, hist, attrs)
    if out is not None:
        write_atomic(ds, out)
        if ckpt is not None and ckpt.exists():
            ckpt.unlink()
    return ds
