"""Solver speed: work–precision, ms per step, baselines, kernels, precision, start-up, memory.

    python benchmarks/bench_solver.py [--quick] [--long] [--clock cpu] [--out benchmarks/results]
        [--no-process]

All timings are medians of ``--repeats`` runs; ratios are against baselines measured in the
same process: the "FFT floor" (one forward + one inverse transform of the (Re ψ, Im ψ) pair
through pglsolver's pyFFTW wrapper, what one split step needs at least) and two plain
numpy.fft Strang split-steps of eq1 at dt = 0.05: the textbook one (``numpy_split``: two
half linear steps per step, each a pair of rfft2/irfft2 per component) and the fused one
(``numpy_fused``: half steps merged, one rfft2/irfft2 pair of the stacked pair per step,
the best plain numpy).
Set-up (ω = 2, b = 4, γ = 2.9, L = 100, N = 256, to t = 50) follows issue 2; the fixed
initial state is seeded noise evolved to t = 100 (see :func:`initial_state`).

Issue 20's additions: every stepper is timed with the compiled kernels (``numba``, the default
where installed) and the numpy reference (``numpy``), in float64 and float32 (the float32 rows
give their error against the float64 reference, at the same point); ms per step at N = 128 and
256 (and 512) for each; start-up before the first step of a ``pgl run`` in a fresh process,
numpy and numba kernels, numba cold (an empty cache folder: it compiles) and warm; a whole
``pgl run`` (N = 256, t = 200, split, dt = 0.05) as a process against the fused numpy script as
a process (:data:`NUMPY_SCRIPT`). The load average is printed before and after: on a shared
machine the ratios are the figures to read.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from pglsolver.numerics._fft import RealFFT2
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.matfuncs import expm_direct
from pglsolver.numerics.models import FieldSetup, build_model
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


def solve(
    stepper: str,
    dt: float,
    N: int = 256,
    t_end: float = T_END,
    kernels: str = "auto",
    precision: str = "float64",
) -> np.ndarray:
    """Final field of the stepper alone (no diagnostics), from the fixed initial state."""
    s = spec(N, dt, t_end)
    grid = Grid(s.domain)
    model = build_model("pgle", s.params, grid, FieldSetup(precision=precision, kernels=kernels))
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


#: kernels × precisions timed per step: (suffix of the result key, kernels, precision); the
#: unsuffixed keys are the default (compiled where numba is installed), float64
VARIANTS = (
    ("", "auto", "float64"),
    ("_numpy", "numpy", "float64"),
    ("_f32", "auto", "float32"),
    ("_numpy_f32", "numpy", "float32"),
)


def ms_per_step(N: int, repeats: int, steps: int = 40) -> dict[str, float]:
    X0 = initial_state(N)
    grid = Grid(spec(N).domain)
    out = {}
    for suffix, dtype in (("", "float64"), ("_f32", "float32")):
        f = RealFFT2(grid.shape, 2, dtype=dtype)
        f.real[...] = X0

        def floor(f=f):
            for _ in range(steps):
                f.forward()
                f.backward()
                f.real[...] = X0

        out[f"fft_floor{suffix}"] = median_time(floor, repeats) / steps * 1e3
    for name, dt in (("split", 0.05), ("etdrk4", 0.25)):
        for suffix, kernels, precision in VARIANTS:
            setup = FieldSetup(precision=precision, kernels=kernels)
            model = build_model("pgle", spec(N).params, grid, setup)
            st = build_stepper(name, model, dt)
            X = X0.copy()
            st.advance(X, 2)
            t = median_time(lambda st=st, X=X: st.advance(X, steps), repeats)
            out[name + suffix] = t / steps * 1e3
    for name, (fn, dt) in BASELINES.items():
        out[name] = median_time(lambda fn=fn, dt=dt: fn(dt, N, steps * dt), repeats) / steps * 1e3
    return out


def targets(table: list[dict], ms: dict[int, dict[str, float]]) -> dict[str, dict]:
    """The speed targets of issue 20 (default kernels): split within 1.15× the FFT floor at
    N = 128 and 256 (float64); ETDRK4 at error ≤ 2e-4 in ≤ 0.35× the fused numpy baseline;
    a float32 split step ≥ 1.8× faster than a float64 one at N = 128."""
    out = {}
    for n in sorted(ms):
        split = ms[n]["split"] / ms[n]["fft_floor"]
        out[f"split_over_floor_N{n}"] = {"value": round(split, 3), "target": 1.15,
                                         "met": split <= 1.15}  # fmt: skip
    n = 128 if 128 in ms else min(ms)
    gain = ms[n]["split"] / ms[n]["split_f32"]
    out[f"split_f64_over_f32_N{n}"] = {"value": round(gain, 3), "target": 1.8, "met": gain >= 1.8}
    ok = [r for r in table if r["stepper"] == "etdrk4" and r["rel_err"] <= 2e-4]
    if ok:
        best = min(ok, key=lambda r: r["wall_s"])
        out["etdrk4_err2e-4_vs_numpy_fused"] = {
            "dt": best["dt"],
            "rel_err": best["rel_err"],
            "value": round(best["wall_vs_numpy_fused"], 3),
            "vs_numpy_split": round(best["wall_vs_numpy_split"], 3),
            "target": 0.35,
            "met": best["wall_vs_numpy_fused"] <= 0.35,
        }
    return out


#: the whole-run comparison of issue 20: a ``pgl run`` of this against :data:`NUMPY_SCRIPT`
PROCESS_RUN = {"omega": 2.0, "gamma": 2.9, "b": 4.0, "L": 100.0, "N": 256, "dt": 0.05,
               "t_end": 200.0, "stepper": "split"}  # fmt: skip

#: the fused numpy Strang split step (:func:`numpy_fused`) as a stand-alone script: numpy only,
#: its own seeded noise start, the final field saved (``.npy``), as a user would write it
NUMPY_SCRIPT = """
import sys
import numpy as np
om, ga, b, L, N, dt, t_end = (float(a) for a in sys.argv[1:8])
N = int(N)
k = 2 * np.pi * np.fft.fftfreq(N, L / N)
kx = 2 * np.pi * np.fft.rfftfreq(N, L / N)
k2 = kx[None, :] ** 2 + k[:, None] ** 2
M = np.empty(k2.shape + (2, 2))
M[..., 0, 0], M[..., 0, 1] = ga - 1 - k2, -om + b * k2
M[..., 1, 0], M[..., 1, 1] = om - b * k2, -ga - 1 - k2
def prop(h):
    w, V = np.linalg.eig(h * M)
    E = (V * np.exp(w)[..., None, :]) @ np.linalg.inv(V)
    return np.moveaxis(E.real, (-2, -1), (0, 1))
