"""Phase diagram, gallery and hysteresis figure of small synthetic cubes."""

import numpy as np
import pytest
import xarray as xr
from matplotlib.colors import to_hex, to_rgba

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.cube.shape import panels
from pglsolver.figures import PATTERN_COLORS, gallery, hysteresis_plot, phase_diagram
from pglsolver.figures.style import NOT_APPLICABLE_COLOR, NOT_APPLICABLE_LABEL, edges, pattern_cmap
from pglsolver.io import STATUS_FLAGS

OMEGA = [0.5, 1.0, 2.0]
GAMMA = [1.0, 2.0]


def cube(b=(4.0,), sweep=None, init=("noise",)) -> xr.Dataset:
    """Stripes everywhere but hexagons at (ω, γ) = (2, 2); the point (0.5, 1) failed."""
    extra = {"sweep": sweep} if sweep else {}
    coords = {"omega": OMEGA, "gamma": GAMMA, "b": list(b), "q": [0.0], "Phi": [0.0],
              "init": list(init), "seed": [1], **extra}  # fmt: skip
    shape = tuple(len(v) for v in coords.values())
    dims = tuple(coords)
    pat = np.full(shape, PATTERN_FLAGS["stripes"], np.int8)
    pat[2, 1] = PATTERN_FLAGS["hexagons"]
    status = np.full(shape, STATUS_FLAGS["ok"], np.int8)
    status[0, 0] = STATUS_FLAGS["failed"]
    pat[0, 0] = PATTERN_FLAGS["not_run"]
    ds = xr.Dataset({"pattern": (dims, pat), "status": (dims, status)}, coords=coords)
    if sweep:
        # the down branch differs at (omega, gamma) = (1, 1)
        ds["pattern"][1, 0, 0, 0, 0, 0, 0, 1] = PATTERN_FLAGS["flat"]
    return ds.assign_attrs(study="synthetic")


def test_edges_halfway_between_centres_and_clipped_to_the_range():
    np.testing.assert_allclose(edges(np.array([0.5, 1.0, 2.0])), [0.5, 0.75, 1.5, 2.0])
    np.testing.assert_allclose(edges(np.array([0.0, 0.25, 0.5])), [0.0, 0.125, 0.375, 0.5])
    lo, hi = edges(np.array([3.0]))
    assert lo < 3.0 < hi
    assert hi - lo < 1.0


def test_panels_one_per_b():
    sels = panels(cube(b=(2.0, 4.0)))
    assert [float(s["b"]) for s in sels] == [2.0, 4.0]


@pytest.fixture(scope="module")
def lines():
    """Lines 1–3 at b = 4 (no line 7: the figures below are about cells, not lines)."""
    from pglsolver.theory.lines import phase_lines

    return {4.0: phase_lines(np.linspace(0.5, 2.0, 7), 4.0, lines=(1, 2, 3))}


def test_panels_one_per_init_side_by_side(tmp_path, lines):
    """A study from two starts (init: [noise, interface]) draws two panels in one row, each
    titled with its init; one init draws one panel whose title names none."""
    ds = cube(init=("noise", "interface"))
    sels = panels(ds)
    assert [s["init"] for s in sels] == ["noise", "interface"]
    assert all(float(s["b"]) == 4.0 for s in sels)
    fig = phase_diagram(ds, tmp_path / "pd.png", theory=lines)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == ["b = 4, init = noise", "b = 4, init = interface"]
    (x0, y0, _, h0), (x1, y1, _, h1) = (ax.get_position().bounds for ax in axes)
    assert x1 > x0
    assert y1 == pytest.approx(y0)
    assert h1 == pytest.approx(h0)
    one = phase_diagram(cube(), tmp_path / "one.png", theory=lines)
    assert one.axes[0].get_title() == "b = 4"


