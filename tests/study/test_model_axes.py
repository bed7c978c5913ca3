"""Grid axes of model parameters (the density model's K, zeta, ...) and epsilon in place of gamma:
the run parameters of every point against pglsolver.theory.density, paths, and bad input."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from pglsolver.errors import ParameterError
from pglsolver.study.config import grid, load_config, run_params, study_axes
from pglsolver.study.points import ALL_AXES, MODEL_AXES, parse_point_path, point_paths
from pglsolver.study.schema import MODEL_KEYS
from pglsolver.theory.density import coupling, forcing_at, onset_gamma, zeta_at

#: beta, rho0 != 1 so that K != zeta and gamma_c differs from eq1's onset.
DENSITY: dict = {
    "study": "density_axes",
    "model": {"name": "density", "beta": 2.0, "rho0": 0.5},
    "grid": {
        "omega": [3.0, 3.5],
        "epsilon": [0.01, 0.05],
        "b": [2.0],
        "K": [0.8, 1.2],
        "init": ["noise"],
        "seed": [1],
    },
    "mesh": {"L": 25.0, "N": 16},
    "numerics": {"stepper": "split", "dt": 0.1, "t_end": 10.0},
}
PGLE: dict = {"study": "p", "grid": {"omega": [1.0], "gamma": [2.0]}}


def with_(base: dict, **sections) -> dict:
    """``base`` with the given sections' keys replaced (``grid={...}`` merges into grid)."""
    cfg = copy.deepcopy(base)
    for name, part in sections.items():
        if isinstance(part, dict):
            cfg.setdefault(name, {}).update(part)
        else:
            cfg[name] = part
    return cfg


def test_K_and_epsilon_give_zeta_and_gamma_of_the_density_theory():
    cfg = load_config(DENSITY)
    pts = grid(cfg)
    assert list(pts.columns) == ["omega", "epsilon", "b", "q", "Phi", "K", "init", "seed"]
    assert len(pts) == 8
    gammas = set()
    for p in pts.to_dict("records"):
        d = run_params(cfg, p)
        assert not {"K", "epsilon"} & set(d)
        assert d["zeta"] == zeta_at(p["K"], 2.0, 0.5) == p["K"] * 2.0 / 0.5
        assert coupling(d["zeta"], 2.0, 0.5) == pytest.approx(p["K"], rel=1e-15)
        want = (1 + p["epsilon"]) * float(onset_gamma(p["omega"], 2.0, 0.5))
        assert d["gamma"] == pytest.approx(want, rel=1e-15)
        assert d["gamma"] == float(forcing_at(p["epsilon"], p["omega"], 2.0, 0.5))
        gammas.add(d["gamma"])
    # gamma_c moves with omega: four different gammas from two epsilons and two omegas
    assert len(gammas) == 4


def test_model_axes_take_the_point_s_own_beta_and_rho0():
    cfg = load_config(with_(DENSITY, grid={"rho0": [0.5, 1.0], "omega": [3.5]}))
    assert study_axes(cfg) == ("omega", "epsilon", "b", "q", "Phi", "rho0", "K", "init", "seed")
    for p in grid(cfg).to_dict("records"):
        d = run_params(cfg, p)
        assert d["rho0"] == p["rho0"]
        assert d["zeta"] == pytest.approx(p["K"] * 2.0 / p["rho0"], rel=1e-15)
        # gamma_c = (omega + a b)/sqrt(1 + b^2), a = 1 + rho0 (b omega > a here)
        gc = (3.5 + (1 + p["rho0"]) * 2.0) / np.sqrt(5.0)
        assert d["gamma"] == pytest.approx((1 + p["epsilon"]) * gc, rel=1e-14)


def test_a_zeta_axis_replaces_model_zeta():
    raw = with_(DENSITY, grid={"zeta": [0.3, 0.6]})
    del raw["grid"]["K"]
    cfg = load_config(raw)
    zetas = sorted({run_params(cfg, p)["zeta"] for p in grid(cfg).to_dict("records")})
    assert zetas == [0.3, 0.6]


def test_paths_of_model_axes_round_trip():
    cfg = load_config(DENSITY)
    pts = grid(cfg)
    paths = point_paths(pts)
    assert paths[0] == "omega~3.0/epsilon~0.01/b~2.0/q~0.0/Phi~0.0/K~0.8/init~noise/seed~1"
    back = parse_point_path(f"results/x/runs/{paths[-1]}/state.nc")
    assert back == pts.iloc[-1].to_dict()


def test_every_model_axis_is_a_model_key_or_derived():
    for model, axes in MODEL_AXES.items():
        assert set(axes) - set(MODEL_KEYS[model]) <= {"K"}
        assert all(a in ALL_AXES for a in axes)


@pytest.mark.parametrize(
    ("cfg", "match"),
    [
        (with_(PGLE, grid={"K": [1.0, 2.0]}),
         r"grid\.K=\[1\.0, 2\.0\]: is a parameter of model density, not of model pgle"),
        (with_(PGLE, grid={"zeta": [1.0]}), r"grid\.zeta=\[1\.0\]: is a parameter of model dens"),
        (with_(DENSITY, grid={"eps": [0.1]}), r"grid\.eps=\[0\.1\]: is a parameter of model pgle"),
        ({"grid": {"omega": [1.0], "epsilon": [0.1]}},
         r"grid\.epsilon=\[0\.1\]: needs the onset of the model.*model\.name is pgle"),
        (with_(DENSITY, grid={"gamma": [3.4]}), r"grid\.epsilon=\[0\.01, 0\.05\]: gives gamma too"),
        ({"grid": {"omega": [1.0]}}, r"grid\.gamma=None: is required \(or grid\.epsilon"),
        (with_(DENSITY, grid={"zeta": [1.0]}), r"grid\.K=\[0\.8, 1\.2\]: sets zeta"),
        (with_(DENSITY, model={"rho0": 0.0}), r"grid\.K=0\.8: .*rho0 = 0"),
        (with_(DENSITY, grid={"beta": [1.0, -1.0]}), r"grid\.beta"),
        (with_(DENSITY, grid={"epsilon": [-1.5]}), r"grid\.epsilon"),
        (with_(DENSITY, points=[{"omega": 3.5, "gamma": 3.4, "b": 2.0, "q": 0.0, "Phi": 0.0,
                                 "init": "noise", "seed": 1}]),
         r"points='1 entries': extra points hold the axes omega, gamma.*this grid has K, epsilon"),
        (with_(DENSITY, hysteresis={"enabled": True, "axis": "gamma"}),
         r"hysteresis\.axis='gamma': is not an axis of the grid"),
    ],
)  # fmt: skip
def test_bad_axes_name_the_key_and_value(cfg, match):
    with pytest.raises(ParameterError, match=match):
        load_config(cfg)


def test_an_unknown_axis_lists_the_model_axes():
    with pytest.raises(ParameterError, match=r"grid\.kappa=.*unknown key; allowed here: .*K, Phi"):
        load_config(with_(DENSITY, grid={"kappa": [1.0]}))
