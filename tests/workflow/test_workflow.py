"""The workflow on a tiny grid: cube, labels, failures, no-op reruns, new points, figures."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

import pglsolver
from pglsolver.analysis.classify import classify_file
from pglsolver.analysis.patterns import PATTERN_FLAGS, pattern_name
from pglsolver.cube.query import query
from pglsolver.errors import QueryError
from pglsolver.io import LABEL_FILE, STATE_FILE, STATUS_FLAGS
from pglsolver.study.config import grid, load_config
from pglsolver.study.points import AXES, point_path

from .conftest import (
    FAILING_POINT,
    TINY,
    file_hashes,
    file_ids,
    job_counts,
    run_snakemake,
    stage_jobs,
    write_config,
)


def _runs(work):
    return work / "results" / "tiny" / "runs"


def _cube(work):
    return work / "results" / "tiny" / "cube.nc"


def test_cube_dims_coords_variables_attributes(tiny_study):
    with pglsolver.open_cube(_cube(tiny_study)) as ds:
        assert tuple(ds["pattern"].dims) == AXES
        assert ds["omega"].values.tolist() == [0.5, 1.0]
        assert ds["gamma"].values.tolist() == [1.2, 2.5]
        assert ds["init"].values.tolist() == ["flat"]
        assert ds.sizes["x"] == ds.sizes["y"] == 16
        for name in ("pattern", "confidence", "status", "failure_reason", "t_reached",
                     "wall_time", "psi_re", "psi_im"):  # fmt: skip
            assert name in ds, name
        assert any(n.startswith("feature_") for n in ds.data_vars)
        assert ds["pattern"].dtype == np.int8
        assert ds["pattern"].chunks is not None  # dask-backed
        assert ds["psi_re"].data.chunksize[-2:] == (16, 16)
        assert ds["pattern"].attrs["flag_meanings"].split() == list(PATTERN_FLAGS)
        assert "_FillValue" not in ds["pattern"].encoding or ds["pattern"].encoding[
            "_FillValue"] is None  # fmt: skip
        assert ds["status"].attrs["flag_meanings"].split() == list(STATUS_FLAGS)
        assert ds.attrs["Conventions"].startswith("CF-")
        assert ds.attrs["numerics_version"] == pglsolver.NUMERICS_VERSION
        assert ds.attrs["study"] == "tiny"
    raw = xr.open_dataset(_cube(tiny_study), decode_cf=False, mask_and_scale=False)
    assert "_FillValue" not in raw["pattern"].attrs
    assert raw["pattern"].encoding.get("zlib")
    raw.close()


def test_labels_agree_with_the_classifier(tiny_study, tmp_path):
    with pglsolver.open_cube(_cube(tiny_study)) as ds:
        ds = ds.load()
    checked = 0
    for row in grid(load_config(TINY)).to_dict("records"):
        if row["omega"] == FAILING_POINT["omega"] and row["gamma"] == FAILING_POINT["gamma"]:
            continue
        state = _runs(tiny_study) / point_path(row) / STATE_FILE
        label = classify_file(state, out=tmp_path / LABEL_FILE)
        cell = ds.sel({k: row[k] for k in AXES})
        assert pattern_name(int(cell["pattern"])) == label.pattern
        assert float(cell["confidence"]) == pytest.approx(label.confidence)
        assert int(cell["status"]) == STATUS_FLAGS["ok"]
        checked += 1
    assert checked == 3


def test_point_without_start_is_marked_and_others_are_kept(tiny_study):
    with pglsolver.open_cube(_cube(tiny_study)) as ds:
        bad = ds.sel(FAILING_POINT).squeeze()
        assert int(bad["status"]) == STATUS_FLAGS["not_applicable"]
        assert int(bad["pattern"]) == PATTERN_FLAGS["not_run"]
        assert "no flat states" in str(bad["failure_reason"].values)
        assert np.isnan(bad["psi_re"].values).all()
        status = ds["status"].values.ravel()
    assert (status == STATUS_FLAGS["ok"]).sum() == 3
    # the failure record stands in for state.nc, so Snakemake saw the output
    rec = next(_runs(tiny_study).glob(f"omega~1.0/gamma~1.2/**/{STATE_FILE}"))
    with xr.open_dataset(rec) as r:
        assert r.attrs["status"] == "not_applicable"
        assert r.attrs["failure_type"] == "InapplicableStart"


def test_cube_passes_cf_checker(tiny_study, tmp_path):
    from compliance_checker.runner import CheckSuite, ComplianceChecker

    from pglsolver.cf import CONVENTIONS

    version = "cf:" + CONVENTIONS.removeprefix("CF-")  # the one the cube declares

    CheckSuite.load_all_available_checkers()
    report = tmp_path / "cf.txt"
    ok, errors = ComplianceChecker.run_checker(
        str(_cube(tiny_study)), [version], 0, "normal", output_filename=str(report),
        output_format="text",
    )  # fmt: skip
    assert ok, report.read_text()
    assert not errors


def test_rerun_is_a_noop(tiny_study):
    proc = run_snakemake(tiny_study, tiny_study / "tiny.yaml", "-n")
    assert "Nothing to be done" in proc.stdout, proc.stdout[-2000:]
    assert job_counts(proc.stdout) == {}


def test_added_grid_value_runs_only_new_points(tiny_copy):
    old = file_ids(_runs(tiny_copy).glob(f"**/{STATE_FILE}"))
    old_labels = file_ids(_runs(tiny_copy).glob(f"**/{LABEL_FILE}"))
    assert len(old) == len(old_labels) == 4
    cfg = {**TINY, "grid": {**TINY["grid"], "gamma": [1.2, 2.5, 3.0]}}
    proc = run_snakemake(tiny_copy, write_config(tiny_copy / "more.yaml", cfg))
    counts = job_counts(proc.stdout)
    assert stage_jobs(counts, "solve") == 2  # each solves and labels one new point
    assert "theory" not in counts
    now = file_ids(_runs(tiny_copy).glob(f"**/{STATE_FILE}"))
    labels = file_ids(_runs(tiny_copy).glob(f"**/{LABEL_FILE}"))
    assert len(now) == len(labels) == 6
    assert all(now[p] == old[p] for p in old)  # old points not recomputed
    assert all(labels[p] == old_labels[p] for p in old_labels)  # nor classified again
    with pglsolver.open_cube(_cube(tiny_copy)) as ds:
        assert ds["gamma"].values.tolist() == [1.2, 2.5, 3.0]


def test_figures_target_redraws_without_solving(tiny_copy):
    study = tiny_copy / "results" / "tiny"
    figures = [study / "phase_diagram.png", study / "phase_diagram.svg", study / "gallery.png",
               study / "explorer.html"]  # fmt: skip
    for f in figures:
        assert f.stat().st_size > 1000
        f.unlink()
    states = file_ids(_runs(tiny_copy).glob(f"**/{STATE_FILE}"))
    cube = file_ids([study / "cube.nc"])
    proc = run_snakemake(tiny_copy, tiny_copy / "tiny.yaml", "figures")
    # one job per figure, each from the cube alone
    assert job_counts(proc.stdout) == {"phase_diagram": 1, "gallery": 1, "explorer": 1,
                                       "figures": 1}
    assert all(f.stat().st_size > 1000 for f in figures)
    assert file_ids(_runs(tiny_copy).glob(f"**/{STATE_FILE}")) == states
    assert file_ids([study / "cube.nc"]) == cube
    assert figures[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in figures[1].read_bytes()[:2000]
    page = figures[3].read_text(encoding="utf-8")  # the explorer, every point on it
    with pglsolver.open_cube(study / "cube.nc") as ds:
        assert page.count('"pattern":') == ds["pattern"].size


def test_bad_config_is_refused_before_any_job(tiny_copy):
    results = tiny_copy / "results"
    before = file_ids(p for p in results.rglob("*") if p.is_file())
    cfg = {**TINY, "mesh": {"L": 20.0, "N": 17}}
    proc = run_snakemake(tiny_copy, write_config(tiny_copy / "bad.yaml", cfg), check=False)
    assert proc.returncode != 0
    assert "mesh.N=17" in proc.stdout
    assert job_counts(proc.stdout) == {}
    assert file_ids(p for p in results.rglob("*") if p.is_file()) == before


def test_queries(tiny_study):
    with pglsolver.open_cube(_cube(tiny_study)) as ds:
        one = query(ds, {"omega": 0.5, "gamma": 2.5})
        assert len(one) == 1
        assert (one["omega"].iloc[0], one["gamma"].iloc[0]) == (0.5, 2.5)
        near = query(ds, {"omega": 0.6, "gamma": 2.4}, nearest=True)
        assert (near["omega"].iloc[0], near["gamma"].iloc[0]) == (0.5, 2.5)
        with pytest.raises(QueryError, match="not a grid value"):
            query(ds, {"omega": 0.6})
        with pytest.raises(QueryError, match=r"outside the cube's range \[0.5, 1\]"):
            query(ds, {"omega": 3.0}, nearest=True)
        inapplicable = query(ds, status="not_applicable")
        assert inapplicable[["omega", "gamma"]].values.tolist() == [[1.0, 1.2]]
        assert len(query(ds, status="failed")) == 0
        some = one["pattern"].iloc[0]
        by_class = query(ds, pattern=some)
        assert (by_class["pattern"] == some).all()
        assert len(by_class) >= 1


def test_query_cli(tiny_study):
    cube = str(_cube(tiny_study))
    pgl = [sys.executable, "-m", "pglsolver.cli"]
    out = subprocess.run([*pgl, "query", cube, "--omega", "0.5", "--gamma", "1.2", "--format",
                          "json"], capture_output=True, text=True, check=True)  # fmt: skip
    rows = json.loads(out.stdout)
    assert [(r["omega"], r["gamma"]) for r in rows] == [(0.5, 1.2)]
    csv = subprocess.run([*pgl, "query", cube, "--status", "not_applicable", "--format",
                          "csv"],
                         capture_output=True, text=True, check=True)  # fmt: skip
    assert csv.stdout.splitlines()[0].startswith("omega,gamma,b,q,Phi,init,seed,pattern")
    assert len(csv.stdout.splitlines()) == 2
    bad = subprocess.run([*pgl, "query", cube, "--omega", "9"], capture_output=True, text=True)
    assert bad.returncode == 2
    assert "omega=9.0: outside the cube's range" in bad.stderr


def test_classifier_change_reruns_no_solve(tiny_copy):
    """Other classifier settings rerun the points' jobs, which link every kept solve back (the
    same bytes: not solved again) and only classify again."""
    states = file_hashes(_runs(tiny_copy).glob(f"**/{STATE_FILE}"))
    labels = file_hashes(_runs(tiny_copy).glob(f"**/{LABEL_FILE}"))
    cfg = {**TINY, "classifier": {"min_periods": 2.0}}
    proc = run_snakemake(tiny_copy, write_config(tiny_copy / "cls.yaml", cfg))
    counts = job_counts(proc.stdout)
    assert stage_jobs(counts, "solve") == 4
    assert counts.get("merge") == 1
    assert file_hashes(_runs(tiny_copy).glob(f"**/{STATE_FILE}")) == states
    logs = "".join(p.read_text() for p in (tiny_copy / "results" / "tiny" / "logs").rglob("*.log"))
    assert logs.count("reused the finished solve") == len(states)
    assert "batch: solving" not in logs
    relabelled = file_hashes(_runs(tiny_copy).glob(f"**/{LABEL_FILE}"))
    assert relabelled.keys() == labels.keys()
    assert all(relabelled[p] != labels[p] for p in labels)  # decided with the new settings
    decided = 0
    for p in relabelled:  # (a point without a solve has a not_run label, decided by no rule)
        with xr.open_dataset(p) as lab:
            if "classifier_settings" in lab.attrs:
                assert json.loads(lab.attrs["classifier_settings"])["min_periods"] == 2.0
                decided += 1
    assert decided >= 2
