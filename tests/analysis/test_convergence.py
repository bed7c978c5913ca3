"""The label-stability stop (issue 10 item 3): runs stop once their label has settled, runs
whose label still changes at the cap are provisional, and a resumed run decides the same."""

import math

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.convergence import (
    COUNT_TOL,
    HISTORY_FEATURES,
    LABEL_DIM,
    RATE_FEATURES,
    SETTLE_FEATURES,
    LabelStability,
    change_at_end,
    coarsening,
    feature_rate,
    interface_rate,
    linear_rate,
    settle_window,
    trackers_for,
)
from pglsolver.analysis.features import FEATURE_INFO
from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.numerics.params import Numerics, RunSpec
from pglsolver.numerics.solver import run
from pglsolver.theory.linear import flat_jacobian, trivial_matrix

BOX = dict(b=4.0, L=30.0, N=32, dt=0.1, stepper="split")
#: flat states exist and are linearly stable (s = 2.29, above line 3)
STABLE_FLAT = dict(BOX, omega=1.0, gamma=2.5, init="flat", noise=1e-3, seed=1)
#: below line 1 (gamma < 1 + omega/b): the noise decays, label none
DECAY = dict(BOX, omega=1.0, gamma=1.0, init="noise", seed=1)
#: just above line 1 (gamma = 1 + omega/b = 1.25): psi = 0 slowly unstable, no flat states
SLOW_RISE = dict(BOX, omega=1.0, gamma=1.3, init="noise", seed=1, noise=0.1)


