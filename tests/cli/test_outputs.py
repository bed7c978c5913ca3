"""One rule for outputs: an existing result file is replaced only with --force, never the
command's own input (the refusals themselves: tests/cli/bad_inputs.py)."""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import netCDF4
import pytest

from pglsolver.cli import main
from pglsolver.io import file_kind

RUN = ["run", "--omega", "0.5", "--gamma", "2", "--b", "4", "--L", "20", "--N", "16", "--dt",
       "0.25", "--t-end", "0.5", "--init", "flat", "--seed", "1"]  # fmt: skip


def _sha(p: Path) -> str:
    return hashlib.sha256(p.read_bytes()).hexdigest()


def _copy_study(solved_study: Path, tmp_path: Path) -> Path:
    dst = tmp_path / "s"
    shutil.copytree(solved_study, dst)
    return dst


def test_force_replaces_a_label_and_a_run_file(solved_study, tmp_path, monkeypatch, capsys):
    """With --force, `pgl classify -o` replaces a study's label with the label of the run it
    classifies, and `pgl run -o` a run file with the new run (the parameters it records)."""
    work = _copy_study(solved_study, tmp_path)
    monkeypatch.chdir(work)
    states = sorted(Path("results/clitiny/runs").rglob("state.nc"))
    a, b = states[0], states[1]
    label = b.with_name("label.nc")
    assert main(["classify", str(a), "-o", str(label)]) == 2
    assert main(["classify", str(a), "-o", str(label), "--force"]) == 0
    with netCDF4.Dataset(label) as lab, netCDF4.Dataset(a) as st:
        assert lab.getncattr("spec_json") == st.getncattr("spec_json")  # a's label now
    out = tmp_path / "r.nc"
    assert main([*RUN, "-o", str(out)]) == 0
    first = _sha(out)
    assert main([*RUN[:4], "2.5", *RUN[5:], "-o", str(out)]) == 2
    assert _sha(out) == first  # refused: unchanged
    assert main([*RUN[:4], "2.5", *RUN[5:], "-o", str(out), "--force"]) == 0
    with netCDF4.Dataset(out) as nc:
        assert float(nc.getncattr("gamma")) == 2.5


def test_merge_rebuilds_its_own_cube_without_force(solved_study, tmp_path, monkeypatch):
    """`pgl merge CONFIG` writes the study's own cube and points file (what it is for); a
    non-result file at -o is replaced as before."""
    work = _copy_study(solved_study, tmp_path)
    monkeypatch.chdir(work)
    cube = Path("results/clitiny/cube.nc")
    before = cube.stat().st_ino
    assert main(["merge", "study.yaml"]) == 0
    assert cube.stat().st_ino != before  # written again (atomically: a new file)
    assert file_kind(cube) == "cube"
    plain = tmp_path / "plain.nc"
    plain.write_bytes(b"not a result file")
    assert main(["merge", "study.yaml", "-o", str(plain), "--points", "none"]) == 0
    assert file_kind(plain) == "cube"


def _error_lines(capsys) -> list[str]:
    return [line for line in capsys.readouterr().err.splitlines() if ": error: " in line]