def na_cube() -> xr.Dataset:
    """Two starts; the interface start does not exist at γ = 1 (not_applicable, pattern
    not_run), every other point is solved (stripes, hexagons at (2, 2))."""
    ds = cube(init=("noise", "interface"))
    ds["status"][:] = STATUS_FLAGS["ok"]
    ds["pattern"].loc[{"omega": 0.5, "gamma": 1.0}] = PATTERN_FLAGS["stripes"]
    na = {"gamma": 1.0, "init": "interface"}
    ds["status"].loc[na] = STATUS_FLAGS["not_applicable"]
    ds["pattern"].loc[na] = PATTERN_FLAGS["not_run"]
    return ds


def _legend(fig) -> set[str]:
    return {t.get_text() for t in fig.legends[0].get_texts()}


def test_not_applicable_cells_are_plain_light_grey(tmp_path, lines):
    """Plain cells of NOT_APPLICABLE_COLOR (one per not_applicable point, none in the noise
    panel), no cross, one legend entry; no "not run" or "failed" entry for them."""
    fig = phase_diagram(na_cube(), tmp_path / "pd.png", theory=lines)
    noise, iface = fig.axes[:2]
    grey = to_rgba(NOT_APPLICABLE_COLOR)

    def grey_cells(ax):
        return [p for p in ax.patches if p.get_facecolor() == grey]

    assert grey_cells(noise) == []
    cells = grey_cells(iface)
    assert sorted(p.get_x() for p in cells) == [0.5, 0.75, 1.5]  # the γ = 1 row's cells
    assert {p.get_y() for p in cells} == {1.0}
    assert not [ln for ax in fig.axes for ln in ax.lines if ln.get_marker() == "x"]
    labels = _legend(fig)
    assert NOT_APPLICABLE_LABEL in labels
    assert not {"not run", "failed solve"} & labels
    assert {"stripes", "hexagons"} <= labels


def test_not_applicable_points_of_a_point_form(tmp_path, lines):
    """The Voronoi form: not_applicable points get light-grey cells, no marker of any kind."""
    from pglsolver.cube.read import point_form

    ds = na_cube()
    pts = point_form(ds.assign_attrs(model="pgle"))
    fig = phase_diagram(pts, tmp_path / "pts.png", theory=lines)
    iface = fig.axes[1]
    img = iface.images[0].get_array()
    grey = np.array(to_rgba(NOT_APPLICABLE_COLOR))
    assert np.isclose(img[2, :], grey).all(axis=-1).any()  # bottom rows: γ = 1
    assert not np.isclose(img[-2, :], grey).all(axis=-1).any()  # top rows: γ = 2
    marked = sum(len(c.get_offsets()) for c in iface.collections if len(c.get_offsets()))
    assert marked == 3  # the three solved points of the panel (γ = 2)
    assert not [ln for ln in iface.lines if ln.get_marker() == "x" and len(ln.get_xdata())]
    assert NOT_APPLICABLE_LABEL in _legend(fig)
    assert "failed solve" not in _legend(fig)


def test_gallery_draws_not_applicable_tiles_grey(tmp_path):
    ds = na_cube()
    field = np.ones((*ds["pattern"].shape, 4, 4))
    field[ds["status"].values == STATUS_FLAGS["not_applicable"]] = np.nan
    ds["psi_re"] = ((*ds["pattern"].dims, "y", "x"), field)
    fig = gallery(ds, tmp_path / "g.png")
    axes = [ax for sf in fig.subfigs for ax in sf.axes if ax.get_title()]
    na = [ax for ax in axes if ax.get_title().endswith("not applicable")]
    assert len(na) == 3
    assert not any(ax.images for ax in na)
    assert all(to_hex(ax.get_facecolor()) == NOT_APPLICABLE_COLOR for ax in na)


def test_pattern_cmap_colours_each_code():
    cmap, norm = pattern_cmap()
    for name, code in PATTERN_FLAGS.items():
        assert to_hex(cmap(norm(code))) == PATTERN_COLORS[name]


