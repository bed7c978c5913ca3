"""docs/numerics.md on what the stationary rule changed in paper_b4: its numbers against the
committed study (docs/paper_b4/points.csv, lines.csv) and the classes of the rule of
NUMERICS_VERSION 4 (docs/stop_rule/paper_b4_v4.csv), and its cost against the same day's run
of that rule (benchmarks/study_profiles)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

ROOT = Path(__file__).resolve().parents[2]
TEXT = " ".join((ROOT / "docs" / "numerics.md").read_text().split())


def stationary_join(study: str, keys: list[str], n: int) -> pd.DataFrame:
    """The classes of the rule of NUMERICS_VERSION 4, docs/stop_rule/<study>_v4.csv (``_old``),
    joined on ``keys`` with the committed study's, docs/<study>/points.csv (``_new``, the
    stationary rule; only the starts the old table has), both of ``n`` points, and with line 7
    of docs/<study>/lines.csv (``above7`` = γ − line 7); the points not applicable or failed
    left out."""
    old = pd.read_csv(ROOT / "docs" / "stop_rule" / f"{study}_v4.csv")
    new = pd.read_csv(ROOT / "docs" / study / "points.csv")
    if "init" in new.columns and "init" not in old.columns:
        new = new[new.init == "noise"].drop(columns="init")
    m = old.merge(new, on=keys, suffixes=("_old", "_new"))
    assert len(m) == len(old) == len(new) == n
    lines = pd.read_csv(ROOT / "docs" / study / "lines.csv")
    on = [k for k in ("b", "omega") if k in lines.columns]
    m = m.merge(lines[[*on, "line7"]], on=on, how="left")
    m["above7"] = m["gamma"] - m["line7"]
    return m[~m["status_old"].isin(["not_applicable", "failed"])]


@pytest.fixture(scope="module")
def both() -> pd.DataFrame:
    return stationary_join("paper_b4", ["omega", "gamma", "init"], 2046)


def _changed(df: pd.DataFrame) -> pd.DataFrame:
    return df[df["pattern_old"] != df["pattern_new"]]


def test_classes_that_change(both):
    noise, iface = both[both.init == "noise"], both[both.init == "interface"]
    assert (len(noise), len(iface)) == (1023, 669)
    ch = _changed(noise)
    assert f"{len(ch)} of the {len(noise)} noise-start cells change class and none" in TEXT
    assert _changed(iface).empty
    up = ch[ch.above7 > 0]
    assert f"Of the {len(ch)}, {len(up)} lie above line 7" in TEXT
    lo, hi, med = up.above7.min(), up.above7.max(), up.above7.median()
    assert f"({lo:.2f}–{hi:.2f} above it, median {med:.2f})" in TEXT
    pairs = up.groupby(["pattern_old", "pattern_new"]).size().to_dict()
    assert pairs == {
        ("labyrinth", "super_oscillons"): 14, ("super_oscillons", "interface"): 8,
        ("decorated_interface", "interface"): 2, ("interface", "flat"): 3,
        ("interface", "super_oscillons"): 3, ("interface", "squares"): 1,
        ("labyrinth", "interface"): 1, ("stripes", "super_oscillons"): 1,
    }  # fmt: skip
    rest = ch[~(ch.above7 > 0)].groupby(["pattern_old", "pattern_new"]).size().to_dict()
    assert rest == {("mixed", "stripes"): 9, ("labyrinth", "interface"): 1}
    assert ch[ch.line7.isna()].omega.tolist() == [0.3]
    assert "9 are `mixed` cells below line 7" in TEXT


def test_labyrinths_above_line_7_and_the_stops(both):
    noise, iface = both[both.init == "noise"], both[both.init == "interface"]
    for col, n, top in (("pattern_old", 33, 0.18), ("pattern_new", 18, 0.12)):
        lab = noise[(noise[col] == "labyrinth") & (noise.above7 > 0)]
        assert len(lab) == n
        assert lab.above7.max() == pytest.approx(top, abs=0.005)
    assert "fall from 33 (up to 0.18 above it) to 18 (up to 0.12)" in TEXT
    page = " ".join((ROOT / "docs" / "paper_b4.md").read_text().split())
    ch = _changed(noise)
    n_up = int((ch.above7 > 0).sum())
    n_lab = len(ch[(ch.pattern_old == "labyrinth") & (ch.pattern_new == "super_oscillons")])
    assert (
        f"{len(ch)} cells of the noise start change class, {n_up} of them above line 7 "
        f"({n_lab} labyrinths become super-oscillons), and none of the interface start; the "
        "labyrinth's cells above line 7 fall from 33 (up to 0.18 above it) to 18 (up to 0.12)"
    ) in page
    for df, words in ((noise, "The noise start's median stop moves from t = {} to {}, its time "
                               "simulated from {} to {} ({:.2f}×)"),
                      (iface, "the interface start's from {} to {} ({:.2f}×)")):  # fmt: skip
        a, b = df.t_reached_old, df.t_reached_new
        vals = [f"{a.median():g}", f"{b.median():g}"]
        if "simulated" in words:
            vals += [f"{a.sum():.0f}", f"{b.sum():.0f}"]
        assert words.format(*vals, b.sum() / a.sum()) in TEXT
    more = int((both.status_new == "provisional").sum() - (both.status_old == "provisional").sum())
    assert f"{more} more points are provisional" in TEXT
    n_noise = int((noise.status_new == "provisional").sum())
    n_iface = int((iface.status_new == "provisional").sum())
    assert f"({n_noise} from noise, {n_iface} from interfaces)" in TEXT


def _wall(profile: dict) -> str:
    minutes, seconds = divmod(round(profile["wall_s"]), 60)
    return f"{minutes} min {seconds} s"


def test_the_cost_is_the_committed_profiles():
    prof = ROOT / "benchmarks" / "study_profiles"
    new = json.loads((prof / "paper_b4_stationary.json").read_text())
    old = json.loads((prof / "paper_b4_sparse.json").read_text())
    assert new["config"] == old["config"] == "config/paper_b4.yaml"
    walls = (_wall(new), _wall(old), new["wall_s"] / old["wall_s"])
    assert (
        "The study took {} on 2 cores against {} with the rule of version 4 on the same day "
        "({:.2f}×;".format(*walls)
        in TEXT
    )
    solves = (new["solve_sum_s"], old["solve_sum_s"], new["solve_sum_s"] / old["solve_sum_s"])
    assert "the points' solves {:.0f} s against {:.0f} s, {:.2f}×;".format(*solves) in TEXT
