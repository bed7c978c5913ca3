"""One rule for outputs: an existing result file is replaced only with --force, never the
command's own input (the refusals themselves: tests/cli/bad_inputs.py)."""

from __future__ import annotations

import hashlib
import shutil
from pathlib import Path

import netCDF4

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
