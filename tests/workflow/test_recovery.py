"""Fault injection (issue 25): recovery from anything, not only a kill, ends in the cube a clean
run gives. Each test breaks a copy of a finished tiny study (N = 32, 6 points, batches of 2)
one way, recovers it with `pgl retry` (or plain Snakemake), and compares the cube with a clean
run's variable by variable (wall_time excepted)."""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import netCDF4
import numpy as np
import pytest
import xarray as xr

from pglsolver.io import LABEL_FILE, STATE_FILE

from .conftest import SNAKEFILE, file_ids, run_snakemake, snakemake_cmd, write_config

REC: dict = {
    "study": "rec",
    "grid": {"omega": [0.5, 1.0], "gamma": [1.6, 2.0, 2.5], "init": ["noise"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 32},
    "numerics": {"stepper": "etdrk4", "dt": 0.25, "t_end": 4.0, "steady_tol": None},
    "theory": {"omega_points": 11, "line7_points": 2},
    "plot": {"dpi": 40},
    "resources": {"batch_size": 2},
}
#: The installed `pgl` (not `python -m`, which would import a source tree in the cwd).
PGL = str(Path(sys.executable).with_name("pgl"))
#: The same study with a setting turned on that older state files do not record (issue 25:2).
REC_STEADY: dict = {**REC, "numerics": {**REC["numerics"], "steady_tol": 1e-3}}
#: What the recoveries are judged by (the figures are remade from these, and cost more jobs
#: than the tiny solves: the runs that compare cubes stop at them)
TARGETS = ("results/rec/cube.nc", "results/rec/points.nc")


def _study(work: Path) -> Path:
    return work / "results" / "rec"


def _states(work: Path) -> list[Path]:
    return sorted((_study(work) / "runs").glob(f"**/{STATE_FILE}"))


def assert_same_cube(a: Path, b: Path) -> None:
    """Two cubes hold the same variables with the same values (wall_time excepted)."""
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        assert set(x.variables) == set(y.variables)
        for name in x.variables:
            if name == "wall_time":
                continue
            u, v = x[name].values, y[name].values
            if u.dtype.kind in "fc":
                assert np.array_equal(u, v, equal_nan=True), name
            else:
                assert np.array_equal(u, v), name
        for key in ("study_config", "numerics_version", "N", "t_end", "steady_tol"):
            assert x.attrs.get(key) == y.attrs.get(key), key


def pgl_retry(
    work: Path, cfg: Path, *extra: str, targets: tuple[str, ...] = TARGETS
) -> subprocess.CompletedProcess:
    """`pgl retry CONFIG -- ARGS` (the documented form) in ``work``."""
    cmd = [PGL, "retry", str(cfg), "--cores", "2",
           "-s", str(SNAKEFILE), *extra, "--", "--scheduler", "greedy", *targets]  # fmt: skip
    return subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=600)  # fmt: skip


@pytest.fixture(scope="session")
def clean(tmp_path_factory) -> Path:
    """The study run once, uninterrupted: the reference."""
    work = tmp_path_factory.mktemp("rec_clean")
    run_snakemake(work, write_config(work / "rec.yaml", REC))
    return work


@pytest.fixture(scope="session")
def clean_steady(tmp_path_factory) -> Path:
    """The study with steady_tol run once, uninterrupted."""
    work = tmp_path_factory.mktemp("rec_steady")
    run_snakemake(work, write_config(work / "rec.yaml", REC_STEADY), *TARGETS)
    return work


@pytest.fixture
def broken(clean, tmp_path) -> Path:
    """A private copy of the clean study, to break."""
    dst = tmp_path / "w"
    subprocess.run(["cp", "-a", str(clean), str(dst)], check=True)  # hard links kept
    return dst


def content_ids(paths) -> dict[str, tuple[int, str]]:
    """(inode, sha256) of each file: unchanged means not solved again (Snakemake sets the
    mtime of every output of a job that ran, also of a kept solve it linked back)."""
    import hashlib

    return {str(p): (p.stat().st_ino, hashlib.sha256(p.read_bytes()).hexdigest())
            for p in paths}  # fmt: skip


