"""docs/atlas.md's counts, distances and agreements are those of the committed atlas tables
(docs/atlas/points.csv, atlas_boundaries.csv, atlas_collapse.csv: the noise start's where the
page speaks of it, the interface start's in its own section), and its wall time is the one
quoted elsewhere."""

from __future__ import annotations

import json
import re

import numpy as np
import pandas as pd

from tests.docs.test_quoted_numbers import ROOT, text

DOC = " ".join(text("docs/atlas.md").split())
ALL = pd.read_csv(ROOT / "docs/atlas/points.csv")
POINTS = ALL[ALL.init == "noise"]
INTERFACE = ALL[(ALL.init == "interface") & (ALL.status != "not_applicable")]
FAMILIES = pd.read_csv(ROOT / "docs/atlas/atlas_boundaries.csv")
FAMILIES = FAMILIES[FAMILIES.init == "noise"]
PAIRS = pd.read_csv(ROOT / "docs/atlas/atlas_collapse.csv")
B = sorted(POINTS["b"].unique())


def _count(b: float, cls: str) -> int:
    return int(((POINTS.b == b) & (POINTS.pattern == cls)).sum())


def _family(name: str, edge: str = "enter") -> pd.DataFrame:
    return FAMILIES[(FAMILIES.family == name) & (FAMILIES.edge == edge)]


def _above_line_7(b: float, cls: str) -> str:
    """Points of class ``cls`` above line 7 in plane b ("—" where line 7 exists nowhere)."""
    lines = pd.read_csv(ROOT / "docs/atlas/lines.csv")
    pts = POINTS[POINTS.b == b].merge(lines[lines.b == b], on=["b", "omega"])
    if pts.line7.isna().all():
        return "—"
    return str(int(((pts.gamma > pts.line7) & (pts.pattern == cls)).sum()))


def test_class_counts_per_plane() -> None:
    """Flat and interface points above line 7 and in the whole plane, per b (the table's two
    pairs of columns: the whole plane adds the points where line 7 does not exist)."""
    for b in B:
        row = (f"| {b:g} | {_above_line_7(b, 'flat')} | {_above_line_7(b, 'interface')} | "
               f"{_count(b, 'flat')} | {_count(b, 'interface')} |")  # fmt: skip
        assert row in DOC, row
    stripes = ", ".join(f"{_count(b, 'stripes')} at b = {b:g}" for b in B[1:-1])
    first, last = B[0], B[-1]
    assert (f"{_count(first, 'stripes')} point at b = {first:g}, {stripes} and "
            f"{_count(last, 'stripes')} at b = {last:g}") in DOC  # fmt: skip
    so = ", ".join(str(_count(b, "super_oscillons")) for b in B)
    assert f"Their count by b, from b = {B[0]:g} to {B[-1]:g}: {so}." in DOC
    for b in B:
        row = f"| b = {b:g} | "
        assert row in DOC
        tail = DOC.split(row, 1)[1].split("|")
        for k, sub in ((2, POINTS[POINTS.b == b]), (4, INTERFACE[INTERFACE.b == b])):
            assert float(tail[k]) == np.median(sub.t_reached), (b, k)
            assert int(tail[k + 1]) == int((sub.status == "provisional").sum()), (b, k)


def test_line_1_holds_at_every_b() -> None:
    onset = _family("onset")
    n_omega = POINTS.omega.nunique()
    inside = (onset.gamma_lo <= onset.gamma_theory) & (onset.gamma_theory <= onset.gamma_hi)
    assert inside.all()
    assert onset.groupby("b").size().eq(n_omega).all()
    assert f"({n_omega} of {n_omega} columns each)" in DOC
    med = onset.assign(a=onset.offset.abs()).groupby("b")["a"].median()
    assert f"is {med.min():.3f}–{med.max():.3f}" in DOC


def test_boundaries_above_lines_3_and_7() -> None:
    lab = _family("stripes_to_labyrinth").groupby("b")["offset"].median()
    quoted = [f"{lab[b]:.2g} (b = {b:g})" for b in lab.index]
    assert "by median " + ", ".join(quoted[:-1]) + " and " + quoted[-1] in DOC
    flat = _family("to_flat").groupby("b")["offset"].median().dropna()
    for b, v in flat.items():
        assert re.search(rf"{v:.2f} \((median, )?b = {b:g}\)", DOC), (b, v)
    enter = _family("super_oscillons").groupby("b")["offset"].median().dropna()
    leave = _family("super_oscillons", "leave").groupby("b")["offset"].median().dropna()
    assert f"end {leave.min():.2f}–{leave.max():.2f} above it" in DOC
    begin = re.search(r"They begin (.*?) above line 7", DOC).group(1)
    for v in enter:
        assert f"{v:.2f}" in begin
    # at b = 0.5 line 7 exists from omega ~ 2.03 on (docs/theory.md): the to_flat rows there
    # are measured against it, those below have no line 7
    small = _family("to_flat")[lambda d: d.b == 0.5]
    assert small[small.omega >= 2.2].gamma_theory.notna().all()
    assert small[small.omega < 2.0].gamma_theory.isna().all()


