"""Checkpointed runs: interrupted anywhere, resumed, they end identical to uninterrupted ones."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from pglsolver.io import write_atomic
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.runfile import History, make_dataset
from pglsolver.numerics.solver import run
from pglsolver.numerics.steppers import SplitStep

PARAMS = dict(
    omega=2.0,
    gamma=2.9,
    b=4.0,
    L=30.0,
    N=32,
    dt=0.05,
    t_end=30.0,
    init="noise",
    seed=7,
    diag_every=1.0,
    snapshot_every=5.0,
    checkpoint_every=4.0,
    stepper="split",
)


def test_resume_after_crash_equals_uninterrupted(tmp_path, monkeypatch):
    spec = RunSpec.from_dict(PARAMS)
    ref = run(spec, checkpoint=tmp_path / "ref.ckpt.nc")
    ckpt, out = tmp_path / "run.ckpt.nc", tmp_path / "run.nc"
    calls = {"n": 0}
    original = SplitStep.advance

    def crashing(self, X, n):
        calls["n"] += 1
        if calls["n"] == 23:  # between checkpoints at t = 20 and t = 24
            raise RuntimeError("simulated crash")
        return original(self, X, n)

    monkeypatch.setattr(SplitStep, "advance", crashing)
    with pytest.raises(RuntimeError, match="simulated crash"):
        run(spec, out=out, checkpoint=ckpt)
    assert not out.exists()  # no half-made run file
    with xr.open_dataset(ckpt) as c:
        assert c.attrs["checkpoint_step"] == 400  # t = 20
    monkeypatch.setattr(SplitStep, "advance", original)
    resumed = run(spec, out=out, checkpoint=ckpt)
    assert not ckpt.exists()
    for name in ("psi_re", "psi_im", "psi_re_snap", "mean_abs2", "rate", "time"):
        np.testing.assert_array_equal(resumed[name].values, ref[name].values)


def test_checkpoint_of_other_parameters_is_refused(tmp_path):
    spec = RunSpec.from_dict({**PARAMS, "t_end": 10.0})
    ckpt = tmp_path / "c.nc"
    other = RunSpec.from_dict({**PARAMS, "t_end": 10.0, "gamma": 3.0})
    ds = make_dataset(other, np.zeros((2, 32, 32)), History(), {"checkpoint_step": 4})
    write_atomic(ds, ckpt)
    with pytest.raises(ValueError, match="checkpoint"):
        run(spec, checkpoint=ckpt)


@pytest.mark.slow
def test_sigkill_then_resume_via_cli(tmp_path):
    """A `pgl run` killed with SIGKILL resumes from its checkpoint and matches a clean run."""
    args = [
        "--omega",
        "2",
        "--gamma",
        "2.9",
        "--b",
        "4",
        "--L",
        "40",
        "--N",
        "64",
        "--dt",
        "0.05",
        "--t-end",
        "400",
        "--seed",
        "3",
        "--checkpoint-every",
        "20",
        "--stepper",
        "split",
    ]
    ckpt, out, ref_out = tmp_path / "c.nc", tmp_path / "r.nc", tmp_path / "ref.nc"
    cmd = [sys.executable, "-m", "pglsolver.cli", "run", *args]
    proc = subprocess.Popen(
        [*cmd, "-o", str(out), "--checkpoint", str(ckpt)],
        start_new_session=True,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.time() + 60
    while not ckpt.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    if not ckpt.exists():
        pytest.skip("run finished before its first checkpoint on this machine")
    assert not out.exists()
    subprocess.run(
        [*cmd, "-o", str(out), "--checkpoint", str(ckpt)], check=True, capture_output=True
    )
    ref_ckpt = tmp_path / "ref.ckpt.nc"
    subprocess.run(
        [*cmd, "-o", str(ref_out), "--checkpoint", str(ref_ckpt)], check=True, capture_output=True
    )
    with xr.open_dataset(out) as a, xr.open_dataset(ref_out) as b:
        np.testing.assert_array_equal(a.psi_re.values, b.psi_re.values)
        np.testing.assert_array_equal(a.mean_abs2.values, b.mean_abs2.values)
    assert not ckpt.exists()


def test_resumed_steady_run_stops_where_uninterrupted_one_does(tmp_path, monkeypatch):
    """A start that is already steady: the sample taken before the first step is not counted
    towards the steady window, neither by an uninterrupted run nor by one resumed."""
    spec = RunSpec.from_dict(
        dict(PARAMS, omega=1.0, gamma=2.5, init="flat", noise=0.0, t_end=50.0, dt=0.1)
        | dict(snapshot_every=None, checkpoint_every=2.0, steady_tol=1e-2, steady_window=5.0)
    )
    ref = run(spec, checkpoint=tmp_path / "ref.nc")
    assert ref.attrs["t_reached"] == pytest.approx(6.0)  # first counted sample at t = 1
    ckpt = tmp_path / "c.nc"
    original, calls = SplitStep.advance, {"n": 0}

    def crashing(self, X, n):
        calls["n"] += 1
        if calls["n"] == 5:  # after the checkpoint at t = 4
            raise RuntimeError("simulated crash")
        return original(self, X, n)

    monkeypatch.setattr(SplitStep, "advance", crashing)
    with pytest.raises(RuntimeError, match="simulated crash"):
        run(spec, out=tmp_path / "r.nc", checkpoint=ckpt)
    monkeypatch.setattr(SplitStep, "advance", original)
    resumed = run(spec, out=tmp_path / "r.nc", checkpoint=ckpt)
    assert resumed.attrs["t_reached"] == ref.attrs["t_reached"]
    np.testing.assert_array_equal(resumed.rate.values, ref.rate.values)


def test_wall_time_of_a_resumed_run_counts_every_segment(tmp_path, monkeypatch):
    """The first segment is made slow (a sleep in each advance): the resumed run's wall_time
    includes it, as stored in the checkpoint, and the fast second segment on top."""
    spec = RunSpec.from_dict(dict(PARAMS, t_end=12.0, snapshot_every=None))
    ckpt = tmp_path / "c.nc"
    original, calls = SplitStep.advance, {"n": 0, "slept": 0.0}

    def slow_then_crash(self, X, n):
        calls["n"] += 1
        if calls["n"] == 10:  # after the checkpoint at t = 8 (samples at t = 1, 2, ...)
            raise RuntimeError("simulated crash")
        time.sleep(0.02)
        calls["slept"] += 0.02
        return original(self, X, n)

    monkeypatch.setattr(SplitStep, "advance", slow_then_crash)
    with pytest.raises(RuntimeError, match="simulated crash"):
        run(spec, out=tmp_path / "r.nc", checkpoint=ckpt)
    with xr.open_dataset(ckpt) as c:
        first = float(c.attrs["wall_time"])
    assert first >= 8 * 0.02  # eight slow advances before the checkpoint at t = 8
    monkeypatch.setattr(SplitStep, "advance", original)
    t0 = time.perf_counter()
    resumed = run(spec, out=tmp_path / "r.nc", checkpoint=ckpt)
    second = time.perf_counter() - t0
    assert first < resumed.attrs["wall_time"] <= first + second
