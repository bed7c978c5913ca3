"""Points whose start does not exist (an interface start where s = sqrt(gamma^2 - omega^2) <= 1:
no flat states) are ``not_applicable``, not failed: solve, classify, merge, query, retry and the
boundary table, on a tiny study made through the job functions."""

from __future__ import annotations

import json
import logging
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.cube.read import open_cube
from pglsolver.io import STATE_FILE, STATUS_FLAGS, failure_record, file_kind, read_status
from tests.cli.conftest import build_study

#: 2 x 2 (omega, gamma) x 2 inits, N = 16, t = 0.5. s <= 1 at gamma = 1.0 (s = 0.87, 0): the
#: interface start does not exist there, the noise start does; gamma = 2.5 has flat states.
TINY = {
    "study": "natiny",
    "grid": {"omega": [0.5, 1.0], "gamma": [1.0, 2.5], "init": ["noise", "interface"],
             "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 0.5, "steady_tol": None},
}  # fmt: skip
NA = {"gamma": 1.0, "init": "interface"}


@pytest.fixture(scope="module")
def study(tmp_path_factory) -> Path:
    """The folder holding ``study.yaml`` and ``results/natiny/{runs,cube.nc,points.nc}``."""
    work = tmp_path_factory.mktemp("na_study")
    infos = build_study(work, TINY)
    (work / "infos.json").write_text(json.dumps(infos))
    return work


def _na_paths(study: Path) -> list[Path]:
    return sorted((study / "results/natiny/runs").glob("*/gamma~1.0/*/*/*/init~interface/*"))


def test_solve_point_writes_a_not_applicable_record(tmp_path, caplog):
    from pglsolver.study.jobs import classify_point, solve_point

    params = dict(omega=1.0, gamma=1.2, b=4.0, L=20.0, N=16, dt=0.25, t_end=0.5,
                  init="interface")  # fmt: skip
    with caplog.at_level(logging.INFO, logger="pglsolver.study.jobs"):
        info = solve_point(params, tmp_path / STATE_FILE)
    assert info["status"] == "not_applicable"
    assert "gamma=1.2" in info["failure_reason"]
    assert "s = sqrt" in info["failure_reason"]
    assert [r.levelno for r in caplog.records] == [logging.INFO]  # no warning: nothing failed
    with xr.open_dataset(tmp_path / STATE_FILE) as ds:
        assert ds.attrs["status"] == "not_applicable"
        assert ds.attrs["failure_type"] == "InapplicableStart"
        assert "psi_re" not in ds
    assert file_kind(tmp_path / STATE_FILE) == "failure"
    assert classify_point(tmp_path / STATE_FILE, tmp_path / "label.nc") == "not_run"
    with xr.open_dataset(tmp_path / "label.nc") as lab:
        assert lab.attrs["status"] == "not_applicable"
        assert int(lab["pattern"]) == PATTERN_FLAGS["not_run"]
        assert lab.attrs["failure_reason"] == info["failure_reason"]
    # a genuine failure is still "failed" (a bad parameter is no inapplicable start)
    bad = solve_point({**params, "gamma": 2.5, "radius": 50.0, "init": "spot"}, tmp_path / "f.nc")
    assert bad["status"] == "failed"
    with pytest.raises(ValueError, match="status='ok'"):
        failure_record(params, ValueError("x"), 0.0, status="ok")


def test_the_cube_holds_not_applicable_points(study):
    infos = json.loads((study / "infos.json").read_text())
    assert sorted(i["status"] for i in infos.values()) == ["not_applicable"] * 2 + ["ok"] * 6
    with open_cube(study / "results/natiny/cube.nc") as ds:
        st = ds["status"]
        assert (st.sel(NA) == STATUS_FLAGS["not_applicable"]).all()
        assert (st.where(~((ds["gamma"] == 1.0) & (ds["init"] == "interface")))
                .fillna(0) == STATUS_FLAGS["ok"]).all()  # fmt: skip
        assert (ds["pattern"].sel(NA) == PATTERN_FLAGS["not_run"]).all()
        assert "no flat states" in str(ds["failure_reason"].sel(NA).values.ravel()[0])
        assert np.isnan(ds["psi_re"].sel(NA).values).all()
        meanings = st.attrs["flag_meanings"].split()
        values = list(st.attrs["flag_values"])
        assert values[meanings.index("not_applicable")] == STATUS_FLAGS["not_applicable"] == 4
        counts = json.loads(ds.attrs["comment"].removeprefix("status counts: "))
        assert counts["not_applicable"] == 2
        assert counts["failed"] == 0
        assert counts["ok"] == 6
    with xr.open_dataset(study / "results/natiny/points.nc") as pts:
        assert int((pts["status"] == STATUS_FLAGS["not_applicable"]).sum()) == 2


def test_query_prints_the_status(study, capsys):
    from pglsolver.cli import main
    from pglsolver.cube.query import query

    with open_cube(study / "results/natiny/cube.nc") as ds:
        df = query(ds, status="not_applicable")
        assert sorted(df["omega"]) == [0.5, 1.0]
        assert set(df["init"]) == {"interface"}
        assert set(df["status"]) == {"not_applicable"}
        assert len(query(ds, status="failed")) == 0
    rc = main(["query", str(study / "results/natiny/cube.nc"), "--gamma", "1.0", "--init",
               "interface", "--format", "csv"])  # fmt: skip
    assert rc == 0
    out = capsys.readouterr().out
    assert out.count("not_applicable") == 2
    assert "no flat states" in out


def test_retry_keeps_not_applicable_points(study, tmp_path, monkeypatch):
    """`pgl retry` deletes failure records to solve them again; not applicable ones stay."""
    from pglsolver.cli.retry import prepare
    from pglsolver.study.config import load_config

    work = tmp_path / "s"
    shutil.copytree(study, work)
    monkeypatch.chdir(work)
    na = _na_paths(work)
    assert len(na) == 2
    before = {p: (p / STATE_FILE).stat().st_mtime_ns for p in na}
    counts = prepare(load_config("study.yaml"))
    assert counts == {"finished": 6, "failed": 0, "not_applicable": 2, "missing": 0,
                      "unlabelled": 0, "quarantined": 0, "no_theory": 1}  # no theory made
    for p in na:
        assert (p / STATE_FILE).stat().st_mtime_ns == before[p]
        assert read_status(p / STATE_FILE)["status"] == "not_applicable"
        assert (p / "label.nc").is_file()
    # a failed point next to them is retried (its record deleted)
    failed = next(p for p in (work / "results/natiny/runs").rglob(STATE_FILE) if
                  p.parent not in na)  # fmt: skip
    from pglsolver.io import write_atomic

    with xr.open_dataset(failed) as ds:  # a failure record of the point's own parameters
        params = json.loads(ds.attrs["spec_json"])
    write_atomic(failure_record(params, RuntimeError("boom"), 0.0), failed)
    counts = prepare(load_config("study.yaml"))
    assert counts["failed"] == 1
    assert counts["not_applicable"] == 2
    assert not failed.exists()
    assert all((p / STATE_FILE).exists() for p in na)


def test_boundary_table_ignores_not_applicable_points(study):
    """The interface panel has one solved point per omega line (gamma = 2.5): no boundary; the
    noise panel's boundaries are those of its own solved points."""
    from pglsolver.cube.boundaries import boundary_table
    from pglsolver.cube.refine import boundary_edges

    with open_cube(study / "results/natiny/cube.nc") as ds:
        ds = ds[["pattern", "status"]].load()
    edges = boundary_edges(ds, ("gamma",))
    assert (edges["init"] == "interface").sum() == 0
    table = boundary_table(ds)
    assert "not_run" not in set(table["class_lo"]) | set(table["class_hi"])
    # made-up classes in the interface panel: still no edge across the not_applicable cells
    ds["pattern"].loc[{"init": "interface", "gamma": 2.5}] = PATTERN_FLAGS["flat"]
    ds["pattern"].loc[NA] = PATTERN_FLAGS["stripes"]  # not solved: must not count as a class
    assert (boundary_edges(ds, ("gamma",))["init"] == "interface").sum() == 0
