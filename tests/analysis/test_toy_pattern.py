"""A new pattern class is one registry entry, its rule in the classifier and its synthetic
example: nothing else.

The toy class ``toy`` (a flat state brighter than a_sat = 1.45) is declared here with
:func:`~pglsolver.analysis.patterns.register`; its rule wraps the classifier's decision tree
(:func:`pglsolver.analysis.rules._rules`, where a real class's branch goes) and its synthetic
example is a :func:`~pglsolver.analysis.synthetic.synthetic_pattern`. A 2 x 2 study of flat
starts, two of them bright, is solved, classified and merged through the job functions, and
the toy is followed into the label files, the cube's flag table, ``pgl query --pattern toy``,
the phase diagram's cells and legend, the atlas's boundary families and the label-stability
stop. The registry is restored after the module.
"""

from __future__ import annotations

import io
import math

import netCDF4
import numpy as np
import pandas as pd
import pytest
import xarray as xr
from matplotlib.colors import to_rgba

from pglsolver.analysis import rules
from pglsolver.analysis.patterns import (
    PATTERN_CLASSES,
    PATTERN_COLORS,
    PATTERN_FLAGS,
    PatternClass,
    class_names,
    decode_flags,
    flag_attrs,
    pattern_code,
    register,
)
from pglsolver.analysis.synthetic import SYNTHETIC_PATTERNS, synthetic_members, synthetic_pattern
from pglsolver.cli import main
from pglsolver.figures import phase_diagram
from pglsolver.figures.atlas import FAMILIES, boundary_families
from tests.analysis.test_convergence import _feed, _tracker
from tests.cli.conftest import build_study
from tests.figures.test_atlas import table as atlas_table

#: Brighter than any synthetic flat state (amplitude ≤ 1.4 · √1.01 ≈ 1.41), darker than the
#: study's flat states at γ = 3.5 (a = √(s − 1) = 1.57 and 1.53 at ω = 0.5, 1).
BRIGHT = 1.45
TOY = PatternClass("toy", 10, "#17becf", "flat_states", f"a flat state with a_sat > {BRIGHT}",
                   settle=("mean_abs2",))  # fmt: skip
STUDY = {
    "study": "toyclass",
    "grid": {"omega": [0.5, 1.0], "gamma": [2.0, 3.5], "init": ["flat"], "seed": [1]},
    "mesh": {"L": 20.0, "N": 16},
    "numerics": {"stepper": "etdrk4", "dt": 0.2, "t_end": 0.4, "steady_tol": None},
}


def _toy_example(d):
    """The toy's synthetic example: a flat state of amplitude 1.6–2.1."""
    return (1.6 + 0.5 * (d.amp - 0.6) / 0.8) * np.ones_like(d.X), None


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    """The toy registered (entry, rule, example) and the study's folder; undone afterwards."""
    decide_tree = rules._rules

    def with_toy(f, box, st, m):
        name, why = decide_tree(f, box, st, m)
        if name == "flat" and f["a_sat"] > BRIGHT:
            return TOY.name, f"a bright flat state (a_sat {f['a_sat']:.2f} > {BRIGHT})"
        return name, why

    register(TOY)
    synthetic_pattern(TOY.name)(_toy_example)
    try:
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(rules, "_rules", with_toy)
            work = tmp_path_factory.mktemp("toy_class")
            build_study(work, STUDY)
            yield work / "results" / "toyclass"
    finally:
        del PATTERN_CLASSES[TOY.name]
        SYNTHETIC_PATTERNS.pop(TOY.name, None)


def test_toy_gets_its_flag_and_a_place_in_every_flag_table(toy):
    assert pattern_code("toy") == 10
    attrs = flag_attrs()
    assert attrs["flag_meanings"].split()[-1] == "toy"
    assert list(attrs["flag_values"])[-1] == 10
    assert class_names("flat_states") == ("flat", "interface", "toy")
    for name in ("cube.nc", "points.nc"):
        with xr.open_dataset(toy / name) as ds:
            assert ds["pattern"].attrs["flag_meanings"] == attrs["flag_meanings"]
            assert list(ds["pattern"].attrs["flag_values"]) == list(attrs["flag_values"])


