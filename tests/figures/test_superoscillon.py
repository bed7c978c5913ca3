"""Figures of the super-oscillon branch: stable parts solid, unstable dashed, folds and line 7."""

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from pglsolver.figures.superoscillon import _branch_lines, branch_figure, stability_runs


def toy_branch():
    """Six points: stable, stable, not computed, unstable, unstable, stable; one fold."""
    nan = np.nan
    lam = np.array([[-1, -1], [-1, -1], [nan, nan], [1, -1], [1, -1], [-1, -1]], float)
    stable = np.array([1, 1, 0, 0, 0, 1], np.int8)
    r = np.linspace(0.05, 10, 20)
    A = -np.cos(np.outer(np.ones(6), r) / 3)
    return xr.Dataset(
        {
            "gamma": ("point", np.array([1.9, 1.85, 1.80, 1.82, 1.84, 1.83])),
            "A0": ("point", A[:, 0]),
            "spot_radius": ("point", np.arange(6.0) + 3),
            "lam": (("point", "m"), lam),
            "stable": ("point", stable),
            "fold_gamma": ("fold", [1.799]),
            "fold_point": ("fold", [2]),
            "fold_kind": ("fold", ["min"]),
            "fold_spot_radius": ("fold", [5.5]),
            "fold_A": (("fold", "r"), A[:1]),
            "fold_B": (("fold", "r"), 0 * A[:1]),
        },
        coords={"r": r},
        attrs={"line7_gamma": 1.7983, "omega": 1.0, "b": 4.0, "radius": 10.0},
    )


def test_runs_carry_stability_over_uncomputed_points():
    """The NaN point takes the stability of the point before it; runs overlap by one point so
    that the drawn segments join."""
    assert stability_runs(toy_branch()) == [(0, 4, True), (3, 6, False), (5, 6, True)]


def test_solid_stable_dashed_unstable():
    ds = toy_branch()
    fig, ax = plt.subplots()
    _branch_lines(ax, ds, ds["gamma"].values, ds["spot_radius"].values)
    styles = [(ln.get_linestyle(), len(ln.get_xdata())) for ln in ax.get_lines()]
    plt.close(fig)
    assert styles == [("-", 4), ("--", 3), ("-", 1)]


def test_branch_figure_writes_png(tmp_path):
    path = tmp_path / "b.png"
    branch_figure(toy_branch(), path)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_omega_figure_curves_end_at_their_fold_dots_with_a_legend_entry(tmp_path):
    """On the folds figure each branch's curve passes through its fold's dot (the sample at
    the fold moved onto the refined fold), and the dots have a legend entry."""
    from pglsolver.figures import superoscillon

    figs = []
    real_save = superoscillon.save
    superoscillon.save = lambda fig, *a, **k: (figs.append(fig), real_save(fig, *a, **k))
    try:
        ds = toy_branch()
        row = {"omega": 1.0, "line7": 1.7983, "folds": [1.799], "gamma_inf": 1.7984}
        superoscillon.omega_figure([ds], [row], tmp_path / "f.png")
    finally:
        superoscillon.save = real_save
    ax = figs[0].axes[0]
    fx = 1.799 - 1.7983
    drawn = [(x, y) for ln in ax.get_lines() for x, y in zip(ln.get_xdata(), ln.get_ydata(),
                                                               strict=True)]  # fmt: skip
    on_curve = [ln for ln in ax.get_lines() if ln.get_marker() in ("None", "", None)
                and np.any(np.isclose(ln.get_xdata(), fx) & np.isclose(ln.get_ydata(), 5.5))]
    assert on_curve  # a branch segment (no marker) ends on the fold
    assert (fx, 5.5) in [(float(x), float(y)) for x, y in drawn]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(lb.startswith("folds") for lb in labels)