def test_collapse_agreements() -> None:
    a, base = PAIRS["agree"], PAIRS["agree_omega_gamma"]
    assert f"In (ωb, s) the agreement is {a.min():.2f}–{a.max():.2f} per pair of b" in DOC
    assert f"In (ω, γ) it is {base.min():.2f}–{base.max():.2f}" in DOC
    small = PAIRS[PAIRS.b1 <= 1.0]
    better = int((small.agree > small.agree_omega_gamma).sum())
    assert f"agrees better in {better} of the {len(small)} pairs that include b = 0.5 or 1" in DOC
    shared = small.shared_bins
    assert f"share only {shared.min()}–{shared.max()} bins" in DOC
    big = PAIRS[PAIRS.b1 >= 2.0]
    worse = int((big.agree < big.agree_omega_gamma).sum())
    assert f"It agrees worse in {worse} of the {len(big)} pairs among b ≥ 2." in DOC


def test_atlas_time_agrees_wherever_quoted() -> None:
    """README's atlas time is the from-empty run docs/atlas.md measures, and that page's
    efficiency is its committed profile's."""
    measured = re.search(r"\*\*All seven planes from empty: (\d+ min \d+ s) wall", DOC).group(1)
    assert f"| {measured} (" in " ".join(text("README.md").split())
    prof = json.loads((ROOT / "benchmarks/study_profiles/atlas_v5.json").read_text())
    minutes, seconds = divmod(round(prof["wall_s"]), 60)
    assert measured == f"{minutes} min {seconds} s"
    assert f"{prof['efficiency']:.2f} of the two cores' time goes to solving" in DOC


def test_rule_check_table_is_the_committed_results() -> None:
    """docs/resolution.md's check of the rule at b = 0.5, 1, 8: agreement with the reference
    per b and region and the disagreements, counted from docs/resolution/atlas.jsonl."""
    import json

    rows = [json.loads(line) for line in (ROOT / "docs/resolution/atlas.jsonl").open()]
    doc = " ".join(text("docs/resolution.md").split())
    total = agreed = 0
    for b in sorted({r["b"] for r in rows}):
        by: dict[str, dict] = {}
        for r in rows:
            if r["b"] == b:
                by.setdefault(r["setting"], {})[(r["omega"], r["gamma"])] = r
        ref, run = by["ref"], by["n128_split_dt0.1_stop"]
        assert set(ref) == set(run)
        n, agree = len(run), sum(run[k]["pattern"] == ref[k]["pattern"] for k in run)
        total, agreed = total + n, agreed + agree
        per = []
        for region in ("below line 1", "lines 1-3", "lines 3-7", "above line 7"):
            ks = [k for k in run if run[k]["region"] == region]
            per.append(f"{sum(run[k]['pattern'] == ref[k]['pattern'] for k in ks)}/{len(ks)}")
        row = f"| {b:g} | atlas numerics | **{100 * agree / n:.1f} % ({agree}/{n})** | "
        assert row + " | ".join(per) + " |" in doc, row
        for k in run:
            if run[k]["pattern"] != ref[k]["pattern"]:
                assert f"b = {b:g}, (ω, γ) = ({k[0]:g}, {k[1]:g})" in doc or (
                    f"b = {b:g}, ({k[0]:g}, {k[1]:g})" in doc
                ), (b, k)
    assert f"**{agreed} of {total} labels agree.**" in doc


def test_interface_start_by_region() -> None:
    """The interface start's table (per b: above line 7 or where it does not exist, between lines
    3 and 7, straight but provisional there, stripes between lines 2 and 3), the settle times
    above line 7, and the band at b = 1 and 0.5, from docs/atlas/points.csv and lines.csv."""
    lines = pd.read_csv(ROOT / "docs/atlas/lines.csv")
    m = INTERFACE.merge(lines, on=["b", "omega"])
    meds = []
    for b in B:
        g = m[m.b == b]
        up = g[(g.gamma > g.line7) | g.line7.isna()]
        mid = g[(g.gamma > g.line3) & (g.gamma <= g.line7)]
        low = g[(g.gamma >= g.line2) & (g.gamma <= g.line3)]
        assert len(up) + len(mid) + len(low) == len(g)
        still = int(((mid.pattern == "interface") & (mid.status == "provisional")).sum())
        row = (f"| {b:g} | {(up.pattern == 'interface').sum()} of {len(up)} | {len(mid)} | "
               f"{still} | {(low.pattern == 'stripes').sum()} of {len(low)} |")  # fmt: skip
        assert row in DOC, row
        assert set(up.pattern) == {"interface"}
        meds.append(up.t_reached.median())
    assert f"settled by t = {min(meds):g}–{max(meds):g} (median per plane)" in DOC
    assert len(ALL[ALL.status == "not_applicable"]) == 672
    assert "672 of them not applicable" in DOC
    band = m[(m.b == 1.0) & (m.gamma > m.line3) & (m.gamma <= m.line7)].sort_values("omega")
    straight = band[band.pattern == "interface"]
    assert (straight.status == "provisional").all()
    assert list(straight.omega) == [1.8, 2.0, 2.2, 2.4]
    assert list(band[band.pattern == "decorated_interface"].omega) == [2.6, 2.8]
    assert list(band[band.pattern == "stripes"].omega) == [3.0]
    below = (straight.line7 - straight.gamma)
    assert f"({below.min():.2f}–{below.max():.2f} below line 7)" in DOC
    half = m[(m.b == 0.5) & (m.gamma > m.line3) & (m.gamma <= m.line7)]
    assert len(half) == 3
    assert set(half.pattern) == {"interface"}
    assert (half.status == "ok").all()
    assert f"settled at t = {half.t_reached.min():g}–{half.t_reached.max():g})" in DOC
