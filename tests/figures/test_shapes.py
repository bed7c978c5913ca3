"""Figures fit the study's shape and tell the truth: properties of the drawn artists.

Cubes are synthetic with the real structure (dims omega, gamma, b, q, Phi, init, seed, status
and pattern flags); the theory lines are the analytic lines 1–3 of pglsolver.theory.
"""

import numpy as np
import pytest
import xarray as xr
import yaml
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba
from matplotlib.patches import Rectangle

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.cli import plot as cli_plot
from pglsolver.figures import PATTERN_COLORS, gallery, hysteresis_plot, phase_diagram
from pglsolver.figures.gallery import MAX_COLUMNS, MAX_ROWS, SCALES, WEAK_FRACTION
from pglsolver.figures.interface import unstable_bands
from pglsolver.figures.style import LOW_CONFIDENCE, PROVISIONAL_STROKE
from pglsolver.io import STATUS_FLAGS
from pglsolver.theory.lines import phase_lines

S, OK = PATTERN_FLAGS, STATUS_FLAGS["ok"]


def make_cube(omega, gamma, q=(0.0,), Phi=(0.0,), sweep=None, fields=False) -> xr.Dataset:
    """Stripes everywhere, status ok, confidence 1."""
    coords = {"omega": list(omega), "gamma": list(gamma), "b": [4.0], "q": list(q),
              "Phi": list(Phi), "init": ["noise"], "seed": [1]}  # fmt: skip
    if sweep:
        coords["sweep"] = list(sweep)
    shape = tuple(len(v) for v in coords.values())
    ds = xr.Dataset(
        {
            "pattern": (tuple(coords), np.full(shape, S["stripes"], np.int8)),
            "status": (tuple(coords), np.full(shape, OK, np.int8)),
            "confidence": (tuple(coords), np.ones(shape)),
            "mean_abs2": (tuple(coords), np.full(shape, 0.5)),
        },
        coords=coords,
    )
    if fields:
        _yy, xx = np.mgrid[0:8, 0:8]
        ds["psi_re"] = ((*coords, "y", "x"), np.broadcast_to(np.sin(xx), (*shape, 8, 8)).copy())
    return ds


def theory(omega) -> dict:
    return {4.0: phase_lines(np.linspace(min(omega), max(omega), 41), 4.0, lines=(1, 2, 3))}


def test_grid_starting_at_zero_draws_nothing_below_zero(tmp_path):
    om = [0.0, 0.5, 1.0, 1.5]
    fig = phase_diagram(make_cube(om, [1.0, 2.0, 3.0]), tmp_path / "p.png", theory=theory(om))
    ax = fig.axes[0]
    assert ax.get_xlim() == (0.0, 1.5)
    mesh = ax.collections[0].get_coordinates()  # (ny + 1, nx + 1, 2) cell corners
    assert mesh[..., 0].min() == 0.0
    assert mesh[..., 0].max() == 1.5
    assert mesh[..., 1].min() == 1.0
    assert mesh[..., 1].max() == 3.0


