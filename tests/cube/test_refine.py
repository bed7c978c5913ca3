"""Refinement at pattern-class boundaries on synthetic cubes with known class regions."""

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from pglsolver.analysis.patterns import flag_attrs, pattern_code
from pglsolver.cli import main
from pglsolver.cube.read import open_cube
from pglsolver.cube.refine import boundary_edges, locate_boundaries, refine_points
from pglsolver.errors import ParameterError
from pglsolver.io import STATUS_FLAGS, write_atomic
from pglsolver.study.points import AXES, canonical, read_fragment, write_fragment

FLAT, STRIPES, HEX = pattern_code("flat"), pattern_code("stripes"), pattern_code("hexagons")
OMEGA = np.linspace(0.0, 3.0, 7)  # h = 0.5
GAMMA = np.linspace(1.0, 4.0, 7)  # h = 0.5


def truth(omega, gamma, b):
    """Known classes: b = 4 a straight boundary gamma = 1.3 + 0.7 omega (flat below, stripes
    above); b = 2 a disc of hexagons of radius 1.1 about (1.5, 2.5) in flat."""
    omega, gamma = np.broadcast_arrays(omega, gamma)
    if b == 4.0:
        return np.where(gamma < 1.3 + 0.7 * omega, FLAT, STRIPES)
    return np.where(np.hypot(omega - 1.5, gamma - 2.5) < 1.1, HEX, FLAT)


def cube_of(points: pd.DataFrame) -> xr.Dataset:
    """A cube (union grid, missing cells not_run) of classified points, like cube.merge."""
    df = points.copy()
    df["pattern"] = [int(truth(r.omega, r.gamma, r.b)) for r in df.itertuples()]
    df["status"] = STATUS_FLAGS["ok"]
    ds = df.set_index(list(AXES)).to_xarray()
    ds["pattern"] = ds["pattern"].fillna(-1).astype(np.int8)
    ds["status"] = ds["status"].fillna(-1).astype(np.int8)
    ds["pattern"].attrs = flag_attrs()
    return ds.transpose(*AXES)


def grid_points(omega, gamma, bs=(4.0, 2.0), seeds=(1, 2)) -> pd.DataFrame:
    idx = pd.MultiIndex.from_product(
        [omega, gamma, list(bs), [0.0], [0.0], ["noise"], list(seeds)], names=list(AXES)
    )
    return idx.to_frame(index=False)


@pytest.fixture
def coarse(tmp_path):
    path = tmp_path / "cube.nc"
    write_atomic(cube_of(grid_points(OMEGA, GAMMA)), path)
    return open_cube(path)


def _existing(cube):
    df = cube[["status"]].load().to_dataframe().reset_index()
    df = df[df["status"] != -1]
    return {tuple(r) for r in df[list(AXES)].itertuples(index=False)}


def test_new_points_only_on_boundary_edges_and_never_existing(coarse):
    new = refine_points(coarse, levels=1)
    edges = boundary_edges(coarse)
    assert len(edges) > 0
    assert (edges["pattern_lo"] != edges["pattern_hi"]).all()
    # one midpoint per boundary edge (the edges are distinct, so are their midpoints)
    assert len(new) == len(edges)
    existing = _existing(coarse)
    assert not {tuple(r) for r in new[list(AXES)].itertuples(index=False)} & existing
    assert not new.duplicated().any()
    for r in new.itertuples():
        on_omega = np.isclose(GAMMA, r.gamma).any() and not np.isclose(OMEGA, r.omega).any()
        on_gamma = np.isclose(OMEGA, r.omega).any() and not np.isclose(GAMMA, r.gamma).any()
        assert on_omega != on_gamma  # a midpoint of exactly one grid edge
        h = 0.25
        if on_omega:
            lo, hi = truth(r.omega - h, r.gamma, r.b), truth(r.omega + h, r.gamma, r.b)
        else:
            lo, hi = truth(r.omega, r.gamma - h, r.b), truth(r.omega, r.gamma + h, r.b)
        assert lo != hi  # its two grid neighbours differ in class
    # both seeds and both b slices are refined, each with its own boundary
    assert set(new["seed"]) == {1, 2}
    assert set(new["b"]) == {2.0, 4.0}
    assert len(new[new.b == 2.0]) != len(new[new.b == 4.0])


def test_levels_give_2n_minus_1_points_per_edge_canonically_rounded(coarse):
    edges = boundary_edges(coarse)
    new = refine_points(coarse, levels=2)
    assert len(new) == 3 * len(edges)
    for a in ("omega", "gamma"):
        np.testing.assert_array_equal(new[a], canonical(np.r_[coarse[a].values, new[a]])[7:])
    assert (np.round(new["omega"] / 0.125, 9) % 1 == 0).all()  # on the quarter grid


