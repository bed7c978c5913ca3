"""Solver speed: work–precision, ms per step, baselines, start-up and memory.

    python benchmarks/bench_solver.py [--quick] [--long] [--clock cpu] [--out benchmarks/results]

All timings are medians of ``--repeats`` runs; ratios are against baselines measured in the
same process: the "FFT floor" (one forward + one inverse transform of the (Re ψ, Im ψ) pair
through pglsolver's pyFFTW wrapper, what one split step needs at least) and two plain
numpy.fft Strang split-steps of eq1 at dt = 0.05: the textbook one (``numpy_split``: two
half linear steps per step, each a pair of rfft2/irfft2 per component) and the fused one
(``numpy_fused``: half steps merged, one rfft2/irfft2 pair of the stacked pair per step,
the best plain numpy).
Set-up (ω = 2, b = 4, γ = 2.9, L = 100, N = 256, to t = 50) follows issue 2; the fixed
initial state is seeded noise evolved to t = 100 (see :func:`initial_state`).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from pglsolver.numerics._fft import RealFFT2
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.matfuncs import expm_direct
from pglsolver.numerics.models import build_model
from pglsolver.numerics.models.pgle import pgle_symbol
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.steppers import build_stepper

P = {"omega": 2.0, "gamma": 2.9, "b": 4.0, "L": 100.0, "N": 256, "seed": 1, "noise": 0.01}
T_END = 50.0


def spec(N: int = 256, dt: float = 0.05, t_end: float = T_END, **kw) -> RunSpec:
    return RunSpec.from_dict({**P, "N": N, "dt": dt, "t_end": t_end, **kw})


#: the clock of every timing but start-up: wall time, or with ``--clock cpu`` this process's
#: CPU time (on a machine shared with other jobs, waits for a core then do not count)
CLOCK = {"clock": time.perf_counter}


def median_time(fn, repeats: int) -> float:
    clock = CLOCK["clock"]
    ts = []
    for _ in range(repeats):
        t = clock()
        fn()
        ts.append(clock() - t)
    return float(np.median(ts))


_STATES: dict[int, np.ndarray] = {}


def initial_state(N: int) -> np.ndarray:
    """The fixed initial state: seeded noise evolved to a developed labyrinth at t = 100.

    Starting from the noise itself makes t = 50 land in the labyrinth's formation, where
    pattern "decisions" amplify any difference and no stepper converges in dt at N = 256.
    """
    if N not in _STATES:
        s = spec(N)
        grid = Grid(s.domain)
        X = make_initial(s, grid)
        build_stepper("etdrk4", build_model("pgle", s.params, grid), 0.1).advance(X, 1000)
        _STATES[N] = X
    return _STATES[N].copy()


def solve(stepper: str, dt: float, N: int = 256, t_end: float = T_END) -> np.ndarray:
    """Final field of the stepper alone (no diagnostics), from the fixed initial state."""
    s = spec(N, dt, t_end)
    grid = Grid(s.domain)
    model = build_model("pgle", s.params, grid)
    st = build_stepper(stepper, model, dt)
    X = initial_state(N)
    st.advance(X, round(t_end / dt))
    return X


def numpy_split(dt: float, N: int = 256, t_end: float = T_END) -> np.ndarray:
    """Baseline: textbook Strang split-step of eq1 with numpy.fft (L/2, N, L/2 every step)."""
    s = spec(N, dt, t_end)
    grid = Grid(s.domain)
    M = pgle_symbol(s.params, grid.k2)
    E = expm_direct((dt / 2 * M).reshape(-1, 2, 2)).reshape(M.shape)
    u, v = initial_state(N)

    def half(u, v):
        uh, vh = np.fft.rfft2(u), np.fft.rfft2(v)
        uh, vh = E[..., 0, 0] * uh + E[..., 0, 1] * vh, E[..., 1, 0] * uh + E[..., 1, 1] * vh
        return np.fft.irfft2(uh, s=u.shape), np.fft.irfft2(vh, s=v.shape)

    for _ in range(round(t_end / dt)):
        u, v = half(u, v)
        f = 1 / np.sqrt(1 + 2 * dt * (u * u + v * v))
        u, v = u * f, v * f
        u, v = half(u, v)
    return np.array([u, v])


def numpy_fused(dt: float, N: int = 256, t_end: float = T_END) -> np.ndarray:
    """Baseline: the same Strang scheme with numpy.fft, half steps merged (the best plain numpy).

    Exact 2×2 linear propagator over a full step between exact cubic flows, half steps only
    at the ends: one rfft2 and one irfft2 of the stacked (Re ψ, Im ψ) pair per step.
    """
    s = spec(N, dt, t_end)
    grid = Grid(s.domain)
    M = pgle_symbol(s.params, grid.k2).reshape(-1, 2, 2)
    E_half, E_full = (
        np.moveaxis(expm_direct(h * M).reshape(*grid.k2.shape, 2, 2), (-2, -1), (0, 1))
        for h in (dt / 2, dt)
    )
    X = initial_state(N)
    shape = X.shape[1:]

    def linear(X, E):
        Xh = np.fft.rfft2(X)
        Y = np.empty_like(Xh)
        np.multiply(E[0, 0], Xh[0], out=Y[0])
        Y[0] += E[0, 1] * Xh[1]
        np.multiply(E[1, 0], Xh[0], out=Y[1])
        Y[1] += E[1, 1] * Xh[1]
        return np.fft.irfft2(Y, s=shape)

    steps = round(t_end / dt)
    X = linear(X, E_half)
    for n in range(steps):
        f = 1 + 2 * dt * (X[0] * X[0] + X[1] * X[1])
        X *= 1 / np.sqrt(f)
        X = linear(X, E_half if n == steps - 1 else E_full)
    return X


#: the baselines, by name: (function of (dt, N, t_end), dt)
BASELINES = {"numpy_split": (numpy_split, 0.05), "numpy_fused": (numpy_fused, 0.05)}


def rel_err(X: np.ndarray, ref: np.ndarray) -> float:
    return float(np.linalg.norm(X - ref) / np.linalg.norm(ref))


def ms_per_step(N: int, repeats: int, steps: int = 40) -> dict[str, float]:
    X0 = initial_state(N)
    grid = Grid(spec(N).domain)
    f = RealFFT2(grid.shape, 2)
    f.real[...] = X0

    def floor():
        for _ in range(steps):
            f.forward()
            f.backward()
            f.real[...] = X0

    out = {"fft_floor": median_time(floor, repeats) / steps * 1e3}
    for name, dt in (("split", 0.05), ("etdrk4", 0.25)):
        model = build_model("pgle", spec(N).params, grid)
        st = build_stepper(name, model, dt)
        X = X0.copy()
        st.advance(X, 2)
        out[name] = median_time(lambda st=st, X=X: st.advance(X, steps), repeats) / steps * 1e3
    for name, (fn, dt) in BASELINES.items():
        out[name] = median_time(lambda fn=fn, dt=dt: fn(dt, N, steps * dt), repeats) / steps * 1e3
    return out


def targets(table: list[dict], ms: dict[int, dict[str, float]]) -> dict[str, dict]:
    """The speed targets of issue 14: split within 1.3× the FFT floor at N = 256 (the largest
    N measured with ``--quick``), ETDRK4 at error ≤ 2e-4 in ≤ 0.4× the fused numpy baseline."""
    n = 256 if 256 in ms else max(ms)
    split = ms[n]["split"] / ms[n]["fft_floor"]
    out = {f"split_over_floor_N{n}": {"value": round(split, 3), "target": 1.3, "met": split <= 1.3}}
    ok = [r for r in table if r["stepper"] == "etdrk4" and r["rel_err"] <= 2e-4]
    if ok:
        best = min(ok, key=lambda r: r["wall_s"])
        out["etdrk4_err2e-4_vs_numpy_fused"] = {
            "dt": best["dt"],
            "rel_err": best["rel_err"],
            "value": round(best["wall_vs_numpy_fused"], 3),
            "vs_numpy_split": round(best["wall_vs_numpy_split"], 3),
            "target": 0.4,
            "met": best["wall_vs_numpy_fused"] <= 0.4,
        }
    return out


#: the run whose peak memory is measured (split: the scheme it always measured)
MEM_RUN = dict(P, dt=0.05, t_end=20, snapshot_every=5, stepper="split")


def startup_and_memory() -> dict[str, float]:
    """Wall time of imports + planning (fresh interpreter) and peak RSS of an N = 256 run."""
    imports = (
        "from pglsolver.numerics.params import RunSpec; from pglsolver.numerics.solver import run;"
    )
    code = (
        "import time; t=time.perf_counter();"
        + imports
        + f"s=RunSpec.from_dict({dict(P, dt=0.25, t_end=0.25, stepper='etdrk4')!r});"
        "run(s); print(time.perf_counter()-t)"
    )
    ts = [float(subprocess.check_output([sys.executable, "-c", code], text=True)) for _ in range(3)]
    code_mem = (
        "import resource;" + imports + f"run(RunSpec.from_dict({MEM_RUN!r}));"
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)"
    )
    rss = float(subprocess.check_output([sys.executable, "-c", code_mem], text=True)) / 1024
    return {"startup_s": float(np.median(ts)), "peak_rss_MB_N256": rss}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N = 128 and fewer points")
    ap.add_argument("--long", action="store_true", help="also time t = 2000 at the labyrinth point")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument(
        "--clock", choices=("wall", "cpu"), default="wall", help="cpu: process time (shared host)"
    )
    ap.add_argument("--out", type=Path, default=Path("benchmarks/results"))
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    N = 128 if a.quick else 256
    CLOCK["clock"] = time.perf_counter if a.clock == "wall" else time.process_time
    results: dict = {"N": N, "t_end": T_END, "clock": a.clock}
    # First, while this process is small: Linux carries a parent's peak RSS over to the
    # ru_maxrss of a child it spawns, so measured after the N = 512 timings it read 305 MB.
    results.update(startup_and_memory())

    ref = solve("etdrk4", 0.01, N)
    table = []
    dts = {"split": [0.1, 0.05, 0.025, 0.0125], "etdrk4": [0.5, 0.4, 0.3, 0.25, 0.125]}
    for name, dlist in dts.items():
        for dt in dlist:
            X = solve(name, dt, N)
            wall = median_time(lambda name=name, dt=dt: solve(name, dt, N), a.repeats)
            table.append({"stepper": name, "dt": dt, "wall_s": wall, "rel_err": rel_err(X, ref)})
    walls = {}
    for name, (fn, dt) in BASELINES.items():
        Xb = fn(dt, N)
        walls[name] = median_time(lambda fn=fn, dt=dt: fn(dt, N), a.repeats)
        table.append(
            {"stepper": name, "dt": dt, "wall_s": walls[name], "rel_err": rel_err(Xb, ref)}
        )
    for row in table:
        for name, wall in walls.items():
            row[f"wall_vs_{name}"] = row["wall_s"] / wall
    results["work_precision"] = table
    results["ms_per_step"] = {
        n: ms_per_step(n, a.repeats) for n in ((64, 128) if a.quick else (128, 256, 512))
    }
    results["targets"] = targets(table, results["ms_per_step"])
    if a.long:
        for name, dt in (("etdrk4", 0.25), ("split", 0.05)):
            t = median_time(lambda name=name, dt=dt: solve(name, dt, 256, 2000.0), 1)
            results[f"labyrinth_t2000_{name}_dt{dt}_s"] = t

    print(f"work-precision, N={N}, t={T_END} (error vs ETDRK4 dt=0.01):")
    print(
        f"{'stepper':12s} {'dt':>7s} {'wall s':>8s} {'rel err':>10s} {'/split':>7s} {'/fused':>7s}"
    )
    for r in table:
        print(
            f"{r['stepper']:12s} {r['dt']:7.4g} {r['wall_s']:8.3f} {r['rel_err']:10.2e} "
            f"{r['wall_vs_numpy_split']:7.2f} {r['wall_vs_numpy_fused']:7.2f}"
        )
    print("ms per step (median):")
    for n, d in results["ms_per_step"].items():
        print(
            f"  N={n}: "
            + ", ".join(f"{k}={v:.3f}" for k, v in d.items())
            + f"; split/floor={d['split'] / d['fft_floor']:.2f}"
            + f", numpy_fused/floor={d['numpy_fused'] / d['fft_floor']:.2f}"
        )
    for k, v in results["targets"].items():
        print(f"target {k}: {v}")
    print(
        f"start-up {results['startup_s']:.2f} s, peak RSS (N=256 run) "
        f"{results['peak_rss_MB_N256']:.0f} MB"
    )
    for k in ("labyrinth_t2000_etdrk4_dt0.25_s", "labyrinth_t2000_split_dt0.05_s"):
        if k in results:
            print(f"{k}: {results[k]:.1f}")
    (a.out / "solver.json").write_text(json.dumps(results, indent=1))
    _plot(table, a.out / "work_precision.png", a.clock)


def _plot(table: list[dict], path: Path, clock: str = "wall") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 4))
    marks = (("split", "o-"), ("etdrk4", "s-"), ("numpy_split", "k*"), ("numpy_fused", "kx"))
    for name, marker in marks:
        rows = [r for r in table if r["stepper"] == name]
        ax.loglog([r["wall_s"] for r in rows], [r["rel_err"] for r in rows], marker, label=name)
        for r in rows:
            ax.annotate(f"{r['dt']:g}", (r["wall_s"], r["rel_err"]), fontsize=7)
    ax.axhline(2e-4, color="grey", lw=0.5, ls="--")
    ax.set_xlabel(f"{'CPU' if clock == 'cpu' else 'wall'} time to t = 50 [s]")
    ax.set_ylabel("relative L2 error of the final field")
    ax.set_title("eq1, ω=2, b=4, γ=2.9, L=100")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
