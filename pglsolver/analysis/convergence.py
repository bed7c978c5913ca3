"""The label-stability stop: classify during a run, stop once the label has settled.

Labyrinths and interfaces coarsen for ever, so the rate ‖∂tψ‖/‖ψ‖ rarely falls below a steady
tolerance; what a phase diagram needs is a label that no longer changes. :class:`LabelStability`
(a :class:`~pglsolver.numerics.trackers.Tracker`; the classifier is above numerics, so it lives
here) classifies the field every ``label_every`` time units with
:func:`pglsolver.analysis.classify.classify` (the run's ω, γ, b; θ for other models) and stops
the run once, over a window of W time units, the label stayed the same and its confidence and the
deciding features :data:`SETTLE_FEATURES` stayed within ``label_tol``. A run that reaches its
``t_end`` cap first is ``provisional``; one whose window is longer than its cap cannot settle
at all and is classified sparsely up to its last ``label_window`` (:data:`SPARSE_FACTOR`). The
history (time, class, confidence, features) is kept on the run file's ``label_time``
dimension, and in checkpoints, so a resumed run decides as an uninterrupted one.

The window is the dynamics' own time scale: W = max(``label_window``,
``label_window_factor`` · τ), τ = 1/|σ| with σ the largest linear growth rate of the point's
base state over the box's modes (the flat state, eq4, where s > 1; ψ = 0, cond1, below). Over
W a linear perturbation changes by e^{W/τ} ≥ e^10 at the default factor 10: the seeded noise
has either saturated or decayed below 1e-6 of the field, so a label that held over W is not a
transient (|ψ|² changes by e^{2W/τ} ≥ e^20: a pattern rising from below the classifier's
"none" threshold cannot stay "none" over W). Near the lines σ → 0 and W grows without bound:
critical slowing down, and the cap rightly calls the point provisional. ``label_window`` is a
floor for points far from any line (it also covers the nonlinear stage, which no linear rate
describes); q and the non-local term are left out of σ.

An interface start of eq1 (``init: interface``) also has the walls' own modes
(:func:`interface_rate`): λ_max, the largest growth rate of transverse modulations
exp(λt + iky) of the straight interface (corrected eq16,
:func:`pglsolver.theory.interface_stability.transverse_spectrum`) over the wavenumbers the box
allows along the wall, k = 2πn/Ly, n ≥ 1. Where λ_max > 0 (negative surface tension σ_s,
coef3: between line 3 and line 7) W becomes max(W, ``label_window_factor``/λ_max): the walls'
undulation must have grown by e^10 before their label is trusted (without it such points
stopped as "interface" at t ≈ 50, long before the decorated interface and the labyrinth of
Fig. interf_fig). Near line 7 λ_max → 0+ and W → ∞: the cap calls the point provisional. A
decaying wall mode (λ_max < 0, above line 7, only ~ −1e-3 there: λ ≈ −σ_s k², coef3) changes
no label and leaves W alone. Where the interface cannot be computed (Newton fails just above
line 3, where the flat state barely decays in space) the walls' time scale is unknown: W = ∞,
so the run goes to its cap and is ``provisional``, and the run file says why
(``interface_rate_failure``; with the flat state's W those runs stopped at t ≈ 50 on transients,
e.g. "hexagons" below line 5). λ_max changes sign where σ_s does, at line 7
(:func:`pglsolver.theory.interface_stability.line7`), up to the box's O(k_1²), k_1 = 2π/Ly
(λ(k) = −σ_s k² + O(k⁴)): measured 0.01 below line 7 in γ at Ly = 100, 0.0025 at Ly = 200.

The search is short, because the instability is long-wave (after eq16: λ > 0 in one band
|k| < k_c, and at threshold the most unstable k is 0, so line 7 is σ_s = 0; for σ_s > 0 the
paper finds λ(k) ≤ 0 for all k). Measured at b = 4 (ω = 0.9–3, γ in steps of 0.1 from line 3
to 0.3 above line 7, Ly = 100, n = 1–32; tests/analysis/test_convergence.py): between lines 3
and 7 λ(k) rises from k = 0 to one maximum and falls, k_c ≤ 0.57 (n ≤ 9), the maximum at
n ≤ 7, λ_max ≤ 0.047; above line 7 every λ(k) < 0, the largest at n = 1, below −σ_s k_1²
(the O(k⁴) term is negative) and within 15 % of it where σ_s ≥ 0.05. So
:func:`interface_rate` solves no eigenproblem where σ_s ≥ 0 (λ_max is coef3's −σ_s k_1²,
``interface_growth_method = "coef3"``); elsewhere it computes λ at n = 1, 2, … and stops at the
first n where λ falls (past the band's maximum), :data:`INTERFACE_K_MAX` capping the search
(``"eq16"``). Cost (2 shared cores under load): the interface (Newton) 0.02–0.2 s, σ_s ≈ 5 ms,
one shift-invert eigen-solve per n 0.04–0.15 s; in all 0.03–0.2 s per point above line 7 (an
interface start there settles at t ≈ 50, a ~0.3 s run), 0.15–0.75 s between lines 3 and 7,
where the runs now last to the cap (~15 s at N = 128).

**Stationary, not only its label.** Domains coarsen under their walls' surface tension σ_s
(coef3: a wall moves with normal velocity σ_s κ towards its centre of curvature, λ = −σ_s k²), so
above line 7 a label can hold over W while the state still changes: a closed domain's area
falls at 2πσ_s whatever its size, and a minority domain of area A is gone after A/(2πσ_s).
The stationary rule (:attr:`LabelStability.stationary`, the studies' rule since
NUMERICS_VERSION 5, :data:`STATIONARY_STOP`) therefore also bounds the change of the
coarsening measures :data:`RATE_FEATURES`
(wall length, minority area, numbers of domains and spots, spot area): each one's rate, the
least-squares slope over the window, times the horizon H = max(t_end − t, W) (the time left to
the cap, and at least one more window) must stay within its tolerance — ``label_tol`` of its
largest value over the window (wall length, spot area), ``label_tol`` (the minority area, a
fraction) or :data:`COUNT_TOL` (a count: under half a domain or spot). The derivation and the
numbers are in docs/numerics.md ("Stationary states"). Under either rule the run file
records the rates of the last window (``label_rate_<feature>``) and the largest projected
change over its tolerance (``label_change_ratio``, ≤ 1: stationary; ``label_change_feature``:
which measure).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from pglsolver.analysis.classify import (
    ClassifierSettings,
    classify,
    theory_point,
    theta_from_attrs,
)
from pglsolver.analysis.features import FEATURE_INFO, FieldFeatures
from pglsolver.analysis.patterns import PATTERN_CLASSES, flag_attrs, pattern_code, pattern_name
from pglsolver.numerics.models import is_eq1
from pglsolver.numerics.params import Numerics, RunSpec
from pglsolver.numerics.runfile import Series, fields
from pglsolver.numerics.trackers import OnDiagnostics, RunState, Tracker
from pglsolver.status import Status
from pglsolver.theory._common import has_flat_states
from pglsolver.theory.linear import flat_growth_rate, trivial_growth_rate

log = logging.getLogger(__name__)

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


#: The coarsening measures whose projected change the stop bounds (module docs), and how:
#: ``relative``: ≤ label_tol · max|value| over the window; ``absolute``: ≤ label_tol (a
#: fraction); ``count``: ≤ :data:`COUNT_TOL`. ``confidence`` is the label's own (the history's
#: ``label_confidence``): its margin to the nearest threshold of the rules, which a class
#: about to turn into another one creeps towards (0.5 on the threshold).
RATE_FEATURES: dict[str, str] = {
    "interface_length": "relative",
    "frac_minor": "absolute",
    "n_domains": "count",
    "n_spots": "count",
    "spot_area": "relative",
    "confidence": "absolute",
}

#: A count (domains, spots) is stationary while its projected change stays under half a
#: domain: rounded, no domain or spot appears or vanishes by the horizon.
COUNT_TOL = 0.5

#: Whether the studies' label stop also requires a stationary state (:attr:`LabelStability.
#: stationary`): the rule since NUMERICS_VERSION 5; False gives the rule of version 4 (label,
#: features, minority area extrapolated to the cap). docs/numerics.md ("Stationary states") has
#: the rule's validation. Either way the run file and the cube record the coarsening measures'
#: rates and change ratio.
STATIONARY_STOP = True

#: A run whose window W is longer than its cap t_end cannot settle (its window is never covered,
#: so it ends provisional by rule): its classifications decide nothing and only record its label
#: history and, over the last ``label_window`` before the cap, the rates it ends with. Such a run
#: is classified every SPARSE_FACTOR · ``label_every`` until that last window and every
#: ``label_every`` within it, so its stop (none), status, last label and recorded rates are those
#: of classifying every ``label_every`` throughout; its history is sparser before the last window.
SPARSE_FACTOR = 10

#: Every feature the label history records (``label_<name>``): those compared, then those
#: whose rate is bounded (the confidence is recorded as ``label_confidence`` beside the class).
HISTORY_FEATURES: tuple[str, ...] = tuple(
    dict.fromkeys([*SETTLE_FEATURES, *(k for k in RATE_FEATURES if k != "confidence")])
)


def compared_features(name: str) -> tuple[str, ...]:
    """The features of :data:`HISTORY_FEATURES` the stop compares for class ``name`` (their
    spread where in :data:`SETTLE_FEATURES`, their rate where in :data:`RATE_FEATURES`): its
    declared :attr:`~pglsolver.analysis.patterns.PatternClass.settle` (none and flat compare
    fewer: their other features are decaying noise), all of them for a class that declares
    none; ValueError naming the class for a feature that is not one of them."""
    settle = PATTERN_CLASSES[name].settle
    if settle is None:
        return HISTORY_FEATURES
    unknown = [f for f in settle if f not in HISTORY_FEATURES]
    if unknown:
        raise ValueError(f"{name}: settle={settle!r}: {unknown} not in {list(HISTORY_FEATURES)}")
    return settle


def rate_features(name: str) -> tuple[str, ...]:
    """The measures of :data:`RATE_FEATURES` whose rate the stop bounds for class ``name``:
    those :func:`compared_features` names, and the label's confidence for every class."""
    names = compared_features(name)
    return tuple(k for k in RATE_FEATURES if k in names or k == "confidence")


