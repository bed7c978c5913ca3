"""Hysteresis (continuation) sweeps through Snakemake, and init as an ordinary grid axis.

Sweep at omega = 1, b = 4 over gamma = 1.41, 1.44, 1.47, 1.50, chosen with pglsolver.theory:
line 5 (1.417) and line 4 (1.425) between the first two points, 1.44 and 1.47 between line 4
and line 3 (1.489), where stripes and hexagons coexist, the top point between line 3 and line 6
(1.516). Up-sweep from noise, down-sweep from hexagons at the top; each point's solve takes the
previous point's state.nc as its init (chained jobs), plus the point's seeded noise. Box
L = 100, N = 128 (L = 50 holds too few wavelengths for hexagons).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from pglsolver.cube.shape import panels
from pglsolver.io import STATE_FILE
from pglsolver.numerics.grid import Domain, Grid
from pglsolver.numerics.initial import smooth_noise
from pglsolver.numerics.params import InitSpec
from pglsolver.study.config import chain_previous, grid, load_config
from pglsolver.study.points import point_path
from pglsolver.theory import line3, line4, line5, line6

from .conftest import job_counts, run_snakemake, stage_jobs, write_config

GAMMAS = [1.41, 1.44, 1.47, 1.5]
HYST: dict = {
    "study": "hyst",
    "grid": {"omega": [1.0], "gamma": GAMMAS, "b": [4.0], "init": ["noise"], "seed": [1]},
    "hysteresis": {"enabled": True, "axis": "gamma", "down_start": "hexagons"},
    "mesh": {"L": 100.0, "N": 128},
    "numerics": {"stepper": "etdrk4", "dt": 0.1, "t_end": 400.0, "steady_tol": 1.0e-4},
    "theory": {"omega_points": 21, "line7_points": 2},
    "plot": {"dpi": 60},
}


@pytest.fixture(scope="module")
def hyst_study(tmp_path_factory):
    work = tmp_path_factory.mktemp("hyst")
    proc = run_snakemake(work, write_config(work / "hyst.yaml", HYST))
    return work, proc.stdout


def test_gamma_range_brackets_the_coexistence_lines():
    g3, g4, g5, g6 = (float(np.ravel(f(1.0, 4.0))[0]) for f in (line3, line4, line5, line6))
    assert GAMMAS[0] < g5 < g4 < GAMMAS[1] < GAMMAS[2] < g3 < GAMMAS[-1] < g6


def test_chain_order():
    cfg = load_config(HYST)
    pts = {(r["sweep"], r["gamma"]): r for r in grid(cfg).to_dict("records")}
    assert len(pts) == 2 * len(GAMMAS)
    assert chain_previous(cfg, pts["up", 1.41]) is None
    assert chain_previous(cfg, pts["up", 1.44])["gamma"] == 1.41
    assert chain_previous(cfg, pts["down", 1.5]) is None  # down_start: hexagons
    prev = chain_previous(cfg, pts["down", 1.44])
    assert (prev["sweep"], prev["gamma"]) == ("down", 1.47)
    cont = load_config({**HYST, "hysteresis": {"enabled": True, "down_start": "continue"}})
    prev = chain_previous(cont, pts["down", 1.5])
    assert (prev["sweep"], prev["gamma"]) == ("up", 1.5)


def test_each_run_starts_from_the_previous_final_state(hyst_study):
    work, out = hyst_study
    cfg = load_config(HYST)
    runs = work / "results" / "hyst" / "runs"
    assert stage_jobs(job_counts(out), "solve") == 2 * len(GAMMAS)
    for row in grid(cfg).to_dict("records"):
        with xr.open_dataset(runs / point_path(row) / STATE_FILE) as ds:
            init, perturb = ds.attrs["init"], ds.attrs["perturb"]
            m0 = float(ds["mean_abs2"].isel(time=0))
        prev = chain_previous(cfg, row)
        if prev is None:
            assert init == ("noise" if row["sweep"] == "up" else "hexagons")
            assert perturb == 0.0
            continue
        prev_file = runs / point_path(prev) / STATE_FILE
        assert Path(work / init).resolve() == prev_file.resolve()
        # the previous final state plus the point's seeded noise of amplitude initial.noise
        assert perturb == InitSpec.noise
        with xr.open_dataset(prev_file) as p:
            psi = p["psi_re"].values + 1j * p["psi_im"].values
        mesh = Grid(Domain(Lx=100.0, Ly=100.0, Nx=128, Ny=128))
        rng = np.random.default_rng(row["seed"])
        psi = psi + perturb * (smooth_noise(mesh, rng) + 1j * smooth_noise(mesh, rng))
        assert m0 == pytest.approx(float(np.mean(np.abs(psi) ** 2)), rel=1e-12)


def test_cube_records_each_points_actual_start(hyst_study):
    work, _ = hyst_study
    cfg = load_config(HYST)
    with xr.open_dataset(work / "results" / "hyst" / "cube.nc") as ds:
        start = ds["start"].load()
    assert list(start["init"].values) == ["noise"]  # the grid's init: not the start
    for row in grid(cfg).to_dict("records"):
        prev = chain_previous(cfg, row)
        want = ("noise" if row["sweep"] == "up" else "hexagons") if prev is None else (
            f"continued:{point_path(prev)}")  # fmt: skip
        assert start.sel(sweep=row["sweep"], gamma=row["gamma"]).item() == want


def test_branches_differ_where_stripes_and_hexagons_coexist(hyst_study):
    work, _ = hyst_study
    with xr.open_dataset(work / "results" / "hyst" / "cube.nc") as ds:
        ds = ds.load()
    assert list(ds["sweep"].values) == ["up", "down"]
    from pglsolver.analysis.patterns import pattern_name

    pat = ds["pattern"].squeeze(["omega", "b", "q", "Phi", "init", "seed"])
    up = [pattern_name(int(c)) for c in pat.sel(sweep="up").values]
    down = [pattern_name(int(c)) for c in pat.sel(sweep="down").values]
    g3, g4 = (float(np.ravel(f(1.0, 4.0))[0]) for f in (line3, line4))
    coexist = [i for i, g in enumerate(GAMMAS) if g4 < g < g3]
    assert coexist
    # up from noise: stripe patterns (ordered or labyrinthine) all the way
    assert set(up) <= {"stripes", "labyrinth"}, up
    # down from hexagons: hexagons stay between lines 4 and 3
    assert all(down[i] == "hexagons" for i in coexist), (up, down)
    assert all(up[i] != down[i] for i in coexist)
    assert (work / "results" / "hyst" / "hysteresis.png").stat().st_size > 0


INIT_AXIS: dict = {
    "study": "inits",
    "grid": {
        "omega": [0.5, 1.0],
        "gamma": [2.5],
        "init": ["noise", "hexagons", "interface"],
        "seed": [1],
    },
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 5.0, "steady_tol": None},
    "theory": {"omega_points": 21, "line7_points": 2},
    "plot": {"dpi": 50},
}


def test_init_axis_compares_starts_at_every_point(tmp_path):
    run_snakemake(tmp_path, write_config(tmp_path / "inits.yaml", INIT_AXIS))
    with xr.open_dataset(tmp_path / "results" / "inits" / "cube.nc") as ds:
        ds = ds.load()
    assert list(ds["init"].values) == ["noise", "hexagons", "interface"]
    assert (ds["status"] != -1).all()  # every (point, init) ran
    assert [p["init"] for p in panels(ds)] == ["noise", "hexagons", "interface"]