def _rate_by_eigenvalues(p):
    """sigma from the 2x2 linearisations themselves (numpy eigenvalues, mode by mode)."""
    m = np.arange(p["N"] // 2 + 1)
    ks = {math.hypot(*ij) * 2 * math.pi / p["L"] for ij in np.ndindex(len(m), len(m))}
    flat = p["gamma"] ** 2 - p["omega"] ** 2 > 1
    mat = flat_jacobian if flat else trivial_matrix
    return max(np.linalg.eigvals(mat(k, p["omega"], p["gamma"], p["b"])).real.max() for k in ks)


@pytest.mark.parametrize("p", [STABLE_FLAT, SLOW_RISE], ids=["flat_state", "psi_0"])
def test_linear_rate_is_the_least_stable_box_mode(p):
    assert linear_rate(RunSpec.from_dict({**p, "t_end": 1.0})) == pytest.approx(
        _rate_by_eigenvalues(p), rel=1e-9, abs=1e-12
    )


def test_settle_features_are_classifier_features():
    assert set(SETTLE_FEATURES) <= set(FEATURE_INFO)
    assert set(SETTLE_FEATURES.values()) <= {"relative", "absolute"}
    assert set(RATE_FEATURES) - {"confidence"} <= set(FEATURE_INFO)
    assert set(RATE_FEATURES.values()) <= {"relative", "absolute", "count"}
    assert set(HISTORY_FEATURES) == set(SETTLE_FEATURES) | set(RATE_FEATURES) - {"confidence"}


def _run(p, **kw):
    spec = RunSpec.from_dict({**p, **kw})
    return run(spec, trackers=trackers_for(spec))


@pytest.mark.parametrize(("p", "label"), [(STABLE_FLAT, "flat"), (DECAY, "none")])
def test_settled_label_stops_the_run_before_its_cap(p, label):
    """A linearly stable state settles at once: at the first classification (every 2) with a
    whole window W = max(label_window, 10/|sigma|) of its final class behind it (W = 4.2 for
    the flat state; 45 for the decay of psi = 0, whose noise at t = 0 is labelled otherwise),
    long before the cap."""
    ds = _run(p, t_end=100.0, label_every=2.0, label_window=4.0)
    window = max(4.0, 10.0 / abs(_rate_by_eigenvalues(p)))
    assert ds.attrs["label_window_effective"] == pytest.approx(window)
    assert ds.attrs["status"] == "ok"
    assert ds.attrs["stop_reason"] == "label_settled"
    codes, t = ds["label_pattern"].values, ds[LABEL_DIM].values
    first = t[np.argmax(codes == PATTERN_FLAGS[label])]  # first time in the final class
    assert (codes[t >= first] == PATTERN_FLAGS[label]).all()
    stop = 2.0 * math.ceil((first + window) / 2.0 - 1e-9)
    assert ds.attrs["t_reached"] == pytest.approx(stop)
    assert ds.attrs["t_reached"] < 100.0
    np.testing.assert_allclose(t, np.arange(0.0, stop + 1.0, 2.0))


@pytest.mark.parametrize(
    "factor",
    [10.0, 0.01],
    ids=["window_longer_than_cap", "label_features_still_moving"],
)
def test_label_still_changing_at_the_cap_is_provisional(factor):
    """A pattern rising from noise at rate sigma ~ 0.05: with W = 10/sigma ~ 200 the cap at
    t = 30 comes first; with a short W (factor 0.01: W = label_window = 4) the window is
    covered, but |psi|^2 grows by e^{2 sigma W} ~ 1.5 over it, beyond label_tol."""
    ds = _run(SLOW_RISE, t_end=30.0, label_every=2.0, label_window=4.0, label_window_factor=factor)
    assert ds.attrs["status"] == "provisional"
    assert ds.attrs["stop_reason"] == "t_end"
    assert ds.attrs["t_reached"] == pytest.approx(30.0)
    assert ds[LABEL_DIM].values[-1] == pytest.approx(30.0)  # classified at the cap too
    a = ds["label_mean_abs2"].values
    t = ds[LABEL_DIM].values
    last = t >= 30.0 - ds.attrs["label_window_effective"] - 1e-9
    if last.sum() > 1:  # the window is covered: its spread of |psi|^2 is beyond label_tol
        assert a[last].max() - a[last].min() > 0.1 * a[last].max()
    assert a[-1] > 2 * a[1]  # the pattern is still rising


@pytest.mark.parametrize("stationary", [False, True])
def test_a_run_that_cannot_settle_is_classified_sparsely_to_the_same_end(monkeypatch, stationary):
    """W ~ 200 beyond the cap t = 30: no stop can happen, so the run is classified every
    SPARSE_FACTOR label_every (here every 20) and every label_every in its last label_window
    (t = 26, 28, 30). Its status, stop, last label and recorded rates and change ratio equal
    those of classifying every label_every throughout (SPARSE_FACTOR = 1), under both rules;
    its checks are those times of the dense history, with the same values there."""
    import pglsolver.analysis.convergence as conv

    monkeypatch.setattr(LabelStability, "stationary", stationary)
    kw = dict(t_end=30.0, label_every=2.0, label_window=4.0, label_window_factor=10.0)
    sparse = _run(SLOW_RISE, **kw)
    monkeypatch.setattr(conv, "SPARSE_FACTOR", 1)
    dense = _run(SLOW_RISE, **kw)
    assert sparse.attrs["label_window_effective"] > 30.0
    np.testing.assert_allclose(sparse[LABEL_DIM].values, [0.0, 20.0, 26.0, 28.0, 30.0])
    np.testing.assert_allclose(dense[LABEL_DIM].values, np.arange(0.0, 31.0, 2.0))
    keys = ["status", "stop_reason", "t_reached", "label_last", "label_change_ratio",
            "label_change_feature", *(f"label_rate_{k}" for k in RATE_FEATURES)]  # fmt: skip
    for k in keys:
        a, b = sparse.attrs[k], dense.attrs[k]
        assert a == b or (a != a and b != b), k  # equal, or both NaN
    at = dense.sel({LABEL_DIM: sparse[LABEL_DIM].values})
    for name in LabelStability.series_names():
        np.testing.assert_array_equal(sparse[name].values, at[name].values)
    np.testing.assert_array_equal(sparse["psi_re"].values, dense["psi_re"].values)


def _tracker(stationary: bool = False, **kw):
    """A label stop on made-up observations: the studies' rule, or the stationary one."""
    spec = RunSpec.from_dict({**STABLE_FLAT, "t_end": 100.0, "label_every": 1.0,
                              "label_window": 3.0, **kw})  # fmt: skip
    tr = LabelStability(spec)
    tr.stationary = stationary
    tr.series.attrs = {}
    return tr


def _feed(tr, rows):
    """Feed observations (t, code, confidence, features) and return the first settled time."""
    tr.series.data = {LABEL_DIM: [], "label_pattern": [], "label_confidence": []}
    tr.series.data.update({f"label_{k}": [] for k in HISTORY_FEATURES})
    for i, (t, code, conf, feats) in enumerate(rows):
        tr.series.data[LABEL_DIM].append(t)
        tr.series.data["label_pattern"].append(code)
        tr.series.data["label_confidence"].append(conf)
        for k in HISTORY_FEATURES:
            tr.series.data[f"label_{k}"].append(feats.get(k, 1.0))
        tr._observe(i)
        if tr.stop:
            return t
    return None


def test_settle_rule_on_made_up_observations():
    step = 2 * math.pi / 30.0  # one step of the box's lattice
    same = [(t, 7, 0.9, {"k_dom": 1.0}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), same) == 3  # W = 3: t = 0..3
    # the class changes at t = 2: the window restarts there
    change = [(t, 7 if t < 2 else 2, 0.9, {}) for t in range(8)]
    assert _feed(_tracker(label_window_factor=0.01), change) == 5
    # k_dom may move by a lattice step (plus label_tol), not by three
    jitter = [(t, 7, 0.9, {"k_dom": 1.0 + step * (t % 2)}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), jitter) == 3
    jumps = [(t, 7, 0.9, {"k_dom": 1.0 + 3 * step * (t % 2)}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), jumps) is None
    # confidence and fractions are compared absolutely, NaN only equals NaN
    conf = [(t, 7, 0.5 + 0.15 * (t % 2), {}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), conf) is None
    nan = [(t, 1, 1.0, {"k_dom": math.nan}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), nan) == 3
    half = [(t, 7, 1.0, {"k_dom": math.nan if t % 2 else 1.0}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), half) is None
    # decaying noise (none) and a flat state: the ripple's k_dom is noise, not compared, and
    # amplitudes below none_abs2 are all "nothing"
    none = [(t, 0, 1.0, {"mean_abs2": 1e-4 * math.exp(-t), "k_dom": 1.0 + t}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), none) == 3
    flat = [(t, 1, 1.0, {"k_dom": 1.0 + t}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), flat) == 3
    rising = [(t, 0, 1.0, {"mean_abs2": 1e-4 * math.exp(t)}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), rising) is None


def test_a_shrinking_domain_is_not_settled_while_it_would_vanish_before_the_end():
    """Interfaces (class 7 here) whose minority fraction falls by 0.01 per time unit: within
    label_tol over the window, but at t = 3 it extrapolates to zero at t = 3 + 0.37/0.01 =
    40 < t_end = 100, so the run goes on. At t_end = 30 the studies' rule (NUMERICS_VERSION 4)
    stops at t = 3 (the cap comes first: the run left to its cap would end as interfaces
    too); the stationary rule sees its area still change by 0.01 (30 - t) > label_tol = 0.1
    until t = 20 and settles there, with a tenth of the box left to lose by the cap. A steady
    fraction stops at once under both."""
    shrinking = [(t, 7, 0.9, {"frac_minor": 0.4 - 0.01 * t}) for t in range(30)]
    for stationary in (False, True):
        tr = _tracker(stationary, label_window_factor=0.01)
        t_settled = _feed(tr, shrinking)
        assert t_settled is None or t_settled >= 30  # here: never, the fraction never levels
        steady = [(t, 7, 0.9, {"frac_minor": 0.4}) for t in range(6)]
        assert _feed(_tracker(stationary, label_window_factor=0.01), steady) == 3
    assert _feed(_tracker(False, label_window_factor=0.01, t_end=30.0), shrinking) == 3
    assert _feed(_tracker(True, label_window_factor=0.01, t_end=30.0), shrinking) == 20


def _first_settled(rate: float, t_end: float, window: float, bound) -> float | None:
    """Where the projected change |rate| max(t_end - t, W) first falls to ``bound(t)`` (t >= W,
    whole time steps): the derived threshold, computed apart from the tracker."""
    for t in range(int(window), int(t_end) + 1):
        if abs(rate) * max(t_end - t, window) <= bound(t) + 1e-12:
            return float(t)
    return None


@pytest.mark.parametrize(
    ("feature", "start", "tol"),
    [("interface_length", 0.05, 0.1 * 0.05), ("spot_area", 0.02, 0.1 * 0.02),
     ("frac_minor", 0.45, 0.1), ("n_domains", 12.0, COUNT_TOL), ("n_spots", 9.0, COUNT_TOL)],
)  # fmt: skip
@pytest.mark.parametrize("fraction", [0.0, 0.2, 0.9, 2.3, 40.0])
def test_projected_change_threshold(feature, start, tol, fraction):
    """A coarsening measure changing at a constant rate r (in a class whose label and other
    features hold): settled at the first t where |r| max(t_end - t, W) <= its tolerance —
    label_tol of its largest value over the window (wall length, spot area; growing here, so
    the latest value), label_tol (minority area, falling), COUNT_TOL (counts, falling). r is
    ``fraction`` of the rate r0 that just passes at t = W, the first chance: r <= r0 stops
    there, r = 2.3 r0 later, and r = 40 r0 of a fraction or count never: at the cap the
    horizon is still W and 40 r0 W exceeds the tolerance, so the state is provisional."""
    t_end, window = 60.0, 3.0
    rate = -fraction * tol / (t_end - window)
    if RATE_FEATURES[feature] == "relative":
        rate = -rate * start / (start + abs(rate) * window)  # passes at t = W for fraction 1
    rows = [(t, 7, 0.9, {feature: start + rate * t}) for t in range(int(t_end) + 1)]
    if RATE_FEATURES[feature] == "relative":
        want = _first_settled(rate, t_end, window, lambda t: 0.1 * (start + rate * t))
    else:
        want = _first_settled(rate, t_end, window, lambda t: tol)
    got = _feed(_tracker(True, label_window_factor=0.01, label_window=window, t_end=t_end),
                rows)  # fmt: skip
    assert got == want
    if fraction <= 1:
        assert got == window
    elif fraction == 2.3:
        assert window < got < t_end
    elif RATE_FEATURES[feature] != "relative":
        assert got is None


def test_a_creeping_confidence_is_not_settled():
    """A class whose features hold but whose confidence creeps towards its threshold (0.5) at
    0.0015 per time unit — 0.075 over a window of 50, within label_tol — is about to turn
    into another: its projected change by the cap at t_end = 400, 0.0015 (400 - t), exceeds
    label_tol until t = 333, so it settles at the next classification, t = 340; steady, it
    stops at t = W."""
    creep = [(t, 9, 1.0 - 0.0015 * t, {}) for t in range(0, 401, 10)]
    tr = _tracker(True, label_every=10.0, label_window=50.0, label_window_factor=0.01,
                  t_end=400.0)  # fmt: skip
    assert _feed(tr, creep) == 340
    steady = [(t, 9, 0.8, {}) for t in range(0, 401, 10)]
    tr = _tracker(True, label_every=10.0, label_window=50.0, label_window_factor=0.01,
                  t_end=400.0)  # fmt: skip
    assert _feed(tr, steady) == 50


def test_coarsening_rates_and_ratio():
    """coarsening(): least-squares slopes (an exact line, and a step of one count), the
    ratio of the largest projected change to its tolerance and which measure it is; a NaN
    series is stationary only where it is all NaN."""
    t = np.arange(0.0, 60.0, 10.0)
    data = {"label_interface_length": 0.08 - 1e-5 * t,
            "label_n_spots": (t >= 30).astype(float), "label_frac_minor": np.full(6, 0.3),
            "label_n_domains": np.full(6, math.nan)}  # fmt: skip
    names = ("interface_length", "n_spots", "frac_minor", "n_domains", "k_dom")
    c = coarsening(t, data, names, 100.0, 0.1)
    assert c.rates["interface_length"] == pytest.approx(-1e-5)
    assert c.rates["frac_minor"] == 0.0
    assert "k_dom" not in c.rates  # a spread feature, not a rate one
    step = feature_rate(t, data["label_n_spots"])
    dt = t - t.mean()
    assert step == pytest.approx(float(dt @ data["label_n_spots"] / (dt @ dt)))
    assert c.feature == "n_spots"
    assert c.ratio == pytest.approx(step * 100.0 / COUNT_TOL)
    assert not c.stationary
    assert coarsening(t, data, ("interface_length",), 100.0, 0.1).ratio == pytest.approx(
        1e-5 * 100.0 / (0.1 * 0.08)
    )
    half_nan = {"label_n_domains": np.where(t > 20, math.nan, 3.0)}
    assert not coarsening(t, half_nan, ("n_domains",), 100.0, 0.1).stationary
    assert coarsening(t, data, ("n_domains",), 100.0, 0.1).stationary


def test_shrinking_disk_is_provisional_and_records_the_curvature_rate(monkeypatch):
    """A disk of psi- (radius 12) in psi+ above line 7 (omega = 1, gamma = 2.1, b = 4,
    sigma_s = 0.45, coef3): its area falls at 2 pi sigma_s whatever its radius (normal velocity
    sigma_s kappa), so its area fraction at -2 pi sigma_s / (Lx Ly). Its label holds over the
    window; under the stationary rule (the studies' since NUMERICS_VERSION 5) the run to
    t = 100 is provisional (the disk, gone by t ~ 160, still shrinks at the cap); both rules
    record that rate within 5 %; the label-only rule of NUMERICS_VERSION 4 stops it at t <= 60
    as an interface."""
    from pglsolver.theory.interface_profile import interface_fd
    from pglsolver.theory.interface_stability import surface_tension

    p = dict(omega=1.0, gamma=2.1, b=4.0, L=50.0, N=64, dt=0.1, stepper="split", init="spot",
             radius=12.0, noise=0.0, seed=1, t_end=100.0, label_every=5.0)  # fmt: skip
    sigma_s = surface_tension(interface_fd(1.0, 2.1, 4.0))
    assert LabelStability.stationary  # the studies' rule
    ds = _run(p)
    monkeypatch.setattr(LabelStability, "stationary", False)
    old = _run(p)
    assert old.attrs["status"] == "ok"
    assert old.attrs["label_last"] == "interface"
    assert old.attrs["t_reached"] <= 60.0
    assert ds.attrs["status"] == "provisional"
    assert (ds["label_pattern"].values[2:] == PATTERN_FLAGS["interface"]).all()
    for d in (ds, old):
        assert d.attrs["label_rate_frac_minor"] == pytest.approx(-2 * math.pi * sigma_s / 50**2,
                                                                 rel=0.05)  # fmt: skip
    assert ds.attrs["label_change_ratio"] > 1
    assert ds.attrs["label_change_feature"] in RATE_FEATURES
    assert ds["label_interface_length"].values[-1] < ds["label_interface_length"].values[2]


def test_change_at_end_replays_the_stationary_rule_on_a_run_file(monkeypatch):
    """change_at_end gives, from a run file's label history, the change ratio and measure the
    stationary rule recorded at the run's end (the shrinking disk above, provisional at its
    cap); from a run made with a label window as long as the cap (it cannot stop) and the
    floor put back, the same numbers: the field and the checks are the same, only the rule's
    window differs."""
    p = dict(omega=1.0, gamma=2.1, b=4.0, L=50.0, N=64, dt=0.1, stepper="split", init="spot",
             radius=12.0, noise=0.0, seed=1, t_end=100.0, label_every=5.0)  # fmt: skip
    monkeypatch.setattr(LabelStability, "stationary", True)
    ds = _run(p)
    got = change_at_end(ds)
    assert got.ratio == ds.attrs["label_change_ratio"]
    assert got.feature == ds.attrs["label_change_feature"]
    long = _run(p, label_window=100.0)
    assert long.attrs["label_window_effective"] >= 100.0
    np.testing.assert_array_equal(long["label_frac_minor"].values, ds["label_frac_minor"].values)
    again = change_at_end(long, label_window=ds.attrs["label_window_effective"])
    assert again.ratio == ds.attrs["label_change_ratio"]
    assert again.feature == ds.attrs["label_change_feature"]
    with pytest.raises(ValueError, match="no label history"):
        change_at_end(ds.drop_dims(LABEL_DIM))


def test_resumed_run_has_the_same_label_history_and_stop(tmp_path):
    p = dict(BOX, omega=2.0, gamma=2.9, init="noise", seed=3, t_end=60.0, label_every=2.0,
             label_window=10.0, checkpoint_every=3.0)  # fmt: skip
    spec = RunSpec.from_dict(p)
    ckpt, out = tmp_path / "c.nc", tmp_path / "r.nc"
    # without an output file the last checkpoint stays: the state of a run killed after it
    ref = run(spec, checkpoint=ckpt, trackers=trackers_for(spec))
    assert ref.attrs["stop_reason"] == "label_settled"
    with xr.open_dataset(ckpt) as c:
        assert c.attrs["checkpoint_step"] < ref.attrs["steps"]
        assert 0 < c.sizes[LABEL_DIM] < ref.sizes[LABEL_DIM]
    resumed = run(spec, out=out, checkpoint=ckpt, trackers=trackers_for(spec))
    for k in ("status", "stop_reason", "t_reached", "label_settled_at"):
        assert resumed.attrs[k] == ref.attrs[k]
    for name in (LABEL_DIM, "label_pattern", "label_confidence", "label_k_dom", "psi_re"):
        np.testing.assert_array_equal(resumed[name].values, ref[name].values)
    with xr.open_dataset(out) as f:  # the history in the file, with CF flag attributes
        assert f["label_pattern"].dtype == np.int8
        assert f["label_pattern"].attrs["flag_meanings"].split()[0] == "not_run"
        assert f[LABEL_DIM].attrs["units"] == "1"


def test_study_config_passes_the_convergence_block():
    from pglsolver.errors import ParameterError
    from pglsolver.study.config import grid, load_config, run_params, schema

    props = schema()["properties"]["convergence"]["properties"]
    defaults = Numerics(dt=0.1, t_end=1.0)
    for key in ("label_window", "label_window_factor", "label_tol"):
        assert props[key]["default"] == getattr(defaults, key)  # one set of defaults
    base = {"grid": {"omega": [1.0], "gamma": [2.5]}}
    on = load_config({**base, "convergence": {"enabled": True, "label_every": 5.0}})
    spec = RunSpec.from_dict(run_params(on, grid(on).to_dict("records")[0]))
    assert spec.numerics.label_every == 5.0
    assert spec.numerics.label_window == props["label_window"]["default"]
    off = load_config(base)
    off_spec = RunSpec.from_dict(run_params(off, grid(off).to_dict("records")[0]))
    assert off_spec.numerics.label_every is None
    with pytest.raises(ParameterError, match=r"convergence\.label_every"):
        load_config({**base, "convergence": {"enabled": True, "label_every": -1}})


# --- the interfaces' own transverse modes in the window of an interface start -----------------

#: b = 4, the study's box: an interface start between lines 3 and 7 and one above line 7
IFACE = dict(b=4.0, L=100.0, N=64, dt=0.1, stepper="split", init="interface", seed=1,
             t_end=1000.0, label_every=10.0)  # fmt: skip


def _spec(**kw):
    return RunSpec.from_dict({**IFACE, **kw})


@pytest.fixture(scope="module")
def gamma7():
    """Line 7 (sigma_s = 0) at b = 4, omega = 1.3 and 2.5."""
    from pglsolver.theory.interface_stability import line7

    return {omega: float(line7(omega, 4.0)) for omega in (1.3, 2.5)}


def test_interface_rate_changes_sign_at_line7(gamma7):
    """lambda_max > 0 below line 7 (sigma_s < 0, coef3), < 0 on and above it; it changes sign
    within the box's O(k_1^2) of line7(omega, 4) (lambda = -sigma_s k^2 + O(k^4)): within 0.02
    in gamma at Ly = 100 and within 0.005 at Ly = 200, below the line."""
    for omega, g7 in gamma7.items():
        for ly, tol in ((100.0, 0.02), (200.0, 0.005)):
            below = interface_rate(_spec(omega=omega, gamma=g7 - tol, Ly=ly))
            on = interface_rate(_spec(omega=omega, gamma=g7 - 1e-4, Ly=ly))  # sigma_s < 0
            assert (below.method, on.method) == ("eq16", "eq16")
            assert below.rate > 0 > on.rate, (omega, ly, below, on)
            assert below.surface_tension < 0
            assert -1e-3 < on.surface_tension < 0


def test_above_line7_no_wall_mode_grows(gamma7):
    """Above line 7 (sigma_s > 0) every box mode decays, the slowest at n = 1, below coef3's
    -sigma_s k_1^2 and close to it: what interface_rate records there without an eigen-solve."""
    from pglsolver.theory.interface_profile import interface_fd
    from pglsolver.theory.interface_stability import transverse_spectrum

    k = 2 * math.pi * np.arange(1, 17) / 100.0
    for omega, g7 in gamma7.items():
        gamma = g7 + 0.3
        r = interface_rate(_spec(omega=omega, gamma=gamma))
        assert (r.method, r.mode) == ("coef3", 1)
        assert r.surface_tension > 0.05
        assert r.rate == pytest.approx(-r.surface_tension * k[0] ** 2)
        lam = transverse_spectrum(k, interface_fd(omega, gamma, 4.0))
        assert (lam < 0).all()
        assert int(np.argmax(lam)) == 0
        assert lam[0] < r.rate
        assert lam[0] == pytest.approx(r.rate, rel=0.15)


def test_interface_rate_is_the_maximum_over_the_box_modes():
    """The search stops past the band's maximum; it finds what all modes n = 1..16 give."""
    from pglsolver.theory.interface_profile import interface_fd
    from pglsolver.theory.interface_stability import transverse_spectrum

    r = interface_rate(_spec(omega=2.1, gamma=2.8))
    lam = transverse_spectrum(2 * math.pi * np.arange(1, 17) / 100.0, interface_fd(2.1, 2.8, 4.0))
    assert lam.max() > 0.01  # well inside the unstable band
    assert r.rate == pytest.approx(lam.max(), rel=1e-6)
    assert r.mode == int(np.argmax(lam)) + 1 > 1
    assert r.method == "eq16"


def test_interface_start_window_is_set_by_the_wall_modes():
    """Between lines 3 and 7 the window of an interface start is factor/lambda_max (> the noise
    start's); above line 7 (lambda_max < 0) it is the noise start's; a start without flat
    states (s <= 1) or another init has no interface rate; where the walls' rate cannot be
    computed the window is infinite (the run goes to its cap, provisional)."""
    between = LabelStability(_spec(omega=2.1, gamma=2.9))
    noise = LabelStability(_spec(omega=2.1, gamma=2.9, init="noise"))
    lam = between.interface.rate
    assert lam > 0
    assert between.window == pytest.approx(max(noise.window, 10.0 / lam))
    assert between.window >= 10.0 / lam > noise.window
    attrs = between.run_attrs()
    assert attrs["interface_growth_rate"] == lam
    assert attrs["label_window_effective"] == between.window
    assert attrs["interface_rate_failure"] == ""
    above = LabelStability(_spec(omega=2.1, gamma=3.5))
    assert above.interface.rate < 0
    assert above.run_attrs()["interface_growth_method"] == "coef3"
    assert above.window == LabelStability(_spec(omega=2.1, gamma=3.5, init="noise")).window
    assert math.isnan(noise.run_attrs()["interface_growth_rate"])
    no_flat = LabelStability(_spec(omega=2.1, gamma=2.2))  # s = 0.66
    assert no_flat.interface is None
    assert math.isnan(no_flat.run_attrs()["interface_growth_rate"])
    assert no_flat.window == LabelStability(_spec(omega=2.1, gamma=2.2, init="noise")).window
    assert settle_window(_spec(omega=2.1, gamma=2.9).numerics, 0.1, math.nan) == math.inf


def test_interface_start_is_not_stopped_before_the_wall_instability_grows(monkeypatch):
    """omega = 2.5, gamma = 3.3 (between lines 3 and 7), L = 40: with the flat state's window
    alone (W = 50) the run stops as "interface" at t ~ 50; with the walls' rate (lambda_max ~
    0.02 at n = 2, W ~ 500) it goes on, and the walls decorate before t = 320."""
    from pglsolver.analysis import convergence

    p = dict(IFACE, omega=2.5, gamma=3.3, L=40.0, N=64, t_end=320.0, label_every=4.0)
    ds = _run(p)
    assert ds.attrs["interface_growth_mode"] == 2
    assert ds.attrs["label_window_effective"] == pytest.approx(
        10.0 / ds.attrs["interface_growth_rate"]
    )
    assert ds.attrs["status"] == "provisional"
    assert ds.attrs["stop_reason"] == "t_end"
    codes = ds["label_pattern"].values
    assert codes[0] == PATTERN_FLAGS["interface"]
    assert (codes != PATTERN_FLAGS["interface"]).any()  # the instability grew before the cap
    monkeypatch.setattr(convergence, "interface_rate", lambda spec: None)
    old = _run(p)  # the window of the flat state alone
    assert old.attrs["label_last"] == "interface"
    assert old.attrs["t_reached"] < 100.0
