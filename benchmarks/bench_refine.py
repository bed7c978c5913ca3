"""Points and cost of boundary refinement vs a uniform 4x finer grid (synthetic classes).

A 13 x 13 (omega, gamma) grid with a curved class boundary gamma = 1.5 + 0.5 omega + 0.2 sin(2
omega); two bisection rounds (levels=1 twice) and one levels=2 round, against the 49 x 49
uniform grid of spacing h/4. Reports the number of solves each needs (the cost of a study is
the number of solves), the worst boundary error along the coarse lines and refine()'s time.

    python benchmarks/bench_refine.py
"""

import time

import numpy as np
import pandas as pd

from pglsolver.analysis.patterns import pattern_code
from pglsolver.cube.refine import locate_boundaries, refine_points
from pglsolver.io import STATUS_FLAGS
from pglsolver.study.points import AXES

OM, GA = np.linspace(0, 3, 13), np.linspace(1, 4, 13)


def boundary(om):
    return 1.5 + 0.5 * om + 0.2 * np.sin(2 * om)


def cube_of(pts):
    df = pts.copy()
    df["pattern"] = np.where(
        df.gamma < boundary(df.omega), pattern_code("flat"), pattern_code("stripes")
    )
    df["status"] = STATUS_FLAGS["ok"]
    ds = df.set_index(list(AXES)).to_xarray()
    ds["pattern"] = ds["pattern"].fillna(-1).astype(np.int8)
    ds["status"] = ds["status"].fillna(-1).astype(np.int8)
    return ds


def grid(om, ga):
    idx = pd.MultiIndex.from_product(
        [om, ga, [4.0], [0.0], [0.0], ["noise"], [1]], names=list(AXES)
    )
    return idx.to_frame(index=False)


def worst_error(cube):
    ga = locate_boundaries(cube, "gamma")
    ga = ga[np.isclose(ga.omega.to_numpy()[:, None], OM).any(axis=1)]
    return float(np.max(np.abs(ga.position - boundary(ga.omega))))


def main():
    rows = []
    fine = grid(np.linspace(0, 3, 49), np.linspace(1, 4, 49))
    rows.append(("uniform h/4", len(fine), worst_error(cube_of(fine)), 0.0))
    pts = grid(OM, GA)
    rows.append(("coarse h", len(pts), worst_error(cube_of(pts)), 0.0))
    t_ref = 0.0
    for _ in range(2):
        t0 = time.perf_counter()
        new = refine_points(cube_of(pts), levels=1)
        t_ref += time.perf_counter() - t0
        pts = pd.concat([pts, new], ignore_index=True)
    rows.append(("2 rounds levels=1", len(pts), worst_error(cube_of(pts)), t_ref))
    t0 = time.perf_counter()
    new = refine_points(cube_of(grid(OM, GA)), levels=2)
    t_ref = time.perf_counter() - t0
    one = pd.concat([grid(OM, GA), new], ignore_index=True)
    rows.append(("1 round levels=2", len(one), worst_error(cube_of(one)), t_ref))
    print(f"{'grid':20s} {'solves':>7s} {'max |gamma_b err|':>18s} {'refine time [s]':>16s}")
    for name, n, err, t in rows:
        print(f"{name:20s} {n:7d} {err:18.4f} {t:16.3f}")


if __name__ == "__main__":
    main()
