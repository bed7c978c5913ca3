"""Workflow overhead: ``snakemake --cores N`` on a grid of very short runs vs a plain loop.

Both sides do the same work with the same functions: per point ``solve_point`` and
``classify_point``, then once ``theory_file``, ``merge_study`` and ``plot_study``. The plain loop
runs them in one Python process (imports paid once); Snakemake runs one job per point and stage
(a fresh Python per job, ``python -m pglsolver.cli.job``). Overhead per job = (T_snakemake -
T_loop) / number of jobs.

    python benchmarks/bench_workflow.py            # 4 x 4 grid, --cores 2 and --cores 1
    python benchmarks/bench_workflow.py --omega 6 --gamma 6 --cores 2

Target: overhead < 0.5 s per job. The figures depend on the machine's load: run it on an
otherwise idle machine (``uptime`` is printed with the results).

Scale mode (issue 14): a grid of ``--scale`` very short runs with ``resources.batch_size`` k
(one solve and one classify job per k points), to the cube and points.nc (no theory, no plots):

    python benchmarks/bench_workflow.py --scale 1000 --batch-size 8 16

It prints the DAG build time (median of ``--dry-runs`` ``snakemake -n``), the all-in overhead per
point ((T_snakemake --cores C - T_loop) / points, the loop doing the same solve, classify and
merge in one process), the merge on its own (``merge_study`` in a fresh Python: its wall and CPU
time, CPU ms a point, and the peak RSS of that process, median of ``--merges``) and that
``open_cube`` gives dask arrays (time of the call). Target: overhead <= 0.1 s per point.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml
from _loop import loop_seconds, run_loop_mode, solve_and_classify  # same folder; run as a script

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))


def study(n_omega: int, n_gamma: int) -> dict:
    """A grid of very short runs (N = 16, 10 steps) around the b = 4 phase diagram."""
    return {
        "study": "bench",
        "grid": {
            "omega": {"start": 0.5, "stop": 2.0, "num": n_omega},
            "gamma": {"start": 1.2, "stop": 3.0, "num": n_gamma},
        },
        "mesh": {"L": 20.0, "N": 16},
        "numerics": {"stepper": "etdrk4", "dt": 0.1, "t_end": 1.0, "steady_tol": None},
        "theory": {"omega_points": 21, "line7_points": 2},
        "plot": {"dpi": 50},
    }


def plain_loop(cfg: dict, workdir: Path) -> float:
    """The same stages in one process; returns the wall time (imports included)."""
    t0 = time.perf_counter()
    from pglsolver.figures.jobs import plot_study
    from pglsolver.study.config import load_config, theory_omega
    from pglsolver.study.jobs import merge_study, theory_file

    cwd = os.getcwd()
    os.chdir(workdir)
    try:
        c = load_config(cfg)
        base = Path(c["results"]) / c["study"]
        solve_and_classify(c, base / "runs")
        th = base / "theory" / "b~4.0.nc"
        theory_file(theory_omega(c), 4.0, th, c["theory"]["line7_points"])
        merge_study(c, base / "cube.nc")
        plot_study(base / "cube.nc", [th], base / "pd.png", base / "pd.svg", base / "g.png", 50)
    finally:
        os.chdir(cwd)
    return time.perf_counter() - t0


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def snakemake_run(cfg_path: Path, workdir: Path, cores: int, extra: list[str]) -> float:
    """Wall time of a whole ``snakemake --cores N`` run of the study (start-up included)."""
    t0 = time.perf_counter()
    subprocess.run(
        [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "-d", str(workdir), "--configfile",
         str(cfg_path), "--cores", str(cores), "--quiet", *extra],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    return time.perf_counter() - t0


# --- scale mode ----------------------------------------------------------------------------


def scale_shape(points: int) -> tuple[int, int]:
    """(n_omega, n_gamma) with n_omega * n_gamma == points, as square as the divisors allow."""
    n_omega = max(d for d in range(1, int(points**0.5) + 1) if points % d == 0)
    return n_omega, points // n_omega


def scale_study(points: int, batch_size: int) -> dict:
    """:func:`study` on ``points`` grid points, batched by ``batch_size``."""
    return {**study(*scale_shape(points)), "resources": {"batch_size": batch_size}}


def scale_targets(cfg: dict) -> list[str]:
    """The merge rule's outputs (cube.nc and points.nc) of a study, relative to its workdir."""
    from pglsolver.study.config import load_config, study_dir

    d = study_dir(load_config(cfg))
    return [str(d / "cube.nc"), str(d / "points.nc")]


