"""The compiled kernels against the numpy reference, the float32 path, and the fallback.

Every model (eq1 with the forcing of eq_11, eq1 with the non-local w, sh1, eq0a/eq0b) × both
steppers × both precisions is stepped 20 times on an N = 16 or 32 mesh by both implementations
from the same state. The compiled kernels do the reference's operations in the same order, so
the only differences allowed are those of the math library: the w flow's exp (numpy's SIMD exp
and LLVM's differ by an ulp) amplified over 20 steps. Tolerance: max |Δ| ≤ 1e-12 · max |X| in
float64 (measured: 0 everywhere but the w split step, 5e-16) and ≤ 2e-5 · max |X| in float32
(measured: 0, and 9e-7 for the w split step), i.e. a few hundred ulps, far below any
difference a scheme or a wrong operand makes (a changed coefficient or a lost term moves the
field by ≥ 1e-3 here). The compiled functions are compiled once per process (numba caches them
on disk), and the meshes are small, so these tests add seconds, not minutes.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from pglsolver.errors import ParameterError
from pglsolver.numerics import kernels, steppers
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.models import FieldSetup, build_model
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.numerics.steppers import SCHEMES, build_stepper

pytest.importorskip("numba")

#: one parameter set per model (and eq1 with q, Φ and with w), in noisy states that evolve
MODELS = {
    "pgle_forced": {"model": "pgle", "omega": 1.0, "gamma": 2.5, "b": 4.0, "q": 0.1, "Phi": 0.3},
    "pgle_w": {"model": "pgle", "omega": 1.0, "gamma": 2.5, "b": 4.0, "eps": 0.002,
               "w_norm": "none", "r0": 3.0},
    "sh": {"model": "sh", "delta": 3.0},
    "density": {"model": "density", "omega": 1.0, "gamma": 2.0, "b": 2.0, "zeta": 1.0,
                "beta": 1.0, "rho0": 1.0},
}  # fmt: skip
MESH = {"pgle_forced": 32, "pgle_w": 16, "sh": 32, "density": 16}
TOL = {"float64": 1e-12, "float32": 2e-5}
STEPS, DT = 20, 0.05


def _spec(name: str, **kw) -> RunSpec:
    d = {**MODELS[name], "L": 20.0, "N": MESH[name], "dt": DT, "t_end": 1.0, "noise": 0.3}
    return RunSpec.from_dict({**d, "seed": 2, **kw})


def _step(spec: RunSpec, stepper: str, precision: str, kern: str) -> tuple[np.ndarray, object]:
    grid = Grid(spec.domain)
    X = make_initial(spec, grid)
    setup = FieldSetup(precision=precision, kernels=kern)
    model = build_model(spec.model, spec.params, grid, setup)
    st = build_stepper(stepper, model, DT)
    st.advance(X, STEPS)
    return X, st


@pytest.mark.parametrize("precision", ["float64", "float32"])
@pytest.mark.parametrize("stepper", list(SCHEMES))
@pytest.mark.parametrize("name", list(MODELS))
def test_compiled_equals_numpy(name, stepper, precision):
    spec = _spec(name)
    ref, st_ref = _step(spec, stepper, precision, "numpy")
    got, st = _step(spec, stepper, precision, "numba")
    assert st_ref.kern is None
    assert st.kern is not None
    assert st.fft.real.dtype == np.dtype(precision)
    scale = np.abs(ref).max()
    assert np.all(np.isfinite(got))
    assert np.abs(got - ref).max() <= TOL[precision] * scale
    X0 = make_initial(spec, Grid(spec.domain))
    assert np.abs(ref - X0).max() > 1e-3 * scale  # the runs moved: the comparison means something


@pytest.mark.parametrize("stepper", list(SCHEMES))
@pytest.mark.parametrize("name", list(MODELS))
def test_float32_is_single_precision(name, stepper):
    """float32 differs from float64 by single-precision rounding: above float64's round-off
    (so the path really is float32) and at most ~1e-4 relative after 20 steps."""
    spec = _spec(name)
    X64, _ = _step(spec, stepper, "float64", "auto")
    X32, st = _step(spec, stepper, "float32", "auto")
    assert st.fft.spec.dtype == np.complex64
    err = np.linalg.norm(X32 - X64) / np.linalg.norm(X64)
    assert 1e-10 < err < 1e-4


def test_precision_is_recorded_and_validated(tmp_path):
    spec = _spec("pgle_forced", precision="float32", t_end=0.25)
    assert spec.to_dict()["precision"] == "float32"  # a run setting, like dt and the stepper
    ds = run(spec, out=tmp_path / "r.nc")
    assert ds.attrs["precision"] == "float32"
    assert ds["psi_re"].dtype == np.float64  # the file keeps float64 fields, rounded once
    with pytest.raises(ParameterError, match="precision"):
        _spec("pgle_forced", precision="float16")
    with pytest.raises(ParameterError, match="kernels"):
        _spec("pgle_forced", kernels="fortran")


def test_env_forces_numpy(monkeypatch):
    monkeypatch.setenv(kernels.ENV, "numpy")
    assert kernels.resolve("auto") == "numpy"
    assert kernels.resolve("numba") == "numba"  # an explicit request wins over the environment
    _, st = _step(_spec("sh"), "split", "float64", "auto")
    assert st.kern is None
    monkeypatch.setenv(kernels.ENV, "cuda")
    with pytest.raises(ParameterError, match=kernels.ENV):
        kernels.resolve("auto")


def test_without_numba_runs_numpy(monkeypatch, tmp_path):
    """numba missing (masked in sys.modules, as if not installed): ``auto`` runs the numpy
    path, writes the same fields as a forced-numpy run, and an explicit ``numba`` is refused."""
    monkeypatch.delenv(kernels.ENV, raising=False)
    monkeypatch.setattr(kernels, "_COMPILED", None)
    monkeypatch.setitem(sys.modules, "numba", None)
    monkeypatch.setitem(sys.modules, "pglsolver.numerics.kernels._compiled", None)
    assert not kernels.available()
    spec = _spec("pgle_forced", t_end=0.5)
    ds = run(spec, out=tmp_path / "auto.nc")
    assert ds.attrs["kernels_used"] == "numpy"
    ref = run(_spec("pgle_forced", t_end=0.5, kernels="numpy"))
    assert np.array_equal(ds["psi_re"].values, ref["psi_re"].values)
    with pytest.raises(ParameterError, match="kernels"):
        build_model("sh", _spec("sh").params, Grid(_spec("sh").domain), FieldSetup(kernels="numba"))


def test_broken_numba_falls_back(monkeypatch):
    """numba found but failing to import: ``auto`` warns and uses numpy; ``numba`` raises."""
    monkeypatch.delenv(kernels.ENV, raising=False)
    monkeypatch.setattr(kernels, "_COMPILED", None)
    monkeypatch.setattr(kernels, "available", lambda: True)
    monkeypatch.setitem(sys.modules, "pglsolver.numerics.kernels._compiled", None)
    assert kernels.load("auto") is None
    with pytest.raises(ParameterError, match="fails to import"):
        kernels.load("numba")


def test_cache_dir(monkeypatch, tmp_path):
    """NUMBA_CACHE_DIR wins; else the package's __pycache__ where writable; else the user's
    cache; else a per-user folder of the temporary directory."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "given"))
    assert kernels.cache_dir() == tmp_path / "given"
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    own = kernels.cache_dir()
    assert own.name == "__pycache__" or own == tmp_path / "xdg" / "pglsolver" / "numba"
    real = kernels._writable
    monkeypatch.setattr(kernels, "_writable", lambda p: "__pycache__" not in str(p) and real(p))
    assert kernels.cache_dir() == tmp_path / "xdg" / "pglsolver" / "numba"
    monkeypatch.setattr(kernels, "_writable", lambda p: False)
    import tempfile

    last = kernels.cache_dir()
    assert last.parent == Path(tempfile.gettempdir())
    assert last.name.startswith("pglsolver-numba-")


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_block_operator_compiled_equals_chunked(rng, dtype):
    """The compiled 2×2 and 1×1 products against the numpy row-chunked ones, in each mode
    (out = Cx in place, out += Cx, out = base + Cx): the same sums in the same order."""
    K, ny, nk = 9, 10, 7
    inverse = rng.integers(0, K, size=(ny, nk))
    blocks = [((0, 1), rng.standard_normal((K, 2, 2))), ((2,), rng.standard_normal((K, 1, 1)))]
    ref = steppers.BlockOperator(blocks, inverse, dtype)
    got = steppers.BlockOperator(blocks, inverse, dtype, kernels.compiled())
    x, y, base = (rng.standard_normal((3, ny, 2 * nk)).astype(dtype) for _ in range(3))
    tmp = np.empty((4, ny, 2 * nk), dtype)
    for kw in ({}, {"accumulate": True}, {"base": base}):
        outs = []
        for op in (ref, got):
            out = x.copy() if not kw else y.copy()
            op.apply(x.copy() if kw else out, out, tmp, **kw)
            outs.append(out)
        assert np.array_equal(*outs), kw