def test_provisional_stroked_and_low_confidence_faded_with_legend(tmp_path):
    """A provisional cell gets one stroke inside it (not a hatch: hatches of neighbouring
    cells joined into long diagonals), apart from its neighbour's; the legend shows the same
    stroke."""
    om, ga = [0.5, 1.0, 1.5], [1.0, 2.0]
    ds = make_cube(om, ga)
    ds["status"][1, 0] = STATUS_FLAGS["provisional"]  # omega = 1, gamma = 1
    ds["status"][2, 1] = STATUS_FLAGS["provisional"]
    ds["status"][2, 0] = STATUS_FLAGS["provisional"]  # omega = 1.5, gamma = 1: a neighbour
    ds["confidence"][0, 1] = LOW_CONFIDENCE - 0.1  # omega = 0.5, gamma = 2
    fig = phase_diagram(ds, tmp_path / "p.png", theory=theory(om))
    ax = fig.axes[0]
    rects = [p for p in ax.patches if isinstance(p, Rectangle)]
    assert not [p for p in rects if p.get_hatch()]
    strokes = sorted((tuple(ln.get_xdata()), tuple(ln.get_ydata())) for ln in ax.lines
                     if ln.get_gid() == "provisional")  # fmt: skip
    assert len(strokes) == 3
    cells = ax.collections[0].get_coordinates()  # (ny + 1, nx + 1, 2) cell corners
    xe, ye = cells[0, :, 0], cells[:, 0, 1]
    for xs, ys in strokes:
        j = int(np.searchsorted(xe, np.mean(xs))) - 1
        i = int(np.searchsorted(ye, np.mean(ys))) - 1
        w, h = xe[j + 1] - xe[j], ye[i + 1] - ye[i]
        assert min(xs) >= xe[j] + 0.2 * w  # inside its cell, clear of every edge
        assert max(xs) <= xe[j + 1] - 0.2 * w
        assert min(ys) >= ye[i] + 0.2 * h
        assert max(ys) <= ye[i + 1] - 0.2 * h
    # the two strokes of the row gamma = 1 do not meet: a gap between them
    row = sorted(s for s in strokes if max(s[1]) < 1.5)
    assert max(row[0][0]) < min(row[1][0])
    faded = [p for p in rects if p.get_facecolor()[3] > 0 and p.get_facecolor()[:3] == (1, 1, 1)]
    assert len(faded) == 1
    assert faded[0].get_x() == 0.5
    assert faded[0].get_y() == 1.5
    handles = {t.get_text(): h for t, h in zip(fig.legends[0].get_texts(),
                                                fig.legends[0].legend_handles, strict=True)}
    prov = [h for lb, h in handles.items() if lb.startswith("provisional")]
    assert len(prov) == 1
    marker = prov[0].get_marker()  # the swatch is the cells' stroke
    assert np.array_equal(marker.vertices, PROVISIONAL_STROKE.vertices)
    assert prov[0].get_markersize() >= 8
    assert any(f"confidence < {LOW_CONFIDENCE:g}" in lb for lb in handles)


def test_refined_cube_is_drawn_as_points_without_filler(tmp_path):
    """A union grid (base 3 x 3 plus two refined points): every pixel has a class colour."""
    om, ga = [0.5, 0.75, 1.0, 1.5], [1.0, 1.5, 2.0, 3.0]
    ds = make_cube(om, ga)
    st = np.full((4, 4), STATUS_FLAGS["not_run"])
    for i, j in [(0, 0), (0, 2), (0, 3), (2, 0), (2, 2), (2, 3), (3, 0), (3, 2), (3, 3),
                 (1, 1), (2, 1)]:  # fmt: skip
        st[i, j] = OK
    pat = np.where(st == OK, S["stripes"], S["not_run"])
    pat[3, :] = np.where(st[3] == OK, S["flat"], S["not_run"])  # omega = 1.5: flat
    ds["status"][:, :, 0, 0, 0, 0, 0] = st
    ds["pattern"][:, :, 0, 0, 0, 0, 0] = pat
    ds.attrs["study_config"] = yaml.safe_dump({"points": [{"omega": 0.75, "gamma": 1.5}]})
    fig = phase_diagram(ds, tmp_path / "p.png", theory=theory(om))
    ax = fig.axes[0]
    assert not any(c.__class__.__name__ == "QuadMesh" for c in ax.collections)
    img = ax.images[0].get_array()
    colours = {tuple(np.round(c, 6)) for c in img.reshape(-1, img.shape[-1])}
    assert tuple(np.round(to_rgba(PATTERN_COLORS["not_run"]), 6)) not in colours
    assert colours == {tuple(np.round(to_rgba(PATTERN_COLORS[n]), 6)) for n in ("stripes", "flat")}
    # the right edge (omega = 1.5) is nearest the flat points, the left edge the stripes
    assert np.allclose(img[:, -1], to_rgba(PATTERN_COLORS["flat"]))
    assert np.allclose(img[:, 0], to_rgba(PATTERN_COLORS["stripes"]))