def test_the_bright_points_are_toy_in_their_label_files_and_the_cube(toy):
    """Label file code → cube code, copied through; decode_flags names it from the cube."""
    for label in sorted(toy.glob("runs/**/label.nc")):
        with netCDF4.Dataset(label) as lab:
            code = int(lab["pattern"][...])
            a_sat = float(lab["feature_a_sat"][...])
        assert code == (10 if a_sat > BRIGHT else PATTERN_FLAGS["flat"]), label
    with xr.open_dataset(toy / "cube.nc") as ds:
        names = decode_flags(ds["pattern"]).squeeze()
        assert (names.sel(gamma=3.5) == "toy").all()
        assert (names.sel(gamma=2.0) == "flat").all()


def test_pgl_query_finds_the_toy_points(toy, capsys):
    assert main(["query", str(toy / "cube.nc"), "--pattern", "toy", "--format", "csv"]) == 0
    df = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert sorted(df["omega"]) == [0.5, 1.0]
    assert set(df["gamma"]) == {3.5}
    assert set(df["pattern"]) == {"toy"}


def test_phase_diagram_draws_the_toy_in_its_colour_with_a_legend_entry(toy, tmp_path):
    with xr.open_dataset(toy / "cube.nc") as ds:
        fig = phase_diagram(ds.load(), tmp_path / "pd.png")
    cells = fig.axes[0].collections[0]
    codes = np.asarray(cells.get_array()).reshape(2, 2)  # rows gamma, columns omega
    assert (codes[1] == 10).all()
    rgba = cells.cmap(cells.norm(codes[1]))
    np.testing.assert_allclose(rgba, [to_rgba(TOY.color)] * 2)
    entries = {t.get_text(): h for t, h in zip(fig.legends[0].get_texts(),
                                                fig.legends[0].legend_handles, strict=True)}
    assert "toy" in entries
    np.testing.assert_allclose(entries["toy"].get_facecolor(), to_rgba(PATTERN_COLORS["toy"]))


def test_the_atlas_families_take_the_toy_by_its_family(toy):
    """A flat_states class: a pattern → toy boundary is a to_flat one (it comes before the
    table's own decorated_interface → interface one at ω = 2), none → toy an onset."""
    rows = pd.DataFrame([(4.0, "noise", 2.0, "labyrinth", "toy", 2.0, 2.1),
                         (4.0, "noise", 3.0, "none", "toy", 1.5, 1.6)],
                        columns=["b", "init", "omega", "class_lo", "class_hi", "gamma_lo",
                                 "gamma_hi"])  # fmt: skip
    fam = boundary_families(pd.concat([atlas_table(), rows], ignore_index=True))
    got = {(r["omega"], r["family"]): r["gamma_lo"] for r in fam.to_dict("records")
           if r["b"] == 4.0}  # fmt: skip
    assert got[(2.0, "to_flat")] == 2.0
    assert got[(3.0, "onset")] == 1.5
    assert FAMILIES["to_flat"].title() == "pattern → flat/interface/toy"
    assert "toy" in FAMILIES["super_oscillons"].classes()["enter"][0]


def test_the_stop_rule_compares_the_features_the_toy_declares(toy):
    """Declared like none (mean |ψ|² only): its k_dom may wander, a pattern's may not."""
    wander = [(t, 10, 1.0, {"k_dom": 1.0 + t}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), wander) == 3
    stripes = [(t, PATTERN_FLAGS["stripes"], 1.0, {"k_dom": 1.0 + t}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), stripes) is None
    rising = [(t, 10, 1.0, {"mean_abs2": math.exp(t)}) for t in range(6)]
    assert _feed(_tracker(label_window_factor=0.01), rising) is None


def test_the_classifier_tells_the_toy_example_from_a_flat_state(toy):
    """Its synthetic example is labelled toy, a synthetic flat state stays flat (the rule
    and the example agree), under the invariance transforms of the classifier's tests."""
    from pglsolver.analysis.validation import evaluate

    members = list(synthetic_members(4, seed=1, classes=("flat", "toy")))
    ev = evaluate(members)
    assert ev.classes[-1] == "toy"
    assert ev.wrong == []
    assert ev.matrix[-1, -1] == 4
    assert set(SYNTHETIC_PATTERNS) == set(class_names())
