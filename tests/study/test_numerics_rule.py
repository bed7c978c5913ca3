"""The per-point numerics rule (pglsolver.study.numerics_rule) on known cases: the fastest mode
of ψ = 0 against a direct maximisation, the box against the onset wavelength of line 1 (points
per wavelength), dt against the stability rule, the cap against the growth time, bad input."""

from __future__ import annotations

import copy
import math
import re

import numpy as np
import pytest

from pglsolver import theory
from pglsolver.errors import ParameterError
from pglsolver.numerics.stability import max_stable_dt
from pglsolver.study.config import grid, load_config, run_params
from pglsolver.study.numerics_rule import box_scale, fastest_growth, onset_k2, point_numerics
from pglsolver.study.resources import study_solve_resources
from pglsolver.theory.linear import trivial_growth_rate

#: the atlas's numerics on a small grid (config/atlas.yaml's rule)
RULED: dict = {
    "study": "ruled",
    "grid": {"omega": [0.0, 1.5, 3.0], "gamma": [0.8, 2.0, 5.0], "b": [0.5, 4.0, 8.0]},
    "mesh": {"L": 100.0, "N": 128},
    "numerics": {"stepper": "split", "dt": 0.1, "t_end": 1000.0, "steady_tol": None},
    "numerics_rule": {"enabled": True, "b_ref": 4.0, "cap_growth_times": 4.0, "cap_max": 2000.0},
    "convergence": {"enabled": True},
}


@pytest.mark.parametrize("b", [0.5, 1.0, 4.0, 8.0])
@pytest.mark.parametrize("omega", [0.0, 0.7, 3.0])
@pytest.mark.parametrize("gamma", [0.8, 1.8, 4.0])
def test_fastest_growth_is_the_maximum_of_the_growth_rate(b, omega, gamma):
    """k*², σ* in closed form equal the maximum of σ(k) (cond1) over a fine k grid."""
    k = np.linspace(0.0, 3.0, 300001)
    rate = trivial_growth_rate(k, omega, gamma, b)
    k2, sigma = fastest_growth(omega, gamma, b)
    assert sigma == pytest.approx(rate.max(), abs=1e-8)
    assert math.sqrt(k2) == pytest.approx(k[rate.argmax()], abs=1e-4)


@pytest.mark.parametrize("b", [0.5, 2.0, 4.0, 8.0])
def test_growth_vanishes_on_line_1_at_the_onset_wavenumber(b):
    """On line 1 (γ² = (ω + b)²/(1 + b²), where b ω > 1) the fastest mode is marginal and its
    wavenumber is the onset one, k₁² = (b ω − 1)/(1 + b²)."""
    omega = 3.0
    k2, sigma = fastest_growth(omega, float(theory.line1(omega, b)), b)
    assert sigma == pytest.approx(0.0, abs=1e-12)
    assert k2 == pytest.approx(onset_k2(omega, b), rel=1e-12)
    assert k2 == pytest.approx((b * omega - 1) / (1 + b * b))


def test_box_keeps_the_points_per_shortest_wavelength():
    """L(b) k₁(b) is the same on every plane (the shortest growing wavelength measured in the
    box and, with N fixed, in mesh points); at b_ref the box is the validated one."""
    cfg = load_config(RULED)
    shown = {}
    for p in grid(cfg).to_dict("records"):
        r = run_params(cfg, p)
        assert r["N"] == 128
        shown.setdefault(p["b"], set()).add(r["L"])
    assert all(len(v) == 1 for v in shown.values())  # one box per plane
    L = {b: v.pop() for b, v in shown.items()}
    assert L[4.0] == 100.0
    per = {b: L[b] * math.sqrt(onset_k2(3.0, b)) / (2 * math.pi) for b in L}
    assert per[0.5] == pytest.approx(per[4.0])
    assert per[8.0] == pytest.approx(per[4.0])
    # known values: b = 8 needs a 35 % larger box, b = 1 and 2 (k1 = 1) a 20 % smaller one
    assert L[8.0] == pytest.approx(100 * math.sqrt((11 / 17) / (23 / 65)))
    assert box_scale(1.0, 4.0, 3.0) == box_scale(2.0, 4.0, 3.0) == pytest.approx(math.sqrt(11 / 17))
    # no finite-k onset at b omega_max <= 1: the validated box
    assert box_scale(0.3, 4.0, 3.0) == 1.0


