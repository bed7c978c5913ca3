"""The time scales of the label stop's stationarity test, for docs/numerics.md ("Stationary
states"): per box (b, its L and cap under config/atlas.yaml's numerics rule; b = 4 is also
paper_b4's box) and ω, at γ − line 7 = 0.05, 0.15, 0.5, 1 above line 7 the surface tension
σ_s (coef3), the lifetime L²/(8σ_s) of a disk of radius L/2 under curvature flow, the horizon
H* = label_tol L²/(2πσ_s) over which one closed domain's area fraction changes by label_tol,
and 1/(σ_s k₁²), the relaxation time of a wall's longest mode k₁ = 2π/L; at 0.05 and 0.15
below line 7 the walls' growth time 1/λ_max (eq16 over k = 2πn/L). A few seconds of CPU::

    .venv/bin/python scripts/stationary_scales.py
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from pglsolver.theory.interface_profile import interface_fd
from pglsolver.theory.interface_stability import surface_tension, transverse_spectrum

ROOT = Path(__file__).resolve().parents[1]
#: (b, ω): the boxes and frequencies of the table.
CASES = ((2.0, 2.0), (4.0, 1.0), (4.0, 2.0), (4.0, 3.0), (8.0, 2.0))
ABOVE, BELOW = (0.05, 0.15, 0.5, 1.0), (0.05, 0.15)
LABEL_TOL = 0.1


def box(b: float) -> tuple[float, float]:
    """L and the cap at ω = 2 of config/atlas.yaml's numerics rule."""
    from pglsolver.study.config import load_config, solve_params

    cfg = load_config(str(ROOT / "config" / "atlas.yaml"))
    p = solve_params(cfg, {"omega": 2.0, "gamma": 3.0, "b": b, "q": 0.0, "Phi": 0.0,
                           "init": "noise", "seed": 1})  # fmt: skip
    return float(p["L"]), float(p["t_end"])


def line7_of(b: float, omega: float) -> float:
    for r in csv.DictReader((ROOT / "docs" / "atlas" / "lines.csv").open()):
        if float(r["b"]) == b and abs(float(r["omega"]) - omega) < 1e-9:
            return float(r["line7"])
    raise KeyError((b, omega))


def lambda_max(omega: float, gamma: float, b: float, L: float) -> float:
    iface = interface_fd(omega, gamma, b)
    ks = 2 * math.pi * np.arange(1, 12) / L
    return max(float(np.max(transverse_spectrum(k, iface, n_eig=2).real)) for k in ks)


def main() -> None:
    print("| b | L | cap | ω | line 7 | γ − line 7 | σ_s | L²/(8σ_s) | H* | 1/(σ_s k₁²) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    below = []
    for b, omega in CASES:
        L, cap = box(b)
        l7 = line7_of(b, omega)
        k1 = 2 * math.pi / L
        for d in ABOVE:
            s = surface_tension(interface_fd(omega, l7 + d, b))
            print(f"| {b:g} | {L:.0f} | {cap:.0f} | {omega:g} | {l7:.4f} | +{d:g} | {s:.3f} "
                  f"| {L * L / (8 * s):.0f} | {LABEL_TOL * L * L / (2 * math.pi * s):.0f} "
                  f"| {1 / (s * k1 * k1):.0f} |")  # fmt: skip
        below.append((b, L, omega, [1 / lambda_max(omega, l7 - d, b, L) for d in BELOW]))
    print("\n| b | L | ω | 1/λ_max at line 7 − 0.05 | at line 7 − 0.15 |\n|---|---|---|---|---|")
    for b, L, omega, times in below:
        print(f"| {b:g} | {L:.0f} | {omega:g} | {times[0]:.0f} | {times[1]:.0f} |")


if __name__ == "__main__":
    main()
