"""The provenance record of a point (issue 25): every setting, the coordinates, the file kind and
numerics_version, checked wherever a point is reused or merged; fragments checked like configs;
the chained down-sweep of a start that does not exist; size limits."""

from __future__ import annotations

import dataclasses
import json
import os
import shutil

import netCDF4
import pytest
import yaml

from pglsolver.errors import InapplicableStart, ParameterError, SizeLimitError
from pglsolver.io import LABEL_FILE, STATE_FILE, failure_record, read_status, write_atomic
from pglsolver.numerics.params import InitSpec, Numerics, RunSpec
from pglsolver.study import resume
from pglsolver.study.config import grid, load_config, run_params
from pglsolver.study.jobs import solve_point
from pglsolver.study.provenance import (
    NOT_SETTINGS,
    audit_state,
    params_record,
    plan_rechecks,
    point_record,
    spec_record,
)
from tests.cli.conftest import BASE, solved_study  # noqa: F401  (the session fixture)


@pytest.fixture
def study(solved_study, tmp_path, monkeypatch):  # noqa: F811
    dst = tmp_path / "s"
    shutil.copytree(solved_study, dst)
    monkeypatch.chdir(dst)
    cfg = load_config("study.yaml")
    states = sorted((dst / "results" / "clitiny" / "runs").rglob(STATE_FILE))
    return cfg, states


def test_the_record_holds_every_runspec_field():
    """Derived from the dataclasses: a field added later (numerics.precision) is compared."""
    spec = RunSpec.from_dict(run_params(load_config(BASE), {"omega": 0.5, "gamma": 2.0, "b": 4.0,
                             "q": 0.0, "Phi": 0.0, "init": "flat", "seed": 1}))  # fmt: skip
    names = {f.name for part in (spec.params, spec.domain, spec.numerics)
             for f in dataclasses.fields(part)} | {"model", "init", "seed", "noise", "perturb",
                                                  "sign", "radius", "hex_k"}  # fmt: skip
    assert set(spec_record(spec)) == names - NOT_SETTINGS
    assert {"omega", "gamma", "seed", "init", "steady_tol", "hex_k"} <= set(spec_record(spec))
    assert spec_record(spec)["steady_tol"] is None  # a setting that is off is compared too


def test_a_key_an_older_file_lacks_takes_its_default_and_is_compared(study):
    cfg, states = study
    with netCDF4.Dataset(states[0], "a") as nc:  # an older file: no label_tol recorded
        params = json.loads(nc.getncattr("spec_json"))
        params.pop("label_tol", None)
        nc.setncattr("spec_json", json.dumps(params))
    point = grid(cfg).to_dict("records")[0]
    assert audit_state(states[0], point_record(cfg, point)).reason is None  # default 0.1 = 0.1
    on = load_config({**BASE, "numerics": {**BASE["numerics"], "steady_tol": 1e-3}})
    why = audit_state(states[0], point_record(on, point)).reason
    assert why == "was solved with steady_tol=None, the config gives 0.001"
    assert Numerics.__dataclass_fields__["label_tol"].default == 0.1


def test_swapped_and_foreign_files_are_told_apart(study):
    cfg, states = study
    pts = grid(cfg).to_dict("records")
    want = [point_record(cfg, p) for p in pts]
    assert [audit_state(s, w).reason for s, w in zip(states, want, strict=True)] == [None, None]
    assert audit_state(states[1], want[0]).reason.startswith("was solved with gamma=2.5")
    a = audit_state(states[0].with_name(LABEL_FILE), want[0])
    assert a.reason.startswith("is a label file")
    cube = states[0].parents[8] / "cube.nc"
    assert audit_state(cube, want[0]).reason.startswith("is a result cube")
    bad = states[0].with_name("bad.nc")
    bad.write_bytes(states[0].read_bytes()[:200])
    assert "not a readable netCDF" in audit_state(bad, want[0]).reason


