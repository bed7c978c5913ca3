"""A tiny atlas (a study over b with the numerics rule) through the workflow: the (ω, γ, b)
cube records each point's box, dt and cap as the rule gives them, is queried and sliced by b,
any b plane is replotted with `pgl plot --b`, and the SLURM dry run gives each solve job the
resources of its own points."""

from __future__ import annotations

import copy
import math
import subprocess
import sys

import numpy as np
import pytest

from pglsolver.cube.read import open_cube
from pglsolver.study.batches import balanced
from pglsolver.study.config import grid, load_config, run_params
from pglsolver.study.resources import run_seconds, study_solve_resources

from .conftest import ROOT, run_snakemake, write_config
from .test_cluster import _job_resources

#: 2 x 2 x 2 points from noise, N = 16; ETDRK4 at dt = 0.25 so that the stability rule lowers
#: dt at gamma = 3.8 (0.6/2.8 = 0.214); a cap of 5 (10 for a slowly growing point)
ATLAS: dict = {
    "study": "atlas_tiny",
    "grid": {"omega": [2.0, 3.0], "gamma": [2.0, 3.8], "b": [1.0, 8.0], "init": ["noise"]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 5.0, "steady_tol": None},
    "numerics_rule": {"enabled": True, "b_ref": 4.0, "cap_max": 10.0},
    "convergence": {"enabled": True, "label_every": 1.0, "label_window": 2.0},
    "theory": {"omega_points": 21, "line7_points": 2},
    "plot": {"dpi": 40},
    "resources": {"batch_size": 2},
}


