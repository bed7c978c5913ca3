"""Roll vs domain pattern: the features against the flat-state amplitude, and the rules on them."""

import numpy as np
import pytest

from pglsolver.analysis.amplitude import amplitude_features, flat_amplitude, k_fastest
from pglsolver.analysis.classify import ClassifierSettings, classify

OMEGA, GAMMA, B = 2.0, 2.9, 4.0  # between lines 3 and 7 at b = 4: flat states exist
L, N = 100.0, 128


def _layout(seed: int = 3) -> np.ndarray:
    """cos φ of a meandering, labyrinth-like layout: 9 wavelengths along x, bent by periodic
    displacements (random phases, amplitudes 3-5 rad): bent enough that the stripe coherence
    (0.6) no longer tells rolls from domains."""
    r = np.random.default_rng(seed)
    x = np.arange(N) * (L / N)
    X, Y = np.meshgrid(x, x)
    q = 2 * np.pi / L
    phi = 9 * q * X
    for mx, my in ((0, 1), (1, 0), (1, 1), (1, -1), (0, 2), (2, 0)):
        phi = phi + r.uniform(3.0, 5.0) * np.sin(q * (mx * X + my * Y) + r.uniform(0, 2 * np.pi))
    return np.cos(phi)


def _psi(A: np.ndarray) -> np.ndarray:
    """ψ = A e^{iθ} on the axis of the flat states (plus a small transverse part)."""
    _, theta = flat_amplitude(OMEGA, GAMMA)
    return (A + 0.05j * A) * np.exp(1j * theta)


@pytest.fixture(scope="module")
def built_fields():
    a, _ = flat_amplitude(OMEGA, GAMMA)
    g = _layout()
    rolls = 2.0 * a * g  # sinusoidal rolls swinging to ±2a
    # ψ± domains: tanh walls, plateaus near a overshooting to 1.3 a, the same zero lines
    domains = 1.3 * a * np.tanh(g / 0.5) / np.tanh(2.0)
    return a, g, _psi(rolls), _psi(domains)


def test_same_layout_rolls_are_stripes_domains_are_labyrinth_with_margins(built_fields):
    _, _, rolls, domains = built_fields
    assert np.array_equal(np.sign(rolls.real), np.sign(domains.real))  # one layout
    st = ClassifierSettings()
    lr = classify(rolls, (L, L), omega=OMEGA, gamma=GAMMA, b=B)
    ld = classify(domains, (L, L), omega=OMEGA, gamma=GAMMA, b=B)
    assert lr.pattern == "stripes", lr.reason
    assert ld.pattern == "labyrinth", ld.reason
    fr, fd = lr.features, ld.features
    assert fr["swing_a"] >= st.swing_max + st.swing_width
    assert fd["swing_a"] <= st.swing_max - st.swing_width
    assert fr["plateau_a"] <= st.plateau_a_min - st.plateau_a_width
    assert fd["plateau_a"] >= st.plateau_a_min + st.plateau_a_width
    assert fd["still_plateau_a"] <= st.still_interface_min - st.still_interface_width
    assert lr.confidence >= 0.9
    assert ld.confidence >= 0.9


def test_field_only_cannot_tell_them_and_says_so(built_fields):
    _, _, rolls, domains = built_fields
    st = ClassifierSettings()
    for psi in (rolls, domains):  # without omega, gamma: the coherence rule of version 1
        lab = classify(psi, (L, L))
        assert lab.pattern == "labyrinth"
        assert lab.confidence <= st.field_only_confidence_max
        assert np.isnan(lab.features["swing_a"])


def test_field_on_both_thresholds_gets_confidence_one_half(built_fields):
    # the crossover above line 3: swing and plateaus on their thresholds -> "in between"
    _, _, _, domains = built_fields
    f = classify(domains, (L, L), omega=OMEGA, gamma=GAMMA, b=B).features
    on = ClassifierSettings(swing_max=f["swing_a"], plateau_a_min=f["plateau_a"])
    lab = classify(domains, (L, L), omega=OMEGA, gamma=GAMMA, b=B, settings=on)
    assert lab.confidence == pytest.approx(0.5, abs=0.02)
    far = ClassifierSettings(swing_max=f["swing_a"] + 2 * on.swing_width,
                             plateau_a_min=f["plateau_a"] - 2 * on.plateau_a_width)
    lab = classify(domains, (L, L), omega=OMEGA, gamma=GAMMA, b=B, settings=far)
    assert lab.pattern == "labyrinth"
    assert lab.confidence == pytest.approx(1.0)


