"""Resolution study: which numerics does a phase label need? (issue 14)

A fixed sample of the points of ``config/paper_b4.yaml`` (b = 4, L = 100, noise start), drawn
per region of Fig. phase (below line 1, between lines 1 and 3, 3 and 7, above 7, so that every
region is covered whatever its share of the grid), is solved and classified exactly as the
workflow does it (:func:`pglsolver.study.config.solve_params`,
:func:`~pglsolver.study.jobs.solve_point`, :func:`~pglsolver.study.jobs.classify_point`) under
several settings (mesh N, stepper, dt,
the label-stability stop and its cap). Each setting's labels are compared with those of the
reference, the finest and longest setting (N = 256, ETDRK4, dt = 0.2, no early stop, t = 1000;
ETDRK4's error at dt = 0.2 is ~1e-5 at the solver benchmark's point, see docs/numerics.md),
and its cost per point (CPU seconds of the solve and classify jobs) is reported next to the
agreement. The cheapest setting with agreement >= 98 % is the one to use.

    python benchmarks/bench_resolution.py               # 33 points, every setting, 2 processes
    python benchmarks/bench_resolution.py --per-region 4 --settings ref n128_split_dt0.2
    python benchmarks/bench_resolution.py --report-only       # the table from the saved results
    python benchmarks/bench_resolution.py --init interface --per-region 4 \
        --settings ref n128_split_dt0.1_stop --out docs/resolution/interface.jsonl
    python benchmarks/bench_resolution.py --settings n128_split_dt0.1_stop_f32 \
        --out docs/resolution/results.jsonl        # float32 next to the saved float64 runs

``--init interface`` starts every point from two straight interfaces instead of noise (the
second start of paper_b4); only points with flat states (s > 1) are drawn, since elsewhere
that start does not exist.

Results are kept point by point in ``--out`` (JSON lines), so an interrupted study resumes
where it stopped; ``--report-only`` prints the markdown table of docs/resolution.md. Costs are
CPU seconds measured inside each worker (``time.process_time``), so two workers on two cores
do not distort them as much as wall times would; they still depend on the machine.
"""

from __future__ import annotations

import argparse
import functools
import json
import multiprocessing as mp
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "config" / "paper_b4.yaml"

#: name -> (mesh N, stepper, dt, label-stability stop on, t_end: the cap, or the fixed end)
SETTINGS: dict[str, tuple[int, str, float, bool, float]] = {
    "ref": (256, "etdrk4", 0.2, False, 1000.0),
    "n128_etdrk4_dt0.2_stop": (128, "etdrk4", 0.2, True, 1000.0),
    "n128_split_dt0.1_stop": (128, "split", 0.1, True, 1000.0),
    "n128_split_dt0.2_stop": (128, "split", 0.2, True, 1000.0),
    "n128_split_dt0.2_cap500": (128, "split", 0.2, True, 500.0),
    "n64_split_dt0.2_stop": (64, "split", 0.2, True, 1000.0),
    "n128_split_dt0.1_stop_f32": (128, "split", 0.1, True, 1000.0),
}
#: settings solved in single precision (``numerics.precision``; every other one is float64):
#: issue 20, float32 may become a study's default only where it changes no label
FLOAT32 = {"n128_split_dt0.1_stop_f32"}
REGIONS = ("below line 1", "lines 1-3", "lines 3-7", "above line 7")


def paper_config(path: Path = PAPER) -> dict:
    """The study config ``path`` (config/paper_b4.yaml) as the workflow reads it."""
    from pglsolver.study.config import load_config

    return load_config(str(path))


@functools.cache
def lines(omega: float, b: float) -> tuple[float, float, float]:
    """Lines 1, 3 and 7 at (omega, b); NaN where a line does not exist (small omega)."""
    from pglsolver import theory

    l3 = float(theory.line3(omega, b))
    l7 = float(theory.line7(omega, b)) if np.isfinite(l3) else np.nan
    return float(theory.line1(omega, b)), l3, l7


def region(omega: float, gamma: float, b: float) -> str:
    """Which region of Fig. phase (omega, gamma) lies in, from the theory lines 1, 3, 7.

    Where line 3 does not exist (omega <= 0.25 at b = 4) there are no stripes: every point
    above line 1 counts as "above line 7" (flat states, interfaces).
    """
    l1, l3, l7 = lines(omega, b)
    if gamma < l1:
        return REGIONS[0]
    if not np.isfinite(l3):
        return REGIONS[3]
    if gamma < l3:
        return REGIONS[1]
    if gamma < l7:
        return REGIONS[2]
    return REGIONS[3]


