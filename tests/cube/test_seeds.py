"""Class fractions over seeds (pglsolver.cube.seeds), against counts made here."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_FLAGS, flag_attrs
from pglsolver.cube.seeds import fractions_table, seed_fractions
from pglsolver.status import STATUS_FLAGS

#: (omega, gamma) -> each seed's (class, status): one cell of chance above line 7, one of one
#: class, one with a failed seed, one with none solved, one tie.
CELLS = {
    (1.0, 3.0): [("flat", "ok"), ("interface", "ok"), ("flat", "ok"),
                 ("super_oscillons", "provisional")],
    (1.0, 4.0): [("labyrinth", "ok")] * 4,
    (2.0, 3.0): [("not_run", "failed"), ("stripes", "ok"), ("stripes", "not_converged"),
                 ("stripes", "ok")],
    (2.0, 4.0): [("not_run", "not_run")] * 3 + [("not_run", "failed")],
    (3.0, 3.0): [("interface", "ok"), ("flat", "ok"), ("interface", "ok"), ("flat", "ok")],
    (3.0, 4.0): [("flat", "ok")] * 4,
}  # fmt: skip
SOLVED = ("ok", "provisional", "not_converged")


def _cube(table: dict[int, str] | None = None) -> xr.Dataset:
    omegas, gammas = sorted({k[0] for k in CELLS}), sorted({k[1] for k in CELLS})
    pattern = np.zeros((len(omegas), len(gammas), 4), np.int8)
    status = np.zeros_like(pattern)
    codes = PATTERN_FLAGS if table is None else {v: k for k, v in table.items()}
    for (w, g), seeds in CELLS.items():
        for s, (cls, st) in enumerate(seeds):
            pattern[omegas.index(w), gammas.index(g), s] = codes[cls]
            status[omegas.index(w), gammas.index(g), s] = STATUS_FLAGS[st]
    attrs = (
        flag_attrs()
        if table is None
        else {
            "flag_values": np.array(list(table), np.int8),
            "flag_meanings": " ".join(table.values()),
        }
    )
    dims = ("omega", "gamma", "seed")
    return xr.Dataset(
        {"pattern": (dims, pattern, attrs), "status": (dims, status)},
        coords={"omega": omegas, "gamma": gammas, "seed": [1, 2, 3, 4]},
    )  # fmt: skip


@pytest.mark.parametrize("other_table", [False, True])
def test_fractions_are_the_solved_seeds_counted(other_table):
    """Each cell's fractions are its solved seeds' classes counted; failed and unsolved seeds
    are left out (n_seeds); the majority is the commonest class (on a tie, the smaller code);
    seed_dependent where they disagree. A cube written with another flag table (two classes'
    codes traded) gives the same."""
    table = None
    if other_table:
        table = {v: k for k, v in PATTERN_FLAGS.items()}
        a, b = PATTERN_FLAGS["flat"], PATTERN_FLAGS["interface"]
        table[a], table[b] = "interface", "flat"
    ds = seed_fractions(_cube(table))
    for (w, g), seeds in CELLS.items():
        cell = ds.sel(omega=w, gamma=g)
        solved = [c for c, st in seeds if st in SOLVED]
        count = Counter(solved)
        assert int(cell["n_seeds"]) == len(solved)
        for cls in cell["class"].values:
            got = float(cell["class_fraction"].sel({"class": cls}))
            if solved:
                assert got == pytest.approx(count[str(cls)] / len(solved))
            else:
                assert np.isnan(got)
        assert int(cell["seed_dependent"]) == int(len(count) > 1)
        if solved:
            top = max(count.values())
            want = min(PATTERN_FLAGS[c] for c, k in count.items() if k == top)
        else:
            want = PATTERN_FLAGS["not_run"]
        assert int(cell["majority"]) == want


def test_table_has_a_row_per_cell_and_the_classes_that_occur():
    df = fractions_table(_cube()).set_index(["omega", "gamma"])
    assert len(df) == len(CELLS)
    occurring = {c for seeds in CELLS.values() for c, st in seeds if st in SOLVED}
    assert {c.removeprefix("fraction_") for c in df.columns if c.startswith("fraction_")} == (
        occurring
    )
    chance = df.loc[(1.0, 3.0)]
    assert chance["fraction_flat"] == 0.5
    assert chance["majority"] == "flat"
    assert chance["seed_dependent"] == 1
    assert df.loc[(2.0, 3.0), "n_seeds"] == 3
    assert df.loc[(2.0, 4.0), "majority"] == "not_run"


def test_a_cube_without_seeds_is_refused():
    cube = _cube().isel(seed=0, drop=True)
    with pytest.raises(ValueError, match="no 'seed' axis"):
        seed_fractions(cube)