def test_retry_after_a_changed_setting_solves_again(broken, clean_steady):
    """Issue 25:1-2: a setting older files lack (steady_tol) turned on, then `pgl retry`."""
    cfg = write_config(broken / "rec.yaml", REC_STEADY)
    before = file_ids(_states(broken))
    proc = pgl_retry(broken, cfg)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert "reused the finished solve" not in _logs(broken)
    after = file_ids(_states(broken))
    assert all(after[k] != before[k] for k in before)  # every point solved again
    for s in _states(broken):
        with netCDF4.Dataset(s) as nc:
            assert json.loads(nc.getncattr("spec_json"))["steady_tol"] == 1e-3
    assert_same_cube(_study(broken) / "cube.nc", _study(clean_steady) / "cube.nc")
    assert "Nothing to be done" in run_snakemake(broken, cfg, "-n", *TARGETS).stdout


def _logs(work: Path) -> str:
    return "".join(p.read_text() for p in (_study(work) / "logs").rglob("*.log"))


def _truncate(path: Path, keep: int = 300) -> None:
    data = path.read_bytes()
    os.unlink(path)  # a new file (the kept hard link stays whole, as a copy would)
    path.write_bytes(data[:keep])


def test_retry_quarantines_bad_and_swapped_files_and_solves_them_again(broken, clean):
    """Issue 25:3-4: truncated, empty, garbage, swapped, foreign-kind, NaN and old-version
    per-point files, a truncated cube and theory file; one `pgl retry`."""
    cfg = write_config(broken / "rec.yaml", REC)
    st = _states(broken)
    _truncate(st[0])
    a, b = st[1], st[2]  # two points' state files swapped
    tmp = a.with_name("swap")
    os.rename(a, tmp)
    os.rename(b, a)
    os.rename(tmp, b)
    os.unlink(st[3])
    shutil.copy(st[3].with_name(LABEL_FILE), st[3])  # a label as the state file
    nan = st[4]  # NaN fields (a new file: the kept link keeps the old one)
    with xr.open_dataset(nan) as ds:
        ds = ds.load()
    ds["psi_re"][:] = np.nan
    os.unlink(nan)
    ds.to_netcdf(nan)
    old = st[5]  # another numerics_version
    with xr.open_dataset(old) as ds:
        ds = ds.load()
    ds.attrs["numerics_version"] = "0"
    os.unlink(old)
    ds.to_netcdf(old)
    st[0].with_name(LABEL_FILE).write_bytes(b"garbage, not netCDF")
    _truncate(_study(broken) / "cube.nc", 500)
    theory = next((_study(broken) / "theory").glob("*.nc"))
    theory.write_bytes(b"")
    proc = pgl_retry(broken, cfg)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert "8 files quarantined" in proc.stdout, proc.stdout[-3000:]
    reasons = next((_study(broken) / "quarantine").glob("*/reasons.txt")).read_text()
    for why in ("not a readable netCDF", "the config gives", "is a label file", "NaN",
                "numerics_version 0", "cube.nc: not a readable", "b~4.0.nc: not a readable"):
        assert why in reasons, (why, reasons)
    assert (_study(broken) / "quarantine").glob(f"*/runs/**/{LABEL_FILE}")  # moved along
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")
    assert "Nothing to be done" in run_snakemake(broken, cfg, "-n", *TARGETS).stdout


def test_snakemake_alone_solves_swapped_points_again(broken, clean):
    """Issue 25:3-4: swapped state files are not merged under the wrong (omega, gamma), an
    empty label is not read: plain Snakemake sees they do not match and makes those points
    again (linking their kept solves back)."""
    cfg = write_config(broken / "rec.yaml", REC)
    st = _states(broken)
    a, b = st[0], st[3]
    tmp = a.with_name("swap")
    os.rename(a, tmp)
    os.rename(b, a)
    os.rename(tmp, b)
    st[1].with_name(LABEL_FILE).write_bytes(b"")  # and an empty label file
    proc = run_snakemake(broken, cfg, *TARGETS)
    assert "3 points of results/rec have a state or label file that does not" in proc.stdout
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")
    assert "Nothing to be done" in run_snakemake(broken, cfg, "-n", *TARGETS).stdout


