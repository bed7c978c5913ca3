"""The study schema, the ``pgl run`` flags and the cube's axis attributes are the models'
parameter declarations (:attr:`pglsolver.numerics.models.base.Model.parameters`), and a study's
grid is its model's.

The declarations of the existing models keep the texts existing cubes carry: a cube of a pgle
study is the same, attribute for attribute, as before the declarations existed.
"""

from __future__ import annotations

import copy

import pytest

from pglsolver.cli import main
from pglsolver.errors import ParameterError
from pglsolver.numerics.models import MODELS
from pglsolver.numerics.models.parameters import AXIS, KEY
from pglsolver.study.axes import STUDY_AXES, STUDY_MODELS, axis_param, base_axes, model_axes
from pglsolver.study.commands import run_flags
from pglsolver.study.config import grid, load_config
from pglsolver.study.schema import schema

PGLE = {"study": "decl", "grid": {"omega": [1.0], "gamma": [2.0, 2.5]},
        "mesh": {"L": 20.0, "N": 16}, "numerics": {"dt": 0.25, "t_end": 0.5}}  # fmt: skip
DENSITY = {"study": "decl_density", "model": {"name": "density", "beta": 1.0, "rho0": 1.0},
           "grid": {"omega": [3.5], "epsilon": [0.05], "K": [0.8]},
           "numerics": {"stepper": "split"}}  # fmt: skip


def with_grid(base: dict, **axes) -> dict:
    cfg = copy.deepcopy(base)
    cfg["grid"].update(axes)
    return cfg


def test_model_keys_in_the_schema_are_the_declarations():
    """Each ``model:`` key of a studied model: its declared value schema, default and
    description (with its paper label)."""
    props = schema()["properties"]["model"]["properties"]
    keys = [(m, k) for m in STUDY_MODELS.values() for k in m.config_keys()]
    assert {k for _, k in keys} == {"eps", "r0", "w_norm", "zeta", "beta", "rho0"}
    for m, key in keys:
        p = m.param(key)
        assert props[key] == {**p.value_schema(), "default": p.default, "description": p.text}


def test_grid_axes_in_the_schema_take_the_declared_bounds():
    """Every axis a study may name is a grid property whose values are bounded as declared
    (γ ≥ 0, q ≥ 0, r0 > 0, β > 0, ε ≥ −1), and a value beyond a bound is refused."""
    grid_props = schema()["properties"]["grid"]["properties"]
    names = {a for m in STUDY_MODELS for a in model_axes(m)}
    assert names == set(grid_props)
    for a in names - {"init", "seed"}:
        items = grid_props[a]["oneOf"][0]["items"]
        assert items == {"type": "number", **axis_param(a).bounds()}, a
    bounded = {a: axis_param(a).bounds() for a in names - {"init", "seed"}}
    assert {a: b for a, b in bounded.items() if b} == {
        "gamma": {"minimum": 0.0}, "q": {"minimum": 0.0}, "r0": {"exclusiveMinimum": 0.0},
        "beta": {"exclusiveMinimum": 0.0}, "epsilon": {"minimum": -1.0},
    }  # fmt: skip
    for bad, field in ((with_grid(PGLE, gamma=[-1.0]), "grid.gamma"),
                       (with_grid(PGLE, r0=[0.0]), "grid.r0"),
                       (with_grid(DENSITY, beta=[-1.0]), "grid.beta")):  # fmt: skip
        with pytest.raises(ParameterError) as err:
            load_config(bad)
        assert err.value.field.startswith(field)


def test_each_model_s_grid_defaults_are_its_declared_defaults():
    """Where a grid names none, an axis of every study of the model takes ``[default]``: pgle's
    b, q, Phi; the density model's too (q, Phi it does not take: held at 0, a value other
    than 0 refused); the grid is the product over the model's axes in their order."""
    for cfg_in in (PGLE, DENSITY):
        cfg = load_config(cfg_in)
        model = MODELS[cfg["model"]["name"]]
        for p in model.parameters:
            if p.role == AXIS and p.default is not None and p.name not in cfg_in["grid"]:
                assert cfg["grid"][p.name] == [p.default], p.name
        assert list(grid(cfg).columns) == [a for a in model_axes(model.name) if a in cfg["grid"]]
        assert set(base_axes(model.name)) - {"gamma"} <= set(cfg["grid"])
    with pytest.raises(ParameterError, match=r"grid\.q=\[0\.5\]: model density does not take q"):
        load_config(with_grid(DENSITY, q=[0.5]))


def test_a_required_axis_without_a_default_is_named():
    """ω has no default (pgle): a grid without it is refused naming grid.omega."""
    with pytest.raises(ParameterError, match=r"^grid\.omega=None: is required$"):
        load_config({"grid": {"gamma": [2.0]}})


#: The axis attributes every existing cube carries (a changed text changes every cube file).
EXISTING_ATTRS = {
    "omega": {"long_name": "detuning omega of eq1", "units": "1"},
    "gamma": {"long_name": "forcing amplitude gamma of eq1", "units": "1"},
    "b": {"long_name": "dispersion coefficient b of eq1", "units": "1"},
    "q": {"long_name": "subharmonic forcing amplitude q (eq_11)", "units": "1"},
    "Phi": {"long_name": "subharmonic forcing phase Phi", "units": "radian"},
    "init": {"long_name": "initial condition"},
    "seed": {"long_name": "random seed of the initial condition"},
    "sweep": {"long_name": "direction of the continuation sweep (hysteresis study)"},
    "epsilon": {"long_name": "relative distance gamma/gamma_c - 1 above the onset", "units": "1"},
    "eps": {"long_name": "non-local coupling amplitude eps (eq. w)", "units": "1"},
    "r0": {"long_name": "range r0 of the non-local coupling (eq. w)", "units": "1"},
    "zeta": {"long_name": "coupling zeta of psi and rho (eq0b)", "units": "1"},
    "beta": {"long_name": "diffusion beta of rho (eq0b)", "units": "1"},
    "rho0": {"long_name": "mean rho0 of the layer thickness rho (eq0b)", "units": "1"},
    "K": {"long_name": "coupling K = zeta rho0/beta of the density model (eq0b)", "units": "1"},
}


