"""Trackers: the observers of a run (diagnostics, steady state, blow-up, progress, files).

Each tracker says at which absolute step it next wants to act (:meth:`Tracker.next_step`) and
acts there (:meth:`Tracker.handle`); :func:`pglsolver.numerics.solver.run` only advances the
state from one such event to the next, so the events, and with them a run resumed from a
checkpoint, sit at the same step numbers as in an uninterrupted run. At an event the trackers
that asked for it act in list order; :class:`BlowUp` acts at every event, before anything is
stored. A tracker ends the run by setting :attr:`Tracker.stop` (its :attr:`Tracker.stop_reason`
becomes the run file's ``stop_reason``, the status ``ok``); a tracker with a stop criterion
names the status of a run that reached the cap without meeting it
(:attr:`Tracker.unmet_status`). Trackers hold no numerics. Times are ``t0 + step·dt``
(:meth:`RunState.time`): a run continued from a run file starts its clock at that file's time.
"""

from __future__ import annotations

import logging
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from pglsolver.errors import BlowUpError, ParameterError
from pglsolver.io import write_atomic
from pglsolver.numerics.diagnostics import diagnostics, sample_frame
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.params import Numerics, RunSpec
from pglsolver.numerics.runfile import History, fields, make_dataset
from pglsolver.numerics.steppers import Stepper
from pglsolver.status import Status

log = logging.getLogger(__name__)


@dataclass
class RunState:
    """What trackers observe: the spec, the state X (advanced in place), its stepper, history.

    ``sample`` is the latest diagnostics sample (set by :class:`DiagnosticsRecorder`);
    ``t0`` the time at step 0; ``wall_before`` the wall time of earlier segments of a run
    resumed from a checkpoint.
    """

    spec: RunSpec
    X: np.ndarray
    stepper: Stepper
    history: History
    sample: dict[str, float] | None = None
    t0: float = 0.0
    wall_before: float = 0.0
    wall_start: float = field(default_factory=time.perf_counter)

    def time(self, step: int) -> float:
        """The time of the absolute step ``step``: ``t0 + step·dt``."""
        return self.t0 + step * self.spec.numerics.dt

    def wall_time(self) -> float:
        """Wall-clock seconds of the run so far, over all its segments."""
        return self.wall_before + time.perf_counter() - self.wall_start


class Tracker:
    """An observer of a run; subclasses override what they need."""

    #: act at every event of the run, whoever asked for it
    every_event: bool = False
    #: set to end the run after the current event ...
    stop: bool = False
    #: ... for this reason (the run file's ``stop_reason``)
    stop_reason: str = ""
    #: status of a run that reached its cap without this tracker's criterion met (None: none)
    unmet_status: str | None = None
    #: the :class:`Numerics` field switching on the stop this tracker implements, if any
    settings_key: str | None = None

    def start(self, step: int, run: RunState) -> None:
        """Called once before the first step (``step`` > 0 when resumed from a checkpoint)."""

    def next_step(self, step: int) -> int | None:
        """The next absolute step after ``step`` at which to act; None: no events of its own."""
        return None

    def handle(self, step: int, run: RunState) -> None:
        """Act at ``step``."""

    def close(self) -> None:
        """Called once when the run ends, also on an error."""

    def run_attrs(self) -> dict[str, object]:
        """Global attributes this tracker adds to the run file."""
        return {}


