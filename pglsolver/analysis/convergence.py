"""The label-stability stop: classify during a run, stop once the label has settled.

Labyrinths and interfaces coarsen for ever, so the rate ‖∂tψ‖/‖ψ‖ rarely falls below a steady
tolerance; what a phase diagram needs is a label that no longer changes. :class:`LabelStability`
(a :class:`~pglsolver.numerics.trackers.Tracker`; the classifier is above numerics, so it lives
here) classifies the field every ``label_every`` time units with
:func:`pglsolver.analysis.classify.classify` (the run's ω, γ, b; θ for other models) and stops
the run once, over a window of W time units, the label stayed the same and its confidence and the
deciding features :data:`SETTLE_FEATURES` stayed within ``label_tol``. A run that reaches its
``t_end`` cap first is ``provisional``. The history (time, class, confidence, features) is kept
on the run file's ``label_time`` dimension, and in checkpoints, so a resumed run decides as an
uninterrupted one.

The window is the dynamics' own time scale: W = max(``label_window``,
``label_window_factor`` · τ), τ = 1/|σ| with σ the largest linear growth rate of the point's
base state over the box's modes (the flat state, eq4, where s > 1; ψ = 0, cond1, below). Over
W a linear perturbation changes by e^{W/τ} ≥ e^10 at the default factor 10: the seeded noise
has either saturated or decayed below 1e-6 of the field, so a label that held over W is not a
transient (|ψ|² changes by e^{2W/τ} ≥ e^20: a pattern rising from below the classifier's
"none" threshold cannot stay "none" over W). Near the lines σ → 0 and W grows without bound:
critical slowing down, and the cap rightly calls the point provisional. ``label_window`` is a
floor for points far from any line (it also covers the nonlinear stage, which no linear rate
describes); q, the non-local term and the interface modes are left out of σ (an interface BVP
per point costs more than the run).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from pglsolver.analysis.classify import (
    ClassifierSettings,
    classify,
    theory_point,
    theta_from_attrs,
)
from pglsolver.analysis.features import FEATURE_INFO
from pglsolver.analysis.patterns import flag_attrs, pattern_code, pattern_name
from pglsolver.numerics.params import Numerics, RunSpec
from pglsolver.numerics.runfile import Series, fields
from pglsolver.numerics.trackers import OnDiagnostics, RunState, Tracker
from pglsolver.theory.linear import flat_growth_rate, trivial_growth_rate

#: The run file's dimension of the label history.
LABEL_DIM = "label_time"

#: Features that must stay put (besides the class): amplitude, what the pattern is made of, its
#: length scale. ``relative``: spread ≤ label_tol · max|value|; ``absolute``: spread ≤ label_tol
#: (fractions). On top of that ``k_dom`` may move by one step of the box's lattice,
#: 2π/min(Lx, Ly), and the amplitudes by the classifier's ``none_abs2`` (|ψ|²) or its root
#: (a_sat): below it every field is the same "nothing".
SETTLE_FEATURES: dict[str, str] = {
    "mean_abs2": "relative",
    "a_sat": "relative",
    "plateau_fraction": "absolute",
    "frac_minor": "absolute",
    "k_dom": "relative",
}
#: Classes whose other features describe decaying noise, not a pattern: only these are compared.
NOISE_CLASSES: dict[str, tuple[str, ...]] = {
    "none": ("mean_abs2",),
    "flat": ("mean_abs2", "a_sat", "plateau_fraction", "frac_minor"),
}


def linear_rate(spec: RunSpec) -> float | None:
    """σ: the largest linear growth rate of the base state over the box's lattice modes.

    The flat state's (eq4, :func:`~pglsolver.theory.linear.flat_growth_rate`) where s > 1,
    ψ = 0's (cond1) otherwise; None for models other than pgle (no time scale: the window is
    ``label_window``).
    """
    if spec.model != "pgle":
        return None
    p, d = spec.params, spec.domain
    mx = 2 * math.pi * np.arange(d.Nx // 2 + 1) / d.Lx
    my = 2 * math.pi * np.arange(d.Ny // 2 + 1) / d.Ly
    k = np.unique(np.hypot(*np.meshgrid(mx, my)))
    flat = p.gamma**2 - p.omega**2 > 1
    rate = (flat_growth_rate if flat else trivial_growth_rate)(k, p.omega, p.gamma, p.b)
    return float(np.max(rate))


def settle_window(num: Numerics, rate: float | None) -> float:
    """W = max(label_window, label_window_factor / |σ|) (inf where σ = 0)."""
    if rate is None:
        return num.label_window
    scale = math.inf if rate == 0 else num.label_window_factor / abs(rate)
    return max(num.label_window, scale)


def _spread_ok(values: list[float], kind: str, tol: float, extra: float = 0.0) -> bool:
    """Whether ``values`` stayed within the tolerance (NaN only equals NaN)."""
    v = np.asarray(values, dtype=float)
    nan = np.isnan(v)
    if nan.any():
        return bool(nan.all())
    spread = float(v.max() - v.min())
    bound = tol * float(np.abs(v).max()) if kind == "relative" else tol
    return spread <= bound + extra + 1e-12


class LabelStability(OnDiagnostics):
    """Classifies every ``label_every`` (and at the last step); stops once the label settled.

    Settled at time t: the observations over [t − W, t] (the earliest at or before t − W) have
    one class, and their confidence and :data:`SETTLE_FEATURES` (those of
    :data:`NOISE_CLASSES` for ``none`` and ``flat``) stayed within ``label_tol``, and the
    minority phase is not shrinking at a rate that would empty it before the run's end.
    ``settings``: the classifier's (default ``ClassifierSettings()``; the study's overrides
    apply to the final label of the classify stage, not to this stop).
    """

    settings_key = "label_every"
    stop_reason = "label_settled"
    unmet_status = "provisional"

    def __init__(self, spec: RunSpec, settings: ClassifierSettings | None = None) -> None:
        num = spec.numerics
        if num.label_every is None:
            raise ValueError("LabelStability needs spec.numerics.label_every")
        super().__init__(num.steps(num.label_every), num.steps(num.t_end))
        self.tol = num.label_tol
        self.rate = linear_rate(spec)
        self.window = settle_window(num, self.rate)
        self.box = (spec.domain.Lx, spec.domain.Ly)
        point = theory_point(spec.to_dict())  # the classifier gets (ω, γ, b) where they apply
        self.point = (
            {"theta": theta_from_attrs(spec.to_dict())}
            if point is None
            else dict(zip(("omega", "gamma", "b"), point, strict=True))
        )
        self.settings = settings or ClassifierSettings()
        floor = self.settings.none_abs2
        self.slack = {"k_dom": 2 * math.pi / min(self.box), "mean_abs2": floor,
                      "a_sat": math.sqrt(floor)}  # fmt: skip
        self.settled_at: float | None = None
        self.t_stop = num.t_end  # the run's end time (start() corrects it for a continued clock)
        self.series = Series(LABEL_DIM)
        self.seconds = 0.0  # wall time spent classifying in this segment

    def start(self, step: int, run: RunState) -> None:
        self.t_stop = run.time(self.total)
        old = run.history.series.get(LABEL_DIM)
        if old is not None:  # resumed from a checkpoint: replay its observations
            self.series = old
            for i in range(len(old.data[LABEL_DIM])):
                self._observe(i)
            return
        self.series.attrs = _series_attrs(self)
        self.series.data = {name: [] for name in self.series.attrs}
        run.history.series[LABEL_DIM] = self.series
        if step == 0:
            self.handle(0, run)

    def handle(self, step: int, run: RunState) -> None:
        t0 = time.perf_counter()
        f = fields(run.spec, run.X)
        psi = f["psi_re"] + 1j * f["psi_im"]
        label = classify(psi, self.box, settings=self.settings, **self.point)
        row = {LABEL_DIM: run.time(step), "label_pattern": np.int8(pattern_code(label.pattern)),
               "label_confidence": label.confidence}  # fmt: skip
        row.update({f"label_{k}": float(label.features.get(k, math.nan)) for k in SETTLE_FEATURES})
        for name, value in row.items():
            self.series.data[name].append(value)
        self._observe(len(self.series.data[LABEL_DIM]) - 1)
        self.seconds += time.perf_counter() - t0

    def _observe(self, i: int) -> None:
        """Decide on observation i (and those before it)."""
        data = self.series.data
        times = np.asarray(data[LABEL_DIM][: i + 1], dtype=float)
        before = np.flatnonzero(times <= times[-1] - self.window + 1e-9)
        if not len(before):
            return
        win = slice(int(before[-1]), i + 1)
        codes = set(data["label_pattern"][win])
        same = len(codes) == 1
        same = same and _spread_ok(data["label_confidence"][win], "absolute", self.tol)
        names = NOISE_CLASSES.get(pattern_name(codes.pop()), tuple(SETTLE_FEATURES))
        for name in names:
            values, kind = data[f"label_{name}"][win], SETTLE_FEATURES[name]
            same = same and _spread_ok(values, kind, self.tol, self.slack.get(name, 0.0))
        if same and "frac_minor" in names:
            same = self._minority_lasts(data["label_frac_minor"][win], times[win])
        if same:
            self.settled_at, self.stop = float(times[-1]), True

    def _minority_lasts(self, frac: list[float], times: np.ndarray) -> bool:
        """False if the minority phase shrinks over the window at a rate that, kept up, empties
        it before the run's end: a closed ψ± domain above line 7 shrinks at a constant rate
        (its area by curvature flow) and the run left to its cap ends flat, so a stop now
        would call it an interface (benchmarks/bench_resolution.py found 5 of 10 such points
        at b = 4, L = 100 stopped as interfaces that the long run ends flat)."""
        f = np.asarray(frac, dtype=float)
        span = float(times[-1] - times[0])
        if not np.isfinite(f).all() or span <= 0:
            return True
        slope = (f[-1] - f[0]) / span
        return not (slope < 0 and f[-1] + slope * (self.t_stop - float(times[-1])) <= 0)

    def run_attrs(self) -> dict[str, Any]:
        codes = self.series.data.get("label_pattern") or []
        return {
            "label_window_effective": self.window,
            "linear_rate": math.nan if self.rate is None else self.rate,
            "label_settled_at": math.nan if self.settled_at is None else self.settled_at,
            "label_last": pattern_name(codes[-1]) if codes else "",
            "label_wall_time": self.seconds,
        }


def _series_attrs(t: LabelStability) -> dict[str, dict[str, Any]]:
    """CF attributes of the label history's coordinate and variables."""
    attrs: dict[str, dict[str, Any]] = {
        LABEL_DIM: {"long_name": "time of the in-run classification", "units": "1",
                    "comment": f"settled: one class, features within label_tol={t.tol:g} over "
                               f"W={t.window:.6g} (pglsolver.analysis.convergence)"},
        "label_pattern": {**flag_attrs(), "long_name": "pattern class during the run"},
        "label_confidence": {"long_name": "confidence of the in-run label", "units": "1"},
    }  # fmt: skip
    for name in SETTLE_FEATURES:
        long_name, units = FEATURE_INFO[name]
        attrs[f"label_{name}"] = {"long_name": f"{long_name} (in-run label)", "units": units}
    return attrs


def trackers_for(spec: RunSpec, settings: ClassifierSettings | None = None) -> list[Tracker]:
    """The trackers above numerics that ``spec`` asks for: :class:`LabelStability` when
    ``label_every`` is set, else none."""
    return [] if spec.numerics.label_every is None else [LabelStability(spec, settings)]


__all__ = [
    "LABEL_DIM",
    "NOISE_CLASSES",
    "SETTLE_FEATURES",
    "LabelStability",
    "linear_rate",
    "settle_window",
    "trackers_for",
]