def test_one_omega_sweep_is_a_line_plot_with_a_class_band(tmp_path):
    ga = [1.0, 1.5, 2.0, 2.5]
    ds = make_cube([1.0], ga)
    ds["pattern"][0, 3] = S["flat"]
    fig = phase_diagram(ds, tmp_path / "p.png", theory=theory([0.5, 1.5]))
    top, band = fig.axes[:2]
    assert len(fig.axes) == 2
    np.testing.assert_array_equal(top.lines[0].get_xdata(), ga)
    np.testing.assert_allclose(top.lines[0].get_ydata(), np.sqrt(0.5))
    cells = band.collections[0].get_array().reshape(1, 4)
    np.testing.assert_array_equal(cells[0], [S["stripes"]] * 3 + [S["flat"]])
    assert band.get_xlim() == (1.0, 2.5)
    # theory lines at omega = 1 as vertical lines where they fall inside the sweep
    g = {k: float(phase_lines(np.array([1.0]), 4.0, lines=(k,))["gamma"].values[0, 0])
         for k in (1, 2, 3)}  # fmt: skip
    vertical = sorted(ln.get_xdata()[0] for ln in top.lines[1:])
    np.testing.assert_allclose(vertical, sorted(v for v in g.values() if 1.0 <= v <= 2.5))


def test_drift_study_is_one_figure_not_one_panel_per_point(tmp_path):
    q, phi = [0.005, 0.01, 0.015, 0.02], [-2.0, -1.0, 0.0, 1.0, 2.0, 3.0]
    ds = make_cube([1.0], [2.5], q=q, Phi=phi)
    ds["v"] = ds["confidence"] * 0 + np.sin(ds["Phi"]) * ds["q"]
    fig = phase_diagram(ds, tmp_path / "p.png", theory={})
    top, band = fig.axes[:2]
    assert len(fig.axes) == 2
    data = [ln for ln in top.lines if ln.get_marker() == "o"]
    assert len(data) == len(q)  # one v(Phi) line per q
    np.testing.assert_allclose(data[1].get_ydata(), 0.01 * np.sin(phi))
    assert band.collections[0].get_array().size == len(q) * len(phi)


def test_gallery_of_twenty_points_wraps_into_at_most_eight_columns(tmp_path):
    ds = make_cube([1.0], [2.5], q=[0.01, 0.02, 0.03, 0.04], Phi=[0, 1, 2, 3, 4], fields=True)
    ds["status"][0, 0, 0, 1, 2] = STATUS_FLAGS["provisional"]
    fig = gallery(ds, tmp_path / "g.png")
    tiles = [ax for sf in fig.subfigs for ax in sf.axes if ax.images]
    assert len(tiles) == 20
    columns = {round(ax.get_position().x0, 3) for ax in tiles}
    assert len(columns) <= MAX_COLUMNS
    titles = [ax.get_title() for ax in tiles]
    assert all("stripes\n1.00" in t for t in titles)
    assert sum("provisional" in t for t in titles) == 1
    assert sum(" ok" in t for t in titles) == 19
    assert all("q=" in t and "Φ=" in t for t in titles)


def test_gallery_of_the_paper_grid_is_thinned_to_at_most_8_by_14_tiles(tmp_path):
    """31 x 33 points (the paper's grid) -> every 5th ω (0, 0.5, ..., 3: 7 values) and every
    4th γ (0.8, 1.2, ..., 4: 9 values; every 3rd would miss γ = 4), the first and last grid
    values among them; the title says exactly which and how many of how many points."""
    omega, gamma = np.linspace(0, 3, 31), np.linspace(0.8, 4, 33)
    fig = gallery(make_cube(omega, gamma, fields=True), tmp_path / "g.png", dpi=30)
    tiles = [ax for sf in fig.subfigs for ax in sf.axes if ax.images]
    assert len(tiles) == 7 * 9 <= MAX_COLUMNS * MAX_ROWS
    labels = " ".join(ax.get_xlabel() + " " + ax.get_ylabel() for ax in tiles)
    for v in ("0", "1.5", "3", "0.8", "1.2", "4"):
        assert f"={v}" in labels.replace(" ", "")
    assert "=0.1" not in labels.replace(" ", "")
    assert "=0.9" not in labels.replace(" ", "")
    title = fig.get_suptitle()
    assert ("thinned: every 5th ω (7 of 31: 0, 0.5, …, 3) and every 4th γ (9 of 33: 0.8, 1.2, "
            "…, 4): 63 of 1023 points a panel") in " ".join(title.split())  # fmt: skip
    # wrapped to the figure's width (at 11 pt a character is about 0.55 em)
    assert max(map(len, title.split("\n"))) <= fig.get_figwidth() * 72 / (0.55 * 11)


