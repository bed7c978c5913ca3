"""Job entry point of the workflow's rules: ``python -m pglsolver.cli.job STAGE ... --log LOG``.

Every rule of the workflow runs one stage of :data:`STAGES` in ``shell:`` (one adapter style;
no ``script:``, which would cost each of the many per-batch jobs the import of Snakemake, about
0.2 s). A stage calls :mod:`pglsolver.study.jobs` or a figure job of the study's kinds
(:mod:`pglsolver.study.kinds`, drawn by :mod:`pglsolver.figures.jobs`, as ``pgl plot`` does).
"""

from __future__ import annotations

import sys

if __name__ == "__main__" and sys.argv[1:2] not in (["merge"], ["figure"]):
    # Only in a job's own process (never when imported), and not in the once-per-study merge
    # and figure jobs, which stream the cube's fields with dask. A per-point job's arrays are small
    # and in memory, yet xarray's duck-array probe on the first DataArray imports dask if it can,
    # about 0.5 s per job. ``None`` in sys.modules makes ``import dask`` raise ImportError, so
    # xarray treats dask as not installed. This must run before xarray is first imported,
    # hence before the imports below (the package root and pglsolver.cli import no xarray).
    sys.modules.setdefault("dask", None)

import argparse
import contextlib
import json
import logging
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pglsolver._lazy import lazy_import
from pglsolver.study import jobs
from pglsolver.timing import JobClock

xr = lazy_import("xarray")  # imported on first use: runs step before it loads

log = logging.getLogger(__name__)


@contextlib.contextmanager
def log_to(path: str | os.PathLike, stage: str = "") -> Iterator[logging.Logger]:
    """Send pglsolver's log records (and an uncaught exception's traceback) to ``path``; at
    the end a line with the job's CPU and start-up (:data:`pglsolver.timing.JOB_LINE`)."""
    clock = JobClock(stage or "job")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    handler = logging.FileHandler(path, mode="w")
    handler.setFormatter(logging.Formatter("%(asctime)s %(name)s %(levelname)s: %(message)s"))
    root = logging.getLogger()
    root.addHandler(handler)
    root.setLevel(logging.INFO)
    logging.captureWarnings(True)
    try:
        jobs.check_plan()  # every job imports the pglsolver that planned its study
        yield log
    except BaseException:
        log.exception("job failed")
        raise
    finally:
        log.info(clock.line())
        root.removeHandler(handler)
        handler.close()


@dataclass(frozen=True)
class Stage:
    """A job stage: its help, its arguments (besides ``--log``: ``(names, keywords)`` of
    ``add_argument``) and what it runs on the parsed arguments."""

    help: str
    args: tuple[tuple[tuple[str, ...], dict[str, Any]], ...]
    run: Callable[[argparse.Namespace], object]


def _pairs(items: Sequence[str] | None, option: str) -> dict[str, str]:
    """``KEY=PATH`` arguments as a mapping (a malformed one is refused naming it)."""
    out = {}
    for item in items or ():
        key, sep, path = item.partition("=")
        if not sep or not key or not path:
            raise SystemExit(f"{option} {item!r}: expected KEY=PATH")
        out[key] = path
    return out


def draw_figure(args: argparse.Namespace) -> None:
    """The figure job ``args.name`` of the study kinds (:mod:`pglsolver.study.kinds`)."""
    from pglsolver.study.kinds import KINDS

    jobs = {f.name: f for k in KINDS for f in k.figures}
    if args.name not in jobs:
        raise SystemExit(f"figure {args.name!r}: not a figure job; one of {', '.join(jobs)}")
    job = jobs[args.name]
    outputs = _pairs(args.out, "--out")
    if set(outputs) != set(job.outputs):
        raise SystemExit(f"figure {job.name}: --out needs {', '.join(job.outputs)}")
    job.function()(args.cube, args.theory, outputs, inputs=_pairs(args.inputs, "--in"),
                   dpi=args.dpi)  # fmt: skip


#: The stages of ``python -m pglsolver.cli.job``: name -> :class:`Stage`. The rules run these.
STAGES: dict[str, Stage] = {
    "solve": Stage(
        "solve one grid point",
        ((("--params",), {"required": True, "help": "the RunSpec mapping as JSON"}),
         (("--out",), {"required": True})),
        lambda a: jobs.solve_point(json.loads(a.params), a.out),
    ),
    "solve-batch": Stage(
        "solve several points (a JSON list of RunSpec mappings on stdin), each labelled next",
        ((("--out",), {"nargs": "+", "required": True, "help": "one state file per point"}),
         (("--labels",), {"nargs": "+", "default": None, "help": "one label file per point"}),
         (("--settings",), {"default": "{}", "help": "classifier overrides (JSON)"}),
         (("--drift",), {"nargs": "+", "default": None, "help": "one drift file per point"})),
        lambda a: jobs.solve_batch(json.loads(sys.stdin.read()), a.out, a.labels,
                                   json.loads(a.settings), a.drift),
    ),
    "merge": Stage(
        "merge a study's point files into cube.nc and points.nc (the study config on stdin)",
        ((("--cube",), {"required": True}), (("--points",), {"required": True}),
         (("--workers",), {"type": int, "default": 1,
                           "help": "processes reading the point files (the job's threads)"})),
        lambda a: jobs.merge_study(json.loads(sys.stdin.read()), a.cube, points_out=a.points,
                                   workers=a.workers),
    ),
    "theory": Stage(
        "phase-diagram lines 1-7 at one b",
        ((("--b",), {"type": float, "required": True}), (("--out",), {"required": True}),
         (("--omega",), {"type": float, "nargs": "+", "required": True}),
         (("--line7-points",), {"type": int, "default": 9})),
        lambda a: jobs.theory_file(a.omega, a.b, a.out, a.line7_points),
    ),
    "figure": Stage(
        "one figure job of the study's kinds (pglsolver.study.kinds) from a cube",
        ((("name",), {}), (("cube",), {}), (("--theory",), {"nargs": "*", "default": []}),
         (("--out",), {"action": "append", "required": True, "help": "KEY=PATH of an output"}),
         (("--in",), {"dest": "inputs", "action": "append", "help": "KEY=PATH it reads"}),
         (("--dpi",), {"type": int, "default": 150})),
        draw_figure,
    ),
}  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    """The job parser: one subcommand per stage of :data:`STAGES`, each with ``--log``."""
    ap = argparse.ArgumentParser(prog="python -m pglsolver.cli.job")
    sub = ap.add_subparsers(dest="stage", required=True)
    for name, st in STAGES.items():
        p = sub.add_parser(name, help=st.help)
        p.add_argument("--log", required=True, help="the job's log file")
        for names, kw in st.args:
            p.add_argument(*names, **kw)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Run one job stage with its log in ``--log``; returns the exit code."""
    args = build_parser().parse_args(argv)
    stage = f"figure-{args.name}" if args.stage == "figure" else args.stage
    with log_to(args.log, stage):
        STAGES[args.stage].run(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
