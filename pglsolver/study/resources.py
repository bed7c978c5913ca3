r"""Cluster resources (wall time, memory) of one solve job, from the study's mesh and numerics.

A scheduler such as SLURM kills a job that runs past its wall-time limit or its memory; a
request far above the need waits longer in the queue. :func:`solve_resources` gives each solve
job a request that grows with the work it does:

.. math::

    T_\text{job} = f_T \bigl(T_0 + n_\text{steps} (t_0 + c_\text{stepper} N^2 \log_2 N)\bigr),
    \qquad n_\text{steps} = \lceil t_\text{end} / \Delta t \rceil,

    M_\text{job} = f_M \,\bigl(M_0 + m_\text{stepper}\, N^2\bigr),

with the start-up time :math:`T_0` (a fresh interpreter importing numpy, xarray, netCDF4,
pyFFTW plans, writing the run file), a per-step overhead :math:`t_0` (Python, diagnostics),
the FFT-bound cost :math:`c` per grid point and :math:`\log_2 N`, the base memory
:math:`M_0` of the interpreter and :math:`m` bytes per grid point of the stepper's arrays, and
safety factors :math:`f_T`, :math:`f_M` (a cluster node is slower, or shared, or on a network
file system). The run budgets the whole of ``t_end``; a steady state reached earlier only ends
the job sooner.

The per-stepper constants :math:`c` and :math:`m` are each scheme's
:attr:`~pglsolver.numerics.steppers.Scheme.cost` in the registry
:data:`pglsolver.numerics.steppers.SCHEMES` (:data:`COSTS` is a view of them). They were
measured with ``python -m pglsolver.cli.job solve`` on
``/usr/bin/time`` (1 thread, pgle, L = 50, noise start, steady_tol off), subtracting a
10-step run from a 210-step run, on a 2-core machine shared with other jobs:

=======  =====  ===================  ========  ========
stepper  N      start-up + 10 steps  per step  peak RSS
=======  =====  ===================  ========  ========
etdrk4   128    1.1 s                2.6 ms    113 MB
etdrk4   256    1.5 s                11.9 ms   134 MB
etdrk4   512    2.8 s                71.8 ms   220 MB
split    128    1.7 s                2.8 ms    109 MB
split    256    1.7 s                4.4 ms    119 MB
split    512    3.0 s                17.0 ms   162 MB
=======  =====  ===================  ========  ========

i.e. about 30 ns (etdrk4) and 10 ns (split) per grid point and :math:`\log_2 N` and step,
and 440 (etdrk4) and 220 (split) bytes per grid point over a base of about 110 MB. The
registry's costs and the constants below round these up; re-measure them on a new cluster with
``python benchmarks/bench_resources.py``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping, Sequence
from typing import Any

from pglsolver.numerics.steppers import DEFAULT_STEPPER, SCHEMES, StepCost

#: cost of each stepper: a view of the registry's Scheme.cost (measured as tabled above)
COSTS: dict[str, StepCost] = {name: scheme.cost for name, scheme in SCHEMES.items()}
#: start-up of a job: interpreter, imports, FFT planning, writing the run file (s)
STARTUP_S = 10.0
#: per-step overhead independent of N: Python, diagnostics (s)
STEP_OVERHEAD_S = 1e-3
#: memory of the interpreter with numpy, xarray, netCDF4, pyFFTW loaded (MB)
BASE_MB = 150.0
#: safety factors on time and memory
TIME_SAFETY = 3.0
MEM_SAFETY = 2.0
#: per point, its label (the classifier, in the same job after the solve: ~0.03 s at N = 128,
#: ~0.5 s at N = 512) and its files, rounded up
LABEL_S = 1.0
#: smallest requests: a scheduler's minimum slot is usually no smaller than this
MIN_RUNTIME_MIN = 5
MIN_MEM_MB = 500


def solve_resources(
    N: int,
    t_end: float,
    dt: float,
    stepper: str,
    *,
    points: int = 1,
    time_safety: float = TIME_SAFETY,
    mem_safety: float = MEM_SAFETY,
) -> dict[str, int]:
    """Wall-time limit and memory of one solve job.

    Parameters
    ----------
    N : int
        Mesh points per side (the mesh is N x N).
    t_end, dt : float
        End time and time step of the run; the job budgets ``ceil(t_end / dt)`` steps.
    stepper : str
        A name registered in :data:`pglsolver.numerics.steppers.SCHEMES`.
    points : int
        Points solved one after the other by the job (a batch, ``resources.batch_size``): one
        start-up, ``points`` times the steps.
    time_safety, mem_safety : float
        Factors applied to the modelled time and memory.

    Returns
    -------
    dict
        ``runtime`` (minutes, int) and ``mem_mb`` (MB, int): the names Snakemake's resources
        and its SLURM executor use (``--time`` and ``--mem``).

    Examples
    --------
    >>> solve_resources(64, 400.0, 0.1, "etdrk4")
    {'runtime': 5, 'mem_mb': 500}
    >>> solve_resources(512, 2000.0, 0.05, "etdrk4")
    {'runtime': 145, 'mem_mb': 525}
    """
    if stepper not in COSTS:
        raise ValueError(f"stepper={stepper!r}: unknown; known: {', '.join(sorted(COSTS))}")
    if N < 2 or t_end <= 0 or dt <= 0 or points < 1:
        raise ValueError(
            f"need N >= 2, t_end > 0, dt > 0, points >= 1; got N={N}, t_end={t_end}, dt={dt},"
            f" points={points}"
        )
    cost = COSTS[stepper]
    cells = float(N) * N
    steps = math.ceil(t_end / dt - 1e-9)
    step_s = STEP_OVERHEAD_S + cost.seconds_per_point_log * cells * math.log2(N)
    seconds = time_safety * (STARTUP_S + points * (steps * step_s + LABEL_S))
    megabytes = mem_safety * (BASE_MB + cost.bytes_per_point * cells / 2**20)
    return {
        "runtime": max(MIN_RUNTIME_MIN, math.ceil(seconds / 60)),
        "mem_mb": max(MIN_MEM_MB, math.ceil(megabytes)),
    }


def run_seconds(run: Mapping[str, Any]) -> float:
    """The modelled wall seconds of one run's steps (no start-up, no safety factor):
    ``ceil(t_end / dt)`` steps of ``t_0 + c N² log₂N`` (N the geometric mean of Nx, Ny).
    A run that stops early costs less; the model budgets its cap."""
    sides = [run.get(k) or run.get("N") for k in ("Nx", "Ny")]
    N = math.sqrt(float(sides[0]) * float(sides[1]))
    cost = COSTS.get(run.get("stepper", DEFAULT_STEPPER), COSTS[DEFAULT_STEPPER])
    steps = math.ceil(float(run["t_end"]) / float(run["dt"]) - 1e-9)
    return steps * (STEP_OVERHEAD_S + cost.seconds_per_point_log * N * N * math.log2(N))


def study_solve_resources(
    config: Mapping[str, Any], points: int = 1, runs: Sequence[Mapping[str, Any]] | None = None
) -> dict[str, int]:
    """:func:`solve_resources` of a validated study config (its ``mesh`` and ``numerics``).

    ``runs``: the run parameters of the job's points where they differ from point to point
    (``numerics_rule``); each of its points is budgeted the steps of the longest one.

    >>> study_solve_resources({"mesh": {"N": 256}, "numerics": {"t_end": 1000.0, "dt": 0.1,
    ...                        "stepper": "etdrk4"}}, points=8)
    {'runtime': 68, 'mem_mb': 500}
    """
    num, mesh = config["numerics"], config["mesh"]
    sides = [mesh.get(k) or mesh.get("N") for k in ("Nx", "Ny")]
    N = math.sqrt(sides[0] * sides[1])  # the cost goes with the number of mesh points
    if runs:
        steps = max(r["t_end"] / r["dt"] for r in runs)
        return solve_resources(N, steps * num["dt"], num["dt"], num["stepper"], points=len(runs))
    return solve_resources(N, num["t_end"], num["dt"], num["stepper"], points=points)


def main(argv: list[str] | None = None) -> int:
    """``python -m pglsolver.study.resources``: print a solve job's request (runtime in
    minutes, mem_mb); ``benchmarks/bench_resources.py`` measures the costs on a node."""
    ap = argparse.ArgumentParser(
        prog="python -m pglsolver.study.resources", description=main.__doc__
    )
    ap.add_argument("--N", type=int, default=64)
    ap.add_argument("--t-end", type=float, default=400.0)
    ap.add_argument("--dt", type=float, default=0.1)
    ap.add_argument("--stepper", choices=sorted(COSTS), default=DEFAULT_STEPPER)
    args = ap.parse_args(argv)
    print(solve_resources(args.N, args.t_end, args.dt, args.stepper))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