def test_declared_axis_attributes_keep_the_texts_of_existing_cubes():
    """The declarations of pgle's, the density model's and the study's axes give the
    attributes (names, order, texts) the cubes had before them."""
    for model in ("pgle", "density"):
        for a in model_axes(model):
            assert axis_param(a, model).attrs() == EXISTING_ATTRS[a], a
    assert STUDY_AXES["sweep"].attrs() == EXISTING_ATTRS["sweep"]
    assert set(EXISTING_ATTRS) == {a for m in ("pgle", "density") for a in model_axes(m)} | {
        "sweep"
    }


def test_a_merged_pgle_cube_carries_the_declared_attributes(tmp_path, monkeypatch):
    """The merge of a solved pgle study (an eps axis too): every dim with its declaration's
    attributes, in the model's axis order."""
    from pglsolver.cube.read import open_cube
    from pglsolver.io import LABEL_FILE, STATE_FILE
    from pglsolver.study.config import run_params
    from pglsolver.study.jobs import classify_point, merge_study, solve_point
    from pglsolver.study.layout import StudyLayout

    monkeypatch.chdir(tmp_path)
    cfg = load_config(with_grid(PGLE, eps=[0.0, 0.001]))
    layout = StudyLayout.of(cfg)
    for p in grid(cfg).to_dict("records"):
        state = layout.point_file(p, STATE_FILE)
        state.parent.mkdir(parents=True)
        solve_point(run_params(cfg, p), state)
        classify_point(state, layout.point_file(p, LABEL_FILE))
    merge_study(cfg, layout.cube)
    with open_cube(layout.cube) as ds:
        dims = list(ds["pattern"].dims)
        assert dims == ["omega", "gamma", "b", "q", "Phi", "eps", "init", "seed"]
        for a in dims:
            assert dict(ds[a].attrs) == axis_param(a, "pgle").attrs() == EXISTING_ATTRS[a]


def test_pgl_run_has_a_flag_per_declared_coefficient(capsys):
    """Every coefficient of every model has its flag, typed as declared, its help the
    declaration's description and paper label, REQUIRED with the models that need it, else
    its default; ``pgl run --help`` lists them."""
    flags = {f.key: f for f in run_flags()}
    for m in MODELS.values():
        for p in (p for p in m.parameters if p.coefficient):
            f = flags[p.name]
            assert f.flag == "--" + p.name.replace("_", "-")
            assert f.type is p.kind
            assert p.description in f.help
            assert f"paper label {p.label}" in f.help
            needs = [n for n, c in MODELS.items()
                     if any(q.name == p.name and q.required for q in c.parameters)]  # fmt: skip
            assert f.help.startswith(f"REQUIRED ({', '.join(needs)}): ") == bool(needs)
            if not needs:
                assert f"default {p.default:g}" in f.help if isinstance(p.default, float) else (
                    f"default {p.default}" in f.help)
    assert flags["omega"].help.startswith("REQUIRED (pgle, density): ")
    assert flags["delta"].help.startswith("REQUIRED (sh): ")
    with pytest.raises(SystemExit):
        main(["run", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert all(f.flag in text for f in flags.values())


def test_pgl_run_names_every_missing_required_flag_at_once(capsys, tmp_path):
    """``pgl run`` with nothing but --omega: one error line naming every other required flag
    (γ, b, the box, the mesh, dt, t_end and -o), exit code 2; the density model adds its ζ
    and β; a complete line runs."""
    assert main(["run", "--omega", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == ("pgl run: error: --gamma, --b, --L (or --Lx and --Ly), --N (or --Nx and "
                   "--Ny), --dt, --t-end, -o: required, not given (as flags, or keys of --config)")
    assert main(["run", "--model", "density", "--omega", "1", "--gamma", "2", "--b", "4",
                 "--L", "10", "--N", "16", "--dt", "0.1", "-o", str(tmp_path / "x.nc")]) == 2
    assert "--zeta, --beta, --t-end: required" in capsys.readouterr().err
    assert main(["run", "--omega", "1", "--gamma", "2", "--b", "4", "--L", "10", "--N", "16",
                 "--dt", "0.1", "--t-end", "0.2", "-o", str(tmp_path / "x.nc")]) == 0
    assert (tmp_path / "x.nc").is_file()


def test_a_key_axis_may_be_given_as_key_or_axis():
    """r0 (pgle) is a model key (default 40) that a grid may vary: a study with grid.r0 has it
    as an axis and its runs take each value; without, the key's value."""
    cfg = load_config(with_grid(PGLE, r0=[20.0, 30.0]))
    assert "r0" in grid(cfg).columns
    assert MODELS["pgle"].param("r0").role == KEY
    from pglsolver.study.config import run_params

    assert sorted({run_params(cfg, p)["r0"] for p in grid(cfg).to_dict("records")}) == [20.0, 30.0]
    plain = load_config(PGLE)
    assert {run_params(plain, p)["r0"] for p in grid(plain).to_dict("records")} == {40.0}