def test_refined_boundary_as_accurate_as_uniform_fine_grid_with_fewer_points(tmp_path):
    """Two bisection rounds (and one levels=2 round) locate the b = 4 line gamma = 1.3 + 0.7
    omega along every coarse grid line as well as a uniform grid of spacing h/4."""
    pts = grid_points(OMEGA, GAMMA, bs=(4.0,), seeds=(1,))
    cube = cube_of(pts)
    for _ in range(2):
        new = refine_points(cube, levels=1)
        assert not new.empty
        pts = pd.concat([pts, new], ignore_index=True)
        assert not pts.duplicated().any()  # no round repeats a point
        cube = cube_of(pts)
    one_round = cube_of(pd.concat([grid_points(OMEGA, GAMMA, (4.0,), (1,)),
                                   refine_points(cube_of(grid_points(OMEGA, GAMMA, (4.0,), (1,))),
                                                 levels=2)]))  # fmt: skip
    fine = cube_of(grid_points(np.linspace(0, 3, 25), np.linspace(1, 4, 25), (4.0,), (1,)))

    def errors(c):
        om = locate_boundaries(c, "omega")  # at fixed gamma: omega_b = (gamma - 1.3)/0.7
        om = om[np.isclose(om["gamma"].to_numpy()[:, None], GAMMA).any(axis=1)]
        e_om = np.abs(om["position"] - (om["gamma"] - 1.3) / 0.7)
        ga = locate_boundaries(c, "gamma")  # at fixed omega: gamma_b = 1.3 + 0.7 omega
        ga = ga[np.isclose(ga["omega"].to_numpy()[:, None], OMEGA).any(axis=1)]
        e_ga = np.abs(ga["position"] - (1.3 + 0.7 * ga["omega"]))
        return len(om), len(ga), max(e_om.max(), e_ga.max()), max(om.error.max(), ga.error.max())

    n_om, n_ga, err_fine, br_fine = errors(fine)
    for c in (cube, one_round):
        m_om, m_ga, err, bracket = errors(c)
        assert (m_om, m_ga) == (n_om, n_ga)  # the same coarse lines cross the boundary
        assert bracket == pytest.approx(br_fine)  # bracket h/8 = 0.0625, as on the fine grid
        assert err <= bracket + 1e-12
        assert err <= err_fine + 1e-12
    n_refined = int((cube["status"] != -1).sum())
    assert n_refined < 0.25 * fine["status"].size  # 625 uniform points
    # the coarse grid alone is 4x worse
    assert errors(cube_of(grid_points(OMEGA, GAMMA, (4.0,), (1,))))[3] == pytest.approx(0.25)


def test_failed_points_are_not_bridged(tmp_path):
    pts = grid_points(OMEGA, GAMMA, bs=(4.0,), seeds=(1,))
    cube = cube_of(pts)
    # fail a point on the boundary: gamma = 2.5, omega = 1.5 (1.3 + 0.7*1.5 = 2.35 < 2.5: stripes)
    sel = dict(omega=1.5, gamma=2.5, b=4.0, q=0.0, Phi=0.0, init="noise", seed=1)
    cube["status"].loc[sel] = STATUS_FLAGS["failed"]
    cube["pattern"].loc[sel] = -1
    new = refine_points(cube)
    row = new[(new.gamma == 2.5)]
    assert 1.5 not in set(row.omega)  # the failed point is not proposed again
    assert 1.25 not in set(row.omega)
    assert 1.75 not in set(row.omega)


def test_fragment_round_trip_and_format(coarse, tmp_path):
    new = refine_points(coarse)
    path = write_fragment(new, tmp_path / "refine.yaml", source="cube.nc", levels=1)
    text = path.read_text()
    assert text.startswith("# pgl refine:")
    first = text.splitlines()[4]
    assert first.startswith("- {omega: ")
    assert first.endswith("init: noise, seed: 1}")
    back = read_fragment(path)
    pd.testing.assert_frame_equal(back, new)


def test_cli_refine(coarse, tmp_path, capsys):
    src = coarse.encoding.get("source")
    out = tmp_path / "r.yaml"
    assert main(["refine", src, "--levels", "1", "-o", str(out)]) == 0
    assert f"{len(refine_points(coarse))} new points" in capsys.readouterr().out
    assert len(read_fragment(out)) == len(refine_points(coarse))
    assert main(["refine", str(tmp_path / "none.nc"), "-o", str(tmp_path / "s.yaml")]) == 2
    assert "pgl refine: error:" in capsys.readouterr().err



def test_bad_levels(coarse):
    with pytest.raises(ParameterError, match="levels"):
        refine_points(coarse, levels=0)


def test_provisional_points_count_as_solved(tmp_path):
    """A provisional point (its label still changing at the cap) has a final field and a class:
    its edges are refined like an ok point's (docs/drift_and_refine.md says so); a not
    applicable point (no start state) is on the line without a class, like a failed one."""
    pts = grid_points(OMEGA, GAMMA, bs=(4.0,), seeds=(1,))
    # along gamma = 2.5 the class changes between omega = 1.5 (stripes) and 2.0 (flat)
    sel = dict(omega=1.5, gamma=2.5, b=4.0, q=0.0, Phi=0.0, init="noise", seed=1)
    ok = refine_points(cube_of(pts))
    assert 1.75 in set(ok[ok.gamma == 2.5].omega)
    prov = cube_of(pts)
    prov["status"].loc[sel] = STATUS_FLAGS["provisional"]
    new = refine_points(prov)
    assert 1.75 in set(new[new.gamma == 2.5].omega)
    pd.testing.assert_frame_equal(new, ok)
    na = cube_of(pts)
    na["status"].loc[sel] = STATUS_FLAGS["not_applicable"]
    na["pattern"].loc[sel] = -1
    row = refine_points(na)
    assert not {1.25, 1.75} & set(row[row.gamma == 2.5].omega)