def test_auto_compiles_only_meshes_where_it_pays(monkeypatch):
    """``auto`` takes numba from AUTO_MIN_POINTS points up (numba installed), numpy below;
    an explicit request and the environment variable win over the mesh size."""
    monkeypatch.delenv(kernels.ENV, raising=False)
    big, small = kernels.AUTO_MIN_POINTS, kernels.AUTO_MIN_POINTS - 1
    assert kernels.resolve("auto", small) == "numpy"
    assert kernels.resolve("auto", big) == ("numba" if kernels.available() else "numpy")
    assert kernels.resolve("auto") == ("numba" if kernels.available() else "numpy")
    if kernels.available():
        assert kernels.resolve("numba", 16) == "numba"
        monkeypatch.setenv(kernels.ENV, "numba")
        assert kernels.resolve("auto", 16) == "numba"
    spec = _spec("sh")  # a small mesh: auto runs the numpy reference
    monkeypatch.delenv(kernels.ENV, raising=False)
    _, st = _step(spec, "split", "float64", "auto")
    assert np.prod(Grid(spec.domain).shape) < big
    assert st.kern is None


@pytest.mark.slow
def test_a_corrupt_cache_is_compiled_again(tmp_path):
    """Issue 36:9: every file of numba's cache garbage (a disk that filled, a killed writer):
    the next compiled run warns, compiles its kernels again and gives the run of the numpy
    kernels (to round-off, as above); the run after it loads the repaired cache."""
    import os
    import subprocess

    import xarray as xr

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONWARNINGS": "ignore"}
    base = [sys.executable, "-m", "pglsolver.cli", "run", "--omega", "1", "--gamma", "2.5",
            "--b", "4", "--L", "20", "--N", "16", "--dt", "0.1", "--t-end", "1", "--seed", "3"]

    def pgl_run(name: str, kernels_: str) -> subprocess.CompletedProcess:
        return subprocess.run([*base, "--kernels", kernels_, "-o", str(tmp_path / name)],
                              env=env, capture_output=True, text=True, timeout=600)  # fmt: skip

    assert pgl_run("ref.nc", "numpy").returncode == 0
    assert pgl_run("first.nc", "numba").returncode == 0  # fills the cache
    files = [p for p in (tmp_path / "cache").rglob("*") if p.is_file()]
    assert any(p.suffix == ".nbi" for p in files)
    for p in files:
        p.write_bytes(b"garbage, not a pickle")
    again = pgl_run("again.nc", "numba")
    assert again.returncode == 0, again.stderr[-2000:]
    assert "is compiled again" in again.stderr
    last = pgl_run("last.nc", "numba")
    assert last.returncode == 0, last.stderr[-2000:]
    assert "is compiled again" not in last.stderr
    with xr.open_dataset(tmp_path / "ref.nc") as ref:
        for name in ("again.nc", "last.nc"):
            with xr.open_dataset(tmp_path / name) as ds:
                scale = float(np.abs(ref["psi_re"]).max())
                for f in ("psi_re", "psi_im"):
                    assert float(np.abs(ds[f] - ref[f]).max()) <= 1e-12 * scale, (name, f)


