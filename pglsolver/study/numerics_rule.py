"""The per-point numerics rule of a study over b (``numerics_rule:``, config/atlas.yaml).

The study's ``mesh`` (L, N) and ``numerics`` (dt, t_end) are those the resolution study
validated at one dispersion ratio, ``b_ref`` (b = 4: docs/resolution.md). The rule carries them
to every point (ω, γ, b) of the study:

* **Box** (per plane b): the shortest wavelength that grows from noise anywhere in the plane is
  the onset wavelength of line 1 at the plane's largest ω, λ₁ = 2π/k₁ with
  k₁² = (b ω_max − 1)/(1 + b²) (cond1; :func:`fastest_growth`: the fastest-growing wavenumber of
  ψ = 0 falls with γ, so its largest value is on line 1). The box is L(b) = L_ref λ₁(b)/λ₁(b_ref)
  on the same N: every plane has the validated points per shortest wavelength and the same box
  measured in wavelengths. Where b ω_max ≤ 1 nothing grows at finite k and the box stays L_ref.
* **Time step** (per point): min(dt_ref, the stepper's stability limit at the point's γ)
  (:func:`pglsolver.numerics.stability.max_stable_dt`; the split step has none).
* **Cap** (per point): t_ref (L/L_ref)², since closed domains shrink by curvature at a rate
  ~ 1/R² and the validated cap left the slowest of them time to vanish (docs/resolution.md),
  but at least t_ref; at least ``cap_growth_times`` growth times ln(1/noise)/σ* of the noise
  (σ* the largest growth rate of ψ = 0, :func:`fastest_growth`) so that a slowly growing
  pattern exists before its label is judged; at most ``cap_max``.

N stays the study's on every plane, so the fields of the cube stack (its ``Lx``, ``Ly``, ``dt``,
``t_end`` variables say what each point ran with). docs/resolution.md has the check of the rule
at the smallest and largest b of the atlas.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from pglsolver.errors import ParameterError
from pglsolver.theory._common import s_of

__all__ = ["box_scale", "fastest_growth", "onset_k2", "point_numerics", "rule_enabled"]


def fastest_growth(omega: float, gamma: float, b: float) -> tuple[float, float]:
    """The fastest-growing mode of ψ = 0 of eq1 (cond1): ``(k*², σ*)``.

    The growth rate σ(k²) = −1 − k² + Re √(γ² − (ω − b k²)²) (b > 0) is concave in k² where
    the root is real and −1 − k² elsewhere, so its maximum is at k = 0,
    σ = −1 + Re √(γ² − ω²), or where dσ/dk² = 0, i.e. ω − b k² = γ/√(1 + b²):
    k*² = (ω − γ/√(1 + b²))/b, σ* = −1 − k*² + γ b/√(1 + b²), whichever is larger. The onset
    (σ* = 0 at k*² > 0) is line 1, cond1.
    """
    if b <= 0:
        raise ParameterError("b", b, "the numerics rule needs b > 0")
    s = s_of(omega, gamma)  # σ(0) = −1 + Re √(γ² − ω²): NaN (no real root) counts 0
    best = (0.0, -1.0 + (s if s > 0 else 0.0))
    root = math.sqrt(1.0 + b * b)
    k2 = (omega - gamma / root) / b
    if k2 > 0 and gamma > 0:
        best = max(best, (k2, -1.0 - k2 + gamma * b / root), key=lambda m: m[1])
    return best


def onset_k2(omega: float, b: float) -> float:
    """k₁² = (b ω − 1)/(1 + b²): the squared wavenumber at onset on line 1 (cond1); ≤ 0 where
    the k = 0 mode goes first (b ω ≤ 1)."""
    return (b * omega - 1.0) / (1.0 + b * b)


def box_scale(b: float, b_ref: float, omega_max: float) -> float:
    """L(b)/L_ref = λ₁(b)/λ₁(b_ref) = k₁(b_ref)/k₁(b) at ω_max (1 where b ω_max ≤ 1)."""
    k2_ref = onset_k2(omega_max, b_ref)
    if k2_ref <= 0:
        raise ParameterError(
            "numerics_rule.b_ref", b_ref,
            f"has no finite-wavenumber onset at the study's largest omega {omega_max:g} "
            "(b_ref * omega_max <= 1): the rule has no wavelength to scale",
        )  # fmt: skip
    k2 = onset_k2(omega_max, b)
    return 1.0 if k2 <= 0 else math.sqrt(k2_ref / k2)


def rule_enabled(config: Mapping[str, Any]) -> bool:
    """Whether the study's points take their numerics from the rule."""
    return bool(config.get("numerics_rule", {}).get("enabled"))


def point_numerics(
    config: Mapping[str, Any], point: Mapping[str, Any], omega_max: float
) -> dict[str, float]:
    """The box (``L``, and ``Lx``/``Ly`` where the mesh sets them), ``dt`` and ``t_end`` of one
    point under the study's ``numerics_rule`` (module docstring), ``omega_max`` the largest ω of
    the study's grid axis (so that a refinement point beyond it does not change every box);
    its other numerics are the study's."""
    from pglsolver.numerics.stability import max_stable_dt

    rule, mesh, num = config["numerics_rule"], config["mesh"], config["numerics"]
    omega, gamma, b = (float(point[k]) for k in ("omega", "gamma", "b"))
    scale = box_scale(b, float(rule["b_ref"]), omega_max)
    out = {k: scale * float(mesh[k]) for k in ("L", "Lx", "Ly") if mesh.get(k) is not None}
    out["dt"] = min(float(num["dt"]), max_stable_dt(num["stepper"], gamma))
    t_ref = float(num["t_end"])
    cap_max = float(rule["cap_max"]) if rule.get("cap_max") is not None else 2.0 * t_ref
    _, rate = fastest_growth(omega, gamma, b)
    noise = float(config["initial"].get("noise") or 0.0)
    cap = t_ref * max(1.0, scale * scale)
    if rate > 0 and 0 < noise < 1:
        cap = max(cap, float(rule["cap_growth_times"]) * math.log(1.0 / noise) / rate)
    # whole label intervals: the cap is where a label is taken (convergence.label_every)
    every = float(config["convergence"].get("label_every") or 10.0)
    out["t_end"] = float(min(cap_max, every * np.ceil(cap / every - 1e-9)))
    return out
