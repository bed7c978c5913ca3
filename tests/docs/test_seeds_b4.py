"""docs/paper_b4.md, "Chance above line 7": its tables and numbers against the committed
docs/seeds_b4 files (points.csv, fractions.csv, bands.md) and docs/paper_b4/points.csv."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from pglsolver.cube.boundaries import markdown_table
from pglsolver.cube.seeds import pooled_fractions

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs" / "seeds_b4"
SECTION = (ROOT / "docs" / "paper_b4.md").read_text().split("## Chance above line 7")[1]
TEXT = " ".join(SECTION.split())


def _script():
    path = ROOT / "scripts" / "seed_fractions.py"
    spec = importlib.util.spec_from_file_location("seed_fractions", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def cells() -> pd.DataFrame:
    return pd.read_csv(DOCS / "fractions.csv")


@pytest.fixture(scope="module")
def points(cells) -> pd.DataFrame:
    p = pd.read_csv(DOCS / "points.csv")
    return p.merge(cells[["omega", "gamma", "gamma_minus_line7"]], on=["omega", "gamma"])


def test_cells_are_the_points_counted(cells, points):
    """Each cell's fractions, majority and seed_dependent are its four points' classes."""
    for (w, g), seeds in points.groupby(["omega", "gamma"]):
        row = cells[(cells.omega == w) & (cells.gamma == g)].iloc[0]
        counts = seeds["pattern"].value_counts()
        assert row["n_seeds"] == len(seeds) == 4
        for cls, n in counts.items():
            assert row[f"fraction_{cls}"] == pytest.approx(n / 4)
        assert row["seed_dependent"] == int(len(counts) > 1)
        assert row["changing"] == pytest.approx((seeds["change_ratio"] > 1).mean())


def test_bands_file_is_the_cells_pooled(cells):
    """bands.md holds pooled_fractions of fractions.csv in the script's bands."""
    table = markdown_table(pooled_fractions(cells, _script().BANDS))
    assert table in (DOCS / "bands.md").read_text()


def test_quoted_table_rows_are_the_bands(cells):
    """The page's table: per band the cells, the fractions (2 digits) and the cells whose
    seeds disagree."""
    bands = pooled_fractions(cells, _script().BANDS)
    rows = [r for r in SECTION.splitlines() if re.match(r"\| −?\d", r)]
    assert len(rows) == len(bands)
    for line, (_, b) in zip(rows, bands.iterrows(), strict=True):
        cols = [c.strip() for c in line.strip("|").split("|")]
        assert int(cols[1]) == b["cells"]
        for col, cls in zip(cols[2:6], ("flat", "interface", "super_oscillons", "labyrinth"),
                            strict=True):  # fmt: skip
            assert float(col) == pytest.approx(b.get(f"fraction_{cls}", 0.0), abs=0.0051)
        assert int(cols[-1]) == b["seed_dependent_cells"]


def test_quoted_counts(cells, points):
    """19 of 20 cells agree up to 0.25 above line 7, 12 of 20 disagree from 0.25 to 0.6, every
    seed is flat from 0.6 up, 44 of 48 seeds are super-oscillons from 0.1 to 0.25, 20 seeds in
    15 cells still change at the cap (14 of them 0.25-0.45 above line 7)."""
    d = cells["gamma_minus_line7"]
    near = cells[(d >= 0) & (d < 0.25)]
    assert "agree in 19 of 20 cells" in TEXT
    assert (len(near), int((near.seed_dependent == 0).sum())) == (20, 19)
    mid = cells[(d >= 0.25) & (d < 0.6)]
    assert "disagree in 12 of 20 cells" in TEXT
    assert (len(mid), int(mid.seed_dependent.sum())) == (20, 12)
    assert (cells[d >= 0.6]["fraction_flat"] == 1).all()
    band = cells[(d >= 0.1) & (d < 0.25)]
    n_so = int((band.fraction_super_oscillons * band.n_seeds).sum())
    assert f"{n_so} of the {int(band.n_seeds.sum())} seeds from 0.1 to 0.25" in TEXT
    moving = points[points.change_ratio > 1]
    cells_moving = len(moving[["omega", "gamma"]].drop_duplicates())
    assert f"{len(moving)} of the {len(points)} seeds, in {cells_moving} cells" in TEXT
    inner = moving[(moving.gamma_minus_line7 >= 0.25) & (moving.gamma_minus_line7 < 0.45)]
    assert f"{len(inner)} of them 0.25–0.45 above line 7" in TEXT


def test_super_oscillon_edges_and_the_saddle_node(cells):
    """Where every seed is super-oscillons: from about 0.08 above line 7 up to the quoted edges
    per omega; the saddle-node values quoted are docs/theory.md's table interpolated in omega."""
    allso = cells[cells.fraction_super_oscillons == 1]
    tops = allso.groupby("omega")["gamma_minus_line7"].max()
    assert "up to 0.19, 0.21, 0.23 and 0.30 at ω = 0.9, 1.0, 1.1 and 1.2" in TEXT
    np.testing.assert_allclose(tops.to_numpy(), [0.19, 0.21, 0.23, 0.30], atol=0.005)
    assert allso["gamma_minus_line7"].min() == pytest.approx(0.08, abs=0.005)
    theory = (ROOT / "docs" / "theory.md").read_text()
    rows = re.findall(r"^\| ([\d.]+) \| [\d.]+ \| [\d.]+ \(max, \+([\d.e+-]+)\)", theory, re.M)
    om, sn = np.array([[float(a), float(b)] for a, b in rows]).T
    want = np.interp([0.9, 1.0, 1.1, 1.2], om, sn)
    assert "0.22, 0.25, 0.27 and 0.30 above line 7" in TEXT
    np.testing.assert_allclose(want, [0.22, 0.25, 0.27, 0.30], atol=0.005)


def _seed_one_against(table: str, points: pd.DataFrame) -> pd.DataFrame:
    """Seed 1 of the strip (at the cap) joined with a paper_b4 table's noise start (at its stop)
    at the 32 points both have."""
    pb4 = pd.read_csv(ROOT / "docs" / table)
    pb4 = pb4[pb4.init == "noise"]
    both = points[points.seed == 1].merge(pb4, on=["omega", "gamma"], suffixes=("_cap", "_stop"))
    assert len(both) == 32
    return both


def test_seed_one_against_paper_b4_at_its_stop(points):
    """Seed 1 of the strip at the cap against paper_b4's noise start at the same 32 points
    (labels at the stop): all the same under the stationary stop; the 7 that the label-only
    stop of NUMERICS_VERSION 4 made differ, as the page lists them."""
    both = _seed_one_against("paper_b4/points.csv", points)
    assert (both.pattern_cap == both.pattern_stop).all()
    assert "All 32 have the same class." in TEXT
    both = _seed_one_against("stop_rule/paper_b4_v4.csv", points)
    diff = both[both.pattern_cap != both.pattern_stop]
    assert "differed at 7 of the 32" in TEXT
    assert len(diff) == 7
    pairs = sorted(zip(diff.pattern_stop, diff.pattern_cap, strict=True))
    want = [("labyrinth", "super_oscillons")] * 3 + [("super_oscillons", "interface")] * 2
    want += [("decorated_interface", "interface"), ("mixed", "stripes")]
    assert pairs == sorted(want)
    lab = diff[diff.pattern_stop == "labyrinth"]["t_reached"]
    assert (lab.min(), lab.max()) == (70.0, 90.0)