def test_a_kept_solve_is_never_linked_back_for_other_settings(study):
    """Issue 25:1: the kept copy of t_end = 0.5 is not reused for t_end = 1."""
    cfg, states = study
    point = grid(cfg).to_dict("records")[0]
    old = run_params(cfg, point)
    assert resume.keep(states[0], old)
    new = {**old, "t_end": 1.0}
    os.unlink(states[0])
    assert not resume.reuse(states[0], new)
    assert not states[0].exists()
    assert resume.reuse(states[0], old)  # its own settings: linked back
    # a file of another point kept under this point's parameters: refused
    shutil.copy(states[1], states[0].with_name("other.nc"))
    os.replace(states[0].with_name("other.nc"), states[0])
    assert not resume.keep(states[0], old)
    kept = resume.solved_path(states[0], old)  # the point's own kept solve stays, untouched
    assert not kept.samefile(states[0])
    assert audit_state(kept, params_record(old)).reason is None


def test_threads_are_not_a_setting(study):
    cfg, states = study
    point = grid(cfg).to_dict("records")[0]
    p = run_params(cfg, point)
    assert params_record({**p, "threads": 4}) == params_record(p)
    assert resume.solved_path(states[0], {**p, "threads": 4}) == resume.solved_path(states[0], p)


def test_the_plan_marks_a_stale_point_once(study):
    """A point whose state does not match gets a recheck mark (its batch's params change, so
    Snakemake reruns it); once the solve kept the mark, the plan gives the same one."""
    from pglsolver.study.jobs import solve_batch
    from pglsolver.study.provenance import RECHECK_FILE, RECHECK_KEY

    cfg, states = study
    runs = states[0].parents[7]
    pts = grid(cfg)
    assert plan_rechecks(cfg, pts, runs) == ({}, [])
    with netCDF4.Dataset(states[0], "a") as nc:
        nc.setncattr("numerics_version", "0")
    marks, stale = plan_rechecks(cfg, pts, runs)
    assert [p.path for p in stale] == [states[0]]
    assert list(marks) == [0]
    assert "numerics_version 0" in marks[0]
    runs_ = [run_params(cfg, p) for p in pts.to_dict("records")]
    solve_batch([{**runs_[0], RECHECK_KEY: marks[0]}, runs_[1]], states)
    assert states[0].with_name(RECHECK_FILE).read_text() == marks[0]
    assert plan_rechecks(cfg, pts, runs) == (marks, [])  # the same params: stable


def test_fragment_points_are_checked_like_a_config(tmp_path):
    pt = {"omega": 1.0, "gamma": 2.5, "b": 4.0, "q": 0.0, "Phi": 0.0, "init": "noise", "seed": 1}
    base = {"grid": {"omega": [1.0], "gamma": [2.0]}, "mesh": {"L": 20.0, "N": 16}}
    for bad, expect in [({"gamma": -1.0}, "points[0].gamma=-1.0"),
                        ({"init": "bogus"}, "points[0].init='bogus'"),
                        ({"seed": -1}, "points[0].seed=-1"),
                        ({"seed": 1.5}, "points[0].seed=1.5"),
                        ({"gamma": float("nan")}, "points[0].gamma=nan")]:  # fmt: skip
        f = tmp_path / "r.yaml"
        f.write_text(yaml.safe_dump({"points": [{**pt, **bad}]}))
        with pytest.raises(ParameterError, match=expect.replace("[", r"\[").replace("]", r"\]")):
            load_config({**base, "point_files": [str(f)]})
    f.write_text(yaml.safe_dump({"points": [pt]}))
    assert len(grid(load_config({**base, "point_files": [str(f)]}))) == 2


