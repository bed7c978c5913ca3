"""docs/stop_rule/table.md is what benchmarks/bench_stop_rule.py makes of the committed runs
(docs/stop_rule/runs.jsonl); its totals, and those docs/numerics.md quotes, agree with a count
made here from the same runs; the runs are points of the committed selection and obey the
rules they replay."""

from __future__ import annotations

import importlib.util
import json
import math

import numpy as np
import pytest

from tests.docs.test_quoted_numbers import ROOT, text

RUNS = ROOT / "docs" / "stop_rule" / "runs.jsonl"
ROWS = [json.loads(line) for line in RUNS.read_text().splitlines() if line.strip()]
TABLE = ROOT / "docs" / "stop_rule" / "table.md"


def _bench():
    spec = importlib.util.spec_from_file_location(
        "bench_stop_rule", ROOT / "benchmarks" / "bench_stop_rule.py"
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _count(rule: str) -> dict[str, float]:
    """The totals of one rule, counted from the runs without the bench's functions."""
    settled = [r for r in ROWS if r[f"stop_{rule}"] is not None]
    long = [r for r in settled if r["t_end"] > r["cap"]]
    label = {id(r): r[f"stop_{rule}"]["label"] for r in settled}
    return {
        "points": len(ROWS),
        "settled": len(settled),
        "changed_cap": sum(label[id(r)] != r["at_cap"]["label"] for r in settled),
        "long_settled": len(long),
        "changed_end": sum(label[id(r)] != r["at_end"]["label"] for r in long),
        "median_t": float(np.median([r[f"stop_{rule}"]["t"] for r in settled])),
        "time": sum(r[f"stop_{rule}"]["t"] if r[f"stop_{rule}"] else r["cap"] for r in ROWS),
    }


def test_table_is_rebuilt_from_the_runs() -> None:
    assert ROWS
    bench = _bench()
    assert bench.report_text(ROWS, bench.read_topology()) == TABLE.read_text()


def test_torus_domains_tell_walls_across_the_box_from_closed_domains() -> None:
    """A band across the box (straight or diagonal) wraps it; a disk, also one cut by the
    box's edges, and a band ending inside the box are closed; two of them count apart."""
    bench = _bench()
    y, x = np.mgrid[0:64, 0:64]
    band = (y >= 20) & (y < 40)
    diagonal = ((x + y) % 64) < 16
    disk = (x - 32) ** 2 + (y - 32) ** 2 < 100
    corner = np.minimum(x, 64 - x) ** 2 + np.minimum(y, 64 - y) ** 2 < 100
    short = band & (x > 10) & (x < 50)
    assert bench.torus_domains(band) == (1, 0)
    assert bench.torus_domains(diagonal) == (1, 0)
    assert bench.torus_domains(disk) == (0, 1)
    assert bench.torus_domains(corner) == (0, 1)
    assert bench.torus_domains(short) == (0, 1)
    assert bench.torus_domains(corner | band) == (1, 1)


@pytest.mark.parametrize("rule", ["old", "new"])
def test_totals_agree_with_a_count_of_the_runs(rule: str) -> None:
    c = _count(rule)
    row = (f"| {rule} | {c['points']} | {c['settled']} | {c['changed_cap']} "
           f"| {c['long_settled']} | {c['changed_end']} | {c['median_t']:.0f} "
           f"| {c['time']:.0f} |")  # fmt: skip
    assert row in TABLE.read_text()


def test_numerics_quotes_the_totals() -> None:
    doc = " ".join(text("docs/numerics.md").split())
    old, new = _count("old"), _count("new")
    n_long = sum(r["t_end"] > r["cap"] for r in ROWS)
    assert f"{len(ROWS)} points ({n_long} of them to 4× the cap)" in doc
    for name, c in (("old", old), ("new", new)):
        assert (f"the {name} rule calls {c['settled']} settled, {c['changed_cap']} of which "
                f"change class by the cap") in doc  # fmt: skip
    assert f"{new['time'] / old['time']:.2f} times the old one's" in doc


def old_settled_in_table(r: dict) -> bool:
    """Whether the committed study table stopped the point before its cap."""
    return r["table_t"] < r["cap"] - 1e-9


def test_runs_are_selected_points_and_obey_their_rules() -> None:
    """Every run is a point of docs/stop_rule/points.csv, once, run to its cap (4× where the
    selection says long); a stop lies within the cap after one window; the old rule's replay
    gives the committed study table's class and stop time wherever that table stopped before
    the cap (the same config, seed and rule); the new rule's stop is stationary (projected
    change within tolerance) and never earlier than the old rule's, whose conditions it
    includes."""
    bench = _bench()
    points = {bench.point_id(p): p for p in bench.read_points()}
    ids = [r["id"] for r in ROWS]
    assert len(set(ids)) == len(ids)
    for r in ROWS:
        p = points[r["id"]]
        assert r["long"] == p["long"]
        assert r["t_end"] == pytest.approx(r["cap"] * (bench.LONG if p["long"] else 1))
        assert r["at_cap"]["t"] == pytest.approx(r["cap"])
        assert r["at_end"]["t"] == pytest.approx(r["t_end"])
        for rule in ("old", "new"):
            stop = r[f"stop_{rule}"]
            if stop is not None:
                assert r["window"] <= stop["t"] + 1e-9 <= r["cap"] + 1e-9
        if r["table_class"] and old_settled_in_table(r):
            assert r["stop_old"]["label"] == r["table_class"]
            assert r["stop_old"]["t"] == pytest.approx(r["table_t"])
        new, old = r["stop_new"], r["stop_old"]
        if new is not None:
            assert not new["change_ratio"] > 1.0
            assert old is not None
            assert old["t"] <= new["t"]
            assert not math.isnan(new["t"])


def test_numerics_quotes_the_topology_and_the_long_runs() -> None:
    """The counts docs/numerics.md gives of the fields named interface at the cap by their
    minority domains' topology (docs/stop_rule/topology.csv), of the long runs' classes at 4×
    the cap, and of the replay's agreement with the committed study tables."""
    doc = " ".join(text("docs/numerics.md").split())
    topo = _bench().read_topology()
    iface = [r for r in ROWS if r["at_cap"]["label"] == "interface"]
    wraps = [r for r in iface if topo[r["id"]] == "wraps"]
    closed = [r for r in iface if topo[r["id"]] == "closed"]
    assert len(wraps) + len(closed) == len(iface)
    assert all(r["init"] == "noise" for r in closed)
    assert (f"Of the {len(iface)} fields the classifier calls `interface` at the cap, "
            f"{len(wraps)} have minority domains that wrap") in doc  # fmt: skip
    assert f"and {len(closed)}, all noise starts, hold one closed minority domain" in doc
    closed_long = [r for r in closed if r["long"]]
    assert all(r["at_end"]["label"] == "flat" for r in closed_long)
    assert f"All {len(closed_long)} of the latter run to 4× the cap are flat there" in doc
    noise = [r for r in wraps if r["long"] and r["init"] == "noise"]
    assert all(r["at_end"]["label"] == "interface" for r in noise)
    starts = [r for r in wraps if r["long"] and r["init"] == "interface"]
    kept = sum(r["at_end"]["label"] == "interface" for r in starts)
    assert (f"the {len(noise)} noise starts of the former run so far are still interfaces, "
            f"and {kept} of the {len(starts)} interface starts") in doc  # fmt: skip
    new = _count("new")
    assert (f"Of the {new['long_settled']} long runs the new rule calls settled, "
            f"{new['changed_end']} change class by 4× the cap") in doc  # fmt: skip
    tabled = [r for r in ROWS if r["table_class"]]
    settled = [r for r in tabled if old_settled_in_table(r)]
    assert (f"at the {len(settled)} points the committed tables have settled, the old rule "
            f"stops at their class and time, and the {len(tabled) - len(settled)} others are "
            "provisional in both") in doc  # fmt: skip
    assert all(r["stop_old"] is None for r in tabled if not old_settled_in_table(r))