def test_phase_diagram_cells_crosses_and_lines(tmp_path):
    ds = cube(b=(2.0, 4.0))
    fig = phase_diagram(ds, [tmp_path / "pd.png", tmp_path / "pd.svg"])
    assert (tmp_path / "pd.png").stat().st_size > 10_000
    assert b"<svg" in (tmp_path / "pd.svg").read_bytes()[:2000]
    ax = fig.axes[0]
    assert ax.get_title() == "b = 2"
    cells = ax.collections[0].get_array().reshape(len(GAMMA), len(OMEGA))
    assert cells[1, 2] == PATTERN_FLAGS["hexagons"]  # rows are gamma
    crosses = [ln for ln in ax.lines if ln.get_marker() == "x"]
    assert len(crosses) == 1
    assert list(crosses[0].get_xdata()) == [0.5]
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert {"stripes", "hexagons", "failed solve", "1: onset (eq. cond1)"} <= set(labels)


def test_gallery_without_fields_says_so(tmp_path):
    fig = gallery(cube(), tmp_path / "g.png")
    assert "holds no fields" in fig.texts[0].get_text()


def test_gallery_tiles_re_psi(tmp_path):
    ds = cube()
    field = np.ones((*ds["pattern"].shape, 4, 4))
    ds["psi_re"] = ((*ds["pattern"].dims, "y", "x"), field)
    fig = gallery(ds, tmp_path / "g.png")
    titles = [ax.get_title() for ax in fig.subfigs[0].axes if ax.images]
    assert len(titles) == 5  # the failed point has no field
    assert {t.split()[0] for t in titles} == {"stripes", "hexagons"}
    assert all(t.endswith(" ok") for t in titles)


def test_hysteresis_outlines_differing_branches(tmp_path):
    ds = cube(sweep=["up", "down"]).isel(omega=[1])
    fig = hysteresis_plot(ds, tmp_path / "h.png")
    assert "branches differ at gamma = 1" in fig.axes[0].get_title()
    with pytest.raises(ValueError, match="no sweep"):
        hysteresis_plot(cube(), tmp_path / "x.png")


def test_line_numbers_are_apart_inside_and_shared_by_coincident_lines():
    """Issue 24: numbers sit right of the window joined to their line's end; lines ending
    closer than a third of a label apart share one label; labels are at least the gap apart
    and none above the window's top."""
    from pglsolver.figures.diagram import _NUMBER_GAP, _number_slots

    ylim = (1.0, 3.5)
    gap = _NUMBER_GAP * (ylim[1] - ylim[0])
    ends = {1: 1.46, 2: 2.24, 4: 2.245, 5: 2.25, 3: 2.45, 6: 2.62, 7: 3.49, 8: 3.5}
    slots = _number_slots([[g, 2.0, k] for k, g in ends.items()], ylim)
    labels = [s[3] for s in slots]
    assert (2, 4, 5) in labels
    assert sorted(k for grp in labels for k in grp) == sorted(ends)
    y = np.array([s[0] for s in slots])
    assert np.all(np.diff(y) >= gap - 1e-12)
    assert y.max() <= ylim[1]
    for _, y_line, x, ks in slots:  # the leader starts on the line(s) it names
        assert x == 2.0
        assert min(ends[k] for k in ks) <= y_line <= max(ends[k] for k in ks)


def test_a_line_leaving_through_the_top_is_numbered_there_without_a_leader():
    """A line that leaves the window through its top gets its number above the frame at the
    exit (no leader: one to the right ran along the top frame and read as the line bending
    flat); a line leaving through the right side keeps its leader, which starts on it."""
    import matplotlib.pyplot as plt
    import xarray as xr

    from pglsolver.figures.diagram import _draw_lines

    om = np.linspace(0.0, 3.0, 61)
    t = xr.Dataset({"gamma": (("line", "omega"), np.array([1.0 + om, 1.0 + 1.5 * om]))},
                   coords={"line": [1, 7], "omega": om})  # fmt: skip
    fig, ax = plt.subplots()
    xlim, ylim = (0.0, 3.0), (0.0, 4.0)
    _draw_lines(ax, t, xlim, ylim)
    notes = {a.get_text(): a for a in ax.texts}
    top = notes["7"]
    assert top.arrow_patch is None
    assert top.xy == pytest.approx((2.0, 4.0))  # 1 + 1.5 omega = 4 at omega = 2
    right = notes["1"]
    assert right.arrow_patch is not None
    assert right.xy == pytest.approx((3.0, 4.0))  # its line's end, at the corner
    for a in ax.texts:  # no leader runs along the top frame
        if a.arrow_patch is not None:
            assert not (a.xy[1] == ylim[1] and a.xyann[1] == ylim[1] and a.xy[0] < xlim[1])
    plt.close(fig)


