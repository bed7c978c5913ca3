"""hysteresis.png of a synthetic sweep at ω = 1, b = 4 over γ = 1.40 … 1.50 (issue 13): the theory
lines are those of the sweep figure (one implementation), at the analytic γ of pglsolver.theory,
and each branch is labelled with the start its first point's state file records."""

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.figures import hysteresis_plot, phase_diagram
from pglsolver.io import STATUS_FLAGS
from pglsolver.theory import line1, line2, line3, line4, line5, line6, line7
from pglsolver.theory.sampling import sampled_phase_lines

GAMMA = [1.40, 1.42, 1.44, 1.46, 1.48, 1.50]


def sweep_cube(start: bool = True) -> xr.Dataset:
    """Stripes up; hexagons down from 1.46 on; the down-sweep started from hexagons."""
    coords = {"sweep": ["up", "down"], "omega": [1.0], "gamma": GAMMA, "b": [4.0], "q": [0.0],
              "Phi": [0.0], "init": ["noise"], "seed": [1]}  # fmt: skip
    shape = tuple(len(v) for v in coords.values())
    dims = tuple(coords)
    pat = np.full(shape, PATTERN_FLAGS["stripes"], np.int8)
    pat[1, 0, 3:] = PATTERN_FLAGS["hexagons"]
    ds = xr.Dataset(
        {
            "pattern": (dims, pat),
            "status": (dims, np.full(shape, STATUS_FLAGS["ok"], np.int8)),
            "confidence": (dims, np.ones(shape)),
            "mean_abs2": (dims, np.full(shape, 0.1)),
        },
        coords=coords,
    )
    if start:
        s = np.full(shape, "continued:elsewhere", object)
        s[0, 0, 0], s[1, 0, -1] = "noise", "hexagons"
        ds["start"] = (dims, s)
    return ds.assign_attrs(study="synthetic")


@pytest.fixture(scope="module")
def theory() -> dict:
    """The sampled lines at ω = 1, b = 4, as the workflow's theory files hold them."""
    return {4.0: sampled_phase_lines(np.array([1.0]), 4.0, line7_points=1)}


def vertical(ax) -> list[float]:
    """The x of the vertical lines of ``ax`` (not the data lines of a sweep figure)."""
    xs = [np.asarray(ln.get_xdata(), float) for ln in ax.lines]
    return sorted(float(x[0]) for x in xs if x.size == 2 and x[0] == x[1])


def test_theory_lines_are_the_sweep_figures_at_the_analytic_gamma(tmp_path, theory):
    ds = sweep_cube()
    fig = hysteresis_plot(ds, tmp_path / "h.png", dpi=50)  # lines sampled here
    ax = fig.axes[0]
    lines = (line1, line2, line3, line4, line5, line6, line7)
    inside = sorted(
        g for g in (float(np.ravel(f(1.0, 4.0))[0]) for f in lines) if 1.40 <= g <= 1.50
    )
    assert len(inside) == 4  # lines 2, 5, 4, 3; line 6 = 1.516 lies beyond the sweep
    np.testing.assert_allclose(vertical(ax), inside, rtol=1e-6)
    top = phase_diagram(ds, tmp_path / "p.png", dpi=50, theory=theory).axes[0]
    np.testing.assert_allclose(vertical(ax), vertical(top), rtol=0, atol=0)
    given = hysteresis_plot(ds, tmp_path / "g.png", dpi=50, theory=theory).axes[0]
    assert vertical(given) == vertical(ax)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert {"2: s = 1", "3: s = s_c", "4: s_c - eps_R", "5: s_c - eps_B"} <= set(labels)
    assert not any(lb.startswith("6:") for lb in labels)


def test_branches_are_labelled_with_their_recorded_start(tmp_path, theory):
    fig = hysteresis_plot(sweep_cube(), tmp_path / "h.png", dpi=50, theory=theory)
    ax = fig.axes[0]
    ticks = [t.get_text() for t in ax.get_yticklabels()]
    assert ticks == ["up\nfrom noise", "down\nfrom hexagons"]
    assert "branches differ at gamma = 1.46, 1.48, 1.5" in ax.get_title()
    # every cell's name sits inside the axes, the half cells at the ends too
    xlo, xhi = ax.get_xlim()
    names = [t for t in ax.texts if t.get_text() in ("stripes", "hexagons")]
    assert len(names) == 2 * len(GAMMA)
    assert all(xlo < t.get_position()[0] < xhi for t in names)
    old = hysteresis_plot(sweep_cube(start=False), tmp_path / "o.png", dpi=50, theory=theory)
    assert [t.get_text() for t in old.axes[0].get_yticklabels()] == ["up", "down"]


def test_a_cube_without_sweep_is_refused(tmp_path):
    with pytest.raises(ValueError, match="no sweep"):
        hysteresis_plot(sweep_cube().isel(sweep=0, drop=True), tmp_path / "x.png")
