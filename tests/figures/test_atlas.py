"""The phase atlas: boundary families, their shift figure, and the collapse in (ω b, s)."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr
from matplotlib.colors import to_rgba

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.figures import PATTERN_COLORS, atlas
from pglsolver.figures.atlas import (
    FAMILIES,
    boundary_families,
    boundary_shift_figure,
    collapse_figure,
    collapse_overlap,
    theory_coordinates,
)
from pglsolver.io import STATUS_FLAGS
from pglsolver.theory import line1, line3
from pglsolver.theory.lines import phase_lines

#: (b, ω, class_lo, class_hi, gamma_lo, gamma_hi) of a hand-made boundary table
ROWS = [
    (4.0, 1.0, "none", "stripes", 1.00, 1.10),
    (4.0, 1.0, "stripes", "none", 1.20, 1.30),  # no family
    (4.0, 1.0, "none", "hexagons", 1.30, 1.40),  # a second onset, higher: dropped
    (4.0, 1.0, "hexagons", "mixed", 1.50, 1.60),
    (4.0, 1.0, "mixed", "super_oscillons", 2.00, 2.10),
    (4.0, 1.0, "super_oscillons", "labyrinth", 2.30, 2.40),
    (4.0, 1.0, "labyrinth", "super_oscillons", 2.50, 2.60),  # second enter: dropped
    (4.0, 1.0, "super_oscillons", "flat", 2.80, 2.90),  # to_flat, and a second leave: dropped
    (4.0, 1.0, "flat", "interface", 3.00, 3.10),  # flat is not a pattern: no family
    (4.0, 2.0, "none", "squares", 1.20, 1.30),
    (4.0, 2.0, "decorated_interface", "interface", 2.40, 2.50),
    (1.0, 1.5, "none", "stripes", 1.40, 1.50),
    (1.0, 1.5, "stripes", "labyrinth", 1.70, 1.80),
]
#: what boundary_families keeps: (b, ω, family, edge) -> (gamma_lo, gamma_hi)
EXPECTED = {
    (1.0, 1.5, "onset", "enter"): (1.40, 1.50),
    (1.0, 1.5, "stripes_to_labyrinth", "enter"): (1.70, 1.80),
    (4.0, 1.0, "onset", "enter"): (1.00, 1.10),
    (4.0, 1.0, "stripes_to_labyrinth", "enter"): (1.50, 1.60),
    (4.0, 1.0, "to_flat", "enter"): (2.80, 2.90),
    (4.0, 1.0, "super_oscillons", "enter"): (2.00, 2.10),
    (4.0, 1.0, "super_oscillons", "leave"): (2.30, 2.40),
    (4.0, 2.0, "onset", "enter"): (1.20, 1.30),
    (4.0, 2.0, "to_flat", "enter"): (2.40, 2.50),
}


def table() -> pd.DataFrame:
    """ROWS as a boundary table (the theory columns are not read by the atlas)."""
    df = pd.DataFrame(ROWS, columns=["b", "omega", "class_lo", "class_hi", "gamma_lo", "gamma_hi"])
    df.insert(1, "init", "noise")
    return df.assign(line=pd.array([1] * len(df), "Int64"), gamma_line=np.nan, distance=np.nan,
                     inside=False)  # fmt: skip


@pytest.fixture(scope="module")
def theory():
    """Lines 1, 3, 6 (no line 7: its BVP is slow) at both b."""
    om = np.linspace(0.5, 2.5, 401)
    return {b: phase_lines(om, b, lines=(1, 3, 6)) for b in (1.0, 4.0)}


def capture(monkeypatch) -> list:
    """The figures the atlas saves (style.save closes them; their artists stay readable)."""
    figs = []
    real = atlas.save

    def keep(fig, *args, **kwargs):
        figs.append(fig)
        real(fig, *args, **kwargs)

    monkeypatch.setattr(atlas, "save", keep)
    return figs


def test_families_first_boundary_and_super_oscillon_edges():
    fam = boundary_families(table())
    got = {(r["b"], r["omega"], r["family"], r["edge"]): (r["gamma_lo"], r["gamma_hi"])
           for r in fam.to_dict("records")}  # fmt: skip
    assert got == EXPECTED
    assert set(fam["init"]) == {"noise"}
    np.testing.assert_allclose(fam["gamma_mid"], 0.5 * (fam["gamma_lo"] + fam["gamma_hi"]))
    assert fam["gamma_theory"].isna().all()  # no theory given
    assert list(fam.columns[:5]) == ["b", "init", "omega", "family", "edge"]


def at(line, rows: pd.DataFrame) -> np.ndarray:
    """γ of a pglsolver.theory line function at each row's (ω, b)."""
    pairs = zip(rows["b"], rows["omega"], strict=True)
    return np.array([float(line(np.array([om]), b)[0]) for b, om in pairs])