@pytest.fixture(scope="module")
def atlas_study(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("atlas")
    cfg = write_config(tmp / "atlas.yaml", ATLAS)
    run_snakemake(tmp, cfg)
    return tmp


def test_cube_records_the_rule_numerics_per_point(atlas_study):
    cfg = load_config(ATLAS)
    ds = open_cube(atlas_study / "results" / "atlas_tiny" / "cube.nc")
    assert dict(ds.sizes)["b"] == 2
    assert {"Lx", "Ly", "dt", "t_end"} <= set(ds.data_vars)
    for p in grid(cfg).to_dict("records"):
        want = run_params(cfg, p)
        cell = ds.sel({k: p[k] for k in ("omega", "gamma", "b", "init", "seed", "q", "Phi")})
        assert float(cell["Lx"]) == pytest.approx(want["L"])
        assert float(cell["dt"]) == pytest.approx(want["dt"])
        assert float(cell["t_end"]) == pytest.approx(want["t_end"])
    assert set(np.round(ds["dt"].values.ravel(), 6)) == {0.25, round(0.6 / 2.8, 6)}
    assert float(ds["Lx"].sel(b=8.0).max()) > 20.0 > float(ds["Lx"].sel(b=1.0).max())
    # the boxes differ: the fields' x, y are cell centres in units of each point's box
    assert ds["x"].values[0] == 0.0
    assert ds["x"].values[-1] == pytest.approx(15 / 16)
    assert "/ Lx" in ds["x"].attrs["long_name"]
    assert np.isfinite(ds["psi_re"].sel(b=8.0).values).all()


def test_cube_is_queried_and_sliced_by_b(atlas_study):
    path = atlas_study / "results" / "atlas_tiny" / "cube.nc"
    ds = open_cube(path)
    plane = ds.sel(b=8.0)
    assert dict(plane.sizes)["omega"] == 2
    assert "b" not in plane.dims
    out = subprocess.run(
        [sys.executable, "-m", "pglsolver.cli", "query", str(path), "--b", "8", "--format", "csv"],
        capture_output=True, text=True, check=True,
    ).stdout.splitlines()  # fmt: skip
    header, rows = out[0].split(","), [r.split(",") for r in out[1:]]
    assert len(rows) == 4
    assert {float(r[header.index("b")]) for r in rows} == {8.0}
    got = {(float(r[header.index("omega")]), float(r[header.index("gamma")])):
           r[header.index("pattern")] for r in rows}  # fmt: skip
    from pglsolver.analysis.patterns import decode_flags

    names = decode_flags(plane["pattern"].squeeze(drop=True))
    for (w, g), name in got.items():
        assert name == str(names.sel(omega=w, gamma=g).values)


def test_pgl_plot_draws_one_b_plane(atlas_study, tmp_path):
    path = atlas_study / "results" / "atlas_tiny" / "cube.nc"
    theory = sorted(str(p) for p in (path.parent / "theory").glob("b~*.nc"))
    subprocess.run(
        [sys.executable, "-m", "pglsolver.cli", "plot", str(path), "--b", "1", "-d",
         str(tmp_path), "--dpi", "40", "--theory", *theory],
        capture_output=True, text=True, check=True,
    )  # fmt: skip
    import pandas as pd

    table = pd.read_csv(tmp_path / "boundaries.csv")
    full = pd.read_csv(atlas_study / "results" / "atlas_tiny" / "boundaries.csv")
    assert (tmp_path / "phase_diagram.png").is_file()
    want = full[full["b"] == 1.0].drop(columns="b").reset_index(drop=True)
    got = table.drop(columns=[c for c in ("b",) if c in table]).reset_index(drop=True)
    pd.testing.assert_frame_equal(got[want.columns], want)
    bad = subprocess.run(
        [sys.executable, "-m", "pglsolver.cli", "plot", str(path), "--b", "3", "-d",
         str(tmp_path)],
        capture_output=True, text=True,
    )  # fmt: skip
    assert bad.returncode != 0
    assert "--b=3" in bad.stderr
    assert "1, 8" in bad.stderr


def test_slurm_dry_run_gives_each_job_its_points_resources(tmp_path):
    """Under the rule a solve job's request is that of its own points (the longest cap)."""
    raw = copy.deepcopy(ATLAS)
    raw["mesh"]["N"] = 512  # (a dry run: nothing is solved) requests above the 5 min floor
    raw["numerics"]["t_end"] = 400.0
    raw["numerics_rule"]["cap_max"] = 4000.0
    raw["grid"]["gamma"] = [1.37, 3.8]  # just above line 1 at omega = 3, b = 8 (1.364): slow
    cfg_path = write_config(tmp_path / "atlas.yaml", raw)
    proc = run_snakemake(
        tmp_path, cfg_path, "-n", "--workflow-profile",
        str(ROOT / "workflow" / "profiles" / "slurm"),
    )  # fmt: skip
    jobs = _job_resources(proc.stdout)
    solves = [r for k, v in jobs.items() if k.startswith("solve_batch_") for r in v]
    cfg = load_config(raw)
    pts = grid(cfg).to_dict("records")
    runs = [run_params(cfg, p) for p in pts]
    batches = balanced([run_seconds(r) for r in runs], 2)  # the workflow's batches
    want = sorted(study_solve_resources(cfg, runs=[runs[i] for i in b])["runtime"]
                  for b in batches)  # fmt: skip
    assert sorted(int(r["runtime"]) for r in solves) == want
    assert len(set(want)) > 1
    caps = [run_params(cfg, p)["t_end"] for p in pts]
    assert max(caps) > 400.0
    assert math.isclose(min(caps), 400.0)


def test_workflow_draws_the_atlas_figures(atlas_study):
    """A study over b also gets atlas_boundaries.png/.csv and atlas_collapse.png/.csv: the
    families table is boundary_families of the study's own boundary table and theory files,
    the collapse table has one row per pair of b."""
    import pandas as pd

    from pglsolver.cube.boundaries import read_theory_files
    from pglsolver.figures.atlas import boundary_families

    root = atlas_study / "results" / "atlas_tiny"
    for name in ("atlas_boundaries.png", "atlas_collapse.png"):
        assert (root / name).stat().st_size > 0
    theory = read_theory_files(sorted((root / "theory").glob("b~*.nc")))
    assert sorted(theory) == [1.0, 8.0]
    want = boundary_families(pd.read_csv(root / "boundaries.csv"), theory)
    got = pd.read_csv(root / "atlas_boundaries.csv")
    pd.testing.assert_frame_equal(got, want, check_dtype=False)
    pairs = pd.read_csv(root / "atlas_collapse.csv")
    assert list(zip(pairs["b1"], pairs["b2"], strict=True)) == [(1.0, 8.0)]
