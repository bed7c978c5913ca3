"""The phase diagram and gallery of a density-model cube over (K, epsilon): the density theory's
lines (K = 1, K = 9/5, onset epsilon = 0) and never lines 1-7 of eq1; the boundary table empty."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.cube.boundaries import boundary_table, markdown_table
from pglsolver.cube.shape import panels, plane_axes
from pglsolver.figures import gallery, phase_diagram
from pglsolver.io import STATUS_FLAGS
from pglsolver.theory.density import K_LINES, forcing_at

K = [0.8, 1.2, 2.0]
EPS = [0.01, 0.05]


def density_cube(omega=(3.5,), x_axis: str = "K", model: str = "density") -> xr.Dataset:
    """Stripes for K < 1, squares above; dims as a density study's cube."""
    coords = {"omega": list(omega), "epsilon": EPS, "b": [2.0], "q": [0.0], "Phi": [0.0],
              x_axis: K, "init": ["noise"], "seed": [1]}  # fmt: skip
    dims = tuple(coords)
    shape = tuple(len(v) for v in coords.values())
    kk = np.broadcast_to(np.reshape(K, (1, 1, 1, 1, 1, -1, 1, 1)), shape)
    pat = np.where(kk < 1, PATTERN_FLAGS["stripes"], PATTERN_FLAGS["squares"]).astype(np.int8)
    status = np.full(shape, STATUS_FLAGS["ok"], np.int8)
    ds = xr.Dataset({"pattern": (dims, pat), "status": (dims, status)}, coords=coords)
    gamma = forcing_at(np.array(EPS)[None, :], np.array(omega)[:, None], 2.0, 1.0)
    ds = ds.assign_coords(gamma=(("omega", "epsilon"), gamma))
    return ds.assign_attrs(study="density", model=model, rho0=1.0, beta=2.0)


def theory_labels(fig) -> list[str]:
    """Labels of the lines drawn in the figure's axes (not the crosses of failed points)."""
    return sorted({ln.get_label() for ax in fig.axes for ln in ax.lines if ln.get_marker() != "x"})


def test_density_plane_is_K_epsilon():
    ds = density_cube()
    assert plane_axes(ds) == ("K", "epsilon")
    assert plane_axes(ds.drop_vars("gamma").rename(epsilon="gamma")) == ("K", "gamma")


def test_density_diagram_draws_the_density_lines_and_no_eq1_line(tmp_path):
    fig = phase_diagram(density_cube(), tmp_path / "pd.png")
    assert (tmp_path / "pd.png").stat().st_size > 5_000
    ax = fig.axes[0]
    # K = 3 lies outside 0.8..2.0: not drawn
    assert theory_labels(fig) == sorted([K_LINES[1.0], K_LINES[1.8], "onset ε = 0 (γ = γ_c)"])
    xs = sorted(float(ln.get_xdata()[0]) for ln in ax.lines if ln.get_label().startswith("K ="))
    assert xs == [1.0, 1.8]
    onset = [ln for ln in ax.lines if ln.get_label().startswith("onset")]
    assert list(onset[0].get_ydata()) == [0.0, 0.0]
    assert ax.get_ylim()[0] < 0 < EPS[0]  # the onset is inside the window
    cells = ax.collections[0].get_array().reshape(len(EPS), len(K))
    assert (cells[:, 0] == PATTERN_FLAGS["stripes"]).all()
    assert (cells[:, 1:] == PATTERN_FLAGS["squares"]).all()
    assert "K" in ax.get_xlabel()
    assert r"\varepsilon" in ax.get_ylabel()
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"stripes", "squares", K_LINES[1.0]} <= legend
    assert not any(t.startswith(("1:", "7:")) for t in legend)


def test_a_theory_mapping_is_not_drawn_on_a_density_cube(tmp_path):
    from pglsolver.theory.sampling import sampled_phase_lines

    lines = {2.0: sampled_phase_lines(np.linspace(3.0, 4.0, 5), 2.0, line7_points=2)}
    fig = phase_diagram(density_cube(), tmp_path / "pd.png", theory=lines)
    assert not any(lab.startswith("eq1") for lab in theory_labels(fig))


def test_a_pgle_cube_still_gets_lines_1_to_7(tmp_path):
    coords = {"omega": [0.5, 1.0], "gamma": [1.5, 2.5], "b": [4.0], "q": [0.0], "Phi": [0.0],
              "init": ["noise"], "seed": [1]}  # fmt: skip
    shape = tuple(len(v) for v in coords.values())
    ds = xr.Dataset(
        {"pattern": (tuple(coords), np.full(shape, PATTERN_FLAGS["stripes"], np.int8)),
         "status": (tuple(coords), np.full(shape, STATUS_FLAGS["ok"], np.int8))},
        coords=coords,
    ).assign_attrs(model="pgle")  # fmt: skip
    fig = phase_diagram(ds, tmp_path / "pd.png")
    labels = theory_labels(fig)
    assert "eq1: line 1" in labels
    assert not any(lab.startswith(("K =", "onset")) for lab in labels)


def test_a_zeta_axis_gets_the_K_lines_at_zeta_of_K(tmp_path):
    fig = phase_diagram(density_cube(x_axis="zeta"), tmp_path / "pd.png")
    ax = fig.axes[0]
    # beta = 2, rho0 = 1: K = 1 at zeta = 2 (outside 0.8..2.0 only K = 9/5 -> zeta 3.6)
    xs = {ln.get_label(): float(ln.get_xdata()[0]) for ln in ax.lines}
    assert xs[K_LINES[1.0]] == pytest.approx(2.0)
    assert K_LINES[1.8] not in xs


def test_omega_values_split_panels(tmp_path):
    ds = density_cube(omega=(3.0, 3.5))
    assert [float(s["omega"]) for s in panels(ds)] == [3.0, 3.5]
    fig = phase_diagram(ds, tmp_path / "pd.png")
    titles = [ax.get_title() for ax in fig.axes if ax.get_visible() and ax.get_title()]
    assert titles == ["b = 2, omega = 3", "b = 2, omega = 3.5"]


def test_density_gallery_tiles_the_K_epsilon_grid(tmp_path):
    ds = density_cube()
    ds["psi_re"] = ((*ds["pattern"].dims, "y", "x"), np.ones((*ds["pattern"].shape, 4, 4)))
    fig = gallery(ds, tmp_path / "g.png")
    labels = {ax.get_xlabel() for ax in fig.axes} | {ax.get_ylabel() for ax in fig.axes}
    assert {"K=0.8", "K=2", "ε=0.01", "ε=0.05"} <= labels


def test_density_boundary_table_is_empty_and_says_why():
    df = boundary_table(density_cube())
    assert df.empty
    assert "lines 1–7 are eq1's" in markdown_table(df)
    assert "model density" in markdown_table(df)


def test_a_pgle_study_over_omega_keeps_its_omega_gamma_plane():
    ds = density_cube(omega=(1.0, 2.0), x_axis="eps", model="pgle").drop_vars("gamma")
    ds = ds.rename(epsilon="gamma").assign_coords(gamma=[1.5, 2.5])
    assert plane_axes(ds) == ("omega", "gamma")  # eps values split panels
    assert [float(s["eps"]) for s in panels(ds)] == K
    assert plane_axes(ds.isel(omega=[0])) == ("eps", "gamma")
