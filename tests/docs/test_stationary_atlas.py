"""docs/numerics.md and docs/atlas.md on what the stationary rule changed in the atlas's noise
start: their numbers against the committed atlas (docs/atlas/points.csv, lines.csv), the classes
of the rule of NUMERICS_VERSION 4 (docs/stop_rule/atlas_v4.csv) and the profile of the noise
start's run (benchmarks/study_profiles)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from tests.docs.test_stationary_paper_b4 import stationary_join

ROOT = Path(__file__).resolve().parents[2]
TEXT = " ".join((ROOT / "docs" / "numerics.md").read_text().split())
ATLAS = " ".join((ROOT / "docs" / "atlas.md").read_text().split())


@pytest.fixture(scope="module")
def both() -> pd.DataFrame:
    return stationary_join("atlas", ["omega", "gamma", "b"], 2464)


def test_classes_that_change(both):
    ch = both[both.pattern_old != both.pattern_new]
    per_b = ", ".join(f"{b:g}: {n}" for b, n in ch.groupby("b").size().items())
    assert f"{len(ch)} of the 2464 cells change class (b = {per_b})" in TEXT
    up = ch[ch.above7 > 0]
    lo, hi, med = up.above7.min(), up.above7.max(), up.above7.median()
    assert (
        f"{len(up)} of them lie above line 7 ({lo:.2f}–{hi:.2f} above it, median {med:.2f})" in TEXT
    )
    pairs = up.groupby(["pattern_old", "pattern_new"]).size()
    big = {
        ("decorated_interface", "interface"): 82, ("super_oscillons", "interface"): 50,
        ("labyrinth", "super_oscillons"): 25, ("interface", "flat"): 9,
    }  # fmt: skip
    assert {k: int(pairs[k]) for k in big} == big
    assert f"and {len(up) - sum(big.values())} make smaller groups" in TEXT
    rest = ch[~(ch.above7 > 0)]
    below, none = rest[rest.line7.notna()], rest[rest.line7.isna()]
    n_mixed = len(below[(below.pattern_old == "mixed") & (below.pattern_new == "stripes")])
    assert f"Of the other {len(rest)}, {len(below)} lie below line 7 ({n_mixed} `mixed`" in TEXT
    n_small_b = int((none.b == 0.5).sum())
    assert (
        f"and {len(none)} where the atlas draws no line 7, {n_small_b} of them at b = 0.5" in TEXT
    )
    small = none[none.b == 0.5]
    assert set(small.pattern_old) == {"interface"}
    ends = small.groupby("pattern_new").size()
    assert (
        f"all interfaces: {ends['flat']} end flat, {ends['squares']} as shrinking closed domains "
        f'(which the classifier calls "squares") and {ends["super_oscillons"]} as super-oscillons'
    ) in TEXT
    assert "219 of the 2464 cells change class, 179 of them above line 7" in ATLAS


def test_labyrinths_stops_and_cost(both):
    lab = [int(((both[c] == "labyrinth") & (both.above7 > 0)).sum())
           for c in ("pattern_old", "pattern_new")]  # fmt: skip
    assert f"The labyrinth's cells above line 7 fall from {lab[0]} to {lab[1]}." in TEXT
    assert f"the labyrinth's cells above line 7 fall from {lab[0]} to {lab[1]}." in ATLAS
    a, b = both.t_reached_old, both.t_reached_new
    assert (
        f"The median stop moves from t = {a.median():g} to {b.median():g}, the time simulated "
        f"from {a.sum():.0f} to {b.sum():.0f} ({b.sum() / a.sum():.2f}×)"
    ) in TEXT
    prov = [int((both[c] == "provisional").sum()) for c in ("status_old", "status_new")]
    assert f"{prov[1] - prov[0]} more points are provisional ({prov[1]} in all)" in TEXT
    prof = json.loads((ROOT / "benchmarks/study_profiles/atlas_stationary.json").read_text())
    assert prof["config"] == "config/atlas.yaml"
    minutes, seconds = divmod(round(prof["wall_s"]), 60)
    assert (
        f"The study took {minutes} min {seconds} s on 2 cores, efficiency {prof['efficiency']:.2f}"
        in TEXT
    )
