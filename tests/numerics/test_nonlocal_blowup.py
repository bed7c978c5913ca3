"""Eq. w's blow-up from noise: the gain G = ε' π r0² k_c² (pglsolver.numerics.models.pgle),
its threshold 3/2 against runs, and the refusal of the start it blows up."""

import math

import numpy as np
import pytest

from pglsolver.errors import BlowUpError, ParameterError
from pglsolver.numerics.grid import Domain, Grid
from pglsolver.numerics.models import PGLEParams, build_model
from pglsolver.numerics.models.pgle import NONLOCAL_BLOWUP_GAIN, nonlocal_gain
from pglsolver.numerics.params import InitSpec, RunSpec
from pglsolver.numerics.solver import run

#: Fig. supos's caption values (eq. w without 1/S) from noise.
CAPTION = dict(model="pgle", omega=1.2, gamma=1.75, b=4.0, eps=0.002, r0=40.0, w_norm="none",
               L=160.0, N=128, dt=0.1, stepper="split", t_end=60.0, init="noise", seed=1,
               noise=0.01)  # fmt: skip


def _r0_for(gain: float, omega: float, b: float, eps: float) -> float:
    """r0 with ε π r0² (ω/b) = ``gain``: an independent inversion of the gain."""
    return math.sqrt(gain / (eps * math.pi * omega / b))


def test_gain_is_w_of_a_stripe_over_half_its_squared_amplitude():
    """For ψ = A cos(k_c x), k_c² = ω/b, eq. w's w (the model's FFT convolution) is uniform
    and equals G A²/2: the balance dA/dt = λA − (3/4 − G/2)A³ the threshold rests on."""
    L, N, n = 160.0, 128, 14
    k = 2 * math.pi * n / L
    p = PGLEParams(omega=4.0 * k**2, gamma=1.75, b=4.0, eps=0.002, r0=40.0, w_norm="none")
    grid = Grid(Domain(L, L, N, N))
    X_, _ = grid.mesh()
    A = 0.8
    w = build_model("pgle", p, grid).w(np.array([A * np.cos(k * X_), 0 * X_]))
    gain = nonlocal_gain(p, L * L)
    assert gain == pytest.approx(0.002 * math.pi * 40.0**2 * k**2, rel=1e-12)
    assert np.allclose(w, gain * A**2 / 2, rtol=1e-9)


def _blowup_time(**over) -> float | None:
    """When a run from noise at ω = 2, γ = 2.9, b = 4 (L = 50) blows up (None: it reaches
    t = 100); built past RunSpec.from_dict, which refuses the start."""
    d = dict(CAPTION, omega=2.0, gamma=2.9, L=50.0, N=64, t_end=100.0, **over)
    spec = RunSpec.from_dict({**d, "init": "interface"})  # the same run, checked
    spec = RunSpec(spec.model, spec.params, spec.domain, spec.numerics,
                   InitSpec(kind="noise", seed=1, noise=0.01))  # fmt: skip
    try:
        run(spec)
    except BlowUpError as exc:
        msg = str(exc)
    else:
        return None
    assert "w_norm=none" in msg  # the reason, not "try a smaller dt"
    assert "smaller dt" not in msg
    return float(msg.split("t=")[1].split(" ")[0])


def test_threshold_against_runs():
    """Below the gain 3/2 a pattern grown from noise saturates (G = 1.2, to t = 100); above
    (G = 1.9) it blows up, at the same time at dt = 0.1 and 0.05: the model's blow-up, not
    the time step's."""
    below = _r0_for(1.2, 2.0, 4.0, 0.002)
    above = _r0_for(1.9, 2.0, 4.0, 0.002)
    assert _blowup_time(r0=below) is None
    t1, t2 = _blowup_time(r0=above), _blowup_time(r0=above, dt=0.05)
    assert t1 is not None
    assert t2 is not None
    assert t1 < 20
    assert abs(t1 - t2) <= 1.0


def test_noise_start_refused_at_caption_values():
    """RunSpec refuses the noise start at the caption values (G = 3.02), naming w_norm; the
    interface and spot starts of Fig. supos, w_norm area and G just below 3/2 pass."""
    with pytest.raises(ParameterError) as exc:
        RunSpec.from_dict(CAPTION)
    assert exc.value.field == "w_norm"
    assert exc.value.value == "none"
    assert "3.02" in exc.value.reason
    assert "finite time" in exc.value.reason
    for over in ({"init": "interface"}, {"init": "spot"}, {"w_norm": "area"},
                 {"r0": 0.99 * _r0_for(NONLOCAL_BLOWUP_GAIN, 1.2, 4.0, 0.002)}):  # fmt: skip
        RunSpec.from_dict({**CAPTION, **over})
    with pytest.raises(ParameterError, match="eps"):  # w_norm area, a strong eps: named eps
        RunSpec.from_dict({**CAPTION, "w_norm": "area", "eps": 0.002 * 160.0**2})


def test_study_config_refuses_noise_start(tmp_path):
    """A study with eq. w without 1/S from noise is refused at load with the key path and the
    point: ω = 0.5 (G = 1.26, the first point) passes, ω = 1.2 (G = 3.02) does not."""
    import yaml

    from pglsolver.study.config import load_config

    cfg = {"study": "w", "model": {"name": "pgle", "eps": 0.002, "r0": 40.0, "w_norm": "none"},
           "grid": {"omega": [0.5, 1.2], "gamma": [1.75], "b": [4.0], "init": ["noise"]},
           "mesh": {"L": 160.0, "N": 128}, "numerics": {"dt": 0.1, "t_end": 100.0}}  # fmt: skip
    with pytest.raises(ParameterError) as exc:
        load_config(cfg)
    assert exc.value.field == "model.w_norm"
    assert "omega=1.2" in exc.value.reason
    cfg["grid"]["init"] = ["interface"]
    path = tmp_path / "ok.yaml"
    path.write_text(yaml.safe_dump(cfg))
    assert load_config(path)["model"]["w_norm"] == "none"