def test_gamma_theory_is_the_families_first_line(theory):
    fam = boundary_families(table(), theory)
    onset = fam[fam["family"] == "onset"]
    want = at(line1, onset)
    np.testing.assert_allclose(onset["gamma_theory"], want, atol=1e-3)
    np.testing.assert_allclose(onset["offset"], onset["gamma_mid"] - want, atol=1e-3)
    s2l = fam[fam["family"] == "stripes_to_labyrinth"]
    want3 = at(line3, s2l)
    assert np.isfinite(want3).all()
    np.testing.assert_allclose(s2l["gamma_theory"], want3, atol=1e-3)
    assert fam.loc[fam["family"] == "to_flat", "gamma_theory"].isna().all()  # no line 7 given


def test_shift_figure_draws_the_tables_boundaries(tmp_path, theory, monkeypatch):
    figs = capture(monkeypatch)
    path = boundary_shift_figure(table(), theory, tmp_path / "shift.png", dpi=40)
    assert path == tmp_path / "shift.png"
    assert path.read_bytes()[:4] == b"\x89PNG"
    (fig,) = figs
    assert len(fig.axes) == len(FAMILIES) == 4
    onset = fig.axes[list(FAMILIES).index("onset")]
    assert "vs line 1" in onset.get_title()
    (bars,) = [c for c in onset.containers if c.get_label() == "b = 4"]
    segs = np.array(bars[2][0].get_segments())  # (ω, γ_lo), (ω, γ_hi) per bar
    rows = {k[1]: v for k, v in EXPECTED.items() if k[0] == 4.0 and k[2] == "onset"}
    np.testing.assert_allclose(segs[:, 0, 0], list(rows))
    np.testing.assert_allclose(segs[:, :, 1], list(rows.values()))
    # line 1 at b = 4, solid, in the colour of b = 4's bars
    solid = [ln for ln in onset.get_lines() if ln.get_linestyle() == "-"
             and to_rgba(ln.get_color()) == to_rgba(bars[0].get_color())]  # fmt: skip
    assert len(solid) == 1
    np.testing.assert_allclose(solid[0].get_ydata(), theory[4.0]["gamma"].sel(line=1))
    so = fig.axes[list(FAMILIES).index("super_oscillons")]
    assert {c.get_label() for c in so.containers} == {"b = 4", "b = 4 (leave)"}


def test_shift_figure_draws_one_start_of_a_table_of_two(tmp_path, theory, monkeypatch):
    """A table of both starts: the figure draws the asked start's boundaries only (the
    interface start's onset bars, shifted by 0.5 here, are not drawn), says which start, and
    refuses a start the table does not have."""
    two = pd.concat([table(), table().assign(init="interface", gamma_lo=lambda d: d.gamma_lo + .5,
                                             gamma_hi=lambda d: d.gamma_hi + .5)])  # fmt: skip
    figs = capture(monkeypatch)
    boundary_shift_figure(two, theory, tmp_path / "shift.png", "noise", dpi=40)
    (fig,) = figs
    onset = fig.axes[list(FAMILIES).index("onset")]
    (bars,) = [c for c in onset.containers if c.get_label() == "b = 4"]
    rows = {k[1]: v for k, v in EXPECTED.items() if k[0] == 4.0 and k[2] == "onset"}
    np.testing.assert_allclose(np.array(bars[2][0].get_segments())[:, :, 1], list(rows.values()))
    assert fig.get_suptitle().endswith("init = noise")
    with pytest.raises(ValueError, match="init='seeds'"):
        boundary_shift_figure(two, theory, tmp_path / "x.png", "seeds", dpi=40)