def sample_points(
    per_region: int,
    seed: int = 14,
    init: str = "noise",
    config: Path = PAPER,
    b: float | None = None,
) -> list[dict]:
    """``per_region`` grid points of paper_b4 from each region, drawn with a fixed seed (a
    third of that below line 1, where every setting finds ψ → 0), started from ``init``
    (``interface``: only points with flat states, s > 1)."""
    from pglsolver.study.config import grid

    cfg = paper_config(config)
    pts = [p for p in grid(cfg).to_dict("records") if p["init"] == "noise"]  # one per (ω, γ)
    if b is not None:  # one plane of a study over b (config/atlas.yaml)
        pts = [p for p in pts if abs(p["b"] - b) < 1e-9]
    if init != "noise":
        pts = [dict(p, init=init) for p in pts if p["gamma"] ** 2 - p["omega"] ** 2 > 1]
    rng = np.random.default_rng(seed)
    by_region: dict[str, list[dict]] = {r: [] for r in REGIONS}
    for p in pts:
        by_region[region(float(p["omega"]), float(p["gamma"]), float(p["b"]))].append(p)
    out = []
    for r in REGIONS:
        if not by_region[r]:
            continue
        n = max(1, per_region // 3) if r == REGIONS[0] else per_region
        idx = rng.choice(len(by_region[r]), size=min(n, len(by_region[r])), replace=False)
        out += [dict(by_region[r][i], region=r) for i in sorted(idx)]
    return out


def setting_config(name: str, config: Path = PAPER) -> dict:
    """The config ``config`` (paper_b4's) with the mesh and numerics of setting ``name``; under
    a numerics rule (config/atlas.yaml) they are the rule's inputs: L and the cap scale per
    point, dt stays within the stepper's stability limit."""
    N, stepper, dt, stop, t_end = SETTINGS[name]
    cfg = paper_config(config)
    cfg["mesh"]["N"] = N
    cfg["numerics"].update(stepper=stepper, dt=dt, t_end=t_end, steady_tol=None)
    cfg["numerics"]["precision"] = "float32" if name in FLOAT32 else "float64"
    cfg["convergence"]["enabled"] = stop
    return cfg


def solve_one(task: tuple[str, dict, Path]) -> dict:
    """Solve and classify one point under one setting; CPU seconds of each stage."""
    from pglsolver.io import read_status
    from pglsolver.study.config import solve_params
    from pglsolver.study.jobs import classify_point, solve_point

    name, point, config = task
    cfg = setting_config(name, config)
    params = solve_params(cfg, {k: v for k, v in point.items() if k != "region"})
    with tempfile.TemporaryDirectory() as tmp:
        state, label = Path(tmp, "state.nc"), Path(tmp, "label.nc")
        c0 = time.process_time()
        solve_point(params, state)
        c1 = time.process_time()
        pattern = classify_point(state, label, cfg["classifier"])
        c2 = time.process_time()
        st = read_status(state)
    return {
        "setting": name,
        "omega": float(point["omega"]),
        "gamma": float(point["gamma"]),
        "b": float(point["b"]),
        "init": str(point.get("init", "noise")),
        "region": point["region"],
        "pattern": pattern,
        "status": st["status"],
        "t_reached": float(st.get("t_reached", np.nan)),
        "solve_cpu": c1 - c0,
        "classify_cpu": c2 - c1,
    }


def key(r: dict) -> tuple:
    """(setting, ω, γ, b) of a result (records without ``b`` are paper_b4's, b = 4)."""
    point = (r["omega"], r["gamma"], r.get("b", 4.0))
    return (r["setting"], *(round(float(v), 6) for v in point))


def load(out: Path, init: str = "noise", b: float | None = None) -> dict[tuple, dict]:
    """The saved results of start ``init`` (records without ``init`` are noise starts), of the
    plane ``b`` only when given."""
    if not out.exists():
        return {}
    rows = (r for r in map(json.loads, out.read_text().splitlines()) if r)
    out_rows = {key(r): r for r in rows if r.get("init", "noise") == init}
    return {k: r for k, r in out_rows.items() if b is None or abs(k[3] - b) < 1e-9}


def report(results: dict[tuple, dict], names: list[str]) -> str:
    """Markdown table: agreement with the reference, per region, and cost per point."""
    ref = {k[1:]: r for k, r in results.items() if k[0] == "ref"}
    ref_cost = statistics.mean(r["solve_cpu"] + r["classify_cpu"] for r in ref.values())
    lines = [
        "| setting | N | stepper | dt | stop | t cap | agree | "
        + " | ".join(REGIONS)
        + " | CPU s/point (mean) | median t | provisional | vs ref |",
        "|---" * (11 + len(REGIONS)) + "|",
    ]
    disagreements = []
    for name in names:
        rows = [r for k, r in results.items() if k[0] == name and k[1:] in ref]
        if not rows:
            continue
        same = [r["pattern"] == ref[key(r)[1:]]["pattern"] for r in rows]
        per = []
        for reg in REGIONS:
            s = [ok for ok, r in zip(same, rows, strict=True) if r["region"] == reg]
            per.append(f"{sum(s)}/{len(s)}")
        cost = statistics.mean(r["solve_cpu"] + r["classify_cpu"] for r in rows)
        prov = sum(r["status"] == "provisional" for r in rows)
        N, stepper, dt, stop, t_end = SETTINGS[name]
        lines.append(
            f"| {name} | {N} | {stepper} | {dt:g} | {'label' if stop else 'none'} | {t_end:g} "
            f"| {100 * sum(same) / len(same):.1f} % ({sum(same)}/{len(same)}) | "
            + " | ".join(per)
            + f" | {cost:.1f} | {statistics.median(r['t_reached'] for r in rows):.0f} "
            f"| {prov}/{len(rows)} | {cost / ref_cost:.3f} |"
        )
        for ok, r in zip(same, rows, strict=True):
            if not ok:
                rr = ref[key(r)[1:]]
                disagreements.append(
                    f"- {name}: ω = {r['omega']:g}, γ = {r['gamma']:g}, b = {key(r)[3]:g} "
                    f"({r['region']}): "
                    f"{r['pattern']} ({r['status']}), reference {rr['pattern']}"
                )
    verdict = "Disagreements:" if disagreements else "No disagreements."
    return "\n".join([*lines, "", verdict, *disagreements])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--per-region", type=int, default=10)
    ap.add_argument("--settings", nargs="+", default=list(SETTINGS), choices=list(SETTINGS))
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument(
        "--out", type=Path, default=ROOT / "benchmarks" / "results" / "resolution.jsonl"
    )
    ap.add_argument("--init", choices=["noise", "interface"], default="noise")
    ap.add_argument("--config", type=Path, default=PAPER, help="study config (paper_b4's)")
    ap.add_argument("--b", type=float, help="the plane b of a study over b (config/atlas.yaml)")
    ap.add_argument("--report-only", action="store_true")
    a = ap.parse_args()
    names = ["ref", *[n for n in a.settings if n != "ref"]]
    if not a.report_only:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        done = load(a.out, a.init)
        points = sample_points(a.per_region, init=a.init, config=a.config, b=a.b)
        # the expensive reference first
        tasks = [(n, p, a.config) for n in names for p in points
                 if key({"setting": n, **p}) not in done]  # fmt: skip
        print(f"{len(points)} points x {len(names)} settings: {len(tasks)} runs to do "
              f"(load {os.getloadavg()[0]:.2f})", flush=True)  # fmt: skip
        t0 = time.perf_counter()
        with mp.get_context("spawn").Pool(a.processes) as pool, a.out.open("a") as f:
            for i, r in enumerate(pool.imap_unordered(solve_one, tasks), 1):
                f.write(json.dumps(r) + "\n")
                f.flush()
                print(f"[{i}/{len(tasks)} {time.perf_counter() - t0:.0f} s] {r['setting']} "
                      f"ω={r['omega']:g} γ={r['gamma']:g}: {r['pattern']} ({r['status']}, "
                      f"t={r['t_reached']:g}, {r['solve_cpu']:.1f} s)", flush=True)  # fmt: skip
    results = load(a.out, a.init, a.b) if a.out.is_file() else {}
    if not results:
        saved = ROOT / "docs" / "resolution" / ("results.jsonl" if a.init == "noise"
                                               else "interface.jsonl")  # fmt: skip
        sys.exit(f"bench_resolution: no {a.init} results in {a.out}; run the study first, or "
                 f"give --out {saved.relative_to(ROOT)} (the committed results)")  # fmt: skip
    print(report(results, names))
    print(f"\nload {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
