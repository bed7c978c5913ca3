"""A hysteresis sweep's chained points: the seeded noise on a continued state, and the cube's
record of each point's actual start (issue 13). The workflow run is tests/workflow."""

import pytest

from pglsolver.cube.merge import start_of
from pglsolver.numerics.params import InitSpec, RunSpec
from pglsolver.study.config import chain_previous, grid, load_config, solve_params
from pglsolver.study.points import point_path

HYST: dict = {
    "study": "hyst",
    "grid": {"omega": [1.0], "gamma": [1.41, 1.44, 1.47], "b": [4.0], "init": ["noise"],
             "seed": [5]},
    "hysteresis": {"enabled": True, "axis": "gamma", "down_start": "hexagons"},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.1, "t_end": 4.0},
}  # fmt: skip


def points(cfg):
    return {(r["sweep"], r["gamma"]): r for r in grid(cfg).to_dict("records")}


@pytest.mark.parametrize("noise", [None, 0.003])
def test_continued_points_get_the_points_seeded_noise(noise):
    raw = {**HYST, "initial": {"noise": noise}} if noise is not None else HYST
    cfg = load_config(raw)
    amplitude = InitSpec.noise if noise is None else noise  # the one default: InitSpec.noise
    for key, point in points(cfg).items():
        spec = RunSpec.from_dict(solve_params(cfg, point))
        if chain_previous(cfg, point) is None:  # fresh starts: noise, or down_start
            assert spec.init.kind == ("noise" if key[0] == "up" else "hexagons")
            assert spec.init.perturb == 0.0
        else:
            assert spec.init.is_file
            assert spec.init.perturb == amplitude
        assert spec.init.seed == 5  # the point's seed: a rerun draws the same noise


def test_a_study_without_hysteresis_never_perturbs():
    cfg = load_config({**HYST, "hysteresis": {"enabled": False}})
    for point in grid(cfg).to_dict("records"):
        assert RunSpec.from_dict(solve_params(cfg, point)).init.perturb == 0.0


def test_start_of_names_the_start_a_state_file_records():
    cfg = load_config(HYST)
    pts = points(cfg)
    prev = point_path(pts["down", 1.47])
    assert start_of("noise") == "noise"
    assert start_of("hexagons") == "hexagons"
    assert start_of(f"results/hyst/runs/{prev}/state.nc") == f"continued:{prev}"
    assert start_of("/tmp/elsewhere/run.nc") == "continued:/tmp/elsewhere/run.nc"
    assert start_of(None) == ""
