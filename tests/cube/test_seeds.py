"""Class fractions over seeds (pglsolver.cube.seeds), against counts made here."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from pglsolver.analysis.patterns import PATTERN_FLAGS, flag_attrs
from pglsolver.cube.seeds import (
    chance_table,
    collapse_seeds,
    fractions_table,
    pooled_fractions,
    seed_fractions,
)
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


def _with_confidence(cube: xr.Dataset) -> xr.Dataset:
    rng = np.random.default_rng(3)
    return cube.assign(
        confidence=(cube["pattern"].dims, rng.uniform(0.3, 1.0, cube["pattern"].shape))
    )


def test_collapsed_cells_are_the_majority_marked_where_seeds_disagree():
    """collapse_seeds: one cell per (omega, gamma) with the majority class of its solved
    seeds, seed_dependent where they disagree, the status worked out here from the seeds
    (provisional if a solved seed is, else not_converged if one is, else ok; failed,
    not_applicable or not_run where none was solved) and the mean confidence of the seeds in
    the majority class; the seed axis keeps its smallest value and lists every seed."""
    cube = _with_confidence(_cube())
    got = collapse_seeds(cube)
    assert got.sizes["seed"] == 1
    assert got["seed"].item() == 1
    assert got["seed"].attrs["seeds"] == "1 2 3 4"
    conf = cube["confidence"]
    for (w, g), seeds in CELLS.items():
        cell = got.sel(omega=w, gamma=g).isel(seed=0)
        solved = [(s, c, st) for s, (c, st) in enumerate(seeds) if st in SOLVED]
        count = Counter(c for _, c, _ in solved)
        if solved:
            top = max(count.values())
            want = min((c for c, k in count.items() if k == top), key=PATTERN_FLAGS.get)
            sts = {st for _, _, st in solved}
            status = next((s for s in ("provisional", "not_converged") if s in sts), "ok")
            mean = np.mean([float(conf.sel(omega=w, gamma=g).isel(seed=s)) for s, c, _ in solved
                            if c == want])  # fmt: skip
            assert float(cell["confidence"]) == pytest.approx(mean)
        else:
            want = "not_run"
            sts = {st for _, st in seeds}
            status = next((s for s in ("failed", "not_applicable") if s in sts), "not_run")
            assert np.isnan(float(cell["confidence"]))
        assert int(cell["pattern"]) == PATTERN_FLAGS[want]
        assert int(cell["status"]) == STATUS_FLAGS[status]
        assert int(cell["seed_dependent"]) == int(len(count) > 1)


def test_boundary_table_skips_seed_dependent_cells():
    """Along gamma at omega = 1 and 3 the lower cell is chance (its seeds disagree): the table
    has no boundary there, and none at omega = 2 (no seed of the upper cell solved). A cube
    whose seeds all end as seed 1 does keeps seed 1's boundaries (flat -> labyrinth at
    omega = 1, interface -> flat at omega = 3), without a seed column."""
    from pglsolver.cube.boundaries import boundary_table

    cube = _cube().expand_dims(b=[4.0], q=[0.0], Phi=[0.0], init=["noise"])
    assert boundary_table(cube).empty
    agree = cube.isel(seed=[0, 0, 0, 0]).assign_coords(seed=[1, 2, 3, 4])
    rows = boundary_table(agree)
    one = boundary_table(cube.isel(seed=[0]))
    cols = ["omega", "gamma_lo", "gamma_hi", "class_lo", "class_hi"]
    assert rows[cols].values.tolist() == [[1.0, 3.0, 4.0, "flat", "labyrinth"],
                                          [3.0, 3.0, 4.0, "interface", "flat"]]  # fmt: skip
    assert rows[cols].equals(one[cols])
    assert "seed" not in rows.columns


def test_pgl_query_seeds_prints_the_fractions_table(tmp_path, capsys):
    """`pgl query cube.nc --seeds` prints fractions_table's rows as CSV, the axis flags pick
    cells and --pattern a majority class; flags that select points, and a cube without seeds,
    get one line naming what is wrong."""
    import io

    import pandas as pd

    from pglsolver.cli import main

    path = tmp_path / "cube.nc"
    _cube().to_netcdf(path)
    assert main(["query", str(path), "--seeds", "--format", "csv"]) == 0
    got = pd.read_csv(io.StringIO(capsys.readouterr().out))
    want = fractions_table(_cube())
    pd.testing.assert_frame_equal(got, want, check_dtype=False)
    assert main(["query", str(path), "--seeds", "--omega", "1.0", "--format", "csv"]) == 0
    got = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert got["gamma"].tolist() == [3.0, 4.0]
    assert set(got["omega"]) == {1.0}
    assert main(["query", str(path), "--seeds", "--pattern", "flat", "--format", "csv"]) == 0
    got = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert list(zip(got["omega"], got["gamma"], strict=True)) == [(1.0, 3.0), (3.0, 3.0),
                                                                 (3.0, 4.0)]  # fmt: skip
    assert main(["query", str(path), "--seeds", "--status", "ok"]) != 0
    assert "--seeds prints cells, not points: it takes no --status" in capsys.readouterr().err
    _cube().isel(seed=[0]).to_netcdf(one := tmp_path / "one.nc")
    assert main(["query", str(one), "--seeds"]) != 0
    assert "fractions over seeds need a study with several seeds" in capsys.readouterr().err


def _chance_cube() -> xr.Dataset:
    """The cells of CELLS at b = 4, with each seed's label_change_ratio: seed 1 still moving."""
    cube = _cube().expand_dims(b=[4.0])
    ratio = np.full(cube["pattern"].shape, 0.5)
    ratio[..., 0] = 3.0
    return cube.assign(label_change_ratio=(cube["pattern"].dims, ratio))


