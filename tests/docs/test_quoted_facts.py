"""Facts the docs quote about results — counts, distances, listings, times, the test count — are
those of the committed data (docs/default/points.csv and boundaries.csv, docs/paper_b4/
boundaries.csv), of the shipped configs and of this package; and every committed picture is
stamped with the numerics and classifier versions and config it was made with, which must be
this code's (a picture older than the code that made it fails here until it is redrawn with
scripts/docs_pictures.py)."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml
from PIL import Image

from pglsolver import NUMERICS_VERSION
from pglsolver.analysis.classify import CLASSIFIER_VERSION
from pglsolver.analysis.patterns import PATTERN_FLAGS
from pglsolver.figures.style import PROVENANCE_KEYS, config_hash
from pglsolver.io import STATUS_FLAGS
from pglsolver.study.config import load_config
from pglsolver.theory.lines import line1, line3
from tests.docs.test_quoted_numbers import ROOT, text

POINTS = pd.read_csv(ROOT / "docs/default/points.csv")
BOUNDS = pd.read_csv(ROOT / "docs/default/boundaries.csv")
#: Line 7 at each ω of the default study, from its theory file (the line its picture draws).
LINE7 = pd.read_csv(ROOT / "docs/default/lines.csv").set_index("omega")["line7"]

#: Committed pictures made before pictures were stamped, each with what redraws it. Keep this
#: short: a picture leaves it when it is redrawn (and then must stay current).
UNSTAMPED = {
    "docs/density_patterns.png": "the density runs of docs/density.md",
    "docs/figures/refined_gallery.png": "the refined study of docs/figures.md",
    "docs/figures/refined_phase_diagram.png": "as refined_gallery.png",
}


def pictures() -> list[str]:
    return sorted(str(p.relative_to(ROOT)) for p in (ROOT / "docs").rglob("*.png"))


@pytest.mark.parametrize("rel", pictures())
def test_committed_picture_is_as_new_as_the_code(rel: str) -> None:
    """A stamped picture carries this package's numerics and classifier versions and the hash
    of its study's shipped config (config/<study>.yaml, validated); an unstamped one must be
    on the short UNSTAMPED list."""
    meta = Image.open(ROOT / rel).info
    if "numerics_version" not in meta:
        assert rel in UNSTAMPED, f"{rel} carries no provenance stamp: redraw it"
        return
    assert rel not in UNSTAMPED, f"{rel} is stamped now: take it off UNSTAMPED"
    assert set(PROVENANCE_KEYS) <= set(meta), rel
    assert meta["numerics_version"] == NUMERICS_VERSION, (
        f"{rel} was made with numerics_version {meta['numerics_version']}; this code has "
        f"{NUMERICS_VERSION}: redraw it from a fresh run"
    )
    assert meta["classifier_version"] == CLASSIFIER_VERSION, rel
    if meta["study"] != "none":
        shipped = ROOT / "config" / f"{meta['study']}.yaml"
        if meta["study"] == "default":
            shipped = ROOT / "config" / "config.yaml"
        assert meta["config_hash"] == config_hash(load_config(str(shipped))), (
            f"{rel} was made with another config than {shipped.name}: redraw it"
        )


def test_unstamped_list_names_only_committed_pictures() -> None:
    assert set(UNSTAMPED) <= set(pictures())


def test_config_hash_is_the_hash_of_the_validated_config() -> None:
    """Equal configs (also written in another key order) hash alike, others differ."""
    cfg = load_config(str(ROOT / "config" / "config.yaml"))
    again = dict(reversed(list(cfg.items())))
    assert config_hash(cfg) == config_hash(again)
    other = {**cfg, "numerics": {**cfg["numerics"], "dt": cfg["numerics"]["dt"] / 2}}
    assert config_hash(other) != config_hash(cfg)
    assert config_hash(None) == "none"
    # the folder the results go to is not a setting of them (a benchmark's copy of a study)
    assert config_hash({**cfg, "results": "elsewhere/default"}) == config_hash(cfg)


def test_config_hash_ignores_settings_left_at_their_defaults() -> None:
    """A key the schema gains later, with a default, must not invalidate the stamps of
    pictures made before: a setting written out at its default hashes as one left out."""
    from pglsolver.study.schema import non_default

    raw = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg = load_config(str(ROOT / "config" / "config.yaml"))
    spelled = load_config({**raw, "numerics": {**raw.get("numerics", {}), "precision": "float64"}})
    assert config_hash(spelled) == config_hash(cfg)
    assert "precision" not in non_default(cfg).get("numerics", {})
    single = load_config({**raw, "numerics": {**raw.get("numerics", {}), "precision": "float32"}})
    assert non_default(single)["numerics"]["precision"] == "float32"
    assert config_hash(single) != config_hash(cfg)


# --- the default study: docs/default.md's region-by-region text against docs/default/*.csv -


def _lines(omega: float) -> dict[int, float]:
    om = np.array([omega])
    return {1: float(line1(om, 4.0)[0]), 3: float(line3(om, 4.0)[0])}


def test_default_counts_and_provisional_points() -> None:
    """112 points, 7 provisional (6 %): six within 0.05 of line 1 or line 3, one interface 0.31
    above line 7 (a shrinking domain); two mixed cells."""
    readme = text("docs/default.md")
    cfg = load_config(str(ROOT / "config" / "config.yaml"))
    assert len(POINTS) == 8 * 14 == cfg["grid"]["omega"]["num"] * cfg["grid"]["gamma"]["num"]
    prov = POINTS[POINTS.status == "provisional"]
    share = round(100 * len(prov) / len(POINTS))
    assert f"{len(prov)} of the {len(POINTS)} points ({share} %) are provisional" in readme
    near = [min(abs(p.gamma - _lines(p.omega)[1]), abs(p.gamma - _lines(p.omega)[3])) < 0.05
            for _, p in prov.iterrows()]  # fmt: skip
    assert sum(near) == 6
    assert "six within 0.05 of line 1 or line 3" in readme
    (far,) = [p for (_, p), n in zip(prov.iterrows(), near, strict=True) if not n]
    above7 = far.gamma - LINE7[far.omega]
    assert far.pattern == "interface"
    assert f"one interface {above7:.2f} above line 7 whose domain was still shrinking" in readme
    mixed = POINTS[POINTS.pattern == "mixed"]
    assert sorted(zip(mixed.omega, mixed.gamma, strict=True)) == [(1.75, 1.5), (1.75, 2.3)]
    assert "`mixed` at ω = 1.75 (γ = 1.5)" in readme
    assert "a second `mixed` cell (γ = 2.3, just above line 3)" in readme


def test_default_below_and_just_above_line_1() -> None:
    """Every point below line 1 is none; the first change along γ lies 0.005–0.09 from line 1,
    to the classes docs/default.md names."""
    readme = text("docs/default.md")
    below = [p for _, p in POINTS.iterrows() if p.gamma < _lines(p.omega)[1]]
    assert below
    assert {p.pattern for p in below} == {"none"}
    first = BOUNDS[BOUNDS.class_lo == "none"].sort_values("gamma_lo").groupby("omega").first()
    d = first.distance.abs()
    assert f"{d.min():.1g}–{d.max():.1g} from the line" in readme
    assert (first.line == 1).all()
    above = dict(first.class_hi)
    assert {o for o, c in above.items() if c == "stripes"} == {0.5, 0.75, 1.0, 1.25, 1.5, 2.0}
    assert above[1.75] == "mixed"
    assert above[0.25] == "labyrinth"
    assert "stripes at ω = 0.5–1.5 and 2" in readme


def test_default_stripes_to_labyrinth_above_line_6() -> None:
    """The stripes -> labyrinth change at ω = 1, 1.25, 1.5, 2: 0.006–0.094 above line 6; at
    ω = 0.5, 0.75 the cell just above line 7 is an interface and a labyrinth."""
    sl = BOUNDS[(BOUNDS.class_lo == "stripes") & (BOUNDS.class_hi == "labyrinth")]
    six = sl[sl.line == 6]
    assert sorted(six.omega) == [1.0, 1.25, 1.5, 2.0]
    above = -six.distance  # distance = line - midpoint
    assert (above > 0).all()
    assert f"lies {above.min():.1g}–{above.max():.2g} above line 6" in text("docs/default.md")
    for omega, name in ((0.5, "an interface"), (0.75, "a labyrinth")):
        col = POINTS[np.isclose(POINTS.omega, omega)]
        first = col[col.gamma > LINE7[omega]].sort_values("gamma").iloc[0]
        assert first.pattern == name.split()[1]
        d = first.gamma - LINE7[omega]
        assert f"{name} at ω = {omega:g} ({d:.2f} above" in text("docs/default.md")


def test_default_above_line_7() -> None:
    """Super-oscillons at ω ≥ 1.25 and 0.19–0.39 above line 7; one decorated interface, at
    ω = 1, γ = 1.9, settled at t = 350 of the cap 400; otherwise flat and interfaces."""
    doc = " ".join(text("docs/default.md").split())
    pts = POINTS.copy()
    pts["above7"] = pts.gamma - LINE7[pts.omega].to_numpy()
    up = pts[pts.above7 > 0]
    so = up[up.pattern == "super_oscillons"]
    assert so.omega.min() == 1.25
    assert f"at ω ≥ 1.25, {so.above7.min():.2f}–{so.above7.max():.2f} above line 7" in doc
    (dec,) = [p for _, p in up.iterrows() if p.pattern == "decorated_interface"]
    assert (dec.omega, dec.gamma, dec.status, dec.t_reached) == (1.0, 1.9, "ok", 350.0)
    assert f"(ω = 1, γ = 1.9, {dec.above7:.2f} above line 7)" in doc
    assert "it settled at t = 350, stationary up to the cap" in doc
    others = set(up.pattern) - {"super_oscillons", "decorated_interface"}
    assert others == {"flat", "interface", "labyrinth"}
    lab = up[up.pattern == "labyrinth"]
    assert f"Labyrinths reach up to {lab.above7.max():.2f} above line 7" in doc


# --- paper_b4: the boundaries quoted from docs/paper_b4/boundaries.csv ------------------------


def test_paper_b4_line_1_distances() -> None:
    """25 none -> stripes boundaries from noise; the quoted median is the absolute one, and the
    signed median is quoted as such."""
    b = pd.read_csv(ROOT / "docs/paper_b4/boundaries.csv")
    s = b[(b.class_lo == "none") & (b.class_hi == "stripes") & (b.init == "noise")]
    d = s.distance
    signed = f"{np.median(d):.3f}".replace("-", "−")
    phrase = (f"{len(s)} boundaries, median absolute distance {np.median(d.abs()):.2g} (as many "
              f"above the line as below: signed median {signed}), all within "
              f"{d.abs().max():.2g}")  # fmt: skip
    assert phrase in text("docs/paper_b4.md")
    assert f"{int(s.inside.sum())} of {len(s)} within one grid step" in text("docs/paper_b4.md")


def _b4_points() -> pd.DataFrame:
    """docs/paper_b4/points.csv with lines 1-7 at each point's ω (docs/paper_b4/lines.csv)."""
    pts = pd.read_csv(ROOT / "docs/paper_b4/points.csv")
    return pts.merge(pd.read_csv(ROOT / "docs/paper_b4/lines.csv"), on="omega")


