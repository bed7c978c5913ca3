"""docs/density.md "The density study" quotes config/density.yaml: its grid (K and epsilon
values, point count), model, mesh and numerics are built here from the config file, so a changed
config (or doc) fails until the other follows."""

from __future__ import annotations

import math

import yaml

from pglsolver.study.config import axis_values, grid, load_config
from tests.docs.test_quoted_numbers import ROOT, text

CONFIG = ROOT / "config" / "density.yaml"


def _join(values) -> str:
    return ", ".join(f"{v:g}" for v in values)


def test_density_doc_quotes_the_shipped_study():
    cfg = load_config(str(CONFIG))
    K, eps = axis_values(cfg, "K"), axis_values(cfg, "epsilon")
    (omega,), (b,) = axis_values(cfg, "omega"), axis_values(cfg, "b")
    m, mesh, n = cfg["model"], cfg["mesh"], cfg["numerics"]
    assert len(grid(cfg)) == len(K) * len(eps)
    doc = text("docs/density.md")
    for phrase in (
        f"K = {_join(K)} × ε = {_join(eps)} ({len(K)} × {len(eps)} = {len(K) * len(eps)} points)",
        f"at ω = {omega:g}, b = {b:g}, ρ0 = {m['rho0']:g}, β = {m['beta']:g}",
        f"(seed {_join(axis_values(cfg, 'seed'))})",
        f"(L = {mesh['L']:.6g}, N = {mesh['N']})",
        f"{n['stepper']} dt = {n['dt']:g} to t_end = {n['t_end']:g}",
        "snakemake --cores 2 --configfile config/density.yaml",
    ):
        assert phrase in doc, f"docs/density.md should say {phrase!r} (config/density.yaml)"
    # the box holds 4 critical wavelengths (k_c = 1 at omega = 3.5, b = 2, rho0 = 1)
    assert mesh["L"] == 8 * math.pi


def test_density_doc_yaml_block_is_the_shipped_grid():
    shipped = yaml.safe_load(CONFIG.read_text())
    raw = (ROOT / "docs" / "density.md").read_text()
    block = raw.split("## The density study", 1)[1].split("```yaml\n", 1)[1].split("```", 1)[0]
    quoted = yaml.safe_load(block)
    assert quoted["grid"] == {k: v for k, v in shipped["grid"].items() if k in quoted["grid"]}
    assert set(shipped["grid"]) - set(quoted["grid"]) <= {"init", "seed"}
    assert quoted["model"] == shipped["model"]
