"""The merge's fast reader (issue 14): the cube it builds holds what an independent xarray read
of every point's files gives, whatever share of the fields it keeps in memory, and
:func:`pglsolver.io.nc_read` decodes as xarray does."""

from __future__ import annotations

import re
import shutil

import netCDF4
import numpy as np
import pytest
import xarray as xr

from pglsolver import parallel
from pglsolver.analysis.patterns import PATTERN_FLAGS, pattern_code
from pglsolver.cube import field_stream, point_reader
from pglsolver.cube.read import open_cube, open_points
from pglsolver.errors import RunFileError
from pglsolver.io import (
    LABEL_FILE,
    STATE_FILE,
    STATUS_FLAGS,
    failure_record,
    nc_read,
    write_atomic,
)
from pglsolver.study.config import grid, load_config, run_params, study_dir
from pglsolver.study.jobs import classify_point, merge_study, solve_point
from pglsolver.study.points import point_paths

#: Five points: a 2 x 2 grid and one extra point (2.0, 2.5), so the cube's 3 x 2 grid has a
#: cell without a point (2.0, 1.2). (1.0, 1.2) has no flat state (its solve leaves a record
#: without fields), (0.5, 1.2) gets a failure record, (1.0, 2.5) stays unsolved.
CONFIG = {
    "study": "merge_reader",
    "grid": {"omega": [0.5, 1.0], "gamma": [1.2, 2.5], "init": ["flat"], "seed": [1]},
    "points": [
        {"omega": 2.0, "gamma": 2.5, "b": 4.0, "q": 0.0, "Phi": 0.0, "init": "flat", "seed": 1}
    ],
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 0.5, "steady_tol": None},
}
N_POINTS = 5
UNSOLVED = {"omega": 1.0, "gamma": 2.5}
FAILED = {"omega": 0.5, "gamma": 1.2}


@pytest.fixture(scope="module")
def solved(tmp_path_factory):
    """The study's folder (``results/merge_reader/runs``) and its config, solved once."""
    work = tmp_path_factory.mktemp("merge_reader")
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(work)
        cfg = load_config(CONFIG)
        pts = grid(cfg)
        for path, point in zip(point_paths(pts), pts.to_dict("records"), strict=True):
            where = {k: point[k] for k in UNSOLVED}
            if where == UNSOLVED:
                continue
            d = study_dir(cfg) / "runs" / path
            d.mkdir(parents=True)
            if where == FAILED:
                record = failure_record(run_params(cfg, point), RuntimeError("boom"), 0.25)
                write_atomic(record, d / STATE_FILE)
            else:
                solve_point(run_params(cfg, point), d / STATE_FILE)
            classify_point(d / STATE_FILE, d / LABEL_FILE)
    return work, cfg


def _merged(solved, tmp_path, monkeypatch, memory=None, block=None, workers=1):
    """merge_study of a private copy of the study (``memory``, ``block``: the field budgets;
    ``workers``: processes reading the files, one point each at the least)."""
    work, cfg = solved
    shutil.copytree(work / "results", tmp_path / "results")
    monkeypatch.chdir(tmp_path)
    if memory is not None:
        monkeypatch.setattr(point_reader, "FIELD_MEMORY_BYTES", memory)
    if block is not None:
        monkeypatch.setattr(field_stream, "FIELD_BLOCK_BYTES", block)
    if workers > 1:
        monkeypatch.setattr(parallel, "MIN_PER_WORKER", 1)
    base = study_dir(cfg)
    ds = merge_study(cfg, base / "cube.nc", points_out=base / "points.nc", workers=workers)
    return cfg, ds


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype.kind == "f":
        return a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)
    return np.array_equal(a, b)


ONE_FIELD = 2 * 4 * 16 * 16  # bytes of psi_re + psi_im of one point


