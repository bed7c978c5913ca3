"""Drift figures: v against q and Φ with the theory q α sin(Φ − Φ0), fits of CSV data (eq2_1)."""

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.drift import DriftDataError, Measurement, theory_drift
from pglsolver.figures import drift_figure
from pglsolver.figures.drift import format_pm, plot_csv_fit, plot_velocity, velocity_table
from pglsolver.theory import experiment as ex

OMEGA, GAMMA, B = 1.0, 2.5, 4.0
PHIS = tuple(k * math.pi / 3 for k in range(-2, 4))


@pytest.fixture(scope="module")
def measurements():
    """The theory's velocities: q = 0.01 at six phases, q = 0.005, 0.02 at Φ = 0."""
    points = [(0.01, p) for p in PHIS] + [(0.005, 0.0), (0.02, 0.0)]
    d = theory_drift(OMEGA, GAMMA, B)
    return [
        Measurement(float(d.velocity(q, p)), 1e-5, OMEGA, GAMMA, B, q, p, 0.0, 10)
        for q, p in points
    ]


def test_plot_velocity_draws_theory_and_data(measurements, tmp_path):
    """Main panel: theory line v = q alpha sin(-Phi0) at Phi = 0 and the 3 q points; inset: Phi."""
    out = tmp_path / "v.png"
    fig = plot_velocity(measurements, path=out)
    assert out.stat().st_size > 10_000
    ax = fig.axes[0]
    d = theory_drift(OMEGA, GAMMA, B)
    q, v = ax.lines[0].get_xdata(), ax.lines[0].get_ydata()
    np.testing.assert_allclose(v, q * d.alpha * np.sin(-d.Phi0), rtol=1e-12)
    assert sorted(ax.lines[1].get_xdata()) == [0.005, 0.01, 0.02]  # errorbar data line
    assert len(ax.child_axes[0].lines[1].get_xdata()) == 6  # the Phi scan at q = 0.01


def test_plot_velocity_writes_its_picture_atomically(measurements, tmp_path, monkeypatch):
    """A save that fails half-way (a kill, a full disk) leaves the previous picture and no
    temporary beside it; a save that succeeds replaces it."""
    import matplotlib.figure

    out = tmp_path / "v.png"
    out.write_bytes(b"previous picture")
    real = matplotlib.figure.Figure.savefig

    def half_way(self, fname, *args, **kwargs):
        Path(fname).write_bytes(b"\x89PNG half")
        raise OSError("disk full")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", half_way)
    with pytest.raises(OSError, match="disk full"):
        plot_velocity(measurements, path=out)
    assert out.read_bytes() == b"previous picture"
    assert [f.name for f in tmp_path.iterdir()] == ["v.png"]
    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", real)
    plot_velocity(measurements, path=out)
    assert out.read_bytes()[:4] == b"\x89PNG"


def test_velocity_table_from_dataset_with_q_phi_dims(measurements):
    df, _ = velocity_table(measurements)
    ds = df.set_index(["q", "Phi"]).to_xarray()
    ds.attrs.update(omega=OMEGA, gamma=GAMMA, b=B)
    back, params = velocity_table(ds)
    assert params == (OMEGA, GAMMA, B)
    assert len(back) == len(measurements)  # the unmeasured (q, Phi) cells (NaN) are dropped
    assert len(plot_velocity(ds).axes[0].child_axes) == 1
    with pytest.raises(DriftDataError, match="dims"):
        velocity_table(xr.Dataset({"v": ("q", [1.0])}, attrs=ds.attrs))
    with pytest.raises(DriftDataError, match="mixed"):
        velocity_table([*measurements, Measurement(0.0, 0.0, 2.0, GAMMA, B, 0.01, 0.0, 0.0, 1)])


def test_drift_figure_picks_the_best_covered_point(measurements, tmp_path):
    """A drift cube with two b values, one without velocities: the figure shows the other."""
    df, _ = velocity_table(measurements)
    v = df.set_index(["q", "Phi"]).to_xarray()
    shape = (1, 1, 2, *v["v"].shape)
    vals = np.full(shape, np.nan)
    vals[0, 0, 1] = v["v"].values
    dims = ("omega", "gamma", "b", "q", "Phi")
    coords = {"omega": [OMEGA], "gamma": [GAMMA], "b": [2.0, B], "q": v.q, "Phi": v.Phi}
    ds = xr.Dataset({"v": (dims, vals), "v_stderr": (dims, np.zeros(shape))}, coords=coords)
    fig = drift_figure(ds, tmp_path / "drift.png")
    assert (tmp_path / "drift.png").stat().st_size > 10_000
    assert "$b$=4" in fig.axes[0].get_title()
    with pytest.raises(ValueError, match="no variable v"):
        drift_figure(ds.drop_vars("v"), tmp_path / "x.png")
    with pytest.raises(ValueError, match="no point"):
        drift_figure(ds.isel(b=[0]), tmp_path / "x.png")


def test_fit_csv_relaxation_recovers_tau(tmp_path, rng):
    t = np.linspace(0, 3, 25)
    mu = ex.relaxation(t, 0.8, 0.7, 0.1) + 0.01 * rng.standard_normal(t.size)
    csv = tmp_path / "relax.csv"
    csv.write_text(
        "# lab run 7\nt,mu\n" + "".join(f"{a},{b}\n" for a, b in zip(t, mu, strict=True))
    )
    fig, res = plot_csv_fit(csv, "relaxation", path=tmp_path / "r.png")
    assert abs(res["tau"] - 0.7) < 3 * res.stderr["tau"] + 0.01
    legend = " ".join(t.get_text() for t in fig.axes[0].get_legend().get_texts())
    assert f"τ = {format_pm(res['tau'], res.stderr['tau'])}" in legend
    assert (tmp_path / "r.png").exists()


def test_format_pm():
    assert format_pm(0.70536, 0.0137) == "0.705 ± 0.014"
    assert format_pm(12.0, 0.0) == "12"
