"""Tables and pictures of the super-oscillon branch for docs/theory.md (issue 23).

Writes the branches to results/superoscillon/*.nc, the tables to
docs/figures/superoscillon_tables.md and the pictures docs/figures/superoscillon_branch.png,
superoscillon_profiles.png, superoscillon_folds.png and sup_osc.png. About 10 min of CPU on
one core (most of it the R = 150 branches and the spectra)::

    .venv/bin/python scripts/superoscillon_branch.py

Convergence: the folds at omega = 1 for h = 0.1, 0.05, 0.025 and domains R = 60, 100, 150,
with the Richardson extrapolation of the 2nd-order FD (h -> 0); the large-spot limit
gamma_inf (fit gamma = gamma_inf + c1/R + c2/R^2) for two h on R = 150.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np
from scipy.optimize import brentq

from pglsolver.figures.superoscillon import (
    branch_figure,
    omega_figure,
    profiles_figure,
    sup_osc_figure,
)
from pglsolver.theory import TheoryError
from pglsolver.theory.continuation import newton_fixed
from pglsolver.theory.interface import interface_fd, line7, surface_tension
from pglsolver.theory.superoscillon import RadialSolution, leading_mode, superoscillon
from pglsolver.theory.superoscillon_branch import (
    _Family,
    branch_dataset,
    branch_spectrum,
    large_spot_fit,
    leading_eigenvalues,
    states_at,
    superoscillon_branch,
    write_branch,
)

ROOT = Path(__file__).resolve().parents[1]
FIG = ROOT / "docs" / "figures"
OUT = ROOT / "results" / "superoscillon"
OMEGAS = (0.75, 1.0, 1.5)  # omega = 2 (R = 100) costs several CPU minutes more: saddle table
B = 4.0


def log(msg: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


def line7_at(omega: float) -> float:
    return float(np.ravel(line7(omega, B))[0])


def line7_fine(omega: float, g7: float) -> float:
    """Line 7 on a finer, longer interface grid (half width 80, h = 0.05) by brentq."""

    def sig(g):
        return surface_tension(interface_fd(omega, g, B, half_width=80.0, h=0.05))

    return brentq(sig, g7 - 2e-3, g7 + 2e-3, xtol=1e-9)


def richardson(coarse: float, fine: float) -> float:
    """h -> 0 limit of a 2nd-order quantity from h and h/2."""
    return fine + (fine - coarse) / 3


def fold_roles(branch) -> list[int]:
    """Indices of (saddle-node, fold 1, fold 2) among the branch's folds: the saddle-node is
    the max fold of largest gamma, fold 1 the first min after it in arclength, fold 2 the
    first max after that (at larger omega the small-spot branch has folds of its own)."""
    k, g = branch.fold_kind, branch.fold_gamma
    sn = max((i for i in range(len(k)) if k[i] == "max"), key=lambda i: g[i])
    f1 = next(i for i in range(sn + 1, len(k)) if k[i] == "min")
    f2 = next(i for i in range(f1 + 1, len(k)) if k[i] == "max")
    return [sn, f1, f2]


def matching_fold(branch, gamma: float, kind: str) -> float:
    """The fold of ``branch`` of the same kind nearest ``gamma`` (the two grids' starts may lie
    on different parts of the branch, so the folds' order can differ)."""
    cand = [g for g, k in zip(branch.fold_gamma, branch.fold_kind, strict=True) if k == kind]
    best = min(cand, key=lambda g: abs(g - gamma))
    if abs(best - gamma) > 2e-3:
        raise RuntimeError(f"no fold near {gamma} ({kind}) on the coarse grid: {cand}")
    return best


def convergence() -> list[str]:
    """Folds at omega = 1 on several (R, h): the first three only (short branches)."""
    rows, folds = [], {}
    for R, n in ((60, 600), (60, 1200), (60, 2400), (100, 2000), (150, 3000)):
        t = time.process_time()
        br = superoscillon_branch(1.0, B, 1.8, radius=R, n=n, max_steps=45)
        f = br.fold_gamma[:3]
        folds[(R, n)] = f
        rows.append(f"| {R} | {R / n:g} | {f[0]:.7f} | {f[1]:.7f} | {f[2]:.7f} | "
                    f"{time.process_time() - t:.1f} |")  # fmt: skip
        log(f"convergence R={R} n={n}: {f}")
    ex = richardson(folds[(60, 1200)], folds[(60, 2400)])
    rows.append(f"| 60 | h → 0 (Richardson, 0.05 and 0.025) | {ex[0]:.7f} | {ex[1]:.7f} | "
                f"{ex[2]:.7f} | |")  # fmt: skip
    head = [
        "| domain R | h | saddle-node (max) | fold 1 (min) | fold 2 (max) | CPU s |",
        "|---|---|---|---|---|---|",
    ]
    return head + rows


def lam_crossing(br, n) -> list[str]:
    """Where the first stable branch (between the saddle-node and fold 1) has lambda0 = -0.0009,
    and the most negative lambda0 on the second stable branch (after fold 2)."""
    fam = _Family(1.0, B, br.radius, n, 1.8)
    fi = br.fold_index

    def lam_on(seg, g):
        i0, i1 = seg
        j = i0 + int(np.argmin(abs(br.gamma[i0 : i1 + 1] - g)))
        u = newton_fixed(fam.F, fam.J, np.concatenate([br.A[j], br.B[j]]), g)
        sol = RadialSolution(1.0, g, B, float(np.sqrt(g * g - 1)), br.r, u[:n], u[n:],
                             "finite differences")  # fmt: skip
        return leading_eigenvalues(sol, modes=(0,))[0], (9 * u[0] - u[1]) / 8

    seg = (fi[0] + 1, fi[1])
    lo = brentq(lambda g: lam_on(seg, g)[0] + 9e-4, br.fold_gamma[1] + 1e-7, 1.795, xtol=1e-9)
    hi = brentq(lambda g: lam_on(seg, g)[0] + 9e-4, 2.0, br.fold_gamma[0] - 1e-7, xtol=1e-9)
    seg3 = (fi[2] + 1, br.gamma.size - 1)
    gs = np.linspace(br.fold_gamma[1] + 2e-3, br.fold_gamma[2] - 1e-4, 41)
    l3 = [lam_on(seg3, g)[0] for g in gs]
    k = int(np.argmin(l3))
    return [
        f"- first stable branch: λ0 = −0.0009 at γ = {lo:.6f} (A(0) = {lam_on(seg, lo)[1]:.4f}; "
        f"fold 1 at {br.fold_gamma[1]:.6f}) and at γ = {hi:.6f} (A(0) = "
        f"{lam_on(seg, hi)[1]:.4f}; saddle-node at {br.fold_gamma[0]:.6f})",
        f"- second stable branch (after fold 2): λ0 is most negative, {l3[k]:.6f}, near "
        f"γ = {gs[k]:.4f}: it never reaches −0.0009",
    ]


def large_spots() -> tuple[list[str], dict]:
    """gamma_inf at omega = 1 on R = 150 for h = 0.1 and 0.05."""
    rows, fits, keep = [], {}, {}
    for n in (1500, 3000):
        t = time.process_time()
        br = superoscillon_branch(1.0, B, 1.8, radius=150.0, n=n, max_steps=2000)
        fits[n] = large_spot_fit(br)
        keep[n] = br
        rows.append(f"| 150 | {150 / n:g} | {fits[n][0]:.7f} | {fits[n][1]:.3g} | "
                    f"{fits[n][2]:.4f} | {len(br.fold_gamma)} | {time.process_time() - t:.0f} |")
        log(f"large spots n={n}: {fits[n]}, folds {br.fold_gamma}")  # fmt: skip
    ex = richardson(fits[1500][0], fits[3000][0])
    rows.append(f"| 150 | h → 0 (Richardson) | {ex:.7f} | | | | |")
    head = [
        "| domain R | h | γ∞ | c1 | c2 | folds found | CPU s |",
        "|---|---|---|---|---|---|---|",
    ]
    return head + rows, {"gamma_inf": ex, "branch": keep[3000], "fit": fits[3000]}


def omega_table() -> tuple[list[str], list[dict], list]:
    rows, table, dss = [], [], []
    for om in OMEGAS:
        g7 = line7_at(om)
        g0 = 1.8 if om == 1.0 else g7 + 0.012
        t = time.process_time()
        s0 = superoscillon(om, g0, B, radius=100.0, n=2000)
        fine = superoscillon_branch(om, B, g0, radius=100.0, n=2000, max_steps=2000, start=s0)
        rc = (np.arange(1000) + 0.5) * 0.1  # the same state on the coarse grid
        c0 = RadialSolution(om, g0, B, s0.s, rc, np.interp(rc, s0.r, s0.A),
                            np.interp(rc, s0.r, s0.B), "finite differences")  # fmt: skip
        coarse = superoscillon_branch(om, B, g0, radius=100.0, n=1000, max_steps=2000, start=c0)
        branch_spectrum(fine, every=3)
        fit_f, fit_c = large_spot_fit(fine), large_spot_fit(coarse)
        roles = fold_roles(fine)
        folds = np.array([richardson(matching_fold(coarse, fine.fold_gamma[i], fine.fold_kind[i]),
                                     fine.fold_gamma[i]) for i in roles])  # fmt: skip
        kinds = [fine.fold_kind[i] for i in roles]
        ginf = richardson(fit_c[0], fit_f[0])
        g7f = line7_fine(om, g7)
        ds = branch_dataset(fine, line7_gamma=g7)
        ds.attrs.update(fit_gamma_inf=fit_f[0], fit_c1=fit_f[1], fit_c=fit_f[2])
        write_branch(ds, OUT / f"branch_omega{om:g}.nc")
        dss.append(ds)
        down = [f for f, k in zip(folds, kinds, strict=True) if k == "min"]
        up = [f for f, k in zip(folds, kinds, strict=True) if k == "max"]
        table.append({"omega": om, "line7": g7f, "folds": down + up[1:], "saddle": up[0],
                      "gamma_inf": ginf})  # fmt: skip
        stable_big = bool(np.all(ds["stable"].values[-6:][np.isfinite(ds["lam"].values[-6:, 0])]))
        f_str = " | ".join(f"{f:.6f} ({k}, {f - g7f:+.2e})" for f, k in
                           zip(folds, kinds, strict=True))  # fmt: skip
        rows.append(f"| {om:g} | {g7f:.6f} | {f_str} | {ginf:.6f} ({ginf - g7f:+.1e}) | "
                    f"{fit_f[2]:.3f} | {'yes' if stable_big else 'no'} |")  # fmt: skip
        log(f"omega={om}: line7 {g7f}, folds {folds}, gamma_inf {ginf} "
            f"({time.process_time() - t:.0f} s)")  # fmt: skip
    head = [
        "| ω | line 7 | saddle-node (max; − line 7) | fold 1 (min) | fold 2 (max) | γ∞ (− line 7)"
        " | c2 | large spots stable |",
        "|---|---|---|---|---|---|---|---|",
    ]
    return head + rows, table, dss


def saddle_table() -> list[str]:
    """The saddle-node and fold 1 for omega = 0.5 .. 2.5 (R = 60, h = 0.05, short branches)
    against the upper edge of the super-oscillon cells of the paper_b4 study (noise starts,
    docs/paper_b4/boundaries.md)."""
    edges = {}
    bfile = ROOT / "docs" / "paper_b4" / "boundaries.md"
    for row in bfile.read_text().splitlines() if bfile.exists() else []:
        c = [x.strip() for x in row.strip("|").split("|")]
        if len(c) > 6 and c[1] == "noise" and c[5] == "super_oscillons":
            edges[round(float(c[2]), 6)] = (float(c[3]), float(c[4]), c[6])
    rows = ["| ω | line 7 | fold 1 | saddle-node | study: last super-oscillon cell → next cell |"
            " saddle-node inside |", "|---|---|---|---|---|---|"]  # fmt: skip
    for om in np.round(np.arange(0.5, 2.51, 0.1), 6):
        g7 = line7_at(om)
        br = None
        for dg in (0.012, 0.03, 0.06, 0.1):  # the start may land on any part of the branch:
            try:  # enough steps that the up half reaches the saddle-node from any of them
                br = superoscillon_branch(om, B, g7 + dg, max_steps=150)
                break
            except TheoryError:
                continue
        if br is None:
            rows.append(f"| {om:g} | {g7:.4f} | — | — | no state found near line 7 | |")
            continue
        sn = max(g for g, k in zip(br.fold_gamma, br.fold_kind, strict=True) if k == "max")
        f1 = min((g for g, k in zip(br.fold_gamma, br.fold_kind, strict=True) if k == "min"),
                 key=lambda g: abs(g - g7))  # fmt: skip
        if om in edges:
            lo, hi, nxt = edges[om]
            cell, inside = f"γ = {lo:g} → {hi:g} ({nxt})", "yes" if lo <= sn <= hi else "no"
        else:
            cell, inside = "—", ""
        if not (abs(f1 - g7) < 2e-3 and sn > f1 + 0.05):
            # from line 7 + 0.012 superoscillon() found a state of another family, whose
            # branch (150 steps a side) does not reach this one's saddle-node
            inside = "not resolved (start on another family)"
        rows.append(f"| {om:g} | {g7:.4f} | {f1:.4f} | {sn:.4f} | {cell} | {inside} |")
        log(rows[-1])
    return rows


def part_conv() -> list[str]:
    return ["## Folds at ω = 1, b = 4 against domain and resolution", "", *convergence(), ""]


def part_lam() -> list[str]:
    br60 = superoscillon_branch(1.0, B, 1.8, radius=60.0, n=2400, max_steps=200)
    return ["## Where λ0 = −0.0009 (the paper's number) is reached, ω = 1, h = 0.025", "",
            *lam_crossing(br60, 2400), ""]  # fmt: skip


def part_large() -> list[str]:
    big, info = large_spots()
    g7f = line7_fine(1.0, line7_at(1.0))
    return ["## Large spots at ω = 1: γ = γ∞ + c1/R + c2/R² (R in [20, 120])", "", *big, "",
            f"Line 7 at ω = 1 (interface half width 80, h = 0.05): {g7f:.7f}; "
            f"γ∞ − line 7 = {info['gamma_inf'] - g7f:+.1e}.", ""]  # fmt: skip


def part_omega() -> list[str]:
    rows, table, _ = omega_table()
    (OUT / "omega_table.json").write_text(json.dumps(table))
    return ["## Folds and the large-spot limit against line 7 over ω (R = 100, h → 0)", "",
            *rows, ""]  # fmt: skip


def part_saddle() -> list[str]:
    return ["## Saddle-node against the super-oscillon cells of paper_b4", "", *saddle_table(),
            ""]  # fmt: skip


PARTS = {"conv": part_conv, "lam": part_lam, "large": part_large, "omega": part_omega,
         "saddle": part_saddle}  # fmt: skip


def figures() -> None:
    import xarray as xr

    table = json.loads((OUT / "omega_table.json").read_text())
    dss = [xr.load_dataset(OUT / f"branch_omega{om:g}.nc") for om in OMEGAS]
    ds1 = next(d for d in dss if d.attrs["omega"] == 1.0)
    branch_figure(ds1, FIG / "superoscillon_branch.png")
    profiles_figure(ds1, FIG / "superoscillon_profiles.png")
    omega_figure(dss, table, FIG / "superoscillon_folds.png")
    br = superoscillon_branch(1.0, B, 1.8)
    stable = [s for s in states_at(br, 1.8) if np.all(leading_eigenvalues(s) < 0)]
    sup_osc_figure(stable, [leading_mode(s) for s in stable], FIG / "sup_osc.png")


def main() -> int:
    """``scripts/superoscillon_branch.py [PART ...]``: run the parts (default all: conv, lam,
    large, omega, saddle; ``assemble``: none), each cached as results/superoscillon/PART.md;
    then assemble the
    tables from the cached parts and draw the figures (they need the omega part)."""
    OUT.mkdir(parents=True, exist_ok=True)
    t0 = time.process_time()
    names = sys.argv[1:] or list(PARTS)
    for name in [] if names == ["assemble"] else names:
        if name not in PARTS:
            raise SystemExit(f"part={name!r}: not one of {', '.join(PARTS)}")
        (OUT / f"{name}.md").write_text("\n".join(PARTS[name]()))
        log(f"part {name} done")
    lines = ["# Super-oscillon branch: tables (scripts/superoscillon_branch.py)", ""]
    for name in PARTS:
        if (OUT / f"{name}.md").exists():
            lines.append((OUT / f"{name}.md").read_text())
    (FIG / "superoscillon_tables.md").write_text("\n".join(lines))
    if (OUT / "omega_table.json").exists():
        figures()
    log(f"tables and figures written; {time.process_time() - t0:.0f} s CPU in all")
    return 0


if __name__ == "__main__":
    sys.exit(main())