def scale_loop(cfg: dict, workdir: Path) -> float:
    """solve + classify of every point and the merge (cube and points.nc), in one process."""
    t0 = time.perf_counter()
    from pglsolver.study.config import load_config
    from pglsolver.study.jobs import merge_study

    os.chdir(workdir)
    c = load_config(cfg)
    base = Path(c["results"]) / c["study"]
    solve_and_classify(c, base / "runs")
    merge_study(c, base / "cube.nc", points_out=base / "points.nc")
    return time.perf_counter() - t0


def _smk(workdir: Path, cfg_path: Path, *args: str) -> list[str]:
    return [SNAKEMAKE, "-s", str(ROOT / "Snakefile"), "-d", str(workdir), "--configfile",
            str(cfg_path), *args]  # fmt: skip


def dry_run(cfg_path: Path, workdir: Path, targets: list[str]) -> float:
    """Wall time of ``snakemake -n`` to ``targets`` (parse the workflow, build the DAG)."""
    t0 = time.perf_counter()
    subprocess.run(_smk(workdir, cfg_path, "-n", "--quiet", "all", "--", *targets),
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    return time.perf_counter() - t0


_MERGE = """
import json, resource, sys, time
t0 = time.perf_counter()
import yaml
from pglsolver.study.config import load_config
from pglsolver.study.jobs import merge_study
c = load_config(yaml.safe_load(open("bench.yaml")))
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t1, c1 = time.perf_counter(), time.process_time()
merge_study(c, "merge/cube.nc", points_out="merge/points.nc")
t2, c2 = time.perf_counter(), time.process_time()
print(json.dumps({"import_s": t1 - t0, "merge_s": t2 - t1, "merge_cpu_s": c2 - c1,
                  "rss_before_mb": rss0 / 1024,
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""

_OPEN = """
import json, sys, time
from pglsolver.cube.merge import open_cube
t0 = time.perf_counter()
import dask.array as da
t1 = time.perf_counter()
ds = open_cube(sys.argv[1])
t2 = time.perf_counter()
p = ds["pattern"]
print(json.dumps({"dask_import_s": t1 - t0, "open_s": t2 - t1, "pattern_chunks": str(p.chunks),
                  "dask": isinstance(p.data, da.Array),
                  "all_dask": all(isinstance(v.data, da.Array) for v in ds.data_vars.values())}))
"""


def merge_alone(workdir: Path) -> dict:
    """``merge_study`` of the solved study in ``workdir`` in a fresh Python (to merge/): the
    merge's wall and CPU time, the peak RSS of that process, its wall time all-in (interpreter,
    imports)."""
    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", _MERGE], cwd=workdir, check=True,
                         capture_output=True, text=True)  # fmt: skip
    res = json.loads(out.stdout.strip().splitlines()[-1])
    res["job_s"] = time.perf_counter() - t0
    return res


def open_lazily(cube: Path) -> dict:
    """``open_cube`` in a fresh Python: the call's time and whether its variables are dask."""
    out = subprocess.run([sys.executable, "-c", _OPEN, str(cube)], check=True,
                         capture_output=True, text=True)  # fmt: skip
    return json.loads(out.stdout.strip().splitlines()[-1])


