"""Failure paths of the study layer (issue 12): stale and foreign state files, holes, dropped
points, NaN queries, stale temporaries, interrupted batches, how a config is read."""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys

import netCDF4
import numpy as np
import pytest
import xarray as xr

from pglsolver import NUMERICS_VERSION
from pglsolver.cube.query import query
from pglsolver.cube.read import open_cube
from pglsolver.errors import OutputPathError, ParameterError, QueryError, VersionError
from pglsolver.io import STATE_FILE, remove_stale_temporaries, write_atomic, write_text_atomic
from pglsolver.study.config import load_config, read_config, run_params
from pglsolver.study.jobs import merge_study, solve_batch
from tests.cli.conftest import BASE, solved_study  # noqa: F401  (the session fixture)


@pytest.fixture
def study(solved_study, tmp_path, monkeypatch):  # noqa: F811
    """A private copy of the solved 2-point study, as the working directory; its config."""
    dst = tmp_path / "s"
    shutil.copytree(solved_study, dst)
    monkeypatch.chdir(dst)
    return load_config("study.yaml")


def _states():
    return sorted(p for p in (os.path.join(d, f) for d, _, fs in os.walk("results")
                              for f in fs) if p.endswith(STATE_FILE))  # fmt: skip


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_query_refuses_non_finite_values(study, bad):
    with open_cube("results/clitiny/cube.nc") as ds:
        with pytest.raises(QueryError, match="must be a finite number"):
            query(ds, {"omega": bad})
        with pytest.raises(QueryError, match="must be a finite number"):
            query(ds, {"gamma": bad}, nearest=True)


def test_merge_refuses_a_changed_mesh_and_keeps_the_cube(study):
    before = os.stat("results/clitiny/cube.nc").st_mtime_ns
    cfg = load_config({**BASE, "mesh": {"L": 20.0, "N": 32}})
    with pytest.raises(ParameterError, match=r"Nx=16: in 2 of 2 state files") as info:
        merge_study(cfg, "results/clitiny/cube.nc")
    assert info.value.field == "Nx"
    assert os.stat("results/clitiny/cube.nc").st_mtime_ns == before


def test_cube_states_the_settings_of_its_state_files(study):
    ds = merge_study(study, "results/clitiny/cube.nc")
    with netCDF4.Dataset(_states()[0]) as nc:
        for key in ("Nx", "Ny", "Lx", "dt", "t_end", "stepper", "numerics_version"):
            assert ds.attrs[key] == nc.getncattr(key), key
    assert isinstance(ds.attrs["N"], (int, np.integer))
    assert ds.attrs["N"] == 16
    assert isinstance(ds.attrs["dt"], float)


def test_merge_refuses_a_state_of_another_numerics_version(study):
    with netCDF4.Dataset(_states()[0], "a") as nc:
        nc.setncattr("numerics_version", "0")
    with pytest.raises(VersionError, match="numerics_version 0"):
        merge_study(study, "results/clitiny/new_cube.nc")
    assert not os.path.exists("results/clitiny/new_cube.nc")  # never stamped "1" over a "0"


def test_query_warns_on_a_cube_of_another_version(study, caplog):
    with netCDF4.Dataset("results/clitiny/cube.nc", "a") as nc:
        nc.setncattr("numerics_version", "0")
    with caplog.at_level("WARNING"), open_cube("results/clitiny/cube.nc"):
        pass
    assert f"numerics_version 0, this pglsolver has {NUMERICS_VERSION}" in caplog.text


def test_missing_state_is_not_run_with_a_reason(study):
    os.unlink(_states()[1])
    ds = merge_study(study, "results/clitiny/cube.nc").squeeze()
    reasons = [str(r) for r in ds["failure_reason"].values.ravel()]
    status = ds["status"].values.ravel().tolist()
    assert sorted(status) == [-1, 0]
    assert "pgl retry" in reasons[status.index(-1)]


def test_merge_refuses_to_drop_solved_points_unless_told(study):
    refined = {**BASE, "points": [{"omega": 0.5, "gamma": 3.0, "b": 4.0, "q": 0.0, "Phi": 0.0,
                                   "init": "flat", "seed": 1}]}  # fmt: skip
    cfg = load_config(refined)
    pt = cfg["points"][0]
    from pglsolver.study.jobs import solve_point
    from pglsolver.study.points import point_path

    d = os.path.join("results/clitiny/runs", point_path(pt))
    os.makedirs(d)
    solve_point(run_params(cfg, pt), os.path.join(d, STATE_FILE))
    assert merge_study(cfg, "results/clitiny/cube.nc").sizes["gamma"] == 3
    with pytest.raises(Exception, match=r"1 solved points .* not points of this config"):
        merge_study(study, "results/clitiny/cube.nc")  # the refinement left out: refused
    ds = merge_study(study, "results/clitiny/cube.nc", drop_points=True)
    assert ds.sizes["gamma"] == 2  # dropped on purpose


