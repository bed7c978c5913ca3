"""Where a study's wall time goes: a study run from empty, its CPU by stage, its efficiency.

    python benchmarks/bench_study.py config/paper_b4.yaml --cores 2
    python benchmarks/bench_study.py CONFIG --cores 2 --json out.json --md out.md
    python benchmarks/bench_study.py CONFIG -- --scheduler greedy      # more snakemake arguments

runs ``snakemake --cores C --configfile CONFIG`` from an empty results folder
(``results/bench_study/<tag>/``, the config's ``results:`` set there) and prints, from
measurements only:

- the wall time, the study's total CPU (every process it started, from ``getrusage``) and
  Snakemake's own process's CPU (its ``getrusage`` at exit);
- CPU by stage, from the ``job ... done`` line each job logs (:mod:`pglsolver.timing`): solve
  jobs split into start-up (the interpreter and imports before the first step, as the solver
  logs it), stepping, in-run label checks, final classification, file writes and the rest;
  classify, theory, merge, each figure job and the explorer page;
- the cores left idle (cores x wall - the study's CPU) and the CPU other processes used
  meanwhile (``/proc/stat`` busy time minus the study's: the load to quote with the figure);
- the sum of the points' solve times (``wall_time`` of points.nc) and the efficiency
  Σ solve / (cores x wall);
- the timeline: time to the first job, the solve phase, and the tail after the last solve.

The stages' CPU and the solve parts are CPU seconds of single-threaded processes; the solve
parts come from the solver's own timers (wall seconds inside one process, equal to its CPU
seconds when it has its core). ``--keep`` leaves the study folder for inspection.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import threading
import time
from datetime import datetime
from pathlib import Path

import yaml

from pglsolver.timing import parse_job_line, parse_point_line

ROOT = Path(__file__).resolve().parents[1]
_FIRST_STEP = re.compile(r"first step ([\d.]+) s after the process started \(([\d.]+) s CPU\)")
_STAMP = re.compile(r"^(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3}) ", re.M)
#: Snakemake in this interpreter, its own getrusage written to argv[1] at exit
_WRAPPER = (
    "import atexit, json, resource, sys\n"
    "out = sys.argv.pop(1)\n"
    "def _own():\n"
    "    r = resource.getrusage(resource.RUSAGE_SELF)\n"
    "    open(out, 'w').write(json.dumps({'user': r.ru_utime, 'sys': r.ru_stime}))\n"
    "atexit.register(_own)\n"
    "from snakemake.cli import main\n"
    "sys.argv[0] = 'snakemake'\n"
    "main()\n"
)


def _busy_seconds() -> float:
    """CPU seconds the whole machine has been busy (``/proc/stat``, all cores)."""
    with open("/proc/stat") as f:
        vals = [float(v) for v in f.readline().split()[1:]]
    idle = vals[3] + (vals[4] if len(vals) > 4 else 0.0)  # idle + iowait
    return (sum(vals[:8]) - idle) / os.sysconf("SC_CLK_TCK")


def _stamp(text: str) -> float:
    """The time of a log line's asctime as a POSIX time."""
    return datetime.strptime(text, "%Y-%m-%d %H:%M:%S,%f").timestamp()


def read_jobs(logs: Path) -> list[dict]:
    """One record per job log under ``logs``: its stage, CPU, start and end, and for solve
    jobs the start-up and every point's parts."""
    jobs = []
    for path in sorted(logs.rglob("*.log")):
        text = path.read_text(errors="replace")
        job = parse_job_line(text)
        if job is None:
            continue
        stamps = _STAMP.findall(text)
        end = _stamp(stamps[-1]) if stamps else float("nan")
        job.update(log=str(path.relative_to(logs)), end=end, start=end - job["age"],
                   points=parse_point_line(text))  # fmt: skip
        m = _FIRST_STEP.search(text)
        job["first_step_s"], job["first_step_cpu"] = (float(m[1]), float(m[2])) if m else (0, 0)
        jobs.append(job)
    return jobs


def solve_sum(study: Path) -> tuple[float, int]:
    """Σ wall_time of the solved points (points.nc) and their number."""
    import xarray as xr

    with xr.open_dataset(study / "points.nc", engine="netcdf4") as ds:
        wt = ds["wall_time"].values
        st = ds["status"].values
        flags = dict(zip(ds["status"].attrs["flag_meanings"].split(),
                         ds["status"].attrs["flag_values"], strict=True))  # fmt: skip
    solved = [flags[k] for k in ("ok", "provisional", "not_converged") if k in flags]
    mask = [s in solved for s in st]
    return float(sum(w for w, m in zip(wt, mask, strict=True) if m)), int(sum(mask))