# the default; every field read again, one cell a block; one field kept, two cells a block
@pytest.mark.parametrize(("memory", "block"), [(None, None), (0, 1), (ONE_FIELD, 2 * ONE_FIELD)])
def test_cube_holds_what_each_points_files_hold(solved, tmp_path, monkeypatch, memory, block):
    cfg, _ = _merged(solved, tmp_path, monkeypatch, memory, block)
    runs = study_dir(cfg) / "runs"
    with open_cube(study_dir(cfg) / "cube.nc") as cube:
        assert all(v.chunks is not None for v in cube.data_vars.values())  # dask-backed
        cube = cube.load()
    pts = open_points(study_dir(cfg) / "points.nc")
    assert pts.sizes["point"] == N_POINTS
    seen, n_features = set(), 0
    points = grid(cfg)
    records = zip(point_paths(points), points.to_dict("records"), strict=True)
    for j, (path, point) in enumerate(records):
        cell = cube.sel(point)
        row = pts.isel(point=j)
        state, label = runs / path / STATE_FILE, runs / path / LABEL_FILE
        if not state.is_file():
            seen.add("not_run")
            assert int(cell["status"]) == STATUS_FLAGS["not_run"] == int(row["status"])
            assert int(cell["pattern"]) == pattern_code("not_run")
            assert "pgl retry" in str(cell["failure_reason"].values)
            assert np.isnan(cell["psi_re"].values).all()
            assert np.isnan(row["psi_im"].values).all()
            continue
        with xr.open_dataset(state) as st, xr.open_dataset(label) as lab:
            status = st.attrs.get("status", "ok")
            seen.add(status)
            assert int(cell["status"]) == STATUS_FLAGS[status] == int(row["status"])
            assert str(cell["failure_reason"].values) == st.attrs.get("failure_reason", "")
            for key in ("t_reached", "wall_time"):
                assert _same(cell[key].values, np.float64(st.attrs.get(key, np.nan)))
            if "psi_re" in st:
                for name in ("psi_re", "psi_im"):
                    want = st[name].values.astype(np.float32)
                    assert _same(cell[name].values, want)
                    assert _same(row[name].values, want)
                    assert _same(cube["x"].values, st["x"].values)
            else:
                assert np.isnan(cell["psi_re"].values).all()
            if status == "failed":  # its label is not read
                assert int(cell["pattern"]) == pattern_code("not_run") == int(row["pattern"])
                assert np.isnan(cell["confidence"].values)
                continue
            assert int(cell["pattern"]) == int(lab["pattern"]) == int(row["pattern"])
            assert _same(cell["confidence"].values, lab["confidence"].values)
            assert str(cell["stop_reason"].values) == st.attrs.get("stop_reason", "")
            assert str(cell["label_reason"].values) == lab.attrs.get("label_reason", "")
            assert (status != "ok") or lab.attrs["label_reason"] != ""
            features = [n for n in lab.data_vars if n not in ("pattern", "confidence", "converged")]
            n_features += len(features)
            for name in features:
                assert _same(cell[name].values, lab[name].values), name
                assert _same(row[name].values, lab[name].values), name
                assert cube[name].attrs["long_name"] == lab[name].attrs["long_name"]
    assert seen >= {"ok", "failed", "not_run"}  # every kind of point was checked
    assert n_features
    # the cell the irregular grid leaves out is not_run, NaN fields
    hole = cube.sel(omega=2.0, gamma=1.2).squeeze()
    assert int(hole["status"]) == STATUS_FLAGS["not_run"]
    assert np.isnan(hole["psi_re"].values).all()


@pytest.mark.parametrize("workers", [1, 3], ids=["one_process", "three_processes"])
def test_field_budgets_change_nothing_in_the_files(solved, tmp_path, monkeypatch, workers):
    """Nor does the number of processes that read the files (four files in three chunks,
    sharing one field's memory: each holds none and the fields are read again)."""
    _merged(solved, tmp_path / "a", monkeypatch)
    cfg, _ = _merged(solved, tmp_path / "b", monkeypatch, memory=ONE_FIELD, block=1,
                     workers=workers)  # fmt: skip
    for name in ("cube.nc", "points.nc"):
        a, b = (xr.open_dataset(tmp_path / d / study_dir(cfg) / name).load() for d in "ab")
        for ds in (a, b):
            ds.attrs.pop("history")
        xr.testing.assert_identical(a, b)
        assert list(a.variables) == list(b.variables)


def _relabel(label, table: dict[int, str], code: int) -> None:
    """Rewrite a label file's pattern as ``code`` of the flag table ``table``."""
    with netCDF4.Dataset(label, "a") as nc:
        var = nc["pattern"]
        var.setncattr("flag_values", np.array(list(table), np.int8))
        var.setncattr("flag_meanings", " ".join(table.values()))
        var[...] = np.int8(code)