def test_below_line_2_never_a_domain_pattern(built_fields):
    _, _, _, domains = built_fields
    omega, gamma = 2.0, 2.1  # s = 0.64 < 1: no flat state
    lab = classify(domains, (L, L), omega=omega, gamma=gamma, b=B)
    assert lab.features["a_theory"] == 0.0
    assert lab.pattern != "labyrinth"


def test_flat_amplitude_and_fastest_k_against_closed_forms():
    a, theta = flat_amplitude(OMEGA, GAMMA)
    s = np.sqrt(GAMMA**2 - OMEGA**2)
    assert a == pytest.approx(np.sqrt(s - 1.0))
    assert theta == pytest.approx(0.5 * np.arctan2(OMEGA, s))
    assert flat_amplitude(2.0, 2.1) == (0.0, pytest.approx(np.nan, nan_ok=True))
    # dλ/d(k²) = 0 of λ = -1 - k² + sqrt(γ² - (ω - b k²)²) gives ω - b k² = γ / sqrt(1 + b²)
    k2 = (OMEGA - GAMMA / np.sqrt(1 + B * B)) / B
    assert k_fastest(OMEGA, GAMMA, B) == pytest.approx(np.sqrt(k2), abs=1e-3)


def test_swing_and_plateau_of_a_sinusoid_against_its_distribution():
    a, theta = flat_amplitude(OMEGA, GAMMA)
    c = 2.0 * a
    n = 512
    x = np.arange(n) * (L / n)
    X, Y = np.meshgrid(x, x)
    # oblique wave (8, 3): the n² samples take n evenly spaced phases
    psi = c * np.cos(2 * np.pi * (8 * X + 3 * Y) / L) * np.exp(1j * theta)
    f = amplitude_features(psi, (L, L), OMEGA, GAMMA, B)
    # for A = c cos(x), x uniform: P(A > q) = arccos(q / c) / π, so q99 = c cos(0.01 π)
    assert f["swing_a"] == pytest.approx(c * np.cos(0.01 * np.pi) / a, rel=2e-3)
    lo, hi = 0.7 * a / c, 1.3 * a / c  # | |A|/a - 1 | < 0.3  <=>  lo < |cos| < hi
    expected = 2 * (np.arccos(lo) - np.arccos(hi)) / np.pi
    assert f["plateau_a"] == pytest.approx(expected, abs=0.01)


def test_still_plateau_of_two_tanh_interfaces_against_closed_form():
    a, theta = flat_amplitude(OMEGA, GAMMA)
    w, n = 2.0, 512
    x = np.arange(n) * (L / n)
    X, _ = np.meshgrid(x, x)
    A = a * np.tanh((L / 4 - np.abs(X - L / 2)) / w)  # interfaces at x = L/4, 3L/4
    unsmoothed = ClassifierSettings(smooth_length=1e-9)  # (settings take lengths > 0)
    f = amplitude_features(A * np.exp(1j * theta), (L, L), OMEGA, GAMMA, B, settings=unsmoothed)
    # plateau: |tanh| > 0.7; still: also (a/w) sech² < 0.25 a k_ref  <=>  tanh² > 1 - 0.25 k_ref w
    k_ref = k_fastest(OMEGA, GAMMA, B)
    t_still = max(0.7, np.sqrt(1 - 0.25 * k_ref * w))
    assert f["plateau_a"] == pytest.approx(1 - 4 * w * np.arctanh(0.7) / L, abs=0.01)
    assert f["still_plateau_a"] == pytest.approx(1 - 4 * w * np.arctanh(t_still) / L, abs=0.01)


def test_unknown_parameters_give_nan_features():
    psi = np.ones((16, 16), complex)
    f = amplitude_features(psi, (10.0, 10.0), None, None)
    assert all(np.isnan(v) for v in f.values())
    f = amplitude_features(psi, (10.0, 10.0), OMEGA, GAMMA, None)
    assert np.isfinite(f["swing_a"])
    assert np.isnan(f["still_plateau_a"])


def test_localised_spot_on_quiet_background_is_named_not_two_phases(rng):
    # a density-model oscillon: one bump on ψ = 0, whose noise splits the sign 50/50
    n, length = 128, 50.0
    x = np.arange(n) * (length / n)
    X, Y = np.meshgrid(x, x)
    r = np.hypot(X - 20.0, Y - 30.0)
    psi = 0.8 * np.exp(-((r / 2.0) ** 2)) * np.cos(1.2 * r) + 1e-4 * rng.standard_normal((n, n))
    lab = classify(psi.astype(complex), (length, length))
    assert lab.features["quiet_fraction"] > 0.9
    assert lab.features["frac_minor"] > 0.3  # the sign alone would call it two phases
    assert lab.pattern == "super_oscillons", lab.reason