Eh, Ef = prop(dt / 2), prop(dt)
X = 0.01 * np.random.default_rng(1).standard_normal((2, N, N))
def linear(X, E):
    Xh = np.fft.rfft2(X)
    Y = np.empty_like(Xh)
    np.multiply(E[0, 0], Xh[0], out=Y[0]); Y[0] += E[0, 1] * Xh[1]
    np.multiply(E[1, 0], Xh[0], out=Y[1]); Y[1] += E[1, 1] * Xh[1]
    return np.fft.irfft2(Y, s=(N, N))
steps = round(t_end / dt)
X = linear(X, Eh)
for n in range(steps):
    X *= 1 / np.sqrt(1 + 2 * dt * (X[0] * X[0] + X[1] * X[1]))
    X = linear(X, Eh if n == steps - 1 else Ef)
np.save(sys.argv[8], X)
"""


def _pgl(args: list[str], env: dict | None = None) -> tuple[float, float | None, float | None]:
    """(wall s, first-step s after process start, its CPU s) of ``pgl run ARGS`` in a fresh
    process, the start-up read from the solver's log line."""
    t = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "pglsolver.cli", "run", *args],
                          capture_output=True, text=True, check=True, env=env)  # fmt: skip
    wall = time.perf_counter() - t
    m = re.search(r"first step ([\d.]+) s after the process started \(([\d.]+) s CPU\)",
                  proc.stderr)  # fmt: skip
    return wall, (float(m[1]) if m else None), (float(m[2]) if m else None)