def test_a_label_file_of_another_flag_table_is_decoded_by_its_own(solved, tmp_path,
                                                                   monkeypatch):  # fmt: skip
    """The merge copies a label file's code through where its flag table is the registry's; a
    file written with another table (its class and stripes traded codes) gives the same cube,
    and one whose class the registry does not know is refused, naming the file."""
    cfg, fresh = _merged(solved, tmp_path / "a", monkeypatch)
    fresh = fresh.load()
    runs = study_dir(cfg) / "runs"
    label = next(p for p in sorted(runs.glob("**/" + LABEL_FILE))
                 if int(xr.open_dataset(p)["pattern"]) != pattern_code("not_run"))  # fmt: skip
    with netCDF4.Dataset(label) as nc:
        code = int(nc["pattern"][...])
    table = dict(zip(PATTERN_FLAGS.values(), PATTERN_FLAGS, strict=True))
    name, other = table[code], "labyrinth" if table[code] == "stripes" else "stripes"
    table[code], table[pattern_code(other)] = other, name
    _relabel(label, table, pattern_code(other))
    base = study_dir(cfg)
    again = merge_study(cfg, base / "cube.nc", points_out=base / "points.nc").load()
    xr.testing.assert_identical(again["pattern"], fresh["pattern"])
    table[pattern_code(other)] = "spirals"
    _relabel(label, table, pattern_code(other))
    want = f"{label}: pattern code {pattern_code(other)} means 'spirals', not a registered class"
    with pytest.raises(RunFileError, match=re.escape(want)):
        merge_study(cfg, base / "cube.nc", points_out=base / "points.nc")


def test_a_bad_file_read_by_another_process_is_refused_naming_it(solved, tmp_path,
                                                                  monkeypatch):  # fmt: skip
    """The audit of the state files in several processes refuses the merge as one does: a
    label file of another flag table's unknown class in the last chunk names that file."""
    cfg, _ = _merged(solved, tmp_path, monkeypatch)
    runs = study_dir(cfg) / "runs"
    label = [p for p in sorted(runs.glob("**/" + LABEL_FILE))
             if int(xr.open_dataset(p)["pattern"]) != pattern_code("not_run")][-1]  # fmt: skip
    with netCDF4.Dataset(label) as nc:
        code = int(nc["pattern"][...])
    table = dict(zip(PATTERN_FLAGS.values(), PATTERN_FLAGS, strict=True))
    table[code] = "spirals"
    _relabel(label, table, code)
    monkeypatch.setattr(parallel, "MIN_PER_WORKER", 1)
    base = study_dir(cfg)
    with pytest.raises(RunFileError, match=re.escape(f"{label}: pattern code {code} means")):
        merge_study(cfg, base / "cube.nc", points_out=base / "points.nc", workers=3)


def test_only_the_memory_budget_of_fields_is_held(solved, tmp_path, monkeypatch):
    work, cfg = solved
    monkeypatch.setattr(point_reader, "FIELD_MEMORY_BYTES", ONE_FIELD)
    recs = point_reader.read_points(grid(cfg), work / study_dir(cfg) / "runs", fields=True,
                                    drift=False)  # fmt: skip
    held = [r["psi"] for r in recs if isinstance(r["psi"], np.ndarray)]
    assert len(held) == 1
    assert held[0].shape == (2, 16, 16)
    assert held[0].dtype == np.float32
    assert sum(r["psi"] is not None for r in recs) == 2  # the other: its state file


def test_returned_cube_is_the_written_one(solved, tmp_path, monkeypatch):
    cfg, ds = _merged(solved, tmp_path, monkeypatch, memory=0, block=1)
    assert ds["psi_re"].chunks is not None  # lazy: read from the state files when computed
    written = xr.open_dataset(study_dir(cfg) / "cube.nc").load()
    numeric = [n for n, v in written.variables.items() if v.dtype.kind in "fi"]
    assert {"psi_re", "psi_im", "status", "pattern", "x"} <= set(numeric)
    xr.testing.assert_identical(ds[numeric].load(), written[numeric])


