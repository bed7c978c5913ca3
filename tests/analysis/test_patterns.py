"""The pattern-class registry (pglsolver.analysis.patterns): the table every file was written
with, the checks of a declaration, the decoding of a stored code by its file's own table, and
no grouping of classes spelt outside the registry."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.colors import to_rgb

from pglsolver.analysis import patterns
from pglsolver.analysis.convergence import HISTORY_FEATURES, compared_features
from pglsolver.analysis.patterns import (
    CLASS_FAMILIES,
    NOT_RUN,
    PATTERN_CLASSES,
    PATTERN_COLORS,
    PATTERN_FLAGS,
    PatternClass,
    class_names,
    flag_attrs,
    register,
    registry_code,
)
from pglsolver.analysis.validation import DATA_PATH
from pglsolver.status import Status

ROOT = Path(__file__).resolve().parents[2]


def test_flag_table_is_the_one_the_stored_files_were_written_with():
    """The validation set (written before the registry) stores its eye labels with
    flag_attrs(): the registry gives the same flag_values in the same flag_meanings order, and
    not_run is the status's own flag."""
    with xr.open_dataset(DATA_PATH) as ds:
        stored = dict(ds.label.attrs)
    attrs = flag_attrs()
    assert attrs["flag_meanings"] == stored["flag_meanings"]
    assert attrs["flag_values"].dtype == np.int8
    assert list(attrs["flag_values"]) == list(stored["flag_values"])
    assert PATTERN_FLAGS[NOT_RUN] == Status.NOT_RUN.flag
    assert list(PATTERN_FLAGS.values()) == sorted(PATTERN_FLAGS.values())


def test_every_class_has_a_distinct_colour_a_family_and_known_settle_features():
    colours = [to_rgb(c) for c in PATTERN_COLORS.values()]
    assert len(set(colours)) == len(colours) == len(PATTERN_CLASSES)
    for c in PATTERN_CLASSES.values():
        assert (c.family is None) == (c.name == NOT_RUN)
        assert c.family is None or c.family in CLASS_FAMILIES
        assert c.description
        assert "\n" not in c.description
        assert set(compared_features(c.name)) <= set(HISTORY_FEATURES)
    # decaying noise (none) and a flat state compare fewer features than a pattern
    assert compared_features("none") == ("mean_abs2",)
    assert "k_dom" not in compared_features("flat")
    assert compared_features("stripes") == HISTORY_FEATURES


def test_families_partition_the_classes():
    """Each class but not_run is in exactly one family; class_names() is all of them."""
    by_family = [set(class_names(f)) for f in CLASS_FAMILIES]
    assert sum(len(s) for s in by_family) == len(class_names()) == len(PATTERN_CLASSES) - 1
    assert set().union(*by_family) == set(class_names())
    assert class_names("ordered") == ("stripes", "hexagons", "squares")
    with pytest.raises(ValueError, match="family='bogus'"):
        class_names("bogus")


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"name": "Toy Class"}, "name='Toy Class'"),
        ({"name": "stripes"}, "name='stripes'.*registered"),
        ({"flag": 2}, "flag=2 is the flag of stripes"),
        ({"flag": 200}, "flag=200 is not an int8"),
        ({"flag": 1.0}, "flag=1.0 is not an int8"),
        ({"color": "red"}, "color='red'"),
        ({"family": "bogus"}, "family='bogus'"),
        ({"family": None}, "family=None"),
    ],
)
def test_register_refuses_a_bad_declaration(change, match):
    fields = {"name": "toy", "flag": 10, "color": "#123456", "family": "ordered",
              "description": "a toy"} | change  # fmt: skip
    before = dict(PATTERN_CLASSES)
    with pytest.raises(ValueError, match=match):
        register(PatternClass(**fields))
    assert before == PATTERN_CLASSES


def test_registry_code_copies_a_code_of_the_same_table_and_recodes_another():
    """An old file whose table gave stripes and labyrinth each other's flags is decoded by
    its own table; a code or a name the registry cannot read is refused, naming the file."""
    same = flag_attrs()
    for code in PATTERN_FLAGS.values():
        assert registry_code(code, same, "f.nc") == code
    old = dict(zip(PATTERN_FLAGS.values(), PATTERN_FLAGS, strict=True))
    old[PATTERN_FLAGS["stripes"]], old[PATTERN_FLAGS["labyrinth"]] = "labyrinth", "stripes"
    swapped = {"flag_values": np.array(list(old), np.int8), "flag_meanings": " ".join(old.values())}
    assert registry_code(PATTERN_FLAGS["stripes"], swapped, "f.nc") == PATTERN_FLAGS["labyrinth"]
    assert registry_code(PATTERN_FLAGS["labyrinth"], swapped, "f.nc") == PATTERN_FLAGS["stripes"]
    other = {"flag_values": np.array([0, 1], np.int8), "flag_meanings": "none spirals"}
    with pytest.raises(ValueError, match=r"old\.nc: pattern code 1 means 'spirals'"):
        registry_code(1, other, "old.nc")
    with pytest.raises(ValueError, match=r"old\.nc: pattern code 5 is not among"):
        registry_code(5, other, "old.nc")
    with pytest.raises(ValueError, match=r"old\.nc: no flag_values"):
        registry_code(0, {}, "old.nc")


def _class_groups(path: Path) -> list[tuple[int, tuple[str, ...]]]:
    """(line, names) of every tuple/list/set literal (or dict's keys) of two or more strings,
    all of them class names."""
    names = set(PATTERN_FLAGS)
    out = []
    for n in ast.walk(ast.parse(path.read_text(), str(path))):
        elts = n.keys if isinstance(n, ast.Dict) else getattr(n, "elts", None)
        if isinstance(n, (ast.Tuple, ast.List, ast.Set, ast.Dict)) and len(elts) > 1:
            vals = [e.value for e in elts if isinstance(e, ast.Constant)]
            if len(vals) == len(elts) and all(isinstance(v, str) and v in names for v in vals):
                out.append((n.lineno, tuple(vals)))
    return out


def test_no_grouping_of_classes_is_spelt_outside_the_registry():
    """Every list or grouping of pattern classes in the package is read from the registry
    (families, settle features). The one left is a rule of the classifier: without ω, γ its
    rules 5-6 cannot tell rolls from domains, so those two labels are capped."""
    found = {
        f"{p.relative_to(ROOT)}:{line}": names
        for p in sorted((ROOT / "pglsolver").rglob("*.py"))
        if p != Path(patterns.__file__)
        for line, names in _class_groups(p)
    }  # fmt: skip
    assert list(found.values()) == [("stripes", "labyrinth")]
    assert next(iter(found)).startswith("pglsolver/analysis/rules.py:")
