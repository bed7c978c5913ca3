"""A tiny density-model study through Snakemake: grid axes K and epsilon (config/density.yaml's
form), no theory file of lines 1-7, a cube with the K coordinate and the gamma of each solve,
and figures that draw the density theory's lines only.

2 x 2 points (K = 0.8, 1.2; epsilon = 0.02, 0.05) at omega = 3.5, b = 2, rho0 = 1 on an N = 16
mesh to t = 20: seconds in all (the classes are not the point here)."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from pglsolver.figures import phase_diagram
from pglsolver.io import STATUS_FLAGS
from pglsolver.study.config import load_config
from pglsolver.theory.density import K_LINES, forcing_at

from .conftest import ROOT, job_counts, run_snakemake, stage_jobs, write_config

DENSITY_TINY: dict = {
    "study": "density_tiny",
    "grid": {
        "omega": [3.5],
        "epsilon": [0.02, 0.05],
        "b": [2.0],
        "K": [0.8, 1.2],
        "init": ["noise"],
        "seed": [1],
    },
    "model": {"name": "density", "beta": 1.0, "rho0": 1.0},
    "mesh": {"L": 25.132741228718345, "N": 16},
    "numerics": {"stepper": "split", "dt": 0.1, "t_end": 20.0, "steady_tol": None},
    "plot": {"dpi": 50},
}


@pytest.fixture(scope="module")
def density_study(tmp_path_factory):
    work = tmp_path_factory.mktemp("density_study")
    proc = run_snakemake(work, write_config(work / "density.yaml", DENSITY_TINY))
    return work / "results" / "density_tiny", job_counts(proc.stdout)


def test_shipped_density_config_has_the_K_and_epsilon_axes():
    cfg = load_config(ROOT / "config" / "density.yaml")
    assert cfg["model"]["name"] == "density"
    assert {"K", "epsilon"} <= set(cfg["grid"])
    assert "gamma" not in cfg["grid"]


def test_no_theory_file_of_lines_1_to_7(density_study):
    study, counts = density_study
    assert stage_jobs(counts, "solve") == 4
    assert counts.get("phase_diagram") == 1
    assert "theory" not in counts
    assert not (study / "theory").exists()


def test_cube_has_K_epsilon_and_the_gamma_of_each_solve(density_study):
    study, _ = density_study
    with xr.open_dataset(study / "cube.nc") as ds:
        ds = ds.load()
    assert {"K", "epsilon"} <= set(ds.dims)
    assert "gamma" not in ds.dims
    assert ds["K"].values.tolist() == [0.8, 1.2]
    assert ds["K"].attrs["long_name"].startswith("coupling K")
    gamma = ds["gamma"].squeeze().transpose("epsilon", "K").values
    want = forcing_at(np.array([0.02, 0.05]), 3.5, 2.0, 1.0)
    np.testing.assert_allclose(gamma, np.repeat(want[:, None], 2, axis=1), rtol=1e-12)
    np.testing.assert_allclose(ds["zeta"].squeeze().transpose("epsilon", "K"), [[0.8, 1.2]] * 2)
    assert "zeta" not in ds.attrs  # it varies: a coordinate, not a global attribute
    assert ds.attrs["model"] == "density"
    assert (ds["status"] == STATUS_FLAGS["ok"]).all()
    with xr.open_dataset(study / "points.nc") as pts:
        assert {"K", "epsilon", "gamma"} <= set(pts.coords)
        assert pts.sizes["point"] == 4


def test_figures_draw_the_density_lines_only(density_study, tmp_path):
    study, _ = density_study
    for name in ("phase_diagram.png", "phase_diagram.svg", "gallery.png"):
        assert (study / name).stat().st_size > 1000
    assert "lines 1–7 are eq1's" in (study / "boundaries.md").read_text()
    with xr.open_dataset(study / "cube.nc") as ds:
        fig = phase_diagram(ds.load(), tmp_path / "pd.png")
    drawn = {ln.get_label() for ax in fig.axes for ln in ax.lines if ln.get_marker() != "x"}
    assert drawn == {K_LINES[1.0], "onset ε = 0 (γ = γ_c)"}  # K = 9/5 lies beyond K = 1.2


def test_as_command_reproduces_zeta_and_gamma_of_a_point(density_study, capsys):
    from pglsolver.cli import main

    study, _ = density_study
    assert main(["query", str(study / "cube.nc"), "--as-command"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 4
    gamma = float(forcing_at(0.05, 3.5, 2.0, 1.0))
    assert any(f"--gamma {gamma!r} " in ln and "--zeta 1.2 " in ln for ln in lines)


def test_density_cube_passes_cf_checker(density_study, tmp_path):
    from compliance_checker.runner import CheckSuite, ComplianceChecker

    from pglsolver.cf import CONVENTIONS

    version = "cf:" + CONVENTIONS.removeprefix("CF-")  # the one the cube declares

    study, _ = density_study
    CheckSuite.load_all_available_checkers()
    report = tmp_path / "cf.txt"
    ok, errors = ComplianceChecker.run_checker(
        str(study / "cube.nc"), [version], 0, "normal", output_filename=str(report),
        output_format="text",
    )  # fmt: skip
    assert ok, report.read_text()
    assert not errors
