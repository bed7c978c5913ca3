"""The solve jobs' costs on this node: start-up, time per step and peak memory per stepper and N.

``python benchmarks/bench_resources.py`` times ``python -m pglsolver.cli.job solve`` in fresh
interpreters (10 and 210 steps, 3 repeats each; the per-step time is the difference of the
medians) and the start-up before the first step as the solver logs it, for N = 128, 256, 512
and every stepper, next to the cost model of :mod:`pglsolver.study.resources` (the constants
the cluster requests are computed from). Re-measure on a new cluster's node and compare.
"""

from __future__ import annotations

import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pglsolver.study.resources import COSTS


def measure(
    N: int, stepper: str, dt: float = 0.05, steps: int = 200, repeats: int = 3
) -> dict[str, float]:
    """Measure start-up, time per step and peak memory of solve jobs on this machine.

    Runs ``python -m pglsolver.cli.job solve`` in fresh interpreters, 10 and ``10 + steps``
    steps, ``repeats`` times each, and returns ``startup_s`` (median of the short runs),
    ``step_s`` (the difference of the medians per step) and ``peak_mb`` (the largest peak
    RSS). Start-up varies by tenths of a second on a shared machine, so a difference that is
    not positive raises ValueError (give more ``steps``) instead of a negative step time.
    """
    walls: dict[int, list[float]] = {10: [], 10 + steps: []}
    peak = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            for n in walls:
                wall, mb = _timed_solve(N, stepper, dt, n, Path(tmp))
                walls[n].append(wall)
                peak = max(peak, mb)
    short, long = (statistics.median(w) for w in walls.values())
    if long <= short:
        raise ValueError(
            f"steps={steps}: {steps} steps took no measurable time beyond start-up "
            f"({long:.3f} s vs {short:.3f} s); measure with more steps"
        )
    return {"startup_s": short, "step_s": (long - short) / steps, "peak_mb": peak}


def _timed_solve(N: int, stepper: str, dt: float, n: int, tmp: Path) -> tuple[float, float]:
    """Wall time and peak RSS (MB) of one ``n``-step solve job in a fresh interpreter."""
    params = {"model": "pgle", "omega": 1.0, "gamma": 2.5, "b": 4.0, "L": 50.0, "N": N,
              "stepper": stepper, "dt": dt, "t_end": dt * n, "steady_tol": None}  # fmt: skip
    code = (
        "import resource, sys; from pglsolver.cli.job import main; "
        "main(sys.argv[1:]); "
        "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, file=sys.stderr)"
    )
    cmd = [sys.executable, "-c", code, "solve", "--params", json.dumps(params)]
    cmd += ["--out", str(tmp / "s.nc"), "--log", str(tmp / "s.log")]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - t0
    return wall, float(proc.stderr.strip().splitlines()[-1]) / 1024


_FIRST_STEP = re.compile(r"first step ([\d.]+) s after the process started \(([\d.]+) s CPU\)")


def first_step(N: int, stepper: str, repeats: int = 3) -> dict[str, float]:
    """Start-up of a solve job before its first step (medians of ``repeats`` fresh jobs):
    ``first_step_s`` wall and ``first_step_cpu_s`` CPU seconds after the process started, as
    the solver logs them (``pglsolver.numerics.solver``)."""
    walls, cpus = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeats):
            _timed_solve(N, stepper, 0.05, 1, Path(tmp))
            m = _FIRST_STEP.search((Path(tmp) / "s.log").read_text())
            if m is None:
                raise ValueError("the job's log has no 'first step' line (not Linux /proc?)")
            walls.append(float(m[1]))
            cpus.append(float(m[2]))
    return {"first_step_s": statistics.median(walls), "first_step_cpu_s": statistics.median(cpus)}


def main() -> int:
    """Print the measured costs of every stepper at N = 128, 256, 512 with the model's."""
    print(f"load average {os.getloadavg()}", flush=True)
    for stepper in sorted(COSTS):
        for N in (128, 256, 512):
            m = measure(N, stepper)
            per = m["step_s"] / (N * N * math.log2(N))
            f = first_step(N, stepper)
            print(
                f"{stepper:7s} N={N:4d}  first step after {f['first_step_s']:.2f} s "
                f"({f['first_step_cpu_s']:.2f} s CPU)  start-up {m['startup_s']:.2f} s  "
                f"step {m['step_s'] * 1e3:.2f} ms ({per * 1e9:.1f} ns/point/log2N)  "
                f"peak {m['peak_mb']:.0f} MB  (model: {COSTS[stepper]})",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