def _counts(sub: pd.DataFrame) -> str:
    """"flat 369, stripes 243, ...": class counts, largest first (ties by name)."""
    c = sub.pattern.str.replace("_", " ").value_counts()
    items = sorted(c.items(), key=lambda kv: (-kv[1], kv[0]))
    return ", ".join(f"{name} {n}" for name, n in items)


def test_paper_b4_counts_are_the_committed_points() -> None:
    """docs/paper_b4.md's counts per start and region, from docs/paper_b4/points.csv."""
    pts = _b4_points()
    doc = text("docs/paper_b4.md")
    noise = pts[pts.init == "noise"]
    iface = pts[(pts.init == "interface") & (pts.status != "not_applicable")]
    na = pts[(pts.init == "interface") & (pts.status == "not_applicable")]
    assert f"**Result from noise** ({len(noise)} points): {_counts(noise)}." in doc
    assert (f"**Result from two interfaces** (right panel; {len(iface)} points with flat "
            f"states): {_counts(iface)}.") in doc  # fmt: skip
    assert f"Not applicable: {len(na)}," in doc
    assert (na.status == "not_applicable").all()
    # above line 7, and at small ω where lines 3-7 do not exist
    above = iface[(iface.gamma > iface.line7) | iface.line7.isna()]
    assert set(above.pattern) == {"interface"}
    assert f"all {len(above)} points keep their straight walls" in doc
    same = noise.merge(above[["omega", "gamma"]], on=["omega", "gamma"])
    assert f"From noise the same points end {_counts(same)}." in doc
    mid = iface[(iface.gamma > iface.line3) & (iface.gamma <= iface.line7)]
    assert f"**Between lines 3 and 7: interfaces are unstable.** {len(mid)} points." in doc
    agree = noise.merge(mid, on=["omega", "gamma"], suffixes=("_n", "_i"))
    agree = int((agree.pattern_n == agree.pattern_i).sum())
    assert f"Noise and interface starts agree on {agree} of the {len(mid)}" in " ".join(doc.split())
    low = iface[(iface.gamma >= iface.line2) & (iface.gamma <= iface.line3)]
    assert set(low.pattern) == {"stripes"}
    assert f"stripes from both starts at all {len(low)} points" in doc
    assert len(above) + len(mid) + len(low) == len(iface)  # the regions cover the start
    prov_n = int((noise.status == "provisional").sum())
    prov_i = int((iface.status == "provisional").sum())
    assert f"Provisional (still changing at the cap): {prov_n} (" in doc
    assert f"Provisional: {prov_i}." in doc