def test_a_down_sweep_from_a_start_that_does_not_exist_is_not_applicable(tmp_path):
    """Issue 25:11: the down-start is not_applicable (s <= 1); the next down point continues
    it, so it is not applicable too (not failed, not retried)."""
    params = {"model": "pgle", "omega": 1.0, "gamma": 1.2, "b": 4.0, "L": 20.0, "N": 16,
              "dt": 0.25, "t_end": 0.5, "init": "hexagons", "seed": 1}  # fmt: skip
    first = tmp_path / "first.nc"
    write_atomic(failure_record(params, InapplicableStart("init", "hexagons", "s <= 1"), 0.0,
                                status="not_applicable"), first)  # fmt: skip
    info = solve_point({**params, "gamma": 1.1, "init": str(first), "perturb": 0.01},
                       tmp_path / "next.nc")  # fmt: skip
    assert info["status"] == "not_applicable"
    assert read_status(tmp_path / "next.nc")["status"] == "not_applicable"
    assert InitSpec().kind == "noise"


@pytest.mark.parametrize(
    ("extra", "expect"),
    [({"numerics": {"t_end": 1e12}}, "numerics.t_end=1000000000000.0: gives 1e+13 time steps"),
     ({"theory": {"omega_points": 10**9}}, "theory.omega_points=1000000000"),
     ({"theory": {"line7_points": 100000}}, "theory.line7_points=100000")],
)  # fmt: skip
def test_sizes_that_exhaust_time_or_memory_are_refused_before_work(extra, expect):
    base = {"grid": {"omega": [1.0], "gamma": [2.0]}, "mesh": {"L": 20.0, "N": 64}}
    with pytest.raises(SizeLimitError, match=expect.replace("+", r"\+")) as info:
        load_config({**base, **extra})
    assert "allow_large: true lifts it" in str(info.value)
    assert load_config({**base, **extra, "allow_large": True})["allow_large"]


def test_plot_warns_on_a_cube_of_another_numerics_version(study, tmp_path, caplog):
    """Issue 25:12: the README says `pgl plot` warns; the figure jobs do."""
    from pglsolver.figures.jobs import plot_study

    _, states = study
    cube = states[0].parents[8] / "cube.nc"
    with netCDF4.Dataset(cube, "a") as nc:
        nc.setncattr("numerics_version", "0")
    with caplog.at_level("WARNING"):
        plot_study(cube, None, tmp_path / "p.png", dpi=30)
    assert "made with numerics_version 0" in caplog.text


def test_refining_a_density_cube_says_what_to_do_instead():
    """Issue 25:11: a density cube (axes K, epsilon) is not 'not a pglsolver result cube'."""
    import numpy as np
    import xarray as xr

    from pglsolver.cube.refine import RefineError, refine_points

    dims = ("omega", "epsilon", "b", "K", "init", "seed")
    shape = (1, 2, 1, 3, 1, 1)
    coords = {"omega": [3.5], "epsilon": [0.01, 0.02], "b": [2.0], "K": [0.8, 1.2, 1.6],
              "init": ["noise"], "seed": [1]}  # fmt: skip
    cube = xr.Dataset({"pattern": (dims, np.zeros(shape, np.int8)),
                       "status": (dims, np.zeros(shape, np.int8))}, coords=coords,
                      attrs={"model": "density"})  # fmt: skip
    with pytest.raises(RefineError, match=r"a density study over \(epsilon, K\) cannot be "
                                          r"refined.*add values to the config's grid"):
        refine_points(cube)


def test_a_write_that_fails_in_hdf5_names_the_file_and_the_free_space(tmp_path, monkeypatch):
    """Issue 25:12: a full disk reads as HDF5's 'HDF error' from netCDF4; say what to do."""
    import xarray as xr

    from pglsolver.errors import OutputPathError

    def full(self, *args, **kwargs):
        raise RuntimeError("NetCDF: HDF error")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full)
    with pytest.raises(OutputPathError, match=r"could not be written .*MB free on its disk\): "
                                              r"free space there"):  # fmt: skip
        write_atomic(xr.Dataset({"a": ("x", [1.0])}), tmp_path / "c.nc")
    assert list(tmp_path.iterdir()) == []  # no temporary left