def test_theory_coordinates_signed_s():
    om = np.array([0.5, 2.0, 1.0, 3.0])
    ga = np.array([1.3, 1.0, 1.0, 2.0])
    x, s = theory_coordinates(om, ga, 2.0)
    np.testing.assert_allclose(x, 2.0 * om)
    want = [np.sqrt(1.3**2 - 0.25), -np.sqrt(4.0 - 1.0), 0.0, -np.sqrt(9.0 - 4.0)]
    np.testing.assert_allclose(s, want)
    assert s[1] < 0 < s[0]


OMEGA = np.linspace(0.2, 2.0, 10)
GAMMA = np.linspace(0.5, 3.0, 12)
BS = (1.0, 2.0, 4.0)


def atlas_cube(rule) -> xr.Dataset:
    """A cube over (ω, γ, b) whose class is ``rule(ω, γ, b)``; at b = 1 one point failed and one
    not run, one provisional (solved)."""
    coords = {"omega": OMEGA, "gamma": GAMMA, "b": list(BS), "q": [0.0], "Phi": [0.0],
              "init": ["noise", "interface"], "seed": [1]}  # fmt: skip
    om, ga, b = np.meshgrid(OMEGA, GAMMA, BS, indexing="ij")
    pat = np.vectorize(lambda *p: PATTERN_FLAGS[rule(*p)])(om, ga, b).astype(np.int8)
    status = np.full(pat.shape, STATUS_FLAGS["ok"], np.int8)
    status[3, 4, 0], status[5, 6, 0] = STATUS_FLAGS["failed"], STATUS_FLAGS["not_run"]
    status[4, 5, 0] = STATUS_FLAGS["provisional"]
    pat[5, 6, 0] = PATTERN_FLAGS["not_run"]
    shape = (*pat.shape, 1, 1, 2, 1)
    dims = tuple(coords)
    return xr.Dataset(
        {"pattern": (dims, np.broadcast_to(pat[..., None, None, None, None], shape)),
         "status": (dims, np.broadcast_to(status[..., None, None, None, None], shape))},
        coords=coords,
    )  # fmt: skip


def _mid(values) -> float:
    v = np.asarray(values, float)
    return 0.5 * (v.min() + v.max())


#: the middle of the solved points' ranges of ω b and s (bins=(2, 2) splits there)
X_MID = _mid(OMEGA[:, None] * np.array(BS))
S_MID = _mid(np.sign(GAMMA[None] ** 2 - OMEGA[:, None] ** 2)
             * np.sqrt(np.abs(GAMMA[None] ** 2 - OMEGA[:, None] ** 2)))  # fmt: skip


def collapsing(om: float, ga: float, b: float) -> str:
    """A class of (ω b, s) alone, constant on each of the 2 × 2 bins."""
    x, s = om * b, np.sign(ga**2 - om**2) * np.sqrt(abs(ga**2 - om**2))
    return [["none", "stripes"], ["hexagons", "flat"]][int(x > X_MID)][int(s > S_MID)]


def test_collapse_figure_one_panel_per_b_one_marker_per_solved_point(tmp_path, monkeypatch):
    figs = capture(monkeypatch)
    cube = atlas_cube(collapsing)
    path = collapse_figure(cube, tmp_path / "collapse.png", dpi=40)
    assert path.read_bytes()[:4] == b"\x89PNG"
    (fig,) = figs
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == ["b = 1", "b = 2", "b = 4"]
    colors = np.vstack([c.get_facecolors() for ax in axes for c in ax.collections])
    solved = OMEGA.size * GAMMA.size * len(BS) - 2  # less the failed and the not-run point
    assert len(colors) == solved
    sel = cube.sel(init="noise", q=0.0, Phi=0.0, seed=1)
    ok = sel["status"].isin([STATUS_FLAGS["ok"], STATUS_FLAGS["provisional"]])
    is_stripes = (sel["pattern"] == PATTERN_FLAGS["stripes"]) & ok
    drawn = np.all(np.isclose(colors, to_rgba(PATTERN_COLORS["stripes"])), axis=1)
    assert drawn.sum() == int(is_stripes.sum()) > 0
    assert axes[0].get_shared_x_axes().joined(axes[0], axes[2])


def test_collapse_overlap_one_where_the_classes_collapse():
    _, s = theory_coordinates(OMEGA[:, None], GAMMA[None], 1.0)
    assert np.all(np.abs(OMEGA[:, None] * np.array(BS) - X_MID) > 1e-6)  # no point on an edge
    assert np.all(np.abs(s - S_MID) > 1e-6)
    df = collapse_overlap(atlas_cube(collapsing), bins=(2, 2))
    assert list(df.columns) == ["b1", "b2", "shared_bins", "agree"]
    assert len(df) == 3
    assert (df["shared_bins"] > 0).all()
    np.testing.assert_allclose(df["agree"], 1.0)