def test_dt_is_the_study_dt_within_the_stability_limit():
    """The split step has no limit (dt = numerics.dt everywhere); ETDRK4 takes
    0.6/(γ − 1) where that is smaller (γ = 5: 0.15 < 0.2)."""
    cfg = load_config(RULED)
    assert {run_params(cfg, p)["dt"] for p in grid(cfg).to_dict("records")} == {0.1}
    raw = copy.deepcopy(RULED)
    raw["numerics"].update(stepper="etdrk4", dt=0.2)
    cfg = load_config(raw)  # no refusal of dt = 0.2 at gamma = 5: the rule lowers it there
    for p in grid(cfg).to_dict("records"):
        dt = run_params(cfg, p)["dt"]
        assert dt == pytest.approx(min(0.2, max_stable_dt("etdrk4", p["gamma"])))
    dt = point_numerics(cfg, {"omega": 1.0, "gamma": 5.0, "b": 4.0}, 3.0)["dt"]
    assert dt == pytest.approx(0.15)


def test_cap_covers_four_growth_times_of_the_noise():
    """Far from line 1 the cap is t_ref; just above it, 4 ln(1/noise)/σ* rounded up to a label
    interval; at most cap_max; below line 1 (nothing grows) t_ref."""
    cfg = load_config(RULED)
    noise = cfg["initial"]["noise"]
    # a larger box: t_ref (L/L_ref)^2, the time closed domains need to shrink; never below t_ref
    scale = box_scale(8.0, 4.0, 3.0)
    want = 10 * math.ceil(1000 * scale**2 / 10)
    assert point_numerics(cfg, {"omega": 1.5, "gamma": 3.0, "b": 8.0}, 3.0)["t_end"] == want == 1830
    assert point_numerics(cfg, {"omega": 1.5, "gamma": 3.0, "b": 2.0}, 3.0)["t_end"] == 1000.0
    assert point_numerics(cfg, {"omega": 1.5, "gamma": 3.0, "b": 4.0}, 3.0)["t_end"] == 1000.0
    assert point_numerics(cfg, {"omega": 1.5, "gamma": 0.8, "b": 4.0}, 3.0)["t_end"] == 1000.0
    g1 = float(theory.line1(3.0, 4.0))
    for dg, want in ((0.012, None), (1e-5, 2000.0)):
        sigma = fastest_growth(3.0, g1 + dg, 4.0)[1]
        cap = point_numerics(cfg, {"omega": 3.0, "gamma": g1 + dg, "b": 4.0}, 3.0)["t_end"]
        if want is None:
            want = 10 * math.ceil(4 * math.log(1 / noise) / sigma / 10)
            assert 1000 < want < 2000
        assert cap == want


def test_rule_off_leaves_the_study_numerics():
    raw = copy.deepcopy(RULED)
    raw["numerics_rule"]["enabled"] = False
    cfg = load_config(raw)
    for p in grid(cfg).to_dict("records"):
        r = run_params(cfg, p)
        assert (r["L"], r["dt"], r["t_end"]) == (100.0, 0.1, 1000.0)


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"grid": {"b": [-1.0, 4.0]}}, "grid.b"),
        ({"numerics_rule": {"b_ref": 0.2}}, "numerics_rule.b_ref"),
        ({"hysteresis": {"enabled": True, "axis": "b"}}, "numerics_rule.enabled"),
        ({"numerics_rule": {"cap_growth_times": 0}}, "numerics_rule.cap_growth_times"),
    ],
)
def test_bad_rule_input_names_the_field(change, field):
    raw = copy.deepcopy(RULED)
    for key, sub in change.items():
        raw.setdefault(key, {}).update(sub)
    with pytest.raises(ParameterError, match="^" + re.escape(field)):
        load_config(raw)


def test_batch_resources_budget_the_longest_run():
    """A job's request under the rule is its points times the steps of the longest of them."""
    cfg = load_config(RULED)
    g1 = float(theory.line1(3.0, 4.0))
    runs = [run_params(cfg, {**p, "omega": 3.0, "gamma": gamma, "b": 4.0})
            for gamma, p in ((g1 + 1e-5, grid(cfg).iloc[0].to_dict()), (3.0, {}))]  # fmt: skip
    assert [r["t_end"] for r in runs] == [2000.0, 1000.0]
    plain = copy.deepcopy(cfg)
    plain["numerics"]["t_end"] = 2000.0
    assert study_solve_resources(cfg, runs=runs) == study_solve_resources(plain, points=2)