def _uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def scale_main(args: argparse.Namespace) -> int:
    """The scale mode: DAG build, overhead per point per batch size, merge, lazy opening."""
    n, cores = args.scale, args.cores[0]
    med = statistics.median
    res: dict = {"points": n, "shape": scale_shape(n), "cores": cores, "uptime": [_uptime()]}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        loops, cpus = [], []
        for r in range(args.repeats):
            c0 = _children_cpu()
            loops.append(loop_seconds(__file__, tmp / f"loop{r}", scale_study(n, 1),
                                      ["--scale", str(n)]))  # fmt: skip
            cpus.append(_children_cpu() - c0)
        res["loop_s"], res["loop_cpu_s"] = med(loops), med(cpus)
        res["uptime"].append(_uptime())
        for k in args.batch_size:
            cfg = scale_study(n, k)
            work = tmp / f"smk_b{k}"
            work.mkdir()
            cfg_path = work / "bench.yaml"
            cfg_path.write_text(yaml.safe_dump(cfg))
            targets = scale_targets(cfg)
            r: dict = {"jobs": 2 * -(-n // k) + 1}  # solve + classify per batch; merge
            r["dag_s"] = med([dry_run(cfg_path, work, targets) for _ in range(args.dry_runs)])
            runs, cpus = [], []
            for i in range(args.repeats):
                if i:  # a rerun from scratch
                    subprocess.run(["rm", "-rf", str(work / "results"), str(work / ".snakemake")],
                                   check=True)  # fmt: skip
                extra = ["--scheduler", "greedy", *args.snakemake_args, "--quiet", "all", "--",
                         *targets]  # fmt: skip
                c0 = _children_cpu()
                runs.append(snakemake_run(cfg_path, work, cores, extra))
                cpus.append(_children_cpu() - c0)
            r["snakemake_s"], r["snakemake_cpu_s"] = med(runs), med(cpus)
            r["overhead_per_point_s"] = (r["snakemake_s"] - res["loop_s"]) / n
            # the extra CPU time per point (what a loaded machine's wall time does not show)
            r["cpu_overhead_per_point_s"] = (r["snakemake_cpu_s"] - res["loop_cpu_s"]) / n
            res[f"batch_{k}"] = r
            res["uptime"].append(_uptime())
        work = tmp / f"smk_b{args.batch_size[-1]}"
        merges = [merge_alone(work) for _ in range(args.merges)]
        res["merge"] = {key: med([m[key] for m in merges]) for key in merges[0]}
        opens = [open_lazily(work / scale_targets(cfg)[0]) for _ in range(args.merges)]
        res["open"] = {**opens[0], **{key: med([o[key] for o in opens])
                                      for key in ("open_s", "dask_import_s")}}  # fmt: skip
        res["uptime"].append(_uptime())
    if args.json:
        print(json.dumps(res, indent=1))
    print(f"{n} points ({res['shape'][0]} omega x {res['shape'][1]} gamma, N = 16, 10 steps), "
          f"--cores {cores}; medians of {args.repeats} (runs), {args.dry_runs} (dry runs), "
          f"{args.merges} (merge, open)")  # fmt: skip
    for u in res["uptime"]:
        print(f"  uptime: {u}")
    print(f"plain loop (solve, classify, merge in one process): {res['loop_s']:7.1f} s wall "
          f"{res['loop_cpu_s']:7.1f} s CPU")  # fmt: skip
    print(f"{'batch_size':>10} {'jobs':>5} {'DAG build (-n)':>15} {'snakemake wall':>15} "
          f"{'CPU':>8} {'overhead/point wall':>20} {'CPU':>8}")  # fmt: skip
    for k in args.batch_size:
        r = res[f"batch_{k}"]
        print(f"{k:>10d} {r['jobs']:>5d} {r['dag_s']:>13.2f} s {r['snakemake_s']:>13.1f} s "
              f"{r['snakemake_cpu_s']:>6.1f} s {r['overhead_per_point_s']:>18.3f} s "
              f"{r['cpu_overhead_per_point_s']:>6.3f} s   (target <= 0.1)")  # fmt: skip
    m, o = res["merge"], res["open"]
    print(f"merge alone: {m['merge_s']:.2f} s in merge_study ({m['merge_cpu_s']:.2f} s CPU, "
          f"{1e3 * m['merge_cpu_s'] / n:.1f} ms CPU a point), {m['job_s']:.2f} s all-in, peak RSS "
          f"{m['peak_rss_mb']:.0f} MB ({m['rss_before_mb']:.0f} MB after the imports)")  # fmt: skip
    print(f"open_cube: {o['open_s']:.3f} s (dask imported before: {o['dask_import_s']:.2f} s); "
          f"pattern dask-backed: {o['dask']} (chunks {o['pattern_chunks']}); every variable "
          f"dask: {o['all_dask']}")  # fmt: skip
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run the comparison and print a table (and JSON with --json)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--omega", type=int, default=4, help="grid points along omega")
    ap.add_argument("--gamma", type=int, default=4, help="grid points along gamma")
    ap.add_argument("--cores", type=int, nargs="+", default=[2, 1])
    ap.add_argument("--json", action="store_true")
    ap.add_argument(
        "--snakemake-args",
        nargs="*",
        default=[],
        metavar="ARG",
        help="extra Snakemake arguments, e.g. --scheduler=greedy",
    )
    ap.add_argument("--scale", type=int, metavar="POINTS", help="scale mode on POINTS points")
    ap.add_argument("--batch-size", type=int, nargs="+", default=[8, 16], help="(scale mode)")
    ap.add_argument("--repeats", type=int, default=1, help="(scale mode) full runs per setting")
    ap.add_argument("--dry-runs", type=int, default=3, help="(scale mode)")
    ap.add_argument("--merges", type=int, default=3, help="(scale mode)")
    ap.add_argument("--loop", metavar="DIR", help="(internal) run only the plain loop in DIR")
    args = ap.parse_args(argv)
    if args.loop:
        return run_loop_mode(args.loop, scale_loop if args.scale else plain_loop)
    if args.scale:
        return scale_main(args)
    cfg = study(args.omega, args.gamma)
    npts = args.omega * args.gamma
    njobs = 2 * npts + 3  # solve + classify per point; theory, merge, plot
    results: dict = {"points": npts, "jobs": njobs, "load": os.getloadavg()}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        c0 = _children_cpu()
        results["loop_s"] = loop_seconds(__file__, tmp / "loop", cfg)
        results["loop_cpu_s"] = _children_cpu() - c0
        for cores in args.cores:
            work = tmp / f"smk{cores}"
            work.mkdir()
            cfg_path = work / "bench.yaml"
            cfg_path.write_text(yaml.safe_dump(cfg))
            c0 = _children_cpu()
            t = snakemake_run(cfg_path, work, cores, args.snakemake_args)
            cpu = _children_cpu() - c0
            results[f"snakemake_cores{cores}_s"] = t
            results[f"snakemake_cores{cores}_cpu_s"] = cpu
            # what the wall-time overhead would be on an idle machine: extra CPU over the cores
            results[f"cpu_overhead_per_job_cores{cores}_s"] = (
                (cpu - results["loop_cpu_s"]) / njobs / cores
            )
            results[f"overhead_per_job_cores{cores}_s"] = (t - results["loop_s"]) / njobs
    if args.json:
        print(json.dumps(results, indent=1))
    print(f"{npts} points, {njobs} jobs; load average {results['load'][0]:.2f}")
    print(
        f"plain loop (one process):     {results['loop_s']:7.1f} s wall "
        f"{results['loop_cpu_s']:7.1f} s CPU"
    )
    for cores in args.cores:
        t = results[f"snakemake_cores{cores}_s"]
        o = results[f"overhead_per_job_cores{cores}_s"]
        cpu = results[f"snakemake_cores{cores}_cpu_s"]
        oc = results[f"cpu_overhead_per_job_cores{cores}_s"]
        print(f"snakemake --cores {cores}:          {t:7.1f} s wall {cpu:7.1f} s CPU   overhead "
              f"{o:+.2f} s/job wall, {oc:+.2f} s/job CPU/cores (target < 0.5)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
