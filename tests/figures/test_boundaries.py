"""The boundary table finds class boundaries placed at known γ (the theory lines themselves)."""

import argparse
import itertools

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.cli import plot as cli_plot
from pglsolver.cube.boundaries import boundary_table, lines_at, write_boundaries
from pglsolver.io import STATUS_FLAGS
from pglsolver.theory.lines import phase_lines, write_phase_lines

OMEGA = np.array([1.5, 2.0, 2.5])
GAMMA = np.round(np.arange(1.0, 3.6, 0.02), 10)
B = 4.0
#: class between consecutive lines: below line 1 none, 1–3 stripes, 3–6 labyrinth, above 6 flat
LINES = (1, 3, 6)
CLASSES = ("none", "stripes", "labyrinth", "flat")


@pytest.fixture(scope="module")
def theory():
    return {B: phase_lines(np.linspace(1.0, 3.0, 201), B, lines=LINES)}


def line_gamma(k: int, om: float) -> float:
    """γ_k(ω) straight from pglsolver.theory (independent of the table's interpolation)."""
    return float(phase_lines(np.array([om]), B, lines=(k,))["gamma"].values[0, 0])


def synthetic(sweep: bool = False) -> xr.Dataset:
    """Classes switching exactly at lines 1, 3, 6 on every ω line; one failed point."""
    pat = np.empty((OMEGA.size, GAMMA.size), np.int8)
    for i, om in enumerate(OMEGA):
        n_below = sum(GAMMA[None, :] > np.array([[line_gamma(k, om)] for k in LINES]))
        pat[i] = [PATTERN_FLAGS[CLASSES[n]] for n in n_below]
    status = np.full(pat.shape, STATUS_FLAGS["ok"], np.int8)
    status[0, 5] = STATUS_FLAGS["failed"]  # inside the "none" band: no boundary across it
    coords = {"omega": OMEGA, "gamma": GAMMA, "b": [B], "q": [0.0], "Phi": [0.0],
              "init": ["noise"], "seed": [1]}  # fmt: skip
    shape = (OMEGA.size, GAMMA.size, 1, 1, 1, 1, 1)
    ds = xr.Dataset(
        {"pattern": (tuple(coords), pat.reshape(shape)),
         "status": (tuple(coords), status.reshape(shape))},
        coords=coords,
    )  # fmt: skip
    if sweep:  # the down branch: stripes persist up to line 6 (no labyrinth)
        down = ds.copy(deep=True)
        down["pattern"] = down["pattern"].where(
            down["pattern"] != PATTERN_FLAGS["labyrinth"], PATTERN_FLAGS["stripes"]
        )
        ds = xr.concat([ds, down], dim=pd.Index(["up", "down"], name="sweep"))
    return ds.assign_attrs(study="synthetic")


def test_each_boundary_is_found_at_its_line(theory):
    df = boundary_table(synthetic(), theory)
    assert len(df) == len(OMEGA) * len(LINES)
    for om, rows in df.groupby("omega"):
        rows = rows.sort_values("gamma_lo")
        assert list(zip(rows["class_lo"], rows["class_hi"], strict=True)) == list(
            itertools.pairwise(CLASSES)
        )
        assert rows["line"].tolist() == list(LINES)
        for r, k in zip(rows.to_dict("records"), LINES, strict=True):
            g = line_gamma(k, om)
            assert r["gamma_lo"] < g <= r["gamma_hi"]  # the last point below, the first above
            assert r["gamma_hi"] - r["gamma_lo"] == pytest.approx(0.02)
            assert r["gamma_line"] == pytest.approx(g, abs=1e-4)
            assert abs(r["distance"]) <= 0.01 + 1e-4
            assert r["inside"]


def test_hysteresis_branches_have_their_own_boundaries(theory):
    df = boundary_table(synthetic(sweep=True), theory)
    assert set(df["sweep"]) == {"up", "down"}
    assert len(df[df["sweep"] == "up"]) == 3 * len(OMEGA)
    down = df[df["sweep"] == "down"]
    assert len(down) == 2 * len(OMEGA)
    assert set(zip(down["class_lo"], down["class_hi"], strict=True)) == {
        ("none", "stripes"), ("stripes", "flat")}  # fmt: skip


def test_lines_at_interpolates_and_is_nan_outside(theory):
    got = lines_at(theory[B], 1.7)
    assert got[3] == pytest.approx(line_gamma(3, 1.7), abs=1e-4)
    assert np.isnan(lines_at(theory[B], 3.5)[1])


def test_files_written_and_printed_by_pgl_plot(tmp_path, theory, capsys):
    ds = synthetic()
    df = write_boundaries(ds, tmp_path / "b.csv", tmp_path / "b.md", theory=theory)
    back = pd.read_csv(tmp_path / "b.csv")
    np.testing.assert_allclose(back["gamma_line"], df["gamma_line"])
    md = (tmp_path / "b.md").read_text()
    assert md.count("\n| 4 |") == len(df)
    # pgl plot: the same table next to the figures, and on stdout
    ds.to_netcdf(tmp_path / "cube.nc")
    tfile = write_phase_lines(theory[B].assign_attrs(b=B), tmp_path / "b~4.0.nc")
    ap = argparse.ArgumentParser()
    cli_plot.add_parser(ap.add_subparsers())
    args = ap.parse_args(["plot", str(tmp_path / "cube.nc"), "--theory", str(tfile),
                          "-d", str(tmp_path / "out"), "--dpi", "40"])  # fmt: skip
    assert cli_plot.run(args) == 0
    printed = capsys.readouterr().out
    table = pd.read_csv(tmp_path / "out" / "boundaries.csv")
    assert len(table) == len(df)
    assert table["line"].tolist() == df["line"].tolist()
    assert "| labyrinth | flat | 6 |" in printed
    assert (tmp_path / "out" / "boundaries.md").read_text() == md
