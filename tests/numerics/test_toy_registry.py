"""A new model and a new scheme need their own file and one registry line, nothing else.

A subprocess imports the toy model (``toy_model.py``: ∂t u = −a u + ∇²u) and the toy scheme
(``toy_scheme.py``: Lie splitting), adds each to its registry, and only then imports the
study side, as a registered model would be seen. The run of the toy equals its exact solution
(every mode decays as exp(−(a + k²) t)); the Lie scheme on eq1 converges at its order 1; a study
of the toy (its key ``model.a``, its grid axis ``a``) validates, and its points are runs of it.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = r"""
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[1])
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.steppers import SCHEMES
import toy_model, toy_scheme
MODELS["toy"] = toy_model.ToyDecay  # the model's registry line
SCHEMES["lie"] = toy_scheme.LIE  # the scheme's registry line

from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.study.config import grid, load_config, run_params
from pglsolver.study.schema import schema

out = {}
base = {"L": 20.0, "N": 16, "seed": 2, "init": "noise", "noise": 0.1, "t_end": 2.0}
spec = RunSpec.from_dict({"model": "toy", "a": 0.5, "dt": 0.1, "stepper": "lie", **base})
X0 = make_initial(spec, Grid(spec.domain))[0]
ds = run(spec, progress=False)
k2 = Grid(spec.domain).k2
exact = np.fft.irfft2(np.fft.rfft2(X0) * np.exp(-(0.5 + k2) * 2.0), s=X0.shape)
out["toy_error"] = float(np.max(np.abs(ds.psi_re.values - exact)) / np.max(np.abs(exact)))
out["toy_fields"] = sorted(v for v in ds.data_vars if ds[v].dims == ("y", "x"))
out["toy_psi_im"] = float(np.max(np.abs(ds.psi_im.values)))

def pgle(stepper, dt):
    s = RunSpec.from_dict({"model": "pgle", "omega": 1.0, "gamma": 2.0, "b": 2.0,
                           "dt": dt, "stepper": stepper, **base})
    d = run(s, progress=False)
    return d.psi_re.values + 1j * d.psi_im.values

ref = pgle("split", 0.005)
out["lie_errors"] = [float(np.max(np.abs(pgle("lie", dt) - ref))) for dt in (0.04, 0.02)]

cfg = load_config({"study": "toy", "model": {"name": "toy", "a": 0.5},
                   "grid": {"omega": [0.0], "gamma": [0.0], "a": [0.5, 2.0]},
                   "mesh": {"L": 20.0, "N": 16},
                   "numerics": {"stepper": "lie", "dt": 0.1, "t_end": 1.0}})
pts = grid(cfg)
out["axes"] = list(pts.columns)
out["a_runs"] = [RunSpec.from_dict(run_params(cfg, p)).params.a for p in pts.to_dict("records")]
props = schema()["properties"]
out["enums"] = [props["model"]["properties"]["name"]["enum"],
                props["numerics"]["properties"]["stepper"]["enum"]]
from pglsolver.cli import main
import contextlib, io, os, tempfile
with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(io.StringIO()):
    os.chdir(tmp)
    code = main(["run", "--model", "toy", "--a", "2.0", "--L", "20", "--N", "16", "--dt", "0.1",
                 "--t-end", "0.5", "--stepper", "lie", "-o", "toy.nc"])
    import xarray as xr
    with xr.open_dataset("toy.nc") as f:
        out["cli"] = [code, f.attrs["model"], float(f.attrs["a"]), f.attrs["stepper"]]
big_dt = {"study": "p", "grid": {"omega": [1.0], "gamma": [4.0]},
          "numerics": {"stepper": "lie", "dt": 0.5}}
out["lie_big_dt"] = load_config(big_dt)["numerics"]["dt"]
print(json.dumps(out))
"""


@pytest.fixture(scope="module")
def toy():
    here = Path(__file__).parent
    res = subprocess.run([sys.executable, "-c", SCRIPT, str(here)], capture_output=True,
                         text=True, timeout=300, check=False)  # fmt: skip
    assert res.returncode == 0, res.stderr[-3000:]
    return json.loads(res.stdout.strip().splitlines()[-1])


def test_toy_model_runs_to_its_exact_solution(toy):
    """Its fields are the declared ones (a real ψ: psi_im = 0) and every mode decayed as
    exp(−(a + k²) t), to round-off."""
    assert toy["toy_fields"] == ["psi_im", "psi_re"]
    assert toy["toy_psi_im"] == 0.0
    assert toy["toy_error"] < 1e-12


def test_toy_scheme_converges_at_its_order(toy):
    """Lie splitting on eq1: halving dt halves the error (order 1, ratio within 1.7–2.3)."""
    e1, e2 = toy["lie_errors"]
    assert 1.7 < e1 / e2 < 2.3


def test_toy_study_validates_and_runs_the_toy(toy):
    """The toy's config key and grid axis, and the toy scheme, are in the study schema; the
    points carry a; the eq1 dt rule asks the scheme (Lie: no limit, dt = 0.5 at γ = 4)."""
    assert toy["axes"] == ["omega", "gamma", "b", "q", "Phi", "a", "init", "seed"]
    assert toy["a_runs"] == [0.5, 2.0]
    models, steppers = toy["enums"]
    assert "toy" in models
    assert "lie" in steppers
    assert toy["lie_big_dt"] == 0.5


def test_toy_runs_from_the_command_line(toy):
    """pgl run gives the toy's coefficient a flag of its own (--a) and takes the toy scheme."""
    assert toy["cli"] == [0, "toy", 2.0, "lie"]
