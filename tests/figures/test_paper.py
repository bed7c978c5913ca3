"""The paper's figures (pglsolver.figures.paper, .sequence) draw what they are given."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.patterns import pattern_code
from pglsolver.figures import paper as pf
from pglsolver.figures.sequence import field_rows, sequence_figure, series_figure

P = {"omega": 1.0, "gamma": 2.0, "b": 4.0}


def _lines(ax):
    return [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]


def test_int_num_and_adj_draw_both_components(tmp_path):
    x = np.linspace(-30, 30, 201)
    fig = pf.int_num_figure(x, np.tanh(x), 0.1 / np.cosh(x), P, tmp_path / "a.png",
                            xlim=(-10, 10))  # fmt: skip
    (ax,) = fig.axes
    solid, dashed = _lines(ax)
    assert solid.get_linestyle() == "-"
    assert dashed.get_linestyle() == "--"
    np.testing.assert_array_equal(solid.get_ydata(), np.tanh(x))
    assert ax.get_xlim() == (-10, 10)
    assert r"\omega$ = 1," in ax.get_title()
    assert r"\gamma$ = 2," in ax.get_title()
    fig = pf.adj_figure(x, np.exp(-x * x), -np.exp(-x * x), P, tmp_path / "b.png")
    assert [ln.get_label() for ln in _lines(fig.axes[0])] == ["$A^+$", "$B^+$"]
    assert (tmp_path / "a.png").stat().st_size > 0


def test_int_spec_draws_every_curve_and_a_zoom(tmp_path):
    k = np.linspace(0, 1, 11)
    curves = [{**P, "omega": 1.3, "k": k, "lam": 0.01 - k**2, "style": "-"},
              {**P, "k": k, "lam": -(k**2), "style": "--"}]  # fmt: skip
    fig = pf.int_spec_figure(curves, tmp_path / "s.png", zoom=(0.3, 0.02))
    (ax,) = fig.axes
    (ins,) = ax.child_axes
    got = _lines(ax)
    assert [ln.get_linestyle() for ln in got] == ["-", "--"]
    assert r"\omega$ = 1.3" in got[0].get_label()
    assert r"\omega$ = 1," in got[1].get_label()
    assert ax.get_xlim() == (0.0, 1.0)
    assert ins.get_xlim() == (0.0, 0.3)
    assert ins.get_ylim() == (-0.02, 0.02)
    assert all(np.max(ln.get_xdata()) <= 0.3 for ln in _lines(ins))


def test_interf_speed_has_the_inset_at_the_given_q(tmp_path):
    q = np.linspace(0, 0.05, 6)
    phi = np.linspace(-np.pi, np.pi, 9)
    fig = pf.interf_speed_figure(q, -2 * q, phi, 0.02 * np.sin(phi), P, tmp_path / "v.png",
                                 q_inset=0.01, points_q=([0.01], [-0.02]))  # fmt: skip
    (ax,) = fig.axes
    (ins,) = ax.child_axes
    assert "q = 0.01" in ins.get_title()
    np.testing.assert_allclose(ins.get_xlim(), (-np.pi, np.pi))
    assert [ln.get_marker() for ln in ax.get_lines()][:2] == ["None", "o"]


def test_phase_theory_draws_the_lines_it_is_given(tmp_path):
    om = np.linspace(0, 3, 7)
    lines = xr.Dataset({"gamma": (("line", "omega"), np.vstack([1 + k * om / 10
                                                                for k in range(1, 8)]))},
                       coords={"line": np.arange(1, 8), "omega": om}, attrs={"b": 4.0})  # fmt: skip
    fig = pf.phase_theory_figure(lines, tmp_path / "p.png", ylim=(0, 4))
    (ax,) = fig.axes
    assert len(_lines(ax)) == 7
    assert {t.get_text() for t in ax.texts} == {str(k) for k in range(1, 8)}
    assert ax.get_xlim() == (0.0, 3.0)
    assert ax.get_ylim() == (0.0, 4.0)


def test_sup_osc_panels_one_per_state(tmp_path):
    r = np.linspace(0, 30, 61)
    states = [{**P, "gamma": 1.8, "r": r, "A": np.tanh(r - 5), "B": 0 * r, "vA": np.exp(-r),
               "vB": 0 * r, "A0": -0.9 - j, "lam": -0.001 * (j + 1)} for j in range(2)]  # fmt: skip
    fig = pf.profile_figure(states, tmp_path / "a.png", rmax=20)
    assert len(fig.axes) == 2
    assert "A(0) = -0.900" in fig.axes[0].get_title()
    assert "-0.00200" in fig.axes[1].get_title()
    assert fig.axes[0].get_xlim() == (0.0, 20.0)
    assert max(_lines(fig.axes[0])[0].get_xdata()) <= 20
    fig = pf.eigenfunction_figure(states[:1], tmp_path / "b.png")
    assert len(fig.axes) == 1
    assert r"\lambda$ = -0.00100" in fig.axes[0].get_title()


def _run(times, n=16, t_series=(10, 20, 30, 40)):
    rng = np.random.default_rng(1)
    snaps = rng.standard_normal((len(times), n, n))
    snaps[1] *= 3  # the largest |Re psi| is in the second panel
    x = np.linspace(0, 10, n, endpoint=False)
    ds = xr.Dataset(
        {"psi_re_snap": (("t_snap", "y", "x"), snaps),
         "psi_im_snap": (("t_snap", "y", "x"), 0 * snaps),
         "series_pattern": ("t_series", [pattern_code(p) for p in
                                         ("stripes", "stripes", "labyrinth", "labyrinth")]),
         "series_wall_length": ("t_series", [1.0, 2.0, 3.0, 4.0]),
         "series_frac_minor": ("t_series", [0.1, 0.2, 0.3, 0.4])},
        coords={"t_snap": list(times), "t_series": list(t_series), "x": x, "y": x},
        attrs={"Lx": 10.0, "Ly": 10.0},
    )  # fmt: skip
    return ds


def test_sequence_panels_share_one_colour_scale_and_name_their_times(tmp_path):
    ds = _run([10.0, 20.0, 40.0])
    fig = sequence_figure(ds, tmp_path / "s.png", title="start: noise")
    panels = [ax for ax in fig.axes if ax.images]
    assert len(panels) == 3
    assert [ax.get_title() for ax in panels] == ["(a) t = 10", "(b) t = 20", "(c) t = 40"]
    vmax = np.abs(ds.psi_re_snap.values).max()
    for ax in panels:
        assert ax.images[0].get_clim() == pytest.approx((-vmax, vmax))
    assert fig._suptitle.get_text() == "start: noise"
    fig = sequence_figure(ds, tmp_path / "t.png", times=[40.0, 10.0])
    assert [ax.get_title() for ax in fig.axes if ax.images] == ["(a) t = 40", "(b) t = 10"]


def test_series_figure_shows_label_length_fraction_and_marks_snapshots(tmp_path):
    ds = _run([10.0, 30.0])
    fig = series_figure(ds, tmp_path / "r.png")
    lab, length, frac = fig.axes
    assert [t.get_text() for t in lab.get_yticklabels()] == ["stripes", "labyrinth"]
    np.testing.assert_array_equal(lab.get_lines()[0].get_ydata(), [0, 0, 1, 1])
    np.testing.assert_array_equal(length.get_lines()[0].get_ydata(), [1, 2, 3, 4])
    assert frac.get_ylim() == (0.0, 0.52)
    assert frac.get_xlim() == (0.0, 40.0)
    marks = [ln.get_xdata()[0] for ln in frac.get_lines()[1:]]
    assert marks == [10.0, 30.0]


def test_field_rows_give_each_row_its_own_colour_scale(tmp_path):
    """Two rows (3 and 1 panels): each row's panels on the symmetric scale of that row's
    largest |value|, lettered across the rows, the empty cells of the shorter row hidden."""
    rng = np.random.default_rng(0)
    top = [(k * rng.standard_normal((8, 8)), (0, 1, 0, 1), f"K = {k}") for k in (1, 2, 3)]
    bottom = [(0.5 * rng.standard_normal((8, 8)), (-1, 1, -1, 1), "spot")]
    fig = field_rows([("top", top), ("bottom", bottom)], tmp_path / "f.png")
    panels = [ax for ax in fig.axes if ax.images]
    assert [ax.get_title() for ax in panels] == ["(a) K = 1", "(b) K = 2", "(c) K = 3",
                                                 "(d) spot"]  # fmt: skip
    vtop = max(abs(f).max() for f, _, _ in top)
    vbot = abs(bottom[0][0]).max()
    for ax in panels[:3]:
        assert ax.images[0].get_clim() == pytest.approx((-vtop, vtop))
    assert panels[3].images[0].get_clim() == pytest.approx((-vbot, vbot))
    assert panels[3].images[0].get_extent() == [-1, 1, -1, 1]
    assert sum(not ax.axison for ax in fig.axes if not ax.images) >= 2
