"""Stop-rule validation: does a point the label-stability stop calls settled keep its class?

Points of every class where it occurs (super-oscillons, decorated interfaces, interfaces and
flat states above line 7, labyrinths near line 7, stripes, mixed) are drawn from the tables
the atlas and paper_b4 had under the rule of NUMERICS_VERSION 4 (docs/stop_rule/atlas_v4.csv,
b = 0.5, 1, 2, 8, and b = 4 where paper_b4 has too few; docs/stop_rule/paper_b4_v4.csv, b = 4,
both starts); the interface start at
b ≠ 4, which no committed study ran, is drawn by region (above line 7, between lines 3 and 7,
between lines 2 and 3). Each point runs with its study's numerics
(:func:`pglsolver.study.config.solve_params`: the atlas's numerics rule, or paper_b4's) to its
cap, and three of each (class, b, start) to four times the cap, without stopping: the run
records the label history the stop reads (:class:`pglsolver.analysis.convergence.LabelStability`)
and at each in-run classification asks two copies of the stop, built for the cap, whether they
would stop there — the rule of NUMERICS_VERSION 4 (``old``: label, features and the minority
area) and the current one (``new``: also the coarsening measures' projected change,
docs/numerics.md "Stationary states"). A run stopped by a rule would have ended there with the
same field, so one run gives the label at each rule's stop, at the cap and at 4× the cap.

    python benchmarks/bench_stop_rule.py select             # docs/stop_rule/points.csv
    python benchmarks/bench_stop_rule.py run --part 1 --parts 8   # one chunk (resumable)
    python benchmarks/bench_stop_rule.py run --per-group 2 --classes interface,labyrinth
                                            # the first 2 of each (start, b, class) only
    python benchmarks/bench_stop_rule.py report             # docs/stop_rule/table.md (written)
    python benchmarks/bench_stop_rule.py gallery            # docs/stop_rule/gallery_*.png

``run`` appends one JSON line per point to docs/stop_rule/runs.jsonl and keeps the fields at
the stops, the cap and 4× the cap (and the whole label history) under
benchmarks/results/stop_rule/ for the gallery; a point already in runs.jsonl is not run again.
Two worker processes (``--processes``); each chunk a few minutes on 2 cores.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import multiprocessing as mp
import os
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "stop_rule"
RESULTS = ROOT / "benchmarks" / "results" / "stop_rule"
CONFIGS = {"atlas": ROOT / "config" / "atlas.yaml", "paper_b4": ROOT / "config" / "paper_b4.yaml"}
B_VALUES = (0.5, 1.0, 2.0, 4.0, 8.0)
#: The classes the study samples, where they occur.
CLASSES = ("super_oscillons", "decorated_interface", "interface", "flat", "labyrinth",
           "stripes", "mixed")  # fmt: skip
#: Points per (class, b, start), and how many of them run to LONG × the cap.
PER_CLASS, N_LONG, LONG = 8, 3, 4
#: Labyrinths "near line 7": at most this far below it (and any distance above).
NEAR_LINE7 = 0.3
#: The interface start at b ≠ 4, by region: (name, points, γ range against the lines).
REGION_POINTS = {"above line 7": 8, "lines 3-7": 12, "lines 2-3": 4}
#: Where lines 3 and 7 are too close for the grid (b ≤ 1): the points at most 0.4 above line 7
#: (line 3 where line 7 does not exist) stand in for the band between them.
JUST_ABOVE = "just above line 7"
POINT_KEYS = ("source", "omega", "gamma", "b", "init", "table_class", "table_t", "line3",
              "line7", "region", "long")  # fmt: skip


# --- the points ------------------------------------------------------------------------------
def _lines() -> dict[tuple[float, float], dict[str, float]]:
    """(b, ω) -> lines 1-7 of the committed tables (NaN where a line does not exist)."""
    out: dict[tuple[float, float], dict[str, float]] = {}
    for name, b in (("atlas", None), ("paper_b4", 4.0)):
        for r in csv.DictReader((ROOT / "docs" / name / "lines.csv").open()):
            key = (float(r.get("b", b)), round(float(r["omega"]), 6))
            out[key] = {k: float(v) if v else math.nan
                        for k, v in r.items() if k.startswith("line")}  # fmt: skip
    return out


def region_of(gamma: float, lines: dict[str, float]) -> str:
    """Above line 7 (or, where it does not exist, above line 3, or line 2), between 3 and 7,
    between 2 and 3, or below line 2."""
    top = next((lines[k] for k in ("line7", "line3", "line2") if math.isfinite(lines[k])), 0.0)
    if gamma >= top:
        return "above line 7"
    if math.isfinite(lines["line3"]) and gamma >= lines["line3"]:
        return "lines 3-7"
    return "lines 2-3" if gamma >= lines["line2"] else "below line 2"


def _spread(cands: list[dict], n: int, key) -> list[dict]:
    """n of ``cands`` evenly spaced in the order of ``key`` (all where there are fewer)."""
    cands = sorted(cands, key=key)
    if len(cands) <= n:
        return cands
    idx = np.unique(np.round(np.linspace(0, len(cands) - 1, n)).astype(int))
    return [cands[i] for i in idx]


def _table_points() -> list[dict]:
    """Every point of the version-4 tables with its lines and region."""
    lines = _lines()
    pts = []
    for source in ("atlas", "paper_b4"):
        for r in csv.DictReader((ROOT / "docs" / "stop_rule" / f"{source}_v4.csv").open()):
            b = float(r.get("b", 4.0))
            if b not in B_VALUES or (source == "atlas" and r.get("init", "noise") != "noise"):
                continue
            ln = lines[(b, round(float(r["omega"]), 6))]
            pts.append({"source": source, "omega": float(r["omega"]), "gamma": float(r["gamma"]),
                        "b": b, "init": r.get("init", "noise"), "table_class": r["pattern"],
                        "table_t": float(r["t_reached"] or "nan"), "line3": ln["line3"],
                        "line7": ln["line7"], "line2": ln["line2"],
                        "region": region_of(float(r["gamma"]), ln)})  # fmt: skip
    return pts


def _above7(p: dict) -> float:
    return p["gamma"] - (p["line7"] if math.isfinite(p["line7"]) else p["line3"])


def select() -> list[dict]:
    """The study's points (module docs): per (b, start, class) up to PER_CLASS, spread in γ −
    line 7 (labyrinths: the nearest to line 7), N_LONG of them (every third) to LONG × cap."""
    pts = _table_points()
    chosen: list[dict] = []
    for b in B_VALUES:
        for init in ("noise", "interface"):
            # paper_b4 at b = 4 (its 0.1 grid), the atlas's b = 4 plane where it has too few
            sources = ["paper_b4", "atlas"] if b == 4.0 else ["atlas"]
            if init == "interface" and b != 4.0:
                chosen += _by_region(pts, b)
                continue
            for cls in CLASSES:
                picked: list[dict] = []
                for source in sources if init == "noise" else ["paper_b4"]:
                    c = [p for p in pts if p["source"] == source and p["b"] == b
                         and p["init"] == init and p["table_class"] == cls
                         and not any(_same(p, q) for q in picked)]  # fmt: skip
                    if cls in ("interface", "flat"):
                        c = [p for p in c if p["region"] == "above line 7"]
                    near = init == "noise" and math.isfinite(c[0]["line7"] if c else math.nan)
                    if cls == "labyrinth" and near:
                        c = [p for p in c if _above7(p) >= -NEAR_LINE7]
                        c = sorted(c, key=lambda p: abs(_above7(p)))[: PER_CLASS - len(picked)]
                    picked += _spread(c, PER_CLASS - len(picked), _order)
                chosen += _mark_long(sorted(picked, key=_order))
    return [{k: p[k] for k in POINT_KEYS} for p in chosen]


def _same(p: dict, q: dict) -> bool:
    return all(abs(p[k] - q[k]) < 1e-9 for k in ("omega", "gamma", "b")) and p["init"] == q["init"]


def _order(p: dict) -> tuple:
    v = _above7(p)
    return (v if math.isfinite(v) else p["gamma"], p["omega"])


def _mark_long(picked: list[dict]) -> list[dict]:
    """N_LONG of the points (indices 0, 3, 6, … of their order, the first ones where fewer)."""
    idx = list(range(0, len(picked), 3))[:N_LONG]
    idx += [i for i in range(len(picked)) if i not in idx][: N_LONG - len(idx)]
    return [dict(p, long=i in idx) for i, p in enumerate(picked)]


def _by_region(pts: list[dict], b: float) -> list[dict]:
    """The interface start at a b without a committed table: the atlas's grid points with
    flat states (s > 1), by region (REGION_POINTS), spread in γ − line 7."""
    grid = [dict(p, init="interface", table_class="", table_t=math.nan)
            for p in pts if p["source"] == "atlas" and p["b"] == b
            and p["gamma"] ** 2 - p["omega"] ** 2 > 1]  # fmt: skip
    out = []
    for reg, n in REGION_POINTS.items():
        c = [p for p in grid if p["region"] == reg]
        if reg == "lines 3-7" and len(c) < n:  # a band too thin for the grid: just above it
            c = [dict(p, region=JUST_ABOVE) for p in grid
                 if p["region"] == "above line 7" and _above7(p) < 0.4]  # fmt: skip
        out += _mark_long(_spread(c, n, _order))
    return out


def write_points(points: list[dict], path: Path) -> None:
    from pglsolver.io import write_text_atomic

    lines = [",".join(POINT_KEYS)]
    for p in points:
        lines.append(",".join(_fmt(p[k]) for k in POINT_KEYS))
    write_text_atomic("\n".join(lines) + "\n", path)


def _fmt(v) -> str:
    if isinstance(v, bool):
        return str(int(v))
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.6g}"
    return str(v)


def read_points(path: Path = OUT / "points.csv") -> list[dict]:
    out = []
    for r in csv.DictReader(path.open()):
        p: dict = dict(r)
        for k in ("omega", "gamma", "b", "table_t", "line3", "line7"):
            p[k] = float(r[k]) if r[k] else math.nan
        p["long"] = r["long"] == "1"
        out.append(p)
    return out


def group_of(p: dict) -> tuple:
    """(start, b, class): the committed table's class, the region for the interface start at
    b ≠ 4 (which no committed table ran)."""
    return (p["init"], p["b"], p["table_class"] or p["region"])


def subset(points: list[dict], per_group: int | None = None, classes: tuple[str, ...] = (),
           inits: tuple[str, ...] = ()) -> list[dict]:  # fmt: skip
    """The first ``per_group`` points of each (start, b, class) of points.csv (all where None),
    in the file's order (γ − line 7 within a group, the long run first: :func:`_mark_long`), so
    that a reduced study keeps the full one's long runs and extends to it; ``classes``,
    ``inits``: only those (classes or regions; all where empty)."""
    seen: dict[tuple, int] = defaultdict(int)
    out = []
    for p in points:
        g = group_of(p)
        if (classes and g[2] not in classes) or (inits and g[0] not in inits):
            continue
        seen[g] += 1
        if per_group is None or seen[g] <= per_group:
            out.append(p)
    return out


def point_id(p: dict) -> str:
    return f"b{p['b']:g}_w{p['omega']:g}_g{p['gamma']:g}_{p['init']}"


# --- the runs --------------------------------------------------------------------------------
def _replay_class():
    """LabelStability recording the history of a long run while two rules built for the cap
    decide where they would have stopped it (imported in the worker)."""
    from pglsolver.analysis.convergence import LABEL_DIM, Coarsening, LabelStability

    class OldRule(LabelStability):
        """The rule of NUMERICS_VERSION 4: no coarsening measures; the minority area
        extrapolated to the cap only."""

        def _measure(self, times, win, names, window) -> None:
            self.change = Coarsening({}, math.nan)

        def horizon(self, t: float, window: float | None = None) -> float:
            return self.t_stop - t

    class NewRule(LabelStability):
        """The stationary rule (docs/numerics.md, "Stationary states")."""

        stationary = True

    class Replay(LabelStability):
        def __init__(self, spec_run, spec_cap, cap: float) -> None:
            super().__init__(spec_run)
            self.cap = cap
            self.rules = {"old": OldRule(spec_cap), "new": NewRule(spec_cap)}
            self.fields: dict[str, np.ndarray] = {}
            self.stops: dict[str, dict] = {}
            self.at_cap: dict = {}

        def handle(self, step, run) -> None:
            self.psi = None
            self._run = run
            super().handle(step, run)

        def _observe(self, i: int) -> None:
            from pglsolver.analysis.patterns import pattern_name
            from pglsolver.numerics.runfile import fields

            data = self.series.data
            t = float(data[LABEL_DIM][i])
            f = fields(self._run.spec, self._run.X) if hasattr(self, "_run") else None
            psi = None if f is None else (f["psi_re"] + 1j * f["psi_im"]).astype(np.complex64)
            row = {"label": pattern_name(data["label_pattern"][i]), "t": t,
                   "confidence": float(data["label_confidence"][i])}  # fmt: skip
            for name, rule in self.rules.items():
                rule.series = self.series
                if rule.settled_at is None and t <= self.cap + 1e-9:
                    rule._observe(i)
                    if rule.stop:
                        self.stops[name] = {**row, "change_ratio": rule.change.ratio,
                                            "change_feature": rule.change.feature}  # fmt: skip
                        self.fields[f"stop_{name}"] = psi
            if abs(t - self.cap) < 1e-6:
                new = self.rules["new"]
                self.at_cap = {**row, "change_ratio": new.change.ratio,
                               "change_feature": new.change.feature,
                               "rates": dict(new.change.rates)}  # fmt: skip
                self.fields["cap"] = psi
            self.at_end = row
            self.fields["end"] = psi

    return Replay


def run_point(task: tuple[dict, Path]) -> dict:
    """Run one point to its cap (LONG × the cap where ``long``); the labels at both rules'
    stops, at the cap and at the end, and the fields there (saved to ``fields_dir``)."""
    from pglsolver.numerics.params import RunSpec
    from pglsolver.numerics.solver import run
    from pglsolver.study.config import load_config, solve_params

    p, fields_dir = task
    cfg = load_config(str(CONFIGS[p["source"]]))
    point = {"omega": p["omega"], "gamma": p["gamma"], "b": p["b"], "q": 0.0, "Phi": 0.0,
             "init": p["init"], "seed": 1}  # fmt: skip
    params = solve_params(cfg, point)
    cap = float(params["t_end"])
    mult = LONG if p["long"] else 1
    spec_cap = RunSpec.from_dict(params)
    spec_run = RunSpec.from_dict({**params, "t_end": cap * mult})
    Replay = _replay_class()
    rep = Replay(spec_run, spec_cap, cap)
    c0, w0 = time.process_time(), time.perf_counter()
    ds = run(spec_run, trackers=[rep], progress=False)
    cpu, wall = time.process_time() - c0, time.perf_counter() - w0
    np.savez_compressed(fields_dir / f"{point_id(p)}.npz",
                        **{k: v for k, v in rep.fields.items() if v is not None})  # fmt: skip
    hist = {k: [float(x) for x in v] for k, v in rep.series.data.items()}
    (fields_dir / f"{point_id(p)}.history.json").write_text(json.dumps(hist))
    return {
        **{k: p[k] for k in POINT_KEYS},
        "id": point_id(p),
        "L": spec_cap.domain.Lx,
        "dt": spec_cap.numerics.dt,
        "cap": cap,
        "t_end": cap * mult,
        "window": rep.rules["new"].window,
        "stop_old": rep.stops.get("old"),
        "stop_new": rep.stops.get("new"),
        "at_cap": rep.at_cap,
        "at_end": rep.at_end,
        "cpu": cpu,
        "wall": wall,
        "label_wall": float(ds.attrs["label_wall_time"]),
    }


def run_points(points: list[dict], part: int, parts: int, processes: int, out: Path) -> None:
    done = {r["id"] for r in load(out)}
    # longest first, then dealt to the parts in turn (before the finished ones are left out,
    # so that parts started at different times share nothing and leave nothing out)
    todo = sorted(points, key=lambda p: (-int(p["long"]), _rank(point_id(p))))
    todo = [p for p in todo[part - 1 :: parts] if point_id(p) not in done]
    RESULTS.mkdir(parents=True, exist_ok=True)
    print(f"{len(todo)} points to run in part {part}/{parts} (load {os.getloadavg()[0]:.2f})",
          flush=True)  # fmt: skip
    t0 = time.perf_counter()
    with mp.get_context("spawn").Pool(processes) as pool, out.open("a") as f:
        for i, r in enumerate(pool.imap_unordered(run_point, [(p, RESULTS) for p in todo]), 1):
            f.write(json.dumps(r) + "\n")
            f.flush()
            so, sn = r["stop_old"] or {}, r["stop_new"] or {}
            print(f"[{i}/{len(todo)} {time.perf_counter() - t0:.0f} s] {r['id']} "
                  f"{r['table_class']}: old {so.get('label', '-')}@{so.get('t', '-')} "
                  f"new {sn.get('label', '-')}@{sn.get('t', '-')} cap {r['at_cap']['label']} "
                  f"end {r['at_end']['label']}@{r['at_end']['t']:g} ({r['wall']:.0f} s)",
                  flush=True)  # fmt: skip
    print(f"part {part}/{parts}: {time.perf_counter() - t0:.0f} s wall "
          f"(load {os.getloadavg()[0]:.2f})")  # fmt: skip


def _rank(name: str) -> str:
    return hashlib.sha1(name.encode()).hexdigest()


def load(path: Path = OUT / "runs.jsonl") -> list[dict]:
    if not path.exists():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


# --- the table -------------------------------------------------------------------------------
def outcome(r: dict, rule: str) -> dict:
    """What rule ``rule`` makes of a point: status ok (settled at its stop, label and time) or
    provisional (the label at the cap); whether it kept its class to the cap and to the end."""
    stop = r[f"stop_{rule}"]
    label = stop["label"] if stop else r["at_cap"]["label"]
    return {
        "status": "ok" if stop else "provisional",
        "label": label,
        "t": stop["t"] if stop else r["cap"],
        "kept_cap": label == r["at_cap"]["label"],
        "kept_end": label == r["at_end"]["label"],
    }


def _median(values: tuple[float, ...]) -> float:
    return float(np.median(values)) if values else math.nan


def table(rows: list[dict]) -> str:
    """The markdown table of docs/stop_rule.md: per start, b and class (the committed
    table's class; the region for the interface start at b ≠ 4), for each rule the points
    it calls settled, how many of them change class by the cap and by 4× the cap, and the
    median stop time."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for r in rows:
        groups[(r["init"], r["b"], r["table_class"] or r["region"])].append(r)
    head = ("| start | b | class (study table) | points | long | rule | settled | changed by cap "
            "| changed by 4× cap (long) | median stop t | provisional |")  # fmt: skip
    out = [head, "|---" * 11 + "|"]
    for (init, b, cls), rs in sorted(
        groups.items(), key=lambda kv: (kv[0][0] != "noise", kv[0][1], kv[0][2])
    ):
        n_long = sum(r["long"] for r in rs)
        for rule in ("old", "new"):
            o = [outcome(r, rule) for r in rs]
            ok = [x for x in o if x["status"] == "ok"]
            ok_long = [x for x, r in zip(o, rs, strict=True) if x["status"] == "ok" and r["long"]]
            chg = sum(not x["kept_cap"] for x in ok)
            chg_end = sum(not x["kept_end"] for x in ok_long)
            med = _median(tuple(x["t"] for x in ok))
            out.append(f"| {init} | {b:g} | {cls} | {len(rs)} | {n_long} | {rule} | {len(ok)} "
                       f"| {chg} | {chg_end}/{len(ok_long)} | "
                       f"{'—' if math.isnan(med) else f'{med:.0f}'} "
                       f"| {len(rs) - len(ok)} |")  # fmt: skip
    return "\n".join(out)


def changes(rows: list[dict], rule: str) -> list[str]:
    """Every point rule ``rule`` calls settled whose class at the cap (or 4× the cap) is
    another, one line each."""
    out = []
    for r in rows:
        o = outcome(r, rule)
        if o["status"] == "ok" and not (o["kept_cap"] and o["kept_end"]):
            out.append(f"- {r['id']} ({r['table_class'] or r['region']}): {o['label']} at "
                       f"t = {o['t']:g}, {r['at_cap']['label']} at the cap {r['cap']:g}, "
                       f"{r['at_end']['label']} at t = {r['at_end']['t']:g}")  # fmt: skip
    return out


def totals(rows: list[dict], rule: str) -> dict:
    """Over all points: how many rule ``rule`` calls settled, how many of those change class
    by the cap, the long runs among them and how many of those change by 4× the cap, the
    median stop time of the settled ones, and the time simulated to the stops (the cap where
    provisional), the solves' cost."""
    o = [(outcome(r, rule), r) for r in rows]
    ok = [(x, r) for x, r in o if x["status"] == "ok"]
    long_ok = [(x, r) for x, r in ok if r["long"]]
    return {
        "points": len(rows),
        "settled": len(ok),
        "changed_cap": sum(not x["kept_cap"] for x, _ in ok),
        "long_settled": len(long_ok),
        "changed_end": sum(not x["kept_end"] for x, _ in long_ok),
        "median_t": _median(tuple(x["t"] for x, _ in ok)),
        "time": sum(x["t"] for x, _ in o),
    }


def torus_domains(mask: np.ndarray) -> tuple[int, int]:
    """(wrapping, closed): the connected components of ``mask`` on the periodic box that wrap
    it (a copy of one meets the next copy in the 2 × 2 tiling: walls across the box) and those
    that do not (closed domains, which curvature flow empties)."""
    from scipy import ndimage

    lab, n = ndimage.label(mask)
    parent = list(range(n + 1))

    def find(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for a, b in [*zip(lab[0], lab[-1], strict=True), *zip(lab[:, 0], lab[:, -1], strict=True)]:
        if a and b:
            parent[find(int(a))] = find(int(b))
    tiled, _ = ndimage.label(np.tile(mask, (2, 2)))
    ny, nx = mask.shape
    wrap = closed = 0
    for root in {find(i) for i in range(1, n + 1)}:
        ys, xs = np.nonzero(np.isin(lab, [i for i in range(1, n + 1) if find(i) == root]))
        y, x = int(ys[0]), int(xs[0])
        copies = {tiled[y, x], tiled[y + ny, x], tiled[y, x + nx], tiled[y + ny, x + nx]}
        wrap, closed = (wrap + 1, closed) if len(copies) < 4 else (wrap, closed + 1)
    return wrap, closed


def minority_topology(r: dict, key: str = "cap", fields_dir: Path = RESULTS) -> str:
    """Of the point's field ``key``: "wraps" where every minority-phase domain (the sign of
    A = Re(ψ e^{−iθ}) with less area) wraps the box, "closed" where none does, "both", or
    "none" (no minority phase, or no flat state)."""
    from pglsolver.theory.linear import flat_state

    try:
        _, theta = flat_state(r["omega"], r["gamma"])
    except ValueError:
        return "none"
    a = (np.load(fields_dir / f"{r['id']}.npz")[key] * np.exp(-1j * theta)).real
    minor = a > 0 if (a > 0).mean() < 0.5 else a <= 0
    if minor.mean() < 1e-3:
        return "none"
    wrap, closed = torus_domains(minor)
    return "wraps" if not closed else ("closed" if not wrap else "both")


def topology_table(rows: list[dict], topology: dict[str, str]) -> list[str]:
    """The fields named ``interface`` at the cap by their minority domains' topology
    (``topology``: point id -> :func:`minority_topology` at the cap), and the class of the
    long runs among them at 4× the cap, per start."""
    out = ["| topology at the cap | start | fields | long runs | their class at 4× the cap |",
           "|---|---|---|---|---|"]  # fmt: skip
    for kind in ("wraps", "closed", "both"):
        for init in ("noise", "interface"):
            rs = [r for r in rows if r["at_cap"]["label"] == "interface"
                  and topology[r["id"]] == kind and r["init"] == init]  # fmt: skip
            if not rs:
                continue
            ends: dict[str, int] = defaultdict(int)
            for r in rs:
                if r["long"]:
                    ends[r["at_end"]["label"]] += 1
            end = ", ".join(f"{k} {v}" for k, v in sorted(ends.items())) or "—"
            out.append(f"| {kind} | {init} | {len(rs)} | {sum(ends.values())} | {end} |")
    return out


def report_text(rows: list[dict], topology: dict[str, str] | None = None) -> str:
    """docs/stop_rule/table.md: the totals per rule, the table per (start, b, class) and every
    settled point whose class changes."""
    n_long = sum(r["long"] for r in rows)
    out = [
        "# Stop-rule validation",
        "",
        f"Made by `python benchmarks/bench_stop_rule.py report` from docs/stop_rule/runs.jsonl: "
        f"{len(rows)} points of docs/stop_rule/points.csv, {n_long} of them run to 4× the cap. "
        "`old`: the label-stability stop of NUMERICS_VERSION 4 (label, features and minority "
        "area); `new`: the current one, which also asks for stationary coarsening measures "
        '(docs/numerics.md, "Stationary states"). The class is the one the study tables of '
        "version 4 (docs/stop_rule/atlas_v4.csv, paper_b4_v4.csv) have at the point; for the "
        "interface start at b ≠ 4, which no such table has, the region.",
        "",
        "| rule | points | settled | changed class by the cap | long runs settled "
        "| changed class by 4× the cap | median stop t | time simulated to the stops |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for rule in ("old", "new"):
        t = totals(rows, rule)
        out.append(f"| {rule} | {t['points']} | {t['settled']} | {t['changed_cap']} "
                   f"| {t['long_settled']} | {t['changed_end']} | {t['median_t']:.0f} "
                   f"| {t['time']:.0f} |")  # fmt: skip
    out += ["", "Per start, b and class:", "", table(rows)]
    if topology is not None:
        out += ["", "Fields named `interface` at the cap, by their minority domains: wrapping the "
                "periodic box (walls across it) or closed (`minority_topology`):", ""]  # fmt: skip
        out += topology_table(rows, topology)
    for rule in ("old", "new"):
        out += [
            "",
            f"Settled points of the {rule} rule whose class changes by the cap or 4× the cap:",
            "",
        ]
        out += changes(rows, rule) or ["none"]
    return "\n".join(out) + "\n"


def write_topology(topology: dict[str, str], path: Path = OUT / "topology.csv") -> None:
    """The cap fields' :func:`minority_topology`, one row per point (the docs test rebuilds
    the table from it without the fields, which are not committed)."""
    from pglsolver.io import write_text_atomic

    lines = ["id,topology_at_cap", *(f"{k},{v}" for k, v in sorted(topology.items()))]
    write_text_atomic("\n".join(lines) + "\n", path)


def read_topology(path: Path = OUT / "topology.csv") -> dict[str, str]:
    with path.open() as f:
        return {r["id"]: r["topology_at_cap"] for r in csv.DictReader(f)}


# --- the gallery -----------------------------------------------------------------------------
def gallery(rows: list[dict], out_dir: Path, fields_dir: Path = RESULTS) -> list[Path]:
    """One picture per (b, start): each point's fields at the old rule's stop, the new rule's
    stop, the cap and the end (4× the cap for the long runs), A/a on a fixed scale, titled with
    the in-run label."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pglsolver.analysis.patterns import PATTERN_CLASSES
    from pglsolver.figures.style import provenance
    from pglsolver.io import savefig_atomic
    from pglsolver.theory.linear import flat_state

    paths = []
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for r in rows:
        groups[(r["b"], r["init"])].append(r)
    for (b, init), rs in sorted(groups.items()):
        rs = sorted(rs, key=lambda r: (r["table_class"] or r["region"], r["omega"], r["gamma"]))
        per_row = 4
        nrow = math.ceil(len(rs) / per_row)
        fig, axes = plt.subplots(nrow, 4 * per_row, figsize=(4 * per_row * 0.9, nrow * 1.05),
                                 squeeze=False)  # fmt: skip
        for ax in axes.flat:
            ax.axis("off")
        for j, r in enumerate(rs):
            z = np.load(fields_dir / f"{r['id']}.npz")
            try:
                amp, theta = flat_state(r["omega"], r["gamma"])
            except ValueError:
                amp, theta = 1.0, 0.0
            amp = amp if amp > 0 else 1.0
            labels = {"stop_old": r["stop_old"], "stop_new": r["stop_new"],
                      "cap": r["at_cap"], "end": r["at_end"]}  # fmt: skip
            for k, key in enumerate(labels):
                ax = axes[j // per_row, 4 * (j % per_row) + k]
                lab = labels[key]
                if key not in z.files or lab is None:
                    ax.set_title(f"{key}: —", fontsize=5)
                    continue
                a = (z[key] * np.exp(-1j * theta)).real / amp
                ax.imshow(a, cmap="RdBu_r", vmin=-1.6, vmax=1.6, interpolation="nearest")
                c = PATTERN_CLASSES[lab["label"]].color
                for s in ax.spines.values():
                    s.set_edgecolor(c)
                ax.set_title(f"{key} t={lab['t']:g}\n{lab['label'][:14]}", fontsize=5,
                             color="k", pad=1)  # fmt: skip
            axes[j // per_row, 4 * (j % per_row)].text(
                0, -0.25, f"{r['id']} ({r['table_class'] or r['region']})", fontsize=5,
                transform=axes[j // per_row, 4 * (j % per_row)].transAxes)  # fmt: skip
        fig.subplots_adjust(0.005, 0.005, 0.995, 0.985, 0.05, 0.6)
        path = out_dir / f"gallery_b{b:g}_{init}.png"
        savefig_atomic(fig, path, dpi=110, metadata=provenance())
        plt.close(fig)
        paths.append(path)
    return paths


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=["select", "run", "report", "gallery"])
    ap.add_argument("--part", type=int, default=1)
    ap.add_argument("--parts", type=int, default=1)
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--out", type=Path, default=OUT / "runs.jsonl")
    ap.add_argument(
        "--per-group",
        type=int,
        default=None,
        help="run only the first N points of each (start, b, class)",
    )
    ap.add_argument("--classes", default="", help="comma-separated classes or regions")
    ap.add_argument("--inits", default="", help="comma-separated starts (noise, interface)")
    a = ap.parse_args()
    OUT.mkdir(parents=True, exist_ok=True)
    if a.what == "select":
        pts = select()
        write_points(pts, OUT / "points.csv")
        print(f"{len(pts)} points, {sum(p['long'] for p in pts)} long")
    elif a.what == "run":
        names = tuple(x for x in a.classes.split(",") if x)
        inits = tuple(x for x in a.inits.split(",") if x)
        pts = subset(read_points(), a.per_group, names, inits)
        run_points(pts, a.part, a.parts, a.processes, a.out)
    elif a.what == "report":
        rows = load(a.out)
        if not rows:
            sys.exit(f"bench_stop_rule: no runs in {a.out}")
        from pglsolver.io import write_text_atomic

        topology = {r["id"]: minority_topology(r) for r in rows}
        write_topology(topology)
        text = report_text(rows, topology)
        write_text_atomic(text, OUT / "table.md")
        print(text)
    else:
        for path in gallery(load(a.out), OUT):
            print(path)


if __name__ == "__main__":
    main()