def test_a_full_disk_names_the_output_not_a_hidden_temporary(tmp_path, monkeypatch, capsys):
    """Issue 36:11: a write that fails as a full disk does (HDF5 says "Permission denied" on
    its file) names the output and the free space, not the temporary; none is left behind."""
    import xarray as xr

    def full(self, path, *args, **kwargs):
        Path(path).write_bytes(b"\\x89HDF")  # a few bytes, then the disk is full
        raise PermissionError(13, "Permission denied", str(path))

    monkeypatch.setattr(xr.Dataset, "to_netcdf", full)
    for argv, out in (([*RUN, "-o", str(tmp_path / "r.nc")], tmp_path / "r.nc"),
                      (["theory", "--omega", "0:1:3", "--lines", "1", "-o",
                        str(tmp_path / "l.nc")], tmp_path / "l.nc")):  # fmt: skip
        capsys.readouterr()
        assert main(argv) == 2
        errors = _error_lines(capsys)
        assert len(errors) == 1, errors
        assert f"output={str(out)!r}: could not be written (Permission denied; " in errors[0]
        assert "MB free on its disk" in errors[0]
        assert ".tmp" not in errors[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == []  # no temporary, no partial file


def test_pgl_run_refuses_a_disk_without_room_before_solving(tmp_path, monkeypatch, capsys):
    """Issue 36:11: a disk without room for the run file's fields is refused before the solve
    (it used to fail after the whole run)."""
    import collections
    import shutil as sh

    import pglsolver.cli.run as cli_run

    usage = collections.namedtuple("usage", "total used free")
    monkeypatch.setattr(sh, "disk_usage", lambda p: usage(10**6, 10**6 - 1000, 1000))
    monkeypatch.setattr(cli_run, "run", lambda *a, **k: pytest.fail("solved"))
    assert main([*RUN, "-o", str(tmp_path / "r.nc")]) == 2
    errors = _error_lines(capsys)
    assert len(errors) == 1
    assert "needs at least 0.0041 MB and its disk has 0.001 MB free" in errors[0]


def test_retry_dry_run_writes_nothing_even_on_a_read_only_study(
    solved_study, tmp_path, monkeypatch, capsys
):
    """Issue 36:13: `pgl retry -n` says what it would do and writes nothing (no audit cache),
    also where the study cannot be written; without -n such a study is refused."""
    import os

    from tests.cli.conftest import snapshot

    work = _copy_study(solved_study, tmp_path)
    monkeypatch.chdir(work)
    for f in Path("results").rglob(".audit_cache.json"):
        f.unlink()
    before = snapshot(work)
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, mode, **k: False if mode & os.W_OK
                        else real(p, mode, **k))  # fmt: skip
    assert main(["retry", "study.yaml", "-n"]) == 0
    out = capsys.readouterr().out
    assert "2 finished points kept" in out
    assert snapshot(work) == before
    assert main(["retry", "study.yaml"]) == 2
    assert "is not writable" in capsys.readouterr().err


def test_a_solved_point_without_a_label_is_not_run_with_its_reason(
    solved_study, tmp_path, monkeypatch
):
    """Issue 36:2: `pgl merge` of a study whose point lost its label.nc (a killed classify, a
    quarantined file) marks it not_run with the reason, not pattern not_run beside status ok
    with no word; the other point is as before."""
    import xarray as xr

    work = _copy_study(solved_study, tmp_path)
    monkeypatch.chdir(work)
    states = sorted(Path("results/clitiny/runs").rglob("state.nc"))
    states[0].with_name("label.nc").unlink()
    assert main(["merge", "study.yaml"]) == 0
    with xr.open_dataset("results/clitiny/points.nc") as pts:
        reasons = [str(r) for r in pts["failure_reason"].values]
        patterns = [int(p) for p in pts["pattern"].values]
    assert reasons[0].startswith("no label.nc: not classified yet")
    assert "`pgl retry` classifies it" in reasons[0]
    assert patterns[0] == -1  # not_run
    assert reasons[1] == ""
    assert patterns[1] != -1


def test_refine_replaces_a_fragment_only_with_force(solved_study, tmp_path, capsys):
    """An existing fragment (a refinement round's points) is refused as -o (bad_inputs.py),
    and replaced with --force."""
    cube = solved_study / "results" / "clitiny" / "cube.nc"
    out = tmp_path / "round1.yaml"
    out.write_text("points: []\n# a round's points\n")
    assert main(["refine", str(cube), "-o", str(out)]) == 2
    assert out.read_text().endswith("# a round's points\n")
    assert main(["refine", str(cube), "-o", str(out), "--force"]) == 0
    assert out.read_text().startswith("# pgl refine:")