def profile(jobs: list[dict], wall: float, cores: int, total_cpu: float, snake_cpu: float,
            solves: float, n_solved: int, foreign: float, t0: float) -> dict:  # fmt: skip
    """The profile's numbers (see the module docstring)."""
    by_stage: dict[str, dict[str, float]] = {}
    for j in jobs:
        s = by_stage.setdefault(j["stage"], {"jobs": 0, "cpu": 0.0})
        s["jobs"] += 1
        s["cpu"] += j["cpu"]
    solve_jobs = [j for j in jobs if j["stage"].startswith("solve")]
    pts = [p for j in solve_jobs for p in j["points"]]

    def total(key: str) -> float:
        return float(sum(p[key] for p in pts if p[key] == p[key]))  # NaN: not done here

    parts = {
        "start-up to the first step": float(sum(j["first_step_cpu"] for j in solve_jobs)),
        "stepping (solve - label checks)": total("solve") - total("label"),
        "in-run label checks": total("label"),
        "final classification": total("classify"),
        "file writes": total("write"),
    }
    solve_cpu = sum(j["cpu"] for j in solve_jobs)
    parts["rest of the solve jobs"] = solve_cpu - sum(parts.values())
    starts = [j["start"] for j in jobs]
    solve_end = max((j["end"] for j in jobs if j["stage"].startswith(("solve", "classify"))),
                    default=t0)  # fmt: skip
    return {
        "wall_s": wall,
        "cores": cores,
        "study_cpu_s": total_cpu,
        "snakemake_cpu_s": snake_cpu,
        "jobs_cpu_s": float(sum(j["cpu"] for j in jobs)),
        "unattributed_cpu_s": total_cpu - snake_cpu - float(sum(j["cpu"] for j in jobs)),
        "idle_core_s": cores * wall - total_cpu,
        "other_processes_cpu_s": foreign,
        "stages": by_stage,
        "solve_parts": parts,
        "solve_sum_s": solves,
        "solved_points": n_solved,
        "efficiency": solves / (cores * wall),
        "to_first_job_s": (min(starts) - t0) if starts else float("nan"),
        "solve_phase_s": solve_end - (min(starts) if starts else t0),
        "tail_s": t0 + wall - solve_end,
        "load_before": os.getloadavg(),
    }


def markdown(p: dict, title: str) -> str:
    """The profile as a markdown report."""
    w, c = p["wall_s"], p["cores"]
    share = lambda s: f"{100 * s / (c * w):5.1f} %"  # noqa: E731
    rows = [("Snakemake's own process", p["snakemake_cpu_s"])]
    for stage, s in sorted(p["stages"].items(), key=lambda kv: -kv[1]["cpu"]):
        rows.append((f"{stage} ({s['jobs']} jobs)", s["cpu"]))
        if stage.startswith("solve"):
            rows += [(f"  - {k}", v) for k, v in p["solve_parts"].items()]
    rows += [("not attributed (shells, Snakemake's helpers)", p["unattributed_cpu_s"]),
             ("cores idle", p["idle_core_s"])]  # fmt: skip
    out = [f"## {title}", "",
           f"- wall **{w:.1f} s** on {c} cores; the study's CPU {p['study_cpu_s']:.1f} s; "
           f"other processes' CPU meanwhile {p['other_processes_cpu_s']:.1f} s "
           f"({100 * p['other_processes_cpu_s'] / (c * w):.1f} % of the machine)",
           f"- Σ solve (points.nc wall_time, {p['solved_points']} points) "
           f"**{p['solve_sum_s']:.1f} s**; efficiency Σ solve / (cores × wall) "
           f"**{p['efficiency']:.3f}**",
           f"- first job after {p['to_first_job_s']:.1f} s; solve phase "
           f"{p['solve_phase_s']:.1f} s; tail after the last solve {p['tail_s']:.1f} s", "",
           "| where | core-seconds | share of cores × wall |", "|---|---:|---:|"]  # fmt: skip
    out += [f"| {k} | {v:.1f} | {share(v)} |" for k, v in rows]
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("config")
    ap.add_argument("--cores", type=int, default=2)
    ap.add_argument("--tag", default=None, help="results/bench_study/<tag>/ (default: the study)")
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--md", type=Path, default=None)
    ap.add_argument("--title", default=None)
    ap.add_argument("--keep", action="store_true", help="keep the study folder")
    argv = sys.argv[1:] if argv is None else list(argv)
    extra = argv[argv.index("--") + 1 :] if "--" in argv else []
    args = ap.parse_args(argv[: len(argv) - len(extra) - bool(extra)])
    args.snakemake_args = extra
    cfg = yaml.safe_load(Path(args.config).read_text())
    tag = args.tag or cfg.get("study", "default")
    results = Path("results") / "bench_study" / tag
    if (ROOT / results).exists():
        shutil.rmtree(ROOT / results)
    cfg["results"] = str(results)
    (ROOT / results).mkdir(parents=True)
    cfg_path = ROOT / results / "config.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    own = ROOT / results / "snakemake_rusage.json"
    cmd = [sys.executable, "-c", _WRAPPER, str(own), "--cores", str(args.cores),
           "--configfile", str(cfg_path), *args.snakemake_args]  # fmt: skip
    samples: list[float] = []
    done = threading.Event()

    def sample() -> None:
        while not done.wait(5.0):
            samples.append(os.getloadavg()[0])

    threading.Thread(target=sample, daemon=True).start()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    busy0, t0 = _busy_seconds(), time.time()
    w0 = time.perf_counter()
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    wall = time.perf_counter() - w0
    busy = _busy_seconds() - busy0
    done.set()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    (ROOT / results / "snakemake.out").write_text(proc.stdout + proc.stderr)
    if proc.returncode:
        print(proc.stderr[-4000:], file=sys.stderr)
        raise SystemExit(f"snakemake failed ({proc.returncode})")
    total = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    snake = json.loads(own.read_text())
    study = ROOT / results / cfg.get("study", "default")
    jobs = read_jobs(study / "logs")
    solves, n = solve_sum(study)
    p = profile(jobs, wall, args.cores, total, snake["user"] + snake["sys"], solves, n,
                max(busy - total, 0.0), t0)  # fmt: skip
    p["load_samples_median"] = statistics.median(samples) if samples else float("nan")
    p["config"] = args.config
    p["points"] = sum(len(j["points"]) for j in jobs if j["stage"].startswith("solve"))
    text = markdown(p, args.title or f"{args.config} on {args.cores} cores")
    print(text)
    if args.json:
        args.json.write_text(json.dumps(p, indent=1, default=float))
    if args.md:
        args.md.write_text(text)
    if not args.keep:
        shutil.rmtree(ROOT / results)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
