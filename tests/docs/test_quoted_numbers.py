"""The numbers the docs quote from a shipped config (grid sizes, ranges, mesh, numerics, the
paper_b4 cost) are the numbers that config gives: each expected phrase is built from the
config file, so a changed config (or doc) fails here until the other follows."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
import yaml

from pglsolver.study.config import axis_values, load_config
from pglsolver.study.resources import solve_resources

ROOT = Path(__file__).resolve().parents[2]


def text(rel: str) -> str:
    """A doc (or config) with every run of whitespace (and ``#`` comment starts) as one space."""
    raw = (ROOT / rel).read_text()
    if rel.endswith(".yaml"):
        raw = re.sub(r"^#\s?", "", raw, flags=re.M)
    return " ".join(raw.split())


def config(name: str) -> dict:
    return load_config(str(ROOT / "config" / name))


def grid_numbers(cfg: dict) -> dict:
    """The quoted figures of a study: sizes and ends of its omega and gamma axes, mesh, numerics."""
    om, ga = axis_values(cfg, "omega"), axis_values(cfg, "gamma")
    (b,) = axis_values(cfg, "b")
    n = cfg["numerics"]
    tol = n["steady_tol"]
    return {
        "no": len(om), "ng": len(ga), "omin": f"{min(om):g}", "omax": f"{max(om):g}",
        "gmin": f"{min(ga):g}", "gmax": f"{max(ga):g}", "b": f"{b:g}",
        "L": f"{cfg['mesh']['L']:g}", "N": cfg["mesh"]["N"], "dt": f"{n['dt']:g}",
        "t_end": f"{n['t_end']:g}", "stepper": n["stepper"].upper(),
        "tol": f"{tol:.0e}".replace("e-0", "e-") if tol else "off",
    }  # fmt: skip


def paper_b4_cpu_minutes(starts: int | None = None) -> int:
    """As :func:`paper_b4_cpu_hours`, in minutes as the cost model returns them."""
    cfg = config("paper_b4.yaml")
    g = grid_numbers(cfg)
    n = cfg["numerics"]
    starts = len(axis_values(cfg, "init")) if starts is None else starts
    return solve_resources(g["N"], n["t_end"], n["dt"], n["stepper"], time_safety=1.0,
                           points=g["no"] * g["ng"] * starts)["runtime"]  # fmt: skip


def paper_b4_cpu_hours(starts: int | None = None) -> int:
    """CPU hours of config/paper_b4.yaml if every point runs to t_end, by the cost model of
    pglsolver.study.resources without its safety factor, to two significant figures: for
    ``starts`` of its starts (default: all of them, ``grid.init``; each start is its own
    (ω, γ) grid of points)."""
    hours = paper_b4_cpu_minutes(starts) / 60
    return int(round(hours, -math.floor(math.log10(hours)) + 1))


def phrases() -> list[tuple[str, str]]:
    """(doc, the phrase it must contain), each phrase filled in from a shipped config."""
    d = grid_numbers(config("config.yaml"))
    p = grid_numbers(config("paper_b4.yaml"))
    h = grid_numbers(config("hysteresis.yaml"))
    hyst = axis_values(config("hysteresis.yaml"), "gamma")
    cpu, one = paper_b4_cpu_hours(), paper_b4_cpu_hours(1)
    hcfg = config("hysteresis.yaml")
    t_h, n_h = hcfg["numerics"]["t_end"], len(hyst)
    return [
        ("README.md", "an {no} × {ng} (ω, γ) grid at b = {b} (ω {omin}–{omax}, γ {gmin}–{gmax}, "
         "L = {L}, N = {N}, {stepper})".format(**d)),
        ("README.md", f"t = {d['t_end']} the cap"),
        ("README.md", f"{d['no'] * d['ng']} points in batches of "
         f"{config('config.yaml')['resources']['batch_size']}"),
        ("README.md", "default: {no} × {ng} (ω, γ) at b = {b}, L = {L}, N = {N}, {stepper}"
         .format(**d)),
        ("README.md", "({no} × {ng} points, L = {L}, N = {N}, {stepper} dt = {dt}, t ≤ {t_end})"
         .format(**p)),
        ("README.md", f"at most ≈ {cpu} CPU hours"),
        ("README.md", "at ω = {omin}, b = {b}".format(**h)),
        ("docs/workflow.md", ": {no} × {ng} points, ω ∈ [{omin}, {omax}], γ ∈ [{gmin}, {gmax}], "
         "b = {b}, L = {L}, N = {N}, {stepper}, dt = {dt}, t_end = {t_end}, steady tolerance "
         "{tol}".format(**d)),
        ("docs/workflow.md", "ω ∈ [{omin}, {omax}] and γ ∈ [{gmin}, {gmax}] in steps of 0.1 "
         "({no} × {ng} = {n} points), L = {L}, N = {N}, {stepper} dt = {dt}, to a settled label "
         "and a stationary state or t = {t_end}".format(n=p["no"] * p["ng"], **p)),
        ("docs/workflow.md", f"both starts at ≈ {cpu} CPU hours"),
        ("docs/workflow.md", f"one start's {p['no'] * p['ng']} points, each run to its cap, at "
         f"≈ {one} CPU hours"),
        ("docs/workflow.md", f"time_safety=1)` returns {paper_b4_cpu_minutes(1)} minutes"),
        ("docs/paper_b4.md", f"at ≈ {cpu} CPU hours"),
        # the chained clock: the up-sweep's last point starts after n - 1 capped points
        ("docs/default.md", f"integrates at most t_end = {t_h:g} more"),
        ("docs/default.md", f"The {n_h - 1} up-sweep points before it ran to their caps, so the "
         f"last one started at t = {(n_h - 1) * t_h:g}"),
        ("docs/workflow.md", f"γ = {min(hyst):g} … {max(hyst):g}"),
        ("config/paper_b4.yaml", "({no} x {ng} = {n} points".format(n=p["no"] * p["ng"], **p)),
    ]  # fmt: skip


@pytest.mark.parametrize(("doc", "phrase"), phrases(), ids=lambda v: v[:40])
def test_doc_quotes_the_config(doc: str, phrase: str) -> None:
    assert phrase in text(doc), f"{doc} should say {phrase!r} (from the shipped config)"


def test_paper_b4_steps_match_its_grid() -> None:
    """'steps of 0.1' in the cost section: the grid's spacing on both axes."""
    cfg = config("paper_b4.yaml")
    for axis in ("omega", "gamma"):
        v = axis_values(cfg, axis)
        assert max(abs((v[i + 1] - v[i]) - 0.1) for i in range(len(v) - 1)) < 1e-9
    assert yaml.safe_load((ROOT / "config/paper_b4.yaml").read_text())["study"] == "paper_b4"