@pytest.mark.parametrize(
    ("values", "encoding"),
    [
        (np.array([1.5, np.nan, -2.0]), {}),  # xarray's default: _FillValue NaN
        (np.array([1.5, np.nan, -2.0]), {"_FillValue": -999.0}),
        (
            np.array([1.5, np.nan, -2.0]),
            {"dtype": "int16", "scale_factor": 0.5, "_FillValue": -1},
        ),
        (np.array([1.0, np.nan, 3.0]), {"dtype": "int8", "_FillValue": -127}),
        (np.array([3, -1, 7], dtype=np.int8), {"_FillValue": None}),
        (np.array([0.25, 4.0, 1e30]), {"dtype": "float32", "missing_value": 1e30}),
        (np.array([1.0, 2.0, 3.0]), {"units": "seconds"}),  # xarray may decode a timedelta
    ],
)
def test_nc_read_decodes_as_xarray(tmp_path, values, encoding):
    ds = xr.Dataset({"v": ("n", values, {"long_name": "a value", "units": "1"})})
    if "units" in encoding:
        ds["v"].attrs["units"] = encoding.pop("units")
    path = tmp_path / "v.nc"
    with np.errstate(invalid="ignore"):  # NaN to an integer encoding
        ds.to_netcdf(path, engine="netcdf4", encoding={"v": encoding})
    with xr.open_dataset(path, engine="netcdf4") as want, netCDF4.Dataset(path) as nc:
        values, attrs = nc_read(nc["v"])
        assert values.dtype == want["v"].dtype
        assert _same(values, want["v"].values)
        assert attrs == want["v"].attrs
        assert _same(nc_read(nc["v"], (slice(1, 3),))[0], want["v"].values[1:3])


#: A shrinking disk of psi- (radius 12) above line 7, still shrinking at the cap t = 100
#: (tests/analysis/test_convergence.py), and the flat state at the same point, settled at once.
STOP_CONFIG = {
    "study": "merge_rates",
    "grid": {"omega": [1.0], "gamma": [2.1], "b": [4.0], "init": ["spot", "flat"], "seed": [1]},
    "mesh": {"L": 50.0, "N": 64},
    "initial": {"radius": 12.0, "noise": 0.0},
    "numerics": {"stepper": "split", "dt": 0.1, "t_end": 100.0, "steady_tol": None},
    "convergence": {"enabled": True, "label_every": 5.0},
}


def test_cube_holds_the_stops_coarsening_rates(tmp_path, monkeypatch):
    """The label stop's coarsening measures reach the cube as each state file has them: the
    largest projected change over its tolerance (label_change_ratio) and every rate; the
    shrinking disk is provisional with its area's rate and a ratio > 1 in the cube, the flat
    state ok with a ratio <= 1 (stationary: what the stationary rule requires, here the
    stop's rule)."""
    from pglsolver.analysis.convergence import LabelStability

    monkeypatch.setattr(LabelStability, "stationary", True)
    monkeypatch.chdir(tmp_path)
    cfg = load_config(STOP_CONFIG)
    pts = grid(cfg)
    runs = study_dir(cfg) / "runs"
    for path, point in zip(point_paths(pts), pts.to_dict("records"), strict=True):
        (runs / path).mkdir(parents=True)
        solve_point(run_params(cfg, point), runs / path / STATE_FILE)
        classify_point(runs / path / STATE_FILE, runs / path / LABEL_FILE)
    base = study_dir(cfg)
    cube = merge_study(cfg, base / "cube.nc", points_out=base / "points.nc").load()
    rates = [n for n in cube.data_vars if n.startswith(point_reader.RATE_PREFIX)]
    assert "label_rate_frac_minor" in rates
    assert cube[point_reader.CHANGE_RATIO].attrs["units"] == "1"
    status = {}
    for path, point in zip(point_paths(pts), pts.to_dict("records"), strict=True):
        cell = cube.sel(point).squeeze()
        with xr.open_dataset(runs / path / STATE_FILE) as st:
            for name in (point_reader.CHANGE_RATIO, *rates):
                assert _same(cell[name].values, np.float64(st.attrs[name])), name
            status[point["init"]] = st.attrs["status"]
            ratio = float(st.attrs[point_reader.CHANGE_RATIO])
            if point["init"] == "spot":
                assert ratio > 1
                assert float(st.attrs["label_rate_frac_minor"]) < 0
            else:
                assert ratio <= 1
    assert status == {"spot": "provisional", "flat": "ok"}