@pytest.mark.parametrize("precision", ["float64", "float32"])
@pytest.mark.parametrize("name", list(MODELS))
def test_compiled_diagnostics_equal_numpy(name, precision):
    """The one-pass diagnostics kernel gives numpy's sample to round-off (sums in another
    order: 1e-12 relative in float64, 1e-5 in float32) and the same phase fractions exactly
    (A is computed in the fields' dtype by both), NaN fractions where there are no flat states
    (sh1, and eq1 below s = 1)."""
    from pglsolver.numerics.diagnostics import DIAGNOSTICS, diagnostics, sample_frame

    cases = [_spec(name)]
    if MODELS[name].get("model") == "pgle":
        cases.append(_spec(name, gamma=1.2))  # s < 1: no flat states
    for spec in cases:
        X, st = _step(spec, "split", precision, "numba")
        dX = st.time_derivative(X)
        frame = sample_frame(spec)
        ref = diagnostics(spec, X, dX, frame)
        got = diagnostics(spec, X, dX, frame, st.kern)
        assert list(got) == list(DIAGNOSTICS) == list(ref)
        tol = TOL[precision] * 10
        for k in ("mean_abs2", "rate"):
            assert got[k] == pytest.approx(ref[k], rel=tol)
        assert got["mean_locked"] == pytest.approx(ref["mean_locked"], rel=tol, abs=tol)
        for k in ("frac_plus", "frac_minus"):
            assert got[k] == ref[k] or (np.isnan(got[k]) and np.isnan(ref[k]))
        assert ref["rate"] > 0
        assert ref["mean_abs2"] > 0