def _flags(d: dict) -> list[str]:
    return [a for k, v in d.items() for a in (f"--{k.replace('_', '-')}", str(v))]


def startup(repeats: int) -> dict[str, float]:
    """Start-up before the first step of ``pgl run`` (N = 256, split, one step) in fresh
    processes: wall and CPU seconds, medians; numpy kernels, numba warm (cached) and numba cold
    (each repeat in an empty NUMBA_CACHE_DIR, so it compiles)."""
    run = _flags({**PROCESS_RUN, "t_end": 0.05})
    out: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        cases = {"numpy": ({"PGLSOLVER_KERNELS": "numpy"}, False),
                 "numba_warm": ({"PGLSOLVER_KERNELS": "numba"}, False),
                 "numba_cold": ({"PGLSOLVER_KERNELS": "numba"}, True)}  # fmt: skip
        _pgl([*run, "-o", f"{tmp}/w.nc"], {**os.environ, "PGLSOLVER_KERNELS": "numba"})  # warm
        for name, (extra, cold) in cases.items():
            walls, cpus = [], []
            for i in range(repeats):
                env = {**os.environ, **extra}
                if cold:
                    env["NUMBA_CACHE_DIR"] = f"{tmp}/cache{i}"
                _, age, cpu = _pgl([*run, "-o", f"{tmp}/s.nc"], env)
                walls.append(age)
                cpus.append(cpu)
            out[f"startup_{name}_s"] = float(np.median(walls))
            out[f"startup_{name}_cpu_s"] = float(np.median(cpus))
    return out