# --- listings, times and counts -------------------------------------------------------------


def _listings() -> list[str]:
    """The ``ncdump -h`` excerpts of a cube quoted in README.md and docs/*.md."""
    out = []
    for doc in ("README.md", *sorted(str(p.relative_to(ROOT)) for p in ROOT.glob("docs/*.md"))):
        raw = (ROOT / doc).read_text()
        out += [m for m in re.findall(r"```text\n(.*?)```", raw, re.S)
                if "pattern:flag_meanings" in m]  # fmt: skip
    return out


def test_cube_listings_are_the_default_cube_of_this_code() -> None:
    """Dimensions from config/config.yaml, this code's numerics_version, the flag values and
    meanings of pattern and status, and the status counts of docs/default/points.csv."""
    cfg = load_config(str(ROOT / "config" / "config.yaml"))
    n = cfg["mesh"]["N"]
    dims = (f"omega = {cfg['grid']['omega']['num']} ; gamma = {cfg['grid']['gamma']['num']} ; "
            f"b = 1 ; q = 1 ; Phi = 1 ; init = 1 ; seed = 1 ; y = {n} ; x = {n} ;")  # fmt: skip
    listings = _listings()
    assert len(listings) == 1  # docs/workflow.md's
    counts = dict.fromkeys(STATUS_FLAGS, 0)
    counts.update(POINTS.status.value_counts().to_dict())
    for listing in listings:
        flat = " ".join(listing.split())
        assert dims in flat
        assert f"(numerics_version {NUMERICS_VERSION})" in flat
        assert " ".join(PATTERN_FLAGS) in flat
        assert f'status:flag_meanings = "{" ".join(STATUS_FLAGS)}"' in flat
        if "status counts" in flat:
            assert f"status counts: {json.dumps(counts)}" in flat
    assert f':numerics_version = "{NUMERICS_VERSION}"' in text("docs/cli.md")  # a run file's