def _next_multiple(step: int, every: int) -> int:
    return (step // every + 1) * every


class OnDiagnostics(Tracker):
    """Acts at each diagnostics time (every ``every`` steps) and at the last step ``total``."""

    def __init__(self, every: int, total: int) -> None:
        self.every, self.total = every, total

    def next_step(self, step: int) -> int | None:
        return min(_next_multiple(step, self.every), self.total)


class DiagnosticsRecorder(OnDiagnostics):
    """Records the diagnostics time series (:data:`~pglsolver.numerics.diagnostics.DIAGNOSTICS`)."""

    def __init__(self, spec: RunSpec, total: int) -> None:
        super().__init__(spec.numerics.steps(spec.numerics.diag_every), total)
        self.frame = sample_frame(spec)

    def start(self, step: int, run: RunState) -> None:
        if step == 0 and not run.history.diag["time"]:
            self.handle(0, run)

    def handle(self, step: int, run: RunState) -> None:
        st = run.stepper
        d = diagnostics(run.spec, run.X, st.time_derivative(run.X), self.frame, st.kern)
        diag = run.history.diag
        diag["time"].append(run.time(step))
        for k, v in d.items():
            diag.setdefault(k, []).append(v)
        run.sample = d


class SteadyState(OnDiagnostics):
    """Stops the run once the rate stayed below ``steady_tol`` for ``steady_window`` time units.

    Observes the samples taken after the start; on resuming it replays those of the checkpoint.
    """

    stop_reason = "steady"

    def __init__(self, num: Numerics, total: int) -> None:
        super().__init__(num.steps(num.diag_every), total)
        self.tol, self.window = num.steady_tol, num.steady_window
        self.since: float | None = None
        self.reached = False
        self.unmet_status = None if self.tol is None else Status.NOT_CONVERGED.value

    def next_step(self, step: int) -> int | None:
        return None if self.tol is None else super().next_step(step)

    def start(self, step: int, run: RunState) -> None:
        diag = run.history.diag
        if self.tol is not None:  # the first sample is the one taken before the first step
            for t, rate in zip(diag["time"][1:], diag.get("rate", [])[1:], strict=True):
                self.observe(t, rate)

    def handle(self, step: int, run: RunState) -> None:
        self.observe(run.time(step), run.sample["rate"])

    def observe(self, t: float, rate: float) -> None:
        """Take the rate sampled at time t."""
        if rate < self.tol:
            self.since = t if self.since is None else self.since
            self.reached = t - self.since >= self.window - 1e-9
        else:
            self.since, self.reached = None, False
        self.stop = self.reached


class BlowUp(Tracker):
    """Raises :class:`BlowUpError` when the field is non-finite or exceeds ``max_amplitude``."""

    every_event = True

    def handle(self, step: int, run: RunState) -> None:
        X, spec = run.X, run.spec
        n = spec.numerics
        amax = float(np.max(np.abs(X))) if np.all(np.isfinite(X)) else math.inf
        if amax > n.max_amplitude:
            p = ", ".join(f"{k}={v}" for k, v in vars(spec.params).items())
            hint = "try a smaller dt"
            try:  # a blow-up of the model itself (eq. w) is no matter of dt
                MODELS[spec.model].check_start(spec.params, spec.domain.Lx * spec.domain.Ly,
                                               "noise")  # fmt: skip
            except ParameterError as exc:
                hint = f"{exc.field}={exc.value}: {exc.reason}"
            raise BlowUpError(
                f"solution blew up at t={run.time(step):.6g} (max|field|={amax:.3g} > "
                f"max_amplitude={n.max_amplitude:g}): model={spec.model} {p}, stepper={n.stepper}, "
                f"dt={n.dt}; {hint}"
            )


class Progress(OnDiagnostics):
    """tqdm bar on a terminal, a log line every 10 % otherwise (batch jobs)."""

    def __init__(self, num: Numerics, total: int, enabled: bool | None) -> None:
        super().__init__(num.steps(num.diag_every), total)
        self.enabled = sys.stderr.isatty() if enabled is None else enabled
        self.bar = None

    def start(self, step: int, run: RunState) -> None:
        if self.enabled:
            from tqdm import tqdm  # optional at import time: only a terminal needs it

            self.bar = tqdm(total=self.total, initial=step, unit="step", leave=False)
        self.last = step
        self.next_log = (step * 10 // self.total + 1) * self.total // 10

    def handle(self, step: int, run: RunState) -> None:
        diag = run.sample
        if self.bar is not None:
            self.bar.update(step - self.last)
            self.bar.set_postfix(t=f"{run.time(step):.4g}", rate=f"{diag['rate']:.2e}")
        elif step >= self.next_log:
            log.info(
                "t=%.6g (%d%%) rate=%.3e <|psi|^2>=%.4g",
                run.time(step),
                100 * step // self.total,
                diag["rate"],
                diag["mean_abs2"],
            )
            self.next_log = (step * 10 // self.total + 1) * self.total // 10
        self.last = step

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


class Snapshots(Tracker):
    """Stores the fields every ``every`` steps (the run file's dim ``t_snap``)."""

    def __init__(self, every: int) -> None:
        self.every = every

    def next_step(self, step: int) -> int | None:
        return _next_multiple(step, self.every)

    def handle(self, step: int, run: RunState) -> None:
        snaps = run.history.snaps
        snaps["t_snap"].append(run.time(step))
        for k, v in fields(run.spec, run.X).items():
            snaps.setdefault(k, []).append(v.copy())


class Checkpoints(Tracker):
    """Rewrites ``path`` atomically every ``every`` steps before the last one ``total``.

    A checkpoint is a run file with ``checkpoint_step``, the clock's ``t_start`` and the wall
    time of the run so far (``wall_time``, summed over the segments of a resumed run).
    """

    def __init__(self, every: int, total: int, path: Path) -> None:
        self.every, self.total, self.path = every, total, path

    def next_step(self, step: int) -> int | None:
        nxt = _next_multiple(step, self.every)
        return nxt if nxt < self.total else None

    def handle(self, step: int, run: RunState) -> None:
        attrs = {"checkpoint_step": step, "t_start": run.t0, "wall_time": run.wall_time()}
        ds = make_dataset(run.spec, run.X, run.history, attrs)
        write_atomic(ds, self.path)


__all__ = [
    "BlowUp",
    "Checkpoints",
    "DiagnosticsRecorder",
    "OnDiagnostics",
    "Progress",
    "RunState",
    "Snapshots",
    "SteadyState",
    "Tracker",
]
