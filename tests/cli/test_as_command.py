"""``pgl query --as-command`` reproduces a study point; a study shares `pgl run`'s defaults."""

from __future__ import annotations

import dataclasses
import os
import shlex
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from pglsolver.cli import main
from pglsolver.numerics.params import InitSpec, Numerics
from pglsolver.study.config import load_config
from pglsolver.study.schema import RUN_DEFAULTS


def _run_in(folder: Path, argv: list[str]) -> int:
    old = Path.cwd()
    os.chdir(folder)
    try:
        return main(argv)
    finally:
        os.chdir(old)


def test_as_command_reproduces_the_state_file(solved_study, tmp_path, capsys):
    """The printed line, run as `pgl run`, gives the study's final field bit for bit."""
    cube = str(solved_study / "results/clitiny/cube.nc")
    assert _run_in(solved_study, ["query", cube, "--gamma", "2.5", "--as-command"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 1
    words = shlex.split(lines[0])
    assert words[:2] == ["pgl", "run"]
    assert "--seed" in words  # seed 1 is not the run default
    out = tmp_path / "again.nc"
    words[words.index("-o") + 1] = str(out)
    assert _run_in(solved_study, words[1:]) == 0
    state = solved_study / "results/clitiny/runs/omega~0.5/gamma~2.5/b~4.0/q~0.0/Phi~0.0"
    state = next(state.rglob("state.nc"))
    with xr.open_dataset(state) as a, xr.open_dataset(out) as b:
        assert a.attrs["t_reached"] == b.attrs["t_reached"]
        for name in ("psi_re", "psi_im"):
            np.testing.assert_array_equal(a[name].values, b[name].values)
    capsys.readouterr()


def test_study_defaults_are_the_run_defaults():
    """A config that names nothing gets the RunSpec dataclass defaults (one registry)."""
    cfg = load_config({"grid": {"omega": [1.0], "gamma": [2.0]}})
    for section, (cls, keys) in RUN_DEFAULTS.items():
        defaults = {f.name: f.default for f in dataclasses.fields(cls)}
        for key, name in keys.items():
            assert cfg[section][key] == defaults[name], (section, key)
    assert cfg["grid"]["seed"] == [InitSpec.seed]
    assert cfg["grid"]["init"] == [InitSpec.kind]
    assert cfg["numerics"]["steady_tol"] is Numerics.steady_tol


@pytest.mark.parametrize(
    ("study_config", "says"),
    [(None, "records no study_config"), ("a: [1", "not valid YAML"), ("- 1\n- 2", "not a mapping")],
)
def test_as_command_without_a_readable_study_config(solved_study, tmp_path, capsys,
                                                    study_config, says):
    """A cube whose study_config is missing or broken: one line naming the cube, exit 2."""
    cube = tmp_path / "cube.nc"
    with xr.open_dataset(solved_study / "results/clitiny/cube.nc") as ds:
        copy = ds.load()
    if study_config is None:
        del copy.attrs["study_config"]
    else:
        copy.attrs["study_config"] = study_config
    copy.to_netcdf(cube)
    assert _run_in(solved_study, ["query", str(cube), "--gamma", "2.5", "--as-command"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert says in err[0]
    assert str(cube) in err[0]