def test_study_times_agree_wherever_quoted() -> None:
    """The paper_b4 study's cost is the one measured in docs/paper_b4.md, wherever it is
    quoted; the default study's time is the same in the quickstart and in docs/performance.md."""
    measured = re.search(r"\*\*(\d+ min \d+ s)\*\* wall", text("docs/paper_b4.md")).group(1)
    for doc in ("README.md", "docs/workflow.md"):
        assert f"{measured} on" in text(doc), doc
        assert "about 13 minutes" not in text(doc)
    readme = text("README.md")
    quick = re.search(r"The study alone took (\d+(?:–\d+)?) s on 2 cores", readme).group(1)
    assert f"The default study takes {quick} s on 2 cores" in text("docs/performance.md")


@pytest.mark.slow
def test_quoted_test_count_is_the_collected_count() -> None:
    """README's test count is pytest's collected count, within 3 % (tests are added often;
    the tolerance keeps the line from failing on every new test, not on a stale count)."""
    quoted = int(re.search(r"\((\d+) tests\)", text("README.md")).group(1))
    proc = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p",
                           "no:xdist", str(ROOT / "tests")], capture_output=True, text=True,
                          cwd=ROOT, timeout=600)  # fmt: skip
    got = int(re.search(r"(\d+) tests? collected", proc.stdout).group(1))
    assert abs(got - quoted) <= 0.03 * got, f"README says {quoted} tests, pytest collects {got}"


def test_quoted_bad_input_count_is_the_suite_s() -> None:
    from tests.cli.bad_inputs import CASES

    assert f"**{len(CASES)} command lines**" in text("docs/bad_inputs.md")


