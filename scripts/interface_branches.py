"""The stationary straight interfaces of int_s near line 3: their branches in gamma at one omega, b.

Pseudo-arclength continuation (:mod:`pglsolver.theory.continuation`) of the finite-difference
interface of :mod:`pglsolver.theory.interface_profile` on one fixed grid (the default grid of
line 3 + 0.002, the widest needed), from two starts at ``--gamma0``:

* ``single``: the single wall followed down from line 3 + 4 (the branch line 7 lies on);
* ``tanh``: what a Newton solve from the b = 0 tanh finds at gamma0 (near line 3 at small b,
  a tight three-wall state).

Each is continued down in gamma (through folds) and up. For every point it prints gamma, the
number of walls (sign changes of A), sigma (coef3) and the largest growth rate at k = 0
(about 0 = the translation mode: stable in 1-D; positive: unstable), the zeros of sigma along
each branch and the located folds. docs/theory.md ("Interface branches at small b") quotes
its output (about a minute of CPU each)::

    .venv/bin/python scripts/interface_branches.py --omega 2 --b 1 --gamma0 2.32
    .venv/bin/python scripts/interface_branches.py --omega 2.6 --b 0.5 --gamma0 2.80
"""

from __future__ import annotations

import argparse
from functools import lru_cache

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigs

from pglsolver.theory.continuation import continue_branch, newton_fixed
from pglsolver.theory.interface_profile import (
    FiniteDifferences,
    Interface,
    _default_grid,
    interface_fd,
)
from pglsolver.theory.interface_stability import surface_tension
from pglsolver.theory.linear import line3


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--omega", type=float, required=True)
    ap.add_argument("--b", type=float, required=True)
    ap.add_argument("--gamma0", type=float, required=True, help="gamma of the two starts")
    ap.add_argument("--up", type=float, default=0.15, help="continue up to gamma0 + this")
    ap.add_argument("--steps", type=int, default=150, help="most points per direction")
    a = ap.parse_args()
    om, b = a.omega, a.b
    g3 = float(line3(om, b))
    # a grid symmetric about x = 0 with a node there: the wall is odd, (A, B)(-x) = -(A, B)(x),
    # and is solved on x > 0 only (the translation mode, even, is left out; it would make the
    # continuation drift sideways)
    x0 = _default_grid(om, g3 + 0.002, b, None, None)
    n = 2 * ((x0.size - 1) // 2)
    x = np.linspace(x0[0], x0[-1], n + 1)
    xi = x[1:-1]
    m, c = xi.size, xi.size // 2
    k = m - c - 1  # nodes with x > 0
    right = np.arange(c + 1, m)
    rows = np.r_[right, m + right]
    half = sp.lil_matrix((m, k))
    half[right, np.arange(k)] = 1.0
    half[c - 1 - np.arange(k), np.arange(k)] = -1.0  # x_(c-j) = -x_(c+j)
    P = sp.block_diag([half, half], format="csc")

    @lru_cache(maxsize=8)
    def fd(g: float) -> FiniteDifferences:
        return FiniteDifferences(om, g, b, np.sqrt(g * g - om * om), x)

    def full(w):
        u = P @ w
        return u[:m], u[m:]

    def F(w, g):
        return fd(float(g)).residual(*full(w))[rows]

    def J(w, g):
        return (fd(float(g)).operator(*full(w))[rows] @ P).tocsc()

    def F_lam(w, g, d=1e-6):
        return (F(w, g + d) - F(w, g - d)) / (2 * d)

    def iface(w, g):
        s = np.sqrt(g * g - om * om)
        A, B = full(w)
        r = np.sqrt(s - 1)
        return Interface(om, g, b, s, x, np.r_[-r, A, r], np.r_[0.0, B, 0.0], "fd")

    def growth(p: Interface) -> float:
        """Largest Re lambda of L at k = 0 (both parities), by shift-invert about 1 (above
        the spectrum, so the eigenvalues found first are those of largest real part)."""
        op = fd(float(p.gamma)).operator(p.A[1:-1], p.B[1:-1])
        return float(np.max(eigs(op, k=4, sigma=1.0, return_eigenvectors=False).real))

    def on_grid(it: Interface, g):
        w = np.r_[np.interp(xi[right], it.x, it.A), np.interp(xi[right], it.x, it.B)]
        return newton_fixed(F, J, w, g)

    single = interface_fd(om, g3 + 4.0, b)
    while single.gamma > a.gamma0:
        g = max(a.gamma0, g3 + 0.5 * (single.gamma - g3))
        single = interface_fd(om, g, b, guess=single, fallback=False)
    starts = {"single": single, "tanh": interface_fd(om, a.gamma0, b)}
    print(f"omega = {om:g}, b = {b:g}: line 3 at gamma = {g3:.5f}; grid {x.size} points, "
          f"half-width {x[-1]:.0f}")  # fmt: skip
    for name, it in starts.items():
        u0 = on_grid(it, a.gamma0)
        for direction in (-1, 1):
            br = continue_branch(F, J, F_lam, u0, a.gamma0, ds=0.002, ds_max=0.01,
                                 direction=direction, max_steps=a.steps,
                                 lam_range=(g3 + 1e-4, a.gamma0 + a.up))  # fmt: skip
            print(f"\n{name} start, {'down' if direction < 0 else 'up'} ({br.stop_reason}):")
            print("   gamma    walls   sigma    lambda(k=0)")
            prev = None
            for i, (w, g) in enumerate(zip(br.u, br.lam, strict=True)):
                p = iface(w, g)
                row = (g, p.walls, surface_tension(p))
                if prev is not None and row[2] * prev[2] < 0:
                    gz = prev[0] + (g - prev[0]) * prev[2] / (prev[2] - row[2])
                    print(f"  sigma = 0 at gamma = {gz:.5f}")
                if i % 10 == 0 or (prev and row[1] != prev[1]) or i == len(br.lam) - 1:
                    print(f"  {g:.5f}  {row[1]:4d}  {row[2]:+.4f}  {growth(p):+.2e}")
                prev = row
            for f in br.folds:
                print(f"  fold ({f.kind}) at gamma = {f.lam:.5f}")


if __name__ == "__main__":
    main()