def process_runs(repeats: int) -> dict[str, float]:
    """A whole ``pgl run`` of :data:`PROCESS_RUN` (default and numpy kernels) and the numpy
    script :data:`NUMPY_SCRIPT`, each as a process: wall seconds, medians."""
    out: dict[str, list[float]] = {"pgl_run": [], "pgl_run_numpy": [], "numpy_script": []}
    p = PROCESS_RUN
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            out["pgl_run"].append(_pgl([*_flags(p), "-o", f"{tmp}/a.nc"])[0])
            env = {**os.environ, "PGLSOLVER_KERNELS": "numpy"}
            out["pgl_run_numpy"].append(_pgl([*_flags(p), "-o", f"{tmp}/b.nc"], env)[0])
            argv = [str(p[k]) for k in ("omega", "gamma", "b", "L", "N", "dt", "t_end")]
            t = time.perf_counter()
            subprocess.run([sys.executable, "-c", NUMPY_SCRIPT, *argv, f"{tmp}/c.npy"],
                           check=True)  # fmt: skip
            out["numpy_script"].append(time.perf_counter() - t)
    res = {f"process_{k}_s": float(np.median(v)) for k, v in out.items()}
    res["process_pgl_run_vs_numpy_script"] = (
        res["process_pgl_run_s"] / res["process_numpy_script_s"]
    )
    return res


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
    ap.add_argument(
        "--no-process", action="store_true", help="skip the start-up and whole-run processes"
    )
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    N = 128 if a.quick else 256
    CLOCK["clock"] = time.perf_counter if a.clock == "wall" else time.process_time
    results: dict = {"N": N, "t_end": T_END, "clock": a.clock}
    # First, while this process is small: Linux carries a parent's peak RSS over to the
    # ru_maxrss of a child it spawns, so measured after the N = 512 timings it read 305 MB.
    results.update(startup_and_memory())

    results["load_before"] = os.getloadavg()
    if not a.no_process:
        results.update(startup(a.repeats))
    ref = solve("etdrk4", 0.01, N)
    table = []
    dts = {"split": [0.1, 0.05, 0.025, 0.0125], "etdrk4": [0.5, 0.4, 0.3, 0.25, 0.125]}
    #: (row suffix, kernels, precision, dts of the row): the default rows, the numpy reference
    #: and float32 at the dts that reach ~3e-3 (split) and ~2e-4 (etdrk4)
    variants = [("", "auto", "float64", dts), ("_numpy", "numpy", "float64", dts),
                ("_f32", "auto", "float32", {"split": [0.05], "etdrk4": [0.4, 0.25]})]  # fmt: skip
    for suffix, kernels, precision, dmap in variants:
        for name, dlist in dmap.items():
            for dt in dlist:
                run = (name, dt, N, T_END, kernels, precision)
                X = solve(*run)
                wall = median_time(lambda run=run: solve(*run), a.repeats)
                row = {"stepper": name + suffix, "dt": dt, "wall_s": wall,
                       "rel_err": rel_err(X, ref)}  # fmt: skip
                if precision == "float32":  # against the same stepper and dt in float64
                    row["err_vs_float64"] = rel_err(X, solve(name, dt, N, T_END, kernels))
                table.append(row)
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
    if not a.no_process:
        results.update(process_runs(a.repeats))
        results["targets"]["pgl_run_vs_numpy_script"] = {
            "value": round(results["process_pgl_run_vs_numpy_script"], 3),
            "target": 0.5,
            "met": results["process_pgl_run_vs_numpy_script"] <= 0.5,
        }
    results["load_after"] = os.getloadavg()
    if a.long:
        for name, dt in (("etdrk4", 0.25), ("split", 0.05)):
            t = median_time(lambda name=name, dt=dt: solve(name, dt, 256, 2000.0), 1)
            results[f"labyrinth_t2000_{name}_dt{dt}_s"] = t

    print(f"load average (1, 5, 15 min): before {results['load_before']}, "
          f"after {results['load_after']}; clock {a.clock}")  # fmt: skip
    print(f"work-precision, N={N}, t={T_END} (error vs ETDRK4 dt=0.01):")
    print(
        f"{'stepper':18s} {'dt':>7s} {'wall s':>8s} {'rel err':>10s} {'/split':>7s} "
        f"{'/fused':>7s} {'vs f64':>9s}"
    )
    for r in table:
        f64 = f"{r['err_vs_float64']:9.2e}" if "err_vs_float64" in r else ""
        print(
            f"{r['stepper']:18s} {r['dt']:7.4g} {r['wall_s']:8.3f} {r['rel_err']:10.2e} "
            f"{r['wall_vs_numpy_split']:7.2f} {r['wall_vs_numpy_fused']:7.2f} {f64}"
        )
    print("ms per step (median); suffixes: _numpy the reference kernels, _f32 float32:")
    for n, d in results["ms_per_step"].items():
        print(
            f"  N={n}: "
            + ", ".join(f"{k}={v:.3f}" for k, v in d.items())
            + f"; split/floor={d['split'] / d['fft_floor']:.2f}"
            + f", split_numpy/floor={d['split_numpy'] / d['fft_floor']:.2f}"
            + f", numpy_fused/floor={d['numpy_fused'] / d['fft_floor']:.2f}"
            + f", split f64/f32={d['split'] / d['split_f32']:.2f}"
            + f", etdrk4 f64/f32={d['etdrk4'] / d['etdrk4_f32']:.2f}"
        )
    for k in sorted(k for k in results if k.startswith(("startup_", "process_"))):
        print(f"{k}: {results[k]:.3f}")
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
    marks = (("split", "o-"), ("etdrk4", "s-"), ("split_numpy", "o:"), ("etdrk4_numpy", "s:"),
             ("split_f32", "^"), ("etdrk4_f32", "v"), ("numpy_split", "k*"),
             ("numpy_fused", "kx"))  # fmt: skip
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