def test_gallery_of_the_default_grid_shows_every_point(tmp_path):
    """The default study's 8 x 14 grid is drawn whole: 112 tiles, one per point, each at its
    (ω, γ) cell, and the title says every point."""
    omega, gamma = np.linspace(0.25, 2, 8), np.linspace(0.9, 3.5, 14)
    fig = gallery(make_cube(omega, gamma, fields=True), tmp_path / "g.png", dpi=30)
    tiles = [ax for sf in fig.subfigs for ax in sf.axes if ax.images]
    assert len(tiles) == 8 * 14
    labels = " ".join(ax.get_ylabel() for ax in tiles).replace(" ", "")
    assert all(f"γ={g:g}" in labels for g in gamma)
    assert "of every point (112)" in fig.get_suptitle()
    assert "thinned" not in fig.get_suptitle()


def test_weak_tile_gets_its_own_scale_only_in_auto_and_per_panel(tmp_path):
    ds = make_cube([0.5, 1.0], [1.0, 2.0], fields=True)
    weak = 0.5 * WEAK_FRACTION
    ds["psi_re"][0, 0] = ds["psi_re"][0, 0] * weak
    for scale, expect in (("auto", weak), ("per_panel", weak), ("shared", 1.0)):
        fig = gallery(ds, tmp_path / f"g_{scale}.png", scale=scale)
        tiles = [ax for ax in fig.subfigs[0].axes if ax.images]
        vmax = {ax.get_title(): ax.images[0].get_clim()[1] for ax in tiles}
        assert min(vmax.values()) == pytest.approx(np.max(np.abs(np.sin(range(8)))) * expect)
    assert cli_plot.SCALES == SCALES


def test_colour_bar_and_legend_cover_no_panel(tmp_path):
    ds = make_cube([0.5, 1.0, 1.5], [1.0, 2.0], fields=True)
    fig = gallery(ds, tmp_path / "g.png")
    r = FigureCanvasAgg(fig).get_renderer()
    cbar = [ax for sf in fig.subfigs for ax in sf.axes if not ax.images and ax.get_visible()]
    tiles = [ax for sf in fig.subfigs for ax in sf.axes if ax.images]
    assert cbar
    for c in cbar:
        assert not any(c.get_window_extent(r).overlaps(t.get_window_extent(r)) for t in tiles)
    h = make_cube([1.0], [1.0, 1.5, 2.0], sweep=["up", "down"])
    fig = hysteresis_plot(h, tmp_path / "h.png")
    r = FigureCanvasAgg(fig).get_renderer()
    leg = fig.legends[0].get_window_extent(r)
    assert not any(leg.overlaps(ax.get_window_extent(r)) for ax in fig.axes)


def test_unstable_band_ends_where_the_growth_rate_crosses_zero():
    k = np.linspace(0, 1, 101)
    lam = k**2 * (0.09 - k**2)  # unstable for 0 < k < 0.3
    (lo, hi), = unstable_bands(k, lam)  # fmt: skip
    assert lo == 0.0
    assert hi == pytest.approx(0.3, abs=1e-3)
    assert unstable_bands(k, -(k**2)) == []


def test_spectrum_ticks_leave_the_linear_band_to_zero():
    """Issue 24: the symlog axis of λ(k) labels 0 and the decades outside its linear band only
    (before, ±1e-3 sat on top of 0); the band's top is the largest growth rate."""
    import matplotlib.pyplot as plt

    from pglsolver.figures.interface import spectrum_panel

    k = np.linspace(0, 1, 41)
    lam = 0.00624 * np.sin(np.pi * k / 0.28) * (k < 0.28) - 2.0 * (k - 0.28) * (k >= 0.28)
    fig, ax = plt.subplots()
    spectrum_panel(ax, k, lam, sigma=None)
    ticks = ax.get_yticks()
    lo, hi = ax.get_ylim()
    assert 0.0 in ticks
    nonzero = ticks[ticks != 0]
    assert np.all(np.abs(nonzero) > lam.max())
    assert np.all((ticks >= lo) & (ticks <= hi))
    assert np.allclose(np.log10(np.abs(nonzero)), np.round(np.log10(np.abs(nonzero))))
    assert any(t < -0.5 for t in ticks)  # the decay side keeps its decades
    plt.close(fig)