def feature_rate(times: np.ndarray, values: np.ndarray) -> float:
    """The least-squares slope d(value)/dt of a series (NaN where a value is NaN or fewer
    than two distinct times)."""
    t, v = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    if len(t) < 2 or not np.isfinite(v).all():
        return math.nan
    dt = t - t.mean()
    den = float(dt @ dt)
    return float(dt @ (v - v.mean()) / den) if den > 0 else math.nan


@dataclass(frozen=True)
class Coarsening:
    """The coarsening measures over one window (:func:`coarsening`).

    ``rates``: d(measure)/dt of each compared measure; ``ratio``: the largest projected change
    over the horizon in units of its tolerance (≤ 1: stationary; NaN: none compared);
    ``feature``: the measure of that ratio ("" where none).
    """

    rates: dict[str, float]
    ratio: float
    feature: str = ""

    @property
    def stationary(self) -> bool:
        """No compared measure changes beyond its tolerance by the horizon."""
        return not self.ratio > 1.0


def coarsening(
    times: np.ndarray, data: dict[str, list[float]], names: tuple[str, ...], horizon: float,
    tol: float,
) -> Coarsening:  # fmt: skip
    """Rates of the measures ``names`` (those of :data:`RATE_FEATURES`; the series
    ``data["label_<name>"]`` at ``times``, one window) and their change projected over
    ``horizon``, each against its tolerance (:data:`RATE_FEATURES`). A measure with a NaN
    counts as stationary where all its values are NaN and as changing otherwise."""
    rates: dict[str, float] = {}
    worst, ratio = "", math.nan
    for name in names:
        kind = RATE_FEATURES.get(name)
        if kind is None:
            continue
        v = np.asarray(data[f"label_{name}"], dtype=float)
        rate = feature_rate(times, v)
        rates[name] = rate
        if np.isnan(v).all():
            r = 0.0
        elif math.isnan(rate):
            r = math.inf
        else:
            bound = {"relative": tol * float(np.abs(v).max()), "absolute": tol,
                     "count": COUNT_TOL}[kind]  # fmt: skip
            change = abs(rate) * horizon
            r = change / bound if bound > 0 else (0.0 if change <= 1e-12 else math.inf)
        if not r <= ratio:  # the first, or a larger one (NaN ratio: none yet)
            worst, ratio = name, r
    return Coarsening(rates, ratio, worst)


