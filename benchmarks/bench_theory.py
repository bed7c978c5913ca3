"""Speed of the theory lines: lines 1-6 for 121 omega, line 7 for 61 omega (b = 4).

Targets (one core): lines 1-6 < 1 s, line 7 < 60 s. Prints the median of several repeats.
Run: ``python benchmarks/bench_theory.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from pglsolver.theory import line1, line2, line3, line4, line5, line6, line7


def _lines_1_6(omega, b):
    return [f(omega, b) for f in (line1, line2, line3, line4, line5, line6)]


def _time(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=5, help="repeats of lines 1-6 (default 5)")
    ap.add_argument("--repeats7", type=int, default=3, help="repeats of line 7 (default 3)")
    ap.add_argument("--b", type=float, default=4.0)
    args = ap.parse_args()
    om121 = np.linspace(0.0, 3.0, 121)
    om61 = np.linspace(0.0, 3.0, 61)
    med, ts = _time(lambda: _lines_1_6(om121, args.b), args.repeats)
    print(f"lines 1-6, 121 omega: median {med:.3f} s over {len(ts)} repeats (target < 1 s)")
    med7, ts7 = _time(lambda: line7(om61, args.b), args.repeats7)
    print(f"line 7,    61 omega: median {med7:.2f} s over {len(ts7)} repeats (target < 60 s)")
    print("all times:", [round(t, 3) for t in ts], [round(t, 2) for t in ts7])


if __name__ == "__main__":
    main()
