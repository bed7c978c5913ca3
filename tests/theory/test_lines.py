"""phase_lines Dataset, its atomic write and the ``pgl theory`` CLI."""

import argparse

import numpy as np
import pytest
import xarray as xr

from pglsolver.cf import CONVENTIONS
from pglsolver.cli import theory as cli_theory
from pglsolver.theory import TheoryError
from pglsolver.theory.linear import line1, line3
from pglsolver.theory.lines import parse_range, phase_lines, write_phase_lines


def _main(argv):
    parser = argparse.ArgumentParser()
    cli_theory.add_parser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


def test_phase_lines_dataset_and_roundtrip(tmp_path):
    om = np.array([0.1, 1.0])
    ds = phase_lines(om, 4.0)
    assert ds.gamma.dims == ("line", "omega")
    assert list(ds.line.values) == [1, 2, 3, 4, 5, 6, 7]
    assert ds.attrs["Conventions"] == CONVENTIONS
    assert ds.gamma.attrs["units"] == "1"
    assert "sigma=0" in str(ds.line_description.sel(line=7).values)
    np.testing.assert_allclose(ds.gamma.sel(line=1).values, line1(om, 4.0))
    # lines 3-7 do not exist at b omega < 1; all exist at omega = 1, in Fig. phase order
    assert np.all(np.isnan(ds.gamma.sel(omega=0.1, line=[3, 4, 5, 6, 7])))
    g = ds.gamma.sel(omega=1.0)
    assert g.sel(line=2) < g.sel(line=5) < g.sel(line=4) < g.sel(line=3) < g.sel(line=6)
    assert g.sel(line=3) < g.sel(line=7)
    path = write_phase_lines(ds, tmp_path / "lines.nc")
    back = xr.load_dataset(path)
    xr.testing.assert_allclose(back.gamma, ds.gamma)
    assert list(tmp_path.iterdir()) == [path]  # no temp file left behind


def test_atomic_write_keeps_old_file_on_failure(tmp_path, monkeypatch):
    ds = phase_lines(np.array([1.0]), 4.0, lines=(1, 2, 3))
    path = write_phase_lines(ds, tmp_path / "lines.nc")
    before = path.read_bytes()

    def boom(*a, **k):
        raise RuntimeError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", boom)
    with pytest.raises(RuntimeError):
        write_phase_lines(phase_lines(np.array([2.0]), 4.0, lines=(1,)), path)
    assert path.read_bytes() == before
    assert list(tmp_path.iterdir()) == [path]


def test_cli_writes_lines(tmp_path):
    out = tmp_path / "l.nc"
    assert (
        _main(["theory", "--b", "4", "--omega", "0.5:2:4", "--lines", "1,3", "-o", str(out)]) == 0
    )
    ds = xr.load_dataset(out)
    np.testing.assert_allclose(ds.omega, [0.5, 1.0, 1.5, 2.0])
    np.testing.assert_allclose(ds.gamma.sel(line=3), line3(ds.omega.values, 4.0))


def test_cli_interface_prints_sigma(capsys, tmp_path):
    png = tmp_path / "p.png"
    assert _main(["theory", "interface", "--omega", "1.3", "--gamma", "2", "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    sigma = float(out.split("sigma=")[1].split()[0])
    assert sigma < 0  # Fig. int_spec: omega = 1.3 is unstable
    assert png.stat().st_size > 1000


def test_bad_ranges():
    with pytest.raises(TheoryError, match="omega='0:3'"):
        parse_range("0:3")
    with pytest.raises(TheoryError, match="omega"):
        parse_range("0:nan:3")
    with pytest.raises(TheoryError, match="line 9"):
        phase_lines(np.array([1.0]), 4.0, lines=(1, 9))
