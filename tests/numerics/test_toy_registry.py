"""A new model and a new scheme need their own file and one registry line, nothing else.

A subprocess imports the toy model (``toy_model.py``: ∂t u = −a u + D∇²u, its parameters a and
D declared once) and the toy scheme (``toy_scheme.py``: Lie splitting), adds each to its
registry, and only then imports the study side, as a registered model would be seen. The run
of the toy equals its exact solution (every mode evolves as exp(−(a + D k²) t)); the Lie scheme
on eq1 converges at its order 1. A study of the toy has the toy's own grid axes a and D and
no ω, γ, b, q or Φ: it validates (naming ω is refused), its points are solved, classified and
merged into a cube whose axes carry the declared attributes, ``pgl query`` selects its points
and prints their ``pgl run`` lines (which rerun them bit for bit), and its phase diagram draws
the cube's classes on the (a, D) plane.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # the toy model through the CLI, a merge and a figure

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
spec = RunSpec.from_dict({"model": "toy", "a": 0.5, "D": 0.7, "dt": 0.1, "stepper": "lie",
                          **base})
X0 = make_initial(spec, Grid(spec.domain))[0]
ds = run(spec, progress=False)
k2 = Grid(spec.domain).k2
exact = np.fft.irfft2(np.fft.rfft2(X0) * np.exp(-(0.5 + 0.7 * k2) * 2.0), s=X0.shape)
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

import contextlib, io, os, tempfile
from pglsolver.cli import main
from pglsolver.errors import ParameterError

def cli(*argv):
    # pgl's exit code, stdout and stderr
    o, e = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(o), contextlib.redirect_stderr(e):
        code = main(list(argv))
    return code, o.getvalue(), e.getvalue()

TOY = {"study": "toy", "model": {"name": "toy"},
       "grid": {"a": [-0.3, 0.2, 1.0], "D": [0.5, 2.0]}, "mesh": {"L": 20.0, "N": 16},
       "initial": {"noise": 0.5}, "numerics": {"stepper": "lie", "dt": 0.1, "t_end": 5.0}}
cfg = load_config(TOY)
out["grid_keys"] = sorted(cfg["grid"])
pts = grid(cfg)
out["axes"] = list(pts.columns)
out["runs"] = [[RunSpec.from_dict(run_params(cfg, p)).params.a,
                RunSpec.from_dict(run_params(cfg, p)).params.D] for p in pts.to_dict("records")]
refused = {}
for name, bad in (("omega", {**TOY, "grid": {**TOY["grid"], "omega": [1.0]}}),
                  ("a", {**TOY, "grid": {"D": [1.0]}})):
    try:
        load_config(bad)
    except ParameterError as exc:
        refused[name] = str(exc)
out["refused"] = refused
props = schema()["properties"]
out["enums"] = [props["model"]["properties"]["name"]["enum"],
                props["numerics"]["properties"]["stepper"]["enum"]]
out["grid_schema_a"] = props["grid"]["properties"]["a"]["oneOf"][0]["items"]
out["grid_schema_D"] = props["grid"]["properties"]["D"]["oneOf"][0]["items"]

from pglsolver.cube.query import query
from pglsolver.cube.read import open_cube
from pglsolver.figures import phase_diagram
from pglsolver.io import LABEL_FILE, STATE_FILE
from pglsolver.study.jobs import classify_point, merge_study, solve_point
from pglsolver.study.layout import StudyLayout

with tempfile.TemporaryDirectory() as tmp:
    os.chdir(tmp)
    code, _, _ = cli("run", "--model", "toy", "--a", "2.0", "--L", "20", "--N", "16", "--dt",
                     "0.1", "--t-end", "0.5", "--stepper", "lie", "-o", "toy.nc")
    import xarray as xr
    with xr.open_dataset("toy.nc") as f:
        out["cli"] = [code, f.attrs["model"], float(f.attrs["a"]), float(f.attrs["D"]),
                      f.attrs["stepper"]]
    layout = StudyLayout.of(cfg)
    for p in pts.to_dict("records"):
        state = layout.point_file(p, STATE_FILE)
        state.parent.mkdir(parents=True, exist_ok=True)
        solve_point(run_params(cfg, p), state)
        classify_point(state, layout.point_file(p, LABEL_FILE))
    merge_study(cfg, layout.cube, layout.points)
    with open_cube(layout.cube) as c:
        out["cube_dims"] = list(c["pattern"].dims)
        out["cube_attrs"] = {a: dict(c[a].attrs) for a in ("a", "D", "init", "seed")}
        pattern = c["pattern"].isel(init=0, seed=0)
        out["pattern"] = pattern.transpose("D", "a").values.tolist()  # rows D, columns a
        sel = query(c, {"a": 1.0})
        out["query_a"] = sorted(set(sel["a"])), sorted(set(sel["D"]))
        fig = phase_diagram(c.load(), "phase_diagram.png")
        ax = fig.axes[0]
        out["figure"] = {"xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
                         "cells": np.asarray(ax.collections[0].get_array()).reshape(2, 3).tolist()}
    _, text, _ = cli("query", str(layout.cube), "--a", "-0.3", "--D", "2.0", "--format", "json")
    out["cli_query"] = json.loads(text)
    _, line, _ = cli("query", str(layout.cube), "--a", "-0.3", "--D", "2.0", "--as-command")
    out["command"] = line.strip()
    import shlex
    cli(*shlex.split(line)[1:])  # pgl run ... -o run.nc, here
    state = layout.point_file(pts.to_dict("records")[1], STATE_FILE)  # a = -0.3, D = 2.0
    with xr.open_dataset("run.nc") as again, xr.open_dataset(state) as st:
        out["rerun_equal"] = bool(np.array_equal(again.psi_re.values, st.psi_re.values))
    out["missing_code"], _, out["missing"] = cli("run", "--model", "toy", "--dt", "0.1")
big_dt = {"study": "p", "grid": {"omega": [1.0], "gamma": [4.0]},
          "numerics": {"stepper": "lie", "dt": 0.5}}
out["lie_big_dt"] = load_config(big_dt)["numerics"]["dt"]
from pglsolver.analysis.patterns import PATTERN_FLAGS
out["codes"] = dict(PATTERN_FLAGS)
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
    """Its fields are the declared ones (a real ψ: psi_im = 0) and every mode evolved as
    exp(−(a + D k²) t), to round-off."""
    assert toy["toy_fields"] == ["psi_im", "psi_re"]
    assert toy["toy_psi_im"] == 0.0
    assert toy["toy_error"] < 1e-12


def test_toy_scheme_converges_at_its_order(toy):
    """Lie splitting on eq1: halving dt halves the error (order 1, ratio within 1.7–2.3)."""
    e1, e2 = toy["lie_errors"]
    assert 1.7 < e1 / e2 < 2.3


def test_toy_study_has_the_toy_s_axes_only(toy):
    """The toy's study names a and D, nothing of eq1: no ω, γ, b, q, Φ in its validated grid
    (D takes its declared default where not given, a is required), ω is refused as another
    model's, and the points run the toy with their a and D. The schema bounds D by its
    declaration (D > 0); the eq1 dt rule asks the scheme (Lie: no limit, dt = 0.5 at γ = 4)."""
    assert toy["grid_keys"] == ["D", "a", "init", "seed"]
    assert toy["axes"] == ["a", "D", "init", "seed"]
    assert toy["runs"] == [[a, D] for a in (-0.3, 0.2, 1.0) for D in (0.5, 2.0)]
    assert toy["refused"]["omega"].startswith("grid.omega=[1.0]: is a parameter of model pgle")
    assert "not of model toy" in toy["refused"]["omega"]
    assert toy["refused"]["a"] == "grid.a=None: is required"
    assert toy["grid_schema_D"] == {"type": "number", "exclusiveMinimum": 0.0}
    assert toy["grid_schema_a"] == {"type": "number"}
    models, steppers = toy["enums"]
    assert "toy" in models
    assert "lie" in steppers
    assert toy["lie_big_dt"] == 0.5


def test_toy_cube_has_its_axes_with_their_declared_attributes(toy):
    """The merge of the solved and classified toy points: dims a, D, init, seed, each axis
    with the long_name and units of its declaration (toy_model.TOY_PARAMS)."""
    assert toy["cube_dims"] == ["a", "D", "init", "seed"]
    assert toy["cube_attrs"]["a"] == {"long_name": "decay rate a of the toy model", "units": "1"}
    assert toy["cube_attrs"]["D"] == {"long_name": "diffusion coefficient D of the toy model",
                                      "units": "1"}  # fmt: skip
    assert toy["cube_attrs"]["init"] == {"long_name": "initial condition"}


def test_toy_cube_classes_follow_the_decay(toy):
    """At a = 1 every mode decays (rate ≥ 1 over t = 5): nothing is left, class none; at
    a = −0.3 the long waves (D k² < 0.3) grow from the noise: a pattern, not none."""
    codes = toy["codes"]
    pattern = toy["pattern"]  # rows D, columns a = -0.3, 0.2, 1.0
    assert [row[2] for row in pattern] == [codes["none"]] * 2
    assert all(row[0] not in (codes["none"], codes["not_run"]) for row in pattern)


def test_toy_query_selects_by_its_own_axes_and_reruns_a_point(toy):
    """query(a=1) holds a = 1 and both D; ``pgl query --a -0.3 --D 2`` prints that point, and
    its ``pgl run`` line (flags from the toy's declarations) reruns it bit for bit."""
    assert toy["query_a"] == [[1.0], [0.5, 2.0]]
    (rec,) = toy["cli_query"]
    assert (rec["a"], rec["D"]) == (-0.3, 2.0)
    assert rec["pattern"] not in ("none", "not_run")
    assert toy["command"].startswith("pgl run --model toy --a -0.3 --D 2.0 ")
    assert toy["rerun_equal"] is True


def test_toy_phase_diagram_draws_the_cube_on_a_d_plane(toy):
    """The phase diagram's plane is the toy's first two axes (a, D), labelled by their
    declarations, its cells the cube's classes (rows D, columns a)."""
    fig = toy["figure"]
    assert fig["xlabel"] == "decay rate a of the toy model"
    assert fig["ylabel"] == "diffusion coefficient D of the toy model"
    assert fig["cells"] == toy["pattern"]


def test_toy_runs_from_the_command_line(toy):
    """pgl run gives the toy's coefficients flags of their own (--a, --D) and takes the toy
    scheme; a run lacking flags names every missing one at once."""
    assert toy["cli"] == [0, "toy", 2.0, 1.0, "lie"]
    assert toy["missing_code"] == 2
    assert "--a, --L (or --Lx and --Ly), --N (or --Nx and --Ny), --t-end, -o: required" in (
        toy["missing"]
    )