def linear_rate(spec: RunSpec) -> float | None:
    """σ: the largest linear growth rate of the base state over the box's lattice modes.

    The flat state's (eq4, :func:`~pglsolver.theory.linear.flat_growth_rate`) where s > 1,
    ψ = 0's (cond1) otherwise; None for models other than pgle (no time scale: the window is
    ``label_window``).
    """
    if not is_eq1(spec.model):
        return None
    p, d = spec.params, spec.domain
    mx = 2 * math.pi * np.arange(d.Nx // 2 + 1) / d.Lx
    my = 2 * math.pi * np.arange(d.Ny // 2 + 1) / d.Ly
    k = np.unique(np.hypot(*np.meshgrid(mx, my)))
    flat = has_flat_states(p.omega, p.gamma)
    rate = (flat_growth_rate if flat else trivial_growth_rate)(k, p.omega, p.gamma, p.b)
    return float(np.max(rate))


#: Largest wavenumber along the walls :func:`interface_rate` searches: about twice the widest
#: unstable band measured at b = 4 (k_c ≤ 0.57, module docs); the search stops earlier, at the
#: band's maximum.
INTERFACE_K_MAX = 1.0


@dataclass(frozen=True)
class InterfaceRate:
    """The walls' transverse growth rate of an interface start (:func:`interface_rate`).

    ``rate``: λ_max over the box modes, ``mode``: its n (k = 2πn/Ly), ``surface_tension``: σ_s
    (coef3), ``method``: ``"eq16"`` (eigenvalues) or ``"coef3"`` (−σ_s k_1², where σ_s ≥ 0);
    NaN, n = 0 and ``method`` "" where not computed, ``failure`` then says why.
    """

    rate: float
    surface_tension: float
    mode: int
    method: str = ""
    failure: str = ""


def interface_rate(spec: RunSpec) -> InterfaceRate | None:
    """λ_max of the two straight interfaces of an ``init: interface`` start of eq1 (module docs).

    σ_s of the interface :func:`~pglsolver.theory.interface_profile.interface_fd`
    (:func:`~pglsolver.theory.interface_stability.surface_tension`, coef3); where σ_s ≥ 0 no
    wall mode grows and λ_max is coef3's −σ_s k_1² (k_1 = 2π/Ly, no eigen-solve), else λ(k) of
    :func:`~pglsolver.theory.interface_stability.transverse_spectrum` (eq16) at k = 2πn/Ly for
    n = 1, 2, … up to the first n where λ falls, n ≤ Ly·INTERFACE_K_MAX/2π and n ≤ Ny/2. None
    for other models and starts; NaN with the reason where s ≤ 1 or the interface or its
    spectrum cannot be computed (the window is then infinite: :func:`settle_window`); None
    too where s ≤ 1 (no flat states: that start does not exist, ``make_initial`` refuses it).
    """
    if not is_eq1(spec.model) or spec.init.kind != "interface":
        return None
    if not has_flat_states(spec.params.omega, spec.params.gamma):
        return None
    from pglsolver.theory import TheoryError
    from pglsolver.theory.interface_profile import interface_fd
    from pglsolver.theory.interface_stability import surface_tension, transverse_spectrum

    p, d = spec.params, spec.domain
    n_max = max(1, min(d.Ny // 2, int(INTERFACE_K_MAX * d.Ly / (2 * math.pi))))
    k1 = 2 * math.pi / d.Ly
    try:
        iface = interface_fd(p.omega, p.gamma, p.b)  # TheoryError where s <= 1
        sigma_s = surface_tension(iface)
        if sigma_s >= 0:  # above line 7: lambda = -sigma_s k^2 + O(k^4) falls from k = 0 on
            return InterfaceRate(-sigma_s * k1 * k1, sigma_s, 1, "coef3")
        best, mode = -math.inf, 0
        for n in range(1, n_max + 1):
            lam = float(transverse_spectrum(n * k1, iface))
            if lam <= best:
                break  # past the band's maximum
            best, mode = lam, n
    except (TheoryError, RuntimeError, ArithmeticError, np.linalg.LinAlgError) as exc:
        reason = f"{type(exc).__name__}: {exc}"
        log.warning("interface start: no transverse growth rate (%s): runs to its cap", reason)
        return InterfaceRate(math.nan, math.nan, 0, failure=reason)
    return InterfaceRate(best, sigma_s, mode, "eq16")


def settle_window(num: Numerics, rate: float | None, interface: float | None = None) -> float:
    """W = max(label_window, label_window_factor / |σ|) (inf where σ = 0), and at least
    label_window_factor / λ_max where the interfaces' rate ``interface`` = λ_max > 0 (inf where
    it is NaN: the walls' rate could not be computed)."""
    if rate is None:
        window = num.label_window
    else:
        scale = math.inf if rate == 0 else num.label_window_factor / abs(rate)
        window = max(num.label_window, scale)
    if interface is not None and math.isnan(interface):
        window = math.inf
    elif interface is not None and interface > 0:
        window = max(window, num.label_window_factor / interface)
    return window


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
    :func:`compared_features` for the class) stayed within ``label_tol``, and the
    minority phase is not shrinking at a rate that would empty it before the run's end.
    ``settings``: the classifier's (default ``ClassifierSettings()``; the study's overrides
    apply to the final label of the classify stage, not to this stop).
    """

    settings_key = "label_every"
    stop_reason = "label_settled"
    unmet_status = Status.PROVISIONAL.value
    #: Settled also needs the coarsening measures' projected change within tolerance (module
    #: docs); False: the rule of NUMERICS_VERSION 4, whose minority area is extrapolated to
    #: the cap only (the rates are measured and recorded either way).
    stationary: bool = STATIONARY_STOP

    def __init__(self, spec: RunSpec, settings: ClassifierSettings | None = None) -> None:
        num = spec.numerics
        if num.label_every is None:
            raise ValueError("LabelStability needs spec.numerics.label_every")
        super().__init__(num.steps(num.label_every), num.steps(num.t_end))
        self.tol = num.label_tol
        self.rate = linear_rate(spec)
        self.interface = interface_rate(spec)
        lam = None if self.interface is None else self.interface.rate
        self.window = settle_window(num, self.rate, lam)
        #: whether a stop can happen before the cap (a settle at t needs an observation at or
        #: before t − W, the first one at the run's start); else classified sparsely
        self.stoppable = self.window <= num.t_end + 1e-9
        self.tail = self.total - num.steps(num.label_window)  # the last window's first step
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
        self.floor = num.label_window
        self.change = Coarsening({}, math.nan)  # the coarsening measures of the last window
        self.t_stop = num.t_end  # the run's end time (start() corrects it for a continued clock)
        self.series = Series(LABEL_DIM)
        self.seconds = 0.0  # wall time spent classifying in this segment
        #: the features of the last in-run label (lazy: those it read), for the final label
        #: of the state the run ends in (``classify(..., known=...)``)
        self.last_features: FieldFeatures | None = None

    def next_step(self, step: int) -> int | None:
        """Every ``label_every``; where no stop can happen, every :data:`SPARSE_FACTOR` of them
        up to the last ``label_window`` before the cap (each check still on the dense
        schedule's steps, the cap's step included)."""
        dense = super().next_step(step)
        if self.stoppable or dense is None or dense >= self.tail:
            return dense
        sparse = (step // (self.every * SPARSE_FACTOR) + 1) * self.every * SPARSE_FACTOR
        first_tail = -(-self.tail // self.every) * self.every  # the tail's first dense step
        return min(sparse, first_tail, self.total)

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
        # only the features its rules and SETTLE_FEATURES read (the same values as in full)
        label = classify(psi, self.box, settings=self.settings, lazy=True, **self.point)
        self.last_features = label.features
        row = {LABEL_DIM: run.time(step), "label_pattern": np.int8(pattern_code(label.pattern)),
               "label_confidence": label.confidence}  # fmt: skip
        row.update({f"label_{k}": float(label.features.get(k, math.nan))
                    for k in HISTORY_FEATURES})  # fmt: skip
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
            self._record_rates(times, i)
            return
        win = slice(int(before[-1]), i + 1)
        codes = set(data["label_pattern"][win])
        same = len(codes) == 1
        same = same and _spread_ok(data["label_confidence"][win], "absolute", self.tol)
        names = compared_features(pattern_name(data["label_pattern"][i]))
        for name in names:
            if name in SETTLE_FEATURES:
                values, kind = data[f"label_{name}"][win], SETTLE_FEATURES[name]
                same = same and _spread_ok(values, kind, self.tol, self.slack.get(name, 0.0))
        if same and "frac_minor" in names:
            same = self._minority_lasts(data["label_frac_minor"][win], times[win])
        self._measure(times, win, rate_features(pattern_name(data["label_pattern"][i])),
                      self.window)  # fmt: skip
        if same and (self.change.stationary or not self.stationary):
            self.settled_at, self.stop = float(times[-1]), True

    @staticmethod
    def series_names() -> tuple[str, ...]:
        """The label history's variables besides its time (the run file's ``label_*``)."""
        return ("label_pattern", "label_confidence", *(f"label_{k}" for k in HISTORY_FEATURES))

    def horizon(self, t: float, window: float | None = None) -> float:
        """H = max(t_end − t, W): how far ahead a rate measured at time t over ``window``
        (default the settle window W) is projected, the time left to the cap and at least one
        more window (so that a state still changing at the cap is provisional)."""
        return max(self.t_stop - t, self.window if window is None else window)

    def _measure(self, times: np.ndarray, win: slice, names: tuple[str, ...],
                 window: float) -> None:  # fmt: skip
        """The coarsening measures over the observations ``win`` (:func:`coarsening`)."""
        data = self.series.data
        series = {f"label_{k}": data[f"label_{k}"][win] for k in names}
        horizon = self.horizon(float(times[-1]), window)
        self.change = coarsening(times[win], series, names, horizon, self.tol)

    def _minority_lasts(self, frac: list[float], times: np.ndarray) -> bool:
        """False if the minority phase shrinks over the window at a rate that, kept up, empties
        it within the horizon (:meth:`horizon`): a closed ψ± domain above line 7 shrinks at a
        constant rate (its area by curvature flow) and the run left to its cap ends flat, so
        a stop now would call it an interface (benchmarks/bench_resolution.py found 5 of 10
        such points at b = 4, L = 100 stopped as interfaces that the long run ends flat)."""
        f = np.asarray(frac, dtype=float)
        span = float(times[-1] - times[0])
        if not np.isfinite(f).all() or span <= 0:
            return True
        slope = (f[-1] - f[0]) / span
        t = float(times[-1])
        horizon = self.horizon(t) if self.stationary else self.t_stop - t
        return not (slope < 0 and f[-1] + slope * horizon <= 0)

    def _record_rates(self, times: np.ndarray, i: int) -> None:
        """Before a whole window W is covered (or where W = ∞): the rates over the last
        ``label_window`` (the window's floor), so that a run ending at its cap still records
        the rates it had."""
        if i < 1:
            return
        start = int(np.flatnonzero(times >= times[-1] - self.floor - 1e-9)[0])
        win = slice(min(start, i - 1), i + 1)
        names = rate_features(pattern_name(self.series.data["label_pattern"][i]))
        self._measure(times, win, names, float(times[-1] - times[win.start]))

    def run_attrs(self) -> dict[str, Any]:
        codes = self.series.data.get("label_pattern") or []
        change = self.change
        return {
            "label_window_effective": self.window,
            "linear_rate": math.nan if self.rate is None else self.rate,
            **_interface_attrs(self.interface),
            "label_settled_at": math.nan if self.settled_at is None else self.settled_at,
            "label_last": pattern_name(codes[-1]) if codes else "",
            "label_change_ratio": change.ratio,
            "label_change_feature": change.feature,
            **{f"label_rate_{k}": change.rates.get(k, math.nan) for k in RATE_FEATURES},
            "label_wall_time": self.seconds,
        }


def change_at_end(run: Any, **numerics: Any) -> Coarsening:
    """The stationary rule's coarsening measures at the last in-run classification of a run
    file's Dataset ``run`` (its label history, ``label_time``): the change ratio it had there
    over the window W of its own spec, with the Numerics fields in ``numerics`` replaced (e.g.
    ``label_window=50.0``: the default floor, for a run made with a longer one so as not to
    stop), the horizon that of the cap (t_end − t, at least W). What the stationary rule
    would call stationary at that time; a run without a label history raises ValueError."""
    import json

    from pglsolver.numerics.params import RunSpec

    if LABEL_DIM not in run.dims:
        raise ValueError(f"the run has no label history ({LABEL_DIM}): solved without the stop")
    spec = RunSpec.from_dict({**json.loads(run.attrs["spec_json"]), **numerics})
    t = LabelStability(spec)
    t.stationary = True
    t.t_stop = float(run.attrs.get("t_start", 0.0)) + spec.numerics.t_end
    t.series = Series(LABEL_DIM, data={
        name: list(run[name].values) for name in (LABEL_DIM, *t.series_names())})  # fmt: skip
    t._observe(len(t.series.data[LABEL_DIM]) - 1)
    return t.change


def _interface_attrs(rate: InterfaceRate | None) -> dict[str, Any]:
    """Run-file attributes of :func:`interface_rate` (NaN, 0 and "" where not computed)."""
    r = rate or InterfaceRate(math.nan, math.nan, 0)
    return {
        "interface_growth_rate": r.rate,
        "interface_growth_mode": r.mode,
        "interface_growth_method": r.method,
        "interface_surface_tension": r.surface_tension,
        "interface_rate_failure": r.failure,
    }


def _series_attrs(t: LabelStability) -> dict[str, dict[str, Any]]:
    """CF attributes of the label history's coordinate and variables."""
    attrs: dict[str, dict[str, Any]] = {
        LABEL_DIM: {"long_name": "time of the in-run classification", "units": "1",
                    "comment": f"settled: one class, features within label_tol={t.tol:g} over "
                               f"W={t.window:.6g}, coarsening measures' projected change within "
                               "their tolerance (pglsolver.analysis.convergence)"},
        "label_pattern": {**flag_attrs(), "long_name": "pattern class during the run"},
        "label_confidence": {"long_name": "confidence of the in-run label", "units": "1"},
    }  # fmt: skip
    for name in HISTORY_FEATURES:
        long_name, units = FEATURE_INFO[name]
        attrs[f"label_{name}"] = {"long_name": f"{long_name} (in-run label)", "units": units}
    return attrs


def trackers_for(spec: RunSpec, settings: ClassifierSettings | None = None) -> list[Tracker]:
    """The trackers above numerics that ``spec`` asks for: :class:`LabelStability` when
    ``label_every`` is set, else none."""
    return [] if spec.numerics.label_every is None else [LabelStability(spec, settings)]


__all__ = [
    "COUNT_TOL",
    "HISTORY_FEATURES",
    "INTERFACE_K_MAX",
    "LABEL_DIM",
    "RATE_FEATURES",
    "SETTLE_FEATURES",
    "SPARSE_FACTOR",
    "Coarsening",
    "InterfaceRate",
    "LabelStability",
    "change_at_end",
    "coarsening",
    "compared_features",
    "feature_rate",
    "interface_rate",
    "linear_rate",
    "rate_features",
    "settle_window",
    "trackers_for",
]