LINE7 = pd.DataFrame({"omega": [1.0, 2.0, 3.0], "b": [4.0] * 3, "line7": [2.9, 3.5, 3.2]})


def test_chance_table_adds_the_distance_to_line_7_and_the_moving_seeds():
    """gamma_minus_line7 is gamma minus the given line 7 at the cell's omega; changing is the
    fraction of the cell's solved seeds with label_change_ratio > 1 (seed 1 here, where it was
    solved), counted here."""
    df = chance_table(_chance_cube(), LINE7).set_index(["omega", "gamma"])
    for (w, g), seeds in CELLS.items():
        row = df.loc[(w, g)]
        l7 = float(LINE7.set_index("omega").loc[w, "line7"])
        assert row["gamma_minus_line7"] == pytest.approx(g - l7)
        solved = [s for s, (_, st) in enumerate(seeds) if st in SOLVED]
        if solved:
            assert row["changing"] == pytest.approx((0 in solved) / len(solved))
        else:
            assert np.isnan(row["changing"])


def test_pooled_bands_count_every_seed_once():
    """Each band's class fractions are its cells' solved seeds counted together (a cell of 3
    seeds weighs 3/4 of one of 4), its seed-dependent cells and moving seeds counted here."""
    df = chance_table(_chance_cube(), LINE7)
    bands = pooled_fractions(df, (-1.0, 0.0, 1.0))
    assert bands["band"].tolist() == ["[-1, +0)", "[+0, +1)"]
    for (lo, hi), row in zip(((-1.0, 0.0), (0.0, 1.0)), bands.to_dict("records"), strict=True):
        l7 = LINE7.set_index("omega")["line7"]
        cells = [(k, v) for k, v in CELLS.items() if lo <= k[1] - l7[k[0]] < hi]
        seeds = [(s, c) for _, v in cells for s, (c, st) in enumerate(v) if st in SOLVED]
        assert row["cells"] == len(cells)
        assert row["seeds"] == len(seeds)
        for cls, n in Counter(c for _, c in seeds).items():
            assert row[f"fraction_{cls}"] == pytest.approx(n / len(seeds))
        assert row["changing"] == pytest.approx(sum(s == 0 for s, _ in seeds) / len(seeds))
        dependent = sum(len({c for c, st in v if st in SOLVED}) > 1 for _, v in cells)
        assert row["seed_dependent_cells"] == dependent


def test_chance_figure_stacks_each_cells_fractions(tmp_path):
    """One panel per omega; at each cell the bars of its classes stack to its fractions (the
    bar of a class starts where the one before ended), a ring over cells with a moving seed."""
    from pglsolver.figures.seeds import chance_figure

    df = chance_table(_chance_cube(), LINE7)
    fig = chance_figure(df, tmp_path / "chance.png")
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title().split(" (")[0] for ax in axes] == [f"b = 4, ω = {w:g}" for w in
                                                             (1, 2, 3)]  # fmt: skip
    for ax, (_, cells) in zip(axes, df.groupby("omega"), strict=True):
        bars = [p for p in ax.patches if p.get_height() > 0]
        for _, row in cells.iterrows():
            x = row["gamma_minus_line7"]
            mine = sorted((p.get_y(), p.get_height()) for p in bars
                          if abs(p.get_x() + p.get_width() / 2 - x) < 1e-9)  # fmt: skip
            fr = sorted(v for k, v in row.items() if k.startswith("fraction_") and v > 0)
            assert sorted(h for _, h in mine) == pytest.approx(fr)
            tops = np.cumsum([0.0] + [h for _, h in mine])
            assert [y for y, _ in mine] == pytest.approx(list(tops[:-1]))
        rings = ax.collections[0].get_offsets()
        assert len(rings) == int((cells["changing"] > 0).sum())
