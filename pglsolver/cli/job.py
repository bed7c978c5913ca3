"""Job entry point of the workflow's rules: ``python -m pglsolver.cli.job STAGE ... --log LOG``.

Every rule of the workflow runs one stage of :data:`STAGES` in ``shell:`` (one adapter style;
no ``script:``, which would cost each of the many per-batch jobs the import of Snakemake, about
0.2 s). A stage calls :mod:`pglsolver.study.jobs` or a figure job; the figure jobs
(:func:`plot_study`, ...) live here, above :mod:`pglsolver.figures` in the layers, and
``pgl plot`` uses them too.
"""

from __future__ import annotations

import sys

if __name__ == "__main__" and sys.argv[1:2] not in (["merge"], ["plot-study"]):
    # Only in a job's own process (never when imported), and not in the once-per-study merge
    # and plot jobs, which stream the cube's fields with dask. A per-point job's arrays are small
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
from pglsolver.figures.jobs import (
    plot_atlas_files,
    plot_drift_file,
    plot_hysteresis_file,
    study_figures,
)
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


#: The outputs of :func:`study_figures` (options of the plot-study stage, ``_`` as ``-``).
_STUDY_FIGURES = ("png", "svg", "gallery", "boundaries_csv", "boundaries_md", "explorer")
#: The outputs of :func:`plot_atlas_files` (options of the plot-atlas stage).
_ATLAS_FIGURES = ("shift_png", "families_csv", "collapse_png", "overlap_csv")


@dataclass(frozen=True)
class Stage:
    """A job stage: its help, its arguments (besides ``--log``: ``(names, keywords)`` of
    ``add_argument``) and what it runs on the parsed arguments."""

    help: str
    args: tuple[tuple[tuple[str, ...], dict[str, Any]], ...]
    run: Callable[[argparse.Namespace], object]


_STATE_OUT = ((("state",), {}), (("out",), {}))
_SETTINGS = (("--settings",), {"default": "{}", "help": "classifier overrides"})
_PLOT = ((("cube",), {}), (("out",), {}), (("--dpi",), {"type": int, "default": 150}))

#: The stages of ``python -m pglsolver.cli.job``: name -> :class:`Stage`. The rules run these.
STAGES: dict[str, Stage] = {
    "solve": Stage(
        "solve one grid point",
        ((("--params",), {"required": True, "help": "the RunSpec mapping as JSON"}),
         (("--out",), {"required": True})),
        lambda a: jobs.solve_point(json.loads(a.params), a.out),
    ),
    "solve-batch": Stage(
        "solve several points (a JSON list of RunSpec mappings on stdin)",
        ((("--out",), {"nargs": "+", "required": True, "help": "one state file per point"}),),
        lambda a: jobs.solve_batch(json.loads(sys.stdin.read()), a.out),
    ),
    "classify": Stage(
        "classify one state file",
        (*_STATE_OUT, _SETTINGS),
        lambda a: jobs.classify_point(a.state, a.out, json.loads(a.settings)),
    ),
    "drift": Stage("drift of one run", _STATE_OUT, lambda a: jobs.drift_point(a.state, a.out)),
    "classify-batch": Stage(
        "classify several state files",
        ((("--states",), {"nargs": "+", "required": True}),
         (("--out",), {"nargs": "+", "required": True}), _SETTINGS),
        lambda a: jobs.classify_batch(a.states, a.out, json.loads(a.settings)),
    ),
    "plot-hysteresis": Stage(
        "hysteresis.png of a cube",
        (*_PLOT, (("--axis",), {"default": "gamma"}),
         (("--theory",), {"nargs": "*", "default": None, "help": "theory files (b~<b>.nc)"})),
        lambda a: plot_hysteresis_file(a.cube, a.out, a.axis, a.dpi, a.theory),
    ),
    "plot-drift": Stage(
        "drift.png of a cube", _PLOT, lambda a: plot_drift_file(a.cube, a.out, dpi=a.dpi)
    ),
    "plot-atlas": Stage(
        "the figures of a study over b: boundaries by b against the lines, the (ω b, s) collapse",
        ((("cube",), {}), (("--boundaries",), {"required": True}),
         (("--theory",), {"nargs": "*", "default": None}),
         *((("--" + k.replace("_", "-"),), {"required": True}) for k in _ATLAS_FIGURES),
         (("--dpi",), {"type": int, "default": 150})),
        lambda a: plot_atlas_files(a.cube, a.boundaries, a.theory,
                                   **{k: getattr(a, k) for k in _ATLAS_FIGURES}, dpi=a.dpi),
    ),
    "merge": Stage(
        "merge a study's point files into cube.nc and points.nc (the study config on stdin)",
        ((("--cube",), {"required": True}), (("--points",), {"required": True})),
        lambda a: jobs.merge_study(json.loads(sys.stdin.read()), a.cube, points_out=a.points),
    ),
    "theory": Stage(
        "phase-diagram lines 1-7 at one b",
        ((("--b",), {"type": float, "required": True}), (("--out",), {"required": True}),
         (("--omega",), {"type": float, "nargs": "+", "required": True}),
         (("--line7-points",), {"type": int, "default": 9})),
        lambda a: jobs.theory_file(a.omega, a.b, a.out, a.line7_points),
    ),
    "plot-study": Stage(
        "phase diagram, gallery, boundary table and explorer page of a cube",
        ((("cube",), {}), (("--theory",), {"nargs": "*", "default": []}),
         *((("--" + k.replace("_", "-"),), {"required": True}) for k in _STUDY_FIGURES),
         (("--dpi",), {"type": int, "default": 150})),
        lambda a: study_figures(a.cube, a.theory, **{k: getattr(a, k) for k in _STUDY_FIGURES},
                                dpi=a.dpi),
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
    with log_to(args.log, args.stage):
        STAGES[args.stage].run(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
