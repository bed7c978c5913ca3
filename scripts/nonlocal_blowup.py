"""Eq. w without 1/S from noise (Fig. supos's ω = 1.2, γ = 1.75, b = 4, ε = 0.002, L = 160):
when each run blows up, at two dt, two N and several r0, against the gain
G = ε π r0² ω/b of pglsolver.numerics.models.pgle.nonlocal_gain (threshold 3/2).

    python scripts/nonlocal_blowup.py      # ≈ 15 s of one core

The runs are built past RunSpec.from_dict, which refuses these starts.
"""

from __future__ import annotations

from pglsolver.errors import BlowUpError
from pglsolver.numerics.models.pgle import nonlocal_gain
from pglsolver.numerics.params import InitSpec, RunSpec
from pglsolver.numerics.solver import run

BASE = dict(model="pgle", omega=1.2, gamma=1.75, b=4.0, eps=0.002, r0=40.0, w_norm="none",
            L=160.0, N=128, dt=0.1, stepper="split", t_end=60.0, init="interface", seed=1,
            noise=0.01)  # fmt: skip
CASES = ({}, {"dt": 0.02}, {"N": 256}, {"r0": 20.0}, {"r0": 28.0}, {"r0": 29.0, "t_end": 300.0},
         {"r0": 30.0}, {"r0": 32.0})  # fmt: skip


def blowup_time(**over) -> float | None:
    """The time the run from noise 0.01 blows up (None: it reaches its t_end)."""
    checked = RunSpec.from_dict({**BASE, **over})
    spec = RunSpec(checked.model, checked.params, checked.domain, checked.numerics,
                   InitSpec(kind="noise", seed=1, noise=0.01))  # fmt: skip
    try:
        run(spec)
    except BlowUpError as exc:
        return float(str(exc).split("t=")[1].split(" ")[0])
    return None


def main() -> None:
    for over in CASES:
        spec = RunSpec.from_dict({**BASE, **over})
        t = blowup_time(**over)
        gain = nonlocal_gain(spec.params, spec.domain.Lx * spec.domain.Ly)
        what = f"blows up at t = {t:g}" if t is not None else f"reaches t = {spec.numerics.t_end:g}"
        print(f"{over or 'caption values'}: G = {gain:.3f}, {what}")


if __name__ == "__main__":
    main()