def test_paper_b4_labyrinth_boundaries() -> None:
    """stripes -> labyrinth 0.004–0.18 (median 0.056) above line 6; labyrinth ->
    super-oscillons 0.04–0.23 (median 0.16) above line 7 in 19 columns (ω = 0.4–2.5)."""
    b = pd.read_csv(ROOT / "docs/paper_b4/boundaries.csv")
    b = b[b.init == "noise"]
    sl = b[(b.class_lo == "stripes") & (b.class_hi == "labyrinth")]
    assert set(sl.line) == {6}
    up = -sl.distance  # distance = line - midpoint: negative above the line
    assert f"{up.min():.1g}–{up.max():.2g} " in text("docs/paper_b4.md")
    assert f"(median {np.median(up):.2g}) above line 6" in text("docs/paper_b4.md")
    ls = b[(b.class_lo == "labyrinth") & (b.class_hi == "super_oscillons")]
    assert set(ls.line) == {7}
    up = -ls.distance
    phrase = f"{up.min():.1g}–{up.max():.2g} (median {np.median(up):.2g}) above line 7"
    assert phrase in text("docs/paper_b4.md")
    where = f"in {len(ls)} columns (ω = {ls.omega.min():g}–{ls.omega.max():g})"
    assert where in text("docs/paper_b4.md")


def test_resolution_float32_table_is_the_committed_results() -> None:
    """docs/resolution.md's single-precision table: agreement with the reference and with the
    float64 setting (label, status, stop time), counted from docs/resolution/*.jsonl."""
    f32, f64 = "n128_split_dt0.1_stop_f32", "n128_split_dt0.1_stop"
    for start, name in (("noise", "results"), ("interface", "interface")):
        rows = [json.loads(line) for line in (ROOT / f"docs/resolution/{name}.jsonl").open()]
        by: dict[str, dict] = {}
        for r in rows:
            by.setdefault(r["setting"], {})[(r["omega"], r["gamma"])] = r
        ref, a, b = by["ref"], by[f64], by[f32]
        assert set(a) == set(b) == set(ref)
        n = len(b)
        agree = sum(b[k]["pattern"] == ref[k]["pattern"] for k in b)
        same = [sum(a[k][f] == b[k][f] for k in b) for f in ("pattern", "status", "t_reached")]
        row = (f"| {start} | {f32} | {100 * agree / n:.1f} % ({agree}/{n}) | "
               f"{same[0]}/{n} | {same[1]}/{n} | {same[2]}/{n} |")  # fmt: skip
        assert row in text("docs/resolution.md"), row


def test_numerics_version_is_the_code_s() -> None:
    """docs/numerics.md names this code's numerics version (not a history that stops short)."""
    assert f"This code's `NUMERICS_VERSION` is {NUMERICS_VERSION}" in text("docs/numerics.md")


def test_paper_b4_high_omega_above_line_7() -> None:
    """docs/paper_b4.md's sentence on ω ≥ 2.3 from noise: at ω = 2.3–2.5 the labyrinth ends
    0.11–0.18 above line 7 with super-oscillons above it up to γ = 4; at ω = 2.6 labyrinths reach
    γ = 4 above line 7; from ω = 2.7 line 7 lies above the grid."""
    pts = _b4_points()
    noise = pts[(pts.init == "noise") & (pts.gamma > pts.line7)]
    ends = []
    for om in (2.3, 2.4, 2.5):
        col = noise[np.isclose(noise.omega, om)].sort_values("gamma")
        lab = col[col.pattern == "labyrinth"]
        above = col[col.gamma > lab.gamma.max() + 1e-9]
        assert set(above.pattern) == {"super_oscillons"}, om
        assert np.isclose(above.gamma.max(), 4.0)
        ends.append(lab.gamma.max() - lab.line7.iloc[0])
    col = noise[np.isclose(noise.omega, 2.6)]
    assert set(col.pattern) == {"labyrinth"}
    assert np.isclose(col.gamma.max(), 4.0)
    lines = pd.read_csv(ROOT / "docs/paper_b4/lines.csv")
    assert (lines[lines.omega >= 2.65].line7 > 4.0).all()
    doc = " ".join(text("docs/paper_b4.md").split())
    assert (f"At ω = 2.3–2.5 the labyrinth ends {min(ends):.2f}–{max(ends):.2f} above line 7 and "
            "super-oscillons fill the grid above it up to γ = 4; at ω = 2.6 the labyrinth "
            f"reaches γ = 4, {4.0 - col.line7.iloc[0]:.2f} above line 7; from ω = 2.7 on, line 7 "
            "lies above the grid (γ > 4).") in doc  # fmt: skip