def test_temporaries_of_live_writers_are_kept(tmp_path):
    out = tmp_path / "f.nc"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()  # fmt: skip
    from pglsolver.io import _host

    mine = tmp_path / f".f.nc.{_host()}.{os.getpid()}.abc.tmp"
    gone = tmp_path / f".f.nc.{_host()}.{dead}.abc.tmp"
    other_host = tmp_path / f".f.nc.otherhost.{dead}.abc.tmp"
    for p in (mine, gone, other_host):
        p.write_text("x")
    assert remove_stale_temporaries(out) == [gone]
    assert mine.exists()
    assert other_host.exists()
    assert not gone.exists()
    write_text_atomic("y", out)  # a write cleans what dead writers left, nothing else
    assert out.read_text() == "y"
    assert mine.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([out.name, mine.name,
                                                                 other_host.name])  # fmt: skip


def test_a_folder_sweep_removes_dead_writers_temporaries_at_any_depth(tmp_path):
    """What `pgl retry` runs on the study folder: a figure killed in mid-write that the rerun
    finds up to date is never written again, so only the sweep removes its temporary."""
    from pglsolver.atomic import remove_stale_temporaries_under
    from pglsolver.io import _host

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()  # fmt: skip
    deep = tmp_path / "runs" / "omega~1.0"
    deep.mkdir(parents=True)
    gone = [tmp_path / f".gallery.png.{_host()}.{dead}.f09gf5eo.tmp",
            deep / f".state.nc.{_host()}.{dead}.x_1.tmp"]  # fmt: skip
    kept = [tmp_path / f".cube.nc.{_host()}.{os.getpid()}.abc.tmp",  # a live writer
            tmp_path / f".cube.nc.otherhost.{dead}.abc.tmp",  # another host's, recent
            tmp_path / "notes.tmp"]  # not a temporary of pglsolver's  # fmt: skip
    for p in gone + kept:
        p.write_text("x")
    assert sorted(remove_stale_temporaries_under(tmp_path)) == sorted(gone)
    assert all(p.exists() for p in kept)
    assert not any(p.exists() for p in gone)


def test_write_atomic_refuses_a_directory(tmp_path):
    (tmp_path / "d.nc").mkdir()
    with pytest.raises(OutputPathError, match="is a directory"):
        write_atomic(xr.Dataset(), tmp_path / "d.nc")


def test_interrupted_batch_does_not_recompute_finished_points(study, monkeypatch):
    from pglsolver.study import jobs, resume

    states = _states()
    runs = [run_params(study, p) for p in
            [{"omega": 0.5, "gamma": g, "b": 4.0, "q": 0.0, "Phi": 0.0, "init": "flat",
              "seed": 1} for g in (2.0, 2.5)]]  # fmt: skip
    # the batch was killed after its first point: that point was kept, Snakemake then deleted
    # every output of the job before rerunning it
    resume.keep(states[0], runs[0])
    kept = os.stat(resume.solved_path(states[0], runs[0])).st_ino
    for s in states:
        os.unlink(s)
    solved = []
    real = jobs._solve
    monkeypatch.setattr(jobs, "_solve", lambda p, o: solved.append(o) or real(p, o))
    solve_batch(runs, states)
    assert solved == [states[1]]  # only the unfinished point was solved
    assert os.stat(states[0]).st_ino == kept  # the same file, linked back
    for s, r in zip(states, runs, strict=True):  # each point kept once, as its state.nc
        d = os.path.dirname(s)
        assert [p for p in os.listdir(d) if ".solved." in p] == [resume.solved_path(s, r).name]
        assert os.path.samefile(resume.solved_path(s, r), s)  # a link: no disk space


def test_config_is_read_alone_and_merged_like_snakemake(tmp_path):
    a = tmp_path / "a.yaml"
    b = tmp_path / "b.yaml"
    a.write_text("grid: {omega: [1.0], gamma: [2.0]}\nmesh: {L: 30.0, N: 32}\n")
    b.write_text("mesh: {N: 16}\nnumerics: {t_end: 10.0}\n")
    cfg = load_config(a)
    assert cfg["mesh"] == {"L": 30.0, "N": 32}  # schema defaults, not config/config.yaml's
    assert cfg["numerics"]["t_end"] != 400.0  # config/config.yaml's t_end is not merged in
    both = read_config([a, b])
    assert both["mesh"] == {"L": 30.0, "N": 16}
    assert both["numerics"] == {"t_end": 10.0}


def test_large_grids_need_the_override():
    big = {"grid": {"omega": {"start": 0, "stop": 1, "num": 300},
                    "gamma": {"start": 1, "stop": 2, "num": 300}}}  # fmt: skip
    with pytest.raises(ParameterError, match="allow_large: true lifts it"):
        load_config(big)
    assert load_config({**big, "allow_large": True})["allow_large"] is True