def test_seeds_drawn_as_majority_with_a_ring_where_they_disagree(tmp_path, lines):
    """Four seeds: one panel (not one per seed), each cell in its seeds' majority class, an open
    ring exactly at the cells whose seeds disagree, its legend entry, and the title says so."""
    from pglsolver.figures.style import SEED_LABEL

    ds = xr.concat([cube()] * 4, dim="seed").assign_coords(seed=[1, 2, 3, 4])
    ds = ds.transpose(*cube()["pattern"].dims)
    ds["pattern"].loc[{"omega": 1.0, "gamma": 2.0, "seed": 2}] = PATTERN_FLAGS["flat"]
    ds["pattern"].loc[{"omega": 2.0, "gamma": 1.0, "seed": [1, 3, 4]}] = PATTERN_FLAGS["flat"]
    fig = phase_diagram(ds, tmp_path / "pd.png", theory=lines)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == ["b = 4"]
    rings = [c for c in axes[0].collections if c.get_gid() == "seed_dependent"]
    assert len(rings) == 1
    assert sorted(map(tuple, rings[0].get_offsets().tolist())) == [(1.0, 2.0), (2.0, 1.0)]
    n = len(OMEGA) * len(GAMMA)
    (mesh,) = [c for c in axes[0].collections if getattr(c, "get_array", lambda: None)() is not None
               and c.get_array().size == n]  # fmt: skip
    cells = np.asarray(mesh.get_array()).reshape(len(GAMMA), len(OMEGA))
    assert cells[1, 1] == PATTERN_FLAGS["stripes"]  # 3 of 4 seeds
    assert cells[0, 2] == PATTERN_FLAGS["flat"]  # 3 of 4 seeds
    assert SEED_LABEL in _legend(fig)
    assert "majority of 4 seeds" in fig._suptitle.get_text()


def test_explorer_shows_every_seed_with_its_own_field():
    """The explorer keeps one panel per seed (titled with it), each cell with that seed's own
    class and field, where the diagram collapses them."""
    import base64

    from pglsolver.figures.explorer import THUMB, explorer_data, thumbnail_png

    ds = xr.concat([cube()] * 2, dim="seed").assign_coords(seed=[1, 2])
    ds = ds.transpose(*cube()["pattern"].dims)
    ds["pattern"].loc[{"omega": 1.0, "gamma": 2.0, "seed": 2}] = PATTERN_FLAGS["flat"]
    rng = np.random.default_rng(5)
    field = rng.uniform(-1, 1, (*ds["pattern"].shape, 4, 4))
    ds["psi_re"] = ((*ds["pattern"].dims, "y", "x"), field)
    data = explorer_data(ds, lines=False)
    assert [p["title"] for p in data["panels"]] == ["b = 4, seed = 1", "b = 4, seed = 2"]
    for panel, seed in zip(data["panels"], (1, 2), strict=True):
        cell = next(r for r in panel["points"] if (r["x"], r["y"]) == (1.0, 2.0))
        assert cell["point"]["seed"] == seed
        assert cell["pattern"] == ("stripes" if seed == 1 else "flat")
        f = ds["psi_re"].sel(omega=1.0, gamma=2.0, seed=seed).squeeze().values
        vmax = float(np.abs(ds["psi_re"]).max())
        png = base64.b64encode(thumbnail_png(f, vmax, THUMB)).decode()
        assert cell["img"] == "data:image/png;base64," + png
