"""Longer time-stepping check of the super-oscillon branch near its folds (issue 23).

The test (tests/theory/test_superoscillon_timestep.py) checks two gammas far from the slow
folds; this script steps states near fold 1 (1.78836) and fold 2 (1.80288), where eigenvalues
are small and the runs long (t = 1000), and writes docs/figures/superoscillon_timestep.md. Each
run: the state of the branch (R = 60, h = 0.05) laid on a 2-D periodic box L = 32, N = 96
(ETDRK4, dt = 0.1, seeded noise 1e-3), max |psi - psi0| recorded every 100 time units. A few
minutes of CPU::

    .venv/bin/python scripts/superoscillon_timestep.py
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

from pglsolver.io import grid_coords, write_atomic
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.solver import run
from pglsolver.theory.linear import flat_state
from pglsolver.theory.superoscillon import RadialSolution
from pglsolver.theory.superoscillon_branch import (
    leading_eigenvalues,
    spot_radius,
    states_at,
    superoscillon_branch,
)

ROOT = Path(__file__).resolve().parents[1]
L, N, T_END = 32.0, 96, 1000.0


def plane(sol: RadialSolution) -> np.ndarray:
    x = grid_coords(L, L, N, N)["x"].values
    X, Y = np.meshgrid(x, x)
    r = np.hypot(X - L / 2, Y - L / 2)
    A = np.interp(r, sol.r, sol.A, right=np.sqrt(sol.s - 1))
    B = np.interp(r, sol.r, sol.B, right=0.0)
    return (A + 1j * B) * np.exp(1j * flat_state(sol.omega, sol.gamma)[1])


def step(sol: RadialSolution, gamma: float, t_end: float, tmp: Path) -> tuple[list, float]:
    """Run from ``sol``'s profile at ``gamma``; (max |psi - psi0| every 100, final radius)."""
    psi0 = plane(sol)
    path = tmp / f"start_{gamma}_{sol.A[0]:.3f}.nc"
    write_atomic(xr.Dataset({"psi_re": (("y", "x"), psi0.real),
                             "psi_im": (("y", "x"), psi0.imag)},
                            coords=grid_coords(L, L, N, N)), path)  # fmt: skip
    spec = RunSpec.from_dict(dict(omega=sol.omega, gamma=gamma, b=sol.b, L=L, N=N, dt=0.1,
                                  t_end=t_end, stepper="etdrk4", init=str(path), perturb=1e-3,
                                  seed=1, snapshot_every=100.0))  # fmt: skip
    out = run(spec, progress=False)
    snaps = out["psi_re_snap"].values + 1j * out["psi_im_snap"].values
    dev = [float(d) for d in np.max(abs(snaps - psi0), axis=(1, 2))]
    # radius of the final spot along the row through the centre, in the locked frame
    theta = flat_state(sol.omega, gamma)[1]
    row = (snaps[-1, N // 2] * np.exp(-1j * theta)).real[N // 2 :]
    x = grid_coords(L, L, N, N)["x"].values[N // 2 :] - L / 2
    return dev, spot_radius(x, row)


def main() -> int:
    br = superoscillon_branch(1.0, 4.0, 1.8)
    f1, f2 = br.fold_gamma[1], br.fold_gamma[2]
    s = states_at(br, 1.7895)
    cases = [
        (f"γ = 1.7895 (fold 1 + {1.7895 - f1:.4f}), stable state A(0) = {s[1].A[0]:.3f}", s[1],
         1.7895),
        (f"γ = 1.775 (fold 1 − {f1 - 1.775:.4f}: no state there) from the same state", s[1],
         1.775),
    ]  # fmt: skip
    s = states_at(br, 1.795)
    cases.append((f"γ = 1.795, middle (unstable) state A(0) = {s[2].A[0]:.3f}", s[2], 1.795))
    s = states_at(br, 1.8)
    cases.append((f"γ = 1.81 (fold 2 + {1.81 - f2:.4f}: no middle or third state) from the "
                  f"γ = 1.8 state A(0) = {s[3].A[0]:.3f}", s[3], 1.81))  # fmt: skip
    lines = ["# Super-oscillons near the folds, time-stepped (scripts/superoscillon_timestep.py)",
             "", "| start | λ0 of the start | max abs(ψ − ψ0) at t = 100, 200, … | spot radius at "
             "the end (start) |", "|---|---|---|---|"]  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        for label, sol, g in cases:
            t0 = time.process_time()
            lam = leading_eigenvalues(sol, modes=(0,))[0] if g == sol.gamma else float("nan")
            dev, rad = step(sol, g, T_END, Path(tmp))
            lines.append(f"| {label} | {lam:+.5f} | {', '.join(f'{d:.3f}' for d in dev)} | "
                         f"{rad:.2f} ({spot_radius(sol.r, sol.A):.2f}) |")  # fmt: skip
            print(lines[-1], f"[{time.process_time() - t0:.0f} s]", flush=True)
    (ROOT / "docs" / "figures" / "superoscillon_timestep.md").write_text("\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