def test_collapse_overlap_below_one_where_they_do_not():
    def raw(om: float, ga: float, b: float) -> str:  # a function of ω, not of ω b
        return "stripes" if om < 1.0 else "hexagons"

    df = collapse_overlap(atlas_cube(raw), bins=(6, 6))
    assert (df["shared_bins"] > 0).all()
    assert (df["agree"] < 1.0).all()


def test_small_multiples_one_panel_per_b_with_its_own_lines(tmp_path):
    """The atlas's phase diagram: one panel per b, every panel's cells the cube's classes on
    one shared colour map, and on each panel the theory lines of its own b (line 1 of b = 1 is
    not line 1 of b = 8)."""
    from pglsolver.figures import phase_diagram

    om, ga, bs = [1.0, 2.0, 3.0], [1.0, 2.0], [1.0, 4.0, 8.0]
    coords = {"omega": om, "gamma": ga, "b": bs, "q": [0.0], "Phi": [0.0], "init": ["noise"],
              "seed": [1]}  # fmt: skip
    shape = tuple(len(v) for v in coords.values())
    pat = np.full(shape, PATTERN_FLAGS["none"], np.int8)
    pat[:, 1, 1] = PATTERN_FLAGS["stripes"]  # b = 4: stripes at gamma = 2
    pat[2, 1, 2] = PATTERN_FLAGS["labyrinth"]  # b = 8: a labyrinth at (3, 2)
    status = np.full(shape, STATUS_FLAGS["ok"], np.int8)
    ds = xr.Dataset({"pattern": (tuple(coords), pat), "status": (tuple(coords), status)},
                    coords=coords).assign_attrs(study="synthetic")  # fmt: skip
    dense = np.linspace(1.0, 3.0, 41)
    theory = {b: phase_lines(dense, b, lines=(1, 3)) for b in bs}
    fig = phase_diagram(ds, tmp_path / "p.png", theory=theory, dpi=40)
    axes = [a for a in fig.axes if a.get_visible() and a.get_title()]
    assert [a.get_title() for a in axes] == [f"b = {b:g}" for b in bs]
    meshes = [a.collections[0] for a in axes]
    assert len({m.cmap.name for m in meshes}) == 1
    assert len({(m.norm.vmin, m.norm.vmax) for m in meshes}) == 1
    for ax, mesh, b in zip(axes, meshes, bs, strict=True):
        cells = np.asarray(mesh.get_array()).reshape(len(ga), len(om))
        np.testing.assert_array_equal(cells, pat[:, :, bs.index(b), 0, 0, 0, 0].T)
        ys = [ln.get_ydata() for ln in ax.get_lines() if ln.get_label() == "eq1: line 1"]
        assert len(ys) == 1
        np.testing.assert_allclose(ys[0], line1(dense, b))


def test_b_colours_are_distinct_and_in_the_order_of_b():
    """The atlas's seven b get seven colours far apart (a sequential map gave b = 3-8 four
    near-identical greens): every pair differs by at least 0.2 in RGB."""
    bs = np.array([8.0, 0.5, 1.0, 2.0, 3.0, 4.0, 6.0])
    colors = atlas._b_colors(bs)
    assert list(colors) == sorted(bs.tolist())
    rgb = np.array([to_rgba(c)[:3] for c in colors.values()])
    gaps = [np.linalg.norm(rgb[i] - rgb[j]) for i in range(7) for j in range(i + 1, 7)]
    assert min(gaps) > 0.2


def test_collapse_figure_labels_every_panel_s_axis_and_explains_negative_s(tmp_path, monkeypatch):
    """Every panel has its own ω b tick labels (the top row had none) and the title says what
    the points below s = 0 are."""
    figs = capture(monkeypatch)
    collapse_figure(atlas_cube(collapsing), tmp_path / "collapse.png", dpi=40)
    (fig,) = figs
    fig.canvas.draw()
    for ax in (ax for ax in fig.axes if ax.get_visible()):
        assert any(t.get_visible() and t.get_text() for t in ax.get_xticklabels())
    assert "s < 0: γ < |ω|, no flat states" in fig._suptitle.get_text()