def test_every_job_imports_the_planning_pglsolver(broken, clean):
    """Issue 25:5: a source tree of another numerics_version in the working directory (a
    checkout not reinstalled): shell and script jobs alike import the pglsolver that plans."""
    import pglsolver

    cfg = write_config(broken / "rec.yaml", REC)
    other = broken / "pglsolver"
    shutil.copytree(Path(pglsolver.__file__).parent, other,
                    ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
    init = other / "__init__.py"
    init.write_text(init.read_text().replace('NUMERICS_VERSION = "', 'NUMERICS_VERSION = "99'))
    for s in _states(broken)[:3]:  # three points to solve again, the cube to merge
        os.unlink(s)
        for kept in s.parent.glob(".solved.*"):
            os.unlink(kept)
    proc = pgl_retry(broken, cfg)
    assert proc.returncode == 0, proc.stdout[-3000:]
    for s in _states(broken):
        with netCDF4.Dataset(s) as nc:
            assert nc.getncattr("numerics_version") == pglsolver.NUMERICS_VERSION
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")


def test_a_job_under_another_pglsolver_fails_loudly(monkeypatch):
    import pglsolver
    from pglsolver.errors import PglError
    from pglsolver.study.jobs import PLAN_ENV, check_plan, plan_stamp

    check_plan({PLAN_ENV: plan_stamp()})
    check_plan({})  # a job run by hand
    _, version, _ = plan_stamp().split("|")
    with pytest.raises(PglError, match=r"numerics_version 99\) from /elsewhere"):
        check_plan({PLAN_ENV: f"/elsewhere|{version}|99"})
    check_plan({PLAN_ENV: f"*|{version}|{pglsolver.NUMERICS_VERSION}"})  # conda: any folder
    with pytest.raises(PglError, match="numerics_version 99"):
        check_plan({PLAN_ENV: f"*|{version}|99"})


def test_retry_refuses_while_another_snakemake_holds_the_study(broken, clean):
    """Issue 25:6: `pgl retry` beside a running Snakemake says who holds the study and
    changes nothing; the running study ends as a clean one."""
    cfg = write_config(broken / "rec.yaml", REC)
    for s in _states(broken):  # a study from scratch: solves, classify, merge, plots to run
        os.unlink(s)
        for kept in s.parent.glob(".solved.*"):
            os.unlink(kept)
    for name in ("cube.nc", "points.nc"):
        os.unlink(_study(broken) / name)
    claim = _study(broken) / ".running.json"
    with open(broken / "run.log", "w") as log:
        proc = subprocess.Popen(snakemake_cmd(broken, cfg, *TARGETS), stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)  # fmt: skip
    try:
        deadline = time.monotonic() + 120
        while not claim.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert claim.exists(), (broken / "run.log").read_text()[-3000:]
        retry = pgl_retry(broken, cfg)
        assert retry.returncode == 2, retry.stdout[-3000:]
        assert f"held by Snakemake pid {proc.pid}" in retry.stdout, retry.stdout[-3000:]
        assert "wait for that run to end" in retry.stdout
        assert proc.wait(timeout=300) == 0, (broken / "run.log").read_text()[-3000:]
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert not claim.exists()
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")


def test_a_killed_plot_leaves_the_old_figure_or_a_whole_new_one(broken, clean):
    """Issue 25:9: SIGKILL during `pgl plot --dpi 600` at random moments; then `pgl retry`."""
    from PIL import Image

    cfg = write_config(broken / "rec.yaml", REC)
    study = _study(broken)
    png = study / "phase_diagram.png"
    old = png.read_bytes()
    rng = random.Random(int(os.environ.get("PGL_FAULT_SEED", "25")))
    cmd = [sys.executable, "-m", "pglsolver.cli", "plot", str(study / "cube.nc"), "-d",
           str(study), "--dpi", "600"]  # fmt: skip
    for _ in range(4):
        p = subprocess.Popen(cmd, cwd=broken, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)  # fmt: skip
        time.sleep(rng.uniform(1.0, 5.0))
        p.send_signal(signal.SIGKILL)
        p.wait()
        data = png.read_bytes()
        if data != old:  # a complete new picture, never a truncated one
            with Image.open(png) as im:
                im.load()
            old = data
    proc = pgl_retry(broken, cfg)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert not [p for p in study.iterdir() if p.name.endswith(".tmp")]
    assert_same_cube(study / "cube.nc", _study(clean) / "cube.nc")


def test_reruns_exactly_as_the_docs_say(broken):
    """Issue 25:10: resources rerun no solve, cube settings remake the cube, a grid value
    inserted (batches of 2 shift) solves only its new points."""
    from .conftest import job_counts, stage_jobs

    old = content_ids(_states(broken))
    nofields = write_config(broken / "f.yaml", {**REC, "cube": {"fields": False}})
    proc = run_snakemake(broken, nofields, *TARGETS)
    assert stage_jobs(job_counts(proc.stdout), "solve") == 0
    assert job_counts(proc.stdout)["merge"] == 1
    with xr.open_dataset(_study(broken) / "cube.nc") as ds:
        assert "psi_re" not in ds
    more = {**REC, "grid": {**REC["grid"], "gamma": [1.6, 1.8, 2.0, 2.5]}}
    run_snakemake(broken, write_config(broken / "m.yaml", more), *TARGETS)
    now = content_ids(_states(broken))
    assert {k: now[k] for k in old} == old  # no old point solved again
    assert len(now) == len(old) + 2  # the two new points
    # another batch size and threads (batches of 2 regrouped into 3): the jobs run and link
    # their kept solves back, none is solved
    regrouped = {**more, "resources": {"batch_size": 3, "solve": {"threads": 2}}}
    proc = run_snakemake(broken, write_config(broken / "r.yaml", regrouped), *TARGETS)
    assert stage_jobs(job_counts(proc.stdout), "solve") > 0
    assert content_ids(_states(broken)) == now


def _label_of(state: Path) -> Path:
    return state.with_name(LABEL_FILE)


def _copy_label_over(src: Path, dst: Path) -> None:
    """Another point's label file copied over a point's own (a new file: no kept link)."""
    os.unlink(dst)
    shutil.copy(src, dst)


def test_a_label_copied_from_another_point_is_made_again_by_snakemake(broken, clean):
    """Issue 36:1: one point's label.nc copied over another's, nothing else broken; plain
    Snakemake sees the label does not belong to its point and classifies that point again."""
    cfg = write_config(broken / "rec.yaml", REC)
    st = _states(broken)
    _copy_label_over(_label_of(st[5]), _label_of(st[0]))
    proc = run_snakemake(broken, cfg, *TARGETS)
    assert "1 points of results/rec have a state or label file that does not" in proc.stdout
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")
    assert "Nothing to be done" in run_snakemake(broken, cfg, "-n", *TARGETS).stdout


def test_a_label_copied_from_another_point_is_quarantined_and_made_again(broken, clean):
    """Issue 36:1: `pgl merge` refuses the copied label; `pgl retry` quarantines it with the
    reason (the state it was made from) and the cube is a clean run's."""
    cfg = write_config(broken / "rec.yaml", REC)
    st = _states(broken)
    _copy_label_over(_label_of(st[5]), _label_of(st[0]))
    merge = subprocess.run([PGL, "merge", str(cfg)], cwd=broken, capture_output=True, text=True)
    assert merge.returncode == 2, merge.stdout + merge.stderr
    assert "label.nc: was classified from a state solved with" in merge.stderr, merge.stderr
    proc = pgl_retry(broken, cfg)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert "1 files quarantined" in proc.stdout, proc.stdout[-3000:]
    reasons = next((_study(broken) / "quarantine").glob("*/reasons.txt")).read_text()
    assert "label.nc: was classified from a state solved with" in reasons, reasons
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")
    assert "Nothing to be done" in run_snakemake(broken, cfg, "-n", *TARGETS).stdout


def test_a_bad_label_alone_is_made_again_by_one_retry(broken, clean):
    """Issue 36:2: a garbage label.nc on a point whose state file is right (nothing else
    broken): `pgl retry` quarantines it and classifies the point again."""
    cfg = write_config(broken / "rec.yaml", REC)
    st = _states(broken)
    kept = content_ids(st)
    _label_of(st[2]).write_bytes(b"garbage, not netCDF")
    proc = pgl_retry(broken, cfg)
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert "1 files quarantined" in proc.stdout, proc.stdout[-3000:]
    assert _label_of(st[2]).is_file(), proc.stdout[-3000:]
    assert content_ids(st) == kept  # no solve
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")
    again = pgl_retry(broken, cfg)
    assert "0 files quarantined" in again.stdout, again.stdout[-3000:]
    assert "Nothing to be done" in run_snakemake(broken, cfg, "-n", *TARGETS).stdout


def test_a_bad_theory_file_alone_is_made_again_by_one_retry(broken, clean):
    """Issue 36:2: an empty theory file (nothing else broken): `pgl retry` quarantines it and
    the figures' run makes it again, equal to a clean run's."""
    cfg = write_config(broken / "rec.yaml", REC)
    theory = next((_study(broken) / "theory").glob("*.nc"))
    theory.write_bytes(b"")
    proc = pgl_retry(broken, cfg, targets=())  # the whole study: the figures need the lines
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert "1 files quarantined" in proc.stdout, proc.stdout[-3000:]
    assert theory.is_file(), proc.stdout[-3000:]
    assert_same_cube(theory, _study(clean) / "theory" / theory.name)
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")


def _checkout(work: Path, numerics_version: str | None = None) -> None:
    """A checkout of this repository in ``work`` (Snakefile, workflow, config, pglsolver),
    its pglsolver of another ``numerics_version`` when given (a checkout not reinstalled)."""
    import pglsolver

    root = SNAKEFILE.parent
    shutil.copy(SNAKEFILE, work / "Snakefile")
    for name in ("workflow", "config"):
        shutil.copytree(root / name, work / name, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(Path(pglsolver.__file__).parent, work / "pglsolver",
                    ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
    if numerics_version is not None:
        init = work / "pglsolver" / "__init__.py"
        text = init.read_text()
        old = f'NUMERICS_VERSION = "{pglsolver.NUMERICS_VERSION}"'
        assert old in text
        init.write_text(text.replace(old, f'NUMERICS_VERSION = "{numerics_version}"'))


def _retry_here(work: Path, cfg: Path, *extra: str) -> subprocess.CompletedProcess:
    """`pgl retry CONFIG` in ``work`` with its ./Snakefile (the default)."""
    cmd = [PGL, "retry", str(cfg), "--cores", "2", *extra, "--", "--scheduler", "greedy",
           *TARGETS]  # fmt: skip
    return subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=600)  # fmt: skip


def test_retry_refuses_a_checkout_of_another_numerics_version(broken, clean):
    """Issue 36:5: the working directory is a checkout whose pglsolver has another
    numerics_version than the `pgl` that runs: `pgl retry` names both and changes nothing
    (it used to plan with the checkout and audit with the install: every point solved again
    at every retry)."""
    import pglsolver

    cfg = write_config(broken / "rec.yaml", REC)
    _checkout(broken, "99")
    before = content_ids(_states(broken))
    proc = _retry_here(broken, cfg)
    assert proc.returncode == 2, proc.stdout[-3000:]
    err = [line for line in proc.stdout.splitlines() if "error:" in line]
    assert len(err) == 1, proc.stdout[-3000:]
    assert "numerics_version 99" in err[0], err
    assert f"numerics_version {pglsolver.NUMERICS_VERSION}" in err[0], err
    assert content_ids(_states(broken)) == before
    assert not (_study(broken) / "quarantine").exists()


def test_retry_in_a_checkout_of_the_same_version_settles(broken, clean):
    """Issue 36:5: in a checkout of the same version `pgl retry` plans and audits with one
    pglsolver, says which, and a second retry finds nothing to do."""
    import pglsolver

    cfg = write_config(broken / "rec.yaml", REC)
    _checkout(broken)
    before = content_ids(_states(broken))
    for _ in range(2):
        proc = _retry_here(broken, cfg)
        assert proc.returncode == 0, proc.stdout[-3000:]
        assert f"with pglsolver {pglsolver.__version__} (numerics_version" in proc.stdout
        assert "0 files quarantined" in proc.stdout, proc.stdout[-3000:]
        assert content_ids(_states(broken)) == before
    assert_same_cube(_study(broken) / "cube.nc", _study(clean) / "cube.nc")
