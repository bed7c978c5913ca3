"""Batched split step (numerics.batch): throughput against the FFT floor and sequential runs.

    python benchmarks/bench_batch.py                  # N = 128, batch 8, 5 repeats (~30 s)
    python benchmarks/bench_batch.py --N 64 128 --batch 16 --repeats 7

Throughput is points·steps per second. All figures are medians of ``--repeats``; in each
repeat every method runs once, in turn, so a change in the machine's load falls on all alike.
Baselines, measured in the same process:

- ``fft_floor``: one forward + one inverse transform of the batch's arrays per step (the
  (B, 2, N, N) state through one plan of 2B fields): what any split step needs at least;
- ``sequential``: the B points as B single :class:`SplitStep` runs, one after the other.

Candidates: :class:`BatchSplitStep` with ``chunk`` = 1, 2, 4, … up to B points stepped together
(``default``: the chunk it picks). A breakdown splits the step of one point (chunk 1) into its
transforms, its linear part and its cubic flow, timed alone. Points: b = 4, ω and γ across
Fig. phase, a third of them with subharmonic forcing; L = 100, dt = 0.05, from seeded noise.
The largest difference between a batched and the sequential field is printed as a check.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
from batch_split import BatchSplitStep

from pglsolver.numerics._fft import RealFFT2
from pglsolver.numerics.grid import Grid
from pglsolver.numerics.initial import make_initial
from pglsolver.numerics.models.pgle import PGLE
from pglsolver.numerics.params import RunSpec
from pglsolver.numerics.steppers import SplitStep

DT = 0.05


def specs(N: int, B: int) -> list[RunSpec]:
    """B points of Fig. phase at b = 4 (ω in 1.5…2.5, γ in 2.1…3.3), every third forced."""
    out = []
    for i in range(B):
        forced = {"q": 0.05, "Phi": 0.5} if i % 3 == 2 else {}
        p = {"omega": 1.5 + (i % 3) * 0.5, "gamma": 2.1 + 1.2 * i / max(B - 1, 1), "b": 4.0}
        out.append(RunSpec.from_dict({**p, **forced, "L": 100.0, "N": N, "dt": DT, "t_end": 1.0}))
    return out


def timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def measure(N: int, B: int, steps: int, repeats: int) -> dict:
    """Median seconds of each method for ``steps`` steps of B points; throughputs; ratios."""
    ss = specs(N, B)
    grid = Grid(ss[0].domain)
    X0 = np.stack([make_initial(s, grid) for s in ss])
    floor_fft = RealFFT2(grid.shape, 2 * B)

    def floor():  # the unnormalised pair scales by N² a step: 50 steps stay far from overflow
        floor_fft.real[...] = X0.reshape(2 * B, *grid.shape)
        for _ in range(steps):
            floor_fft.forward()
            floor_fft.backward()

    singles = [SplitStep(PGLE(s.params, grid), DT) for s in ss]
    Xseq = X0.copy()

    def sequential():
        for st, X in zip(singles, Xseq, strict=True):
            st.advance(X, steps)

    params = [s.params for s in ss]
    chunks = sorted({c for c in (1, 2, 4, 8, 16, B) if c <= B})
    batched = {f"chunk={c}": BatchSplitStep(params, grid, DT, chunk=c) for c in chunks}
    batched["default"] = BatchSplitStep(params, grid, DT)
    Xb = {k: X0.copy() for k in batched}
    methods = {"fft_floor": floor, "sequential": sequential}
    methods.update({k: (lambda st=st, X=Xb[k]: st.advance(X, steps)) for k, st in batched.items()})
    for fn in methods.values():  # warm-up: plans, caches, first-touch of the work arrays
        fn()
    times: dict[str, list[float]] = {k: [] for k in methods}
    for _ in range(repeats):
        for k, fn in methods.items():
            times[k].append(timed(fn))
    med = {k: float(np.median(v)) for k, v in times.items()}
    thr = {k: B * steps / t for k, t in med.items()}
    worst = max(
        float(np.max(np.abs(X - Xseq)) / np.max(np.abs(Xseq))) for X in Xb.values()
    )  # every batched run took the same steps as the sequential ones
    return {
        "N": N,
        "batch": B,
        "steps": steps,
        "repeats": repeats,
        "default_chunk": batched["default"].chunk,
        "median_s": med,
        "throughput_pts_steps_per_s": thr,
        "vs_fft_floor": {k: thr[k] / thr["fft_floor"] for k in thr},
        "vs_sequential": {k: thr[k] / thr["sequential"] for k in thr},
        "max_rel_diff_vs_sequential": worst,
        "breakdown_us_per_point_step": breakdown(batched["chunk=1"], Xb["chunk=1"], repeats),
    }


def breakdown(st: BatchSplitStep, X: np.ndarray, repeats: int, n: int = 50) -> dict:
    """Microseconds of each part of one point's step (chunk 1), each timed alone."""
    w = st._work[1]
    sl, live = slice(0, 1), np.ones(1, bool)

    def fft():
        w.fft.forward()
        w.fft.backward()
        w.real *= w.fft.scale  # one cheap pass: keeps the values bounded

    parts = {
        "transforms": fft,
        "linear": lambda: st.full.apply(w.fspec, w.tmp, sl),
        "cubic": lambda: st._cubic(w, sl, 0, False, live, X),
    }
    w.real[...] = X[:1] * np.sqrt(2 * DT)
    out = {}
    for k, fn in parts.items():
        ts = [timed(lambda fn=fn: [fn() for _ in range(n)]) / n for _ in range(repeats)]
        out[k] = float(np.median(ts)) * 1e6
    w.fft.forward()  # leave a spectrum that the linear part may scale without growing
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, nargs="+", default=[128])
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--steps", type=int, default=50, help="at most 60 (the floor's growth)")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/results"))
    a = ap.parse_args()
    if a.repeats < 3:
        ap.error("--repeats must be >= 3 (medians)")
    if not 1 <= a.steps <= 60:
        ap.error("--steps must be in 1..60: the floor's unnormalised transforms grow by N² a step")
    a.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = [measure(N, a.batch, a.steps, a.repeats) for N in a.N]
    for r in results:
        print(
            f"N={r['N']} batch={r['batch']} steps={r['steps']} repeats={r['repeats']} "
            f"(default chunk {r['default_chunk']}); points·steps/s, medians:"
        )
        print(f"  {'method':12s} {'pts·steps/s':>12s} {'/fft_floor':>10s} {'/sequential':>11s}")
        for k, v in r["throughput_pts_steps_per_s"].items():
            print(f"  {k:12s} {v:12.0f} {r['vs_fft_floor'][k]:10.2f} {r['vs_sequential'][k]:11.2f}")
        b = r["breakdown_us_per_point_step"]
        print(
            "  one point's step, parts alone [µs]: "
            + ", ".join(f"{k} {v:.1f}" for k, v in b.items())
        )
        print(f"  max rel diff batched vs sequential fields: {r['max_rel_diff_vs_sequential']:.1e}")
    print(f"total {time.perf_counter() - t0:.0f} s")
    (a.out / "batch.json").write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
