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
import functools
import json
import logging
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pglsolver._lazy import lazy_import
from pglsolver.study import jobs

xr = lazy_import("xarray")  # imported on first use: runs step before it loads

log = logging.getLogger(__name__)


@contextlib.contextmanager
def log_to(path: str | os.PathLike) -> Iterator[logging.Logger]:
    """Send pglsolver's log records (and an uncaught exception's traceback) to ``path``."""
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
        root.removeHandler(handler)
        handler.close()


# --- the figure jobs (pglsolver.figures, matplotlib: imported by the plot jobs only) ---------


def _load(cube: str | os.PathLike) -> xr.Dataset:
    """A cube (or theory file) in memory, opened without dask (a job runs without it)."""
    with xr.open_dataset(cube, engine="netcdf4") as ds:
        return ds.load()


def _load_cube(cube: str | os.PathLike) -> xr.Dataset:
    """:func:`_load` of a cube, with a warning when its numerics_version is not this
    pglsolver's (:func:`pglsolver.study.provenance.check_version`)."""
    from pglsolver.study.provenance import check_version

    ds = _load(cube)
    check_version(ds.attrs, str(cube))
    return ds


def _theory_lines(theory: Sequence[str | os.PathLike] | None) -> dict[float, xr.Dataset] | None:
    """The study's theory files by b (None: none given, the figure computes its lines)."""
    if not theory:
        return None
    lines = {}
    for p in theory:
        t = _load(p)
        lines[float(t.attrs["b"])] = t
    return lines


def plot_hysteresis_file(
    cube: str | os.PathLike,
    out: str | os.PathLike,
    axis: str = "gamma",
    dpi: int = 150,
    theory: Sequence[str | os.PathLike] | None = None,
) -> None:
    """hysteresis.png of a hysteresis cube (:func:`pglsolver.figures.hysteresis_plot`), its
    theory lines from the study's theory files where given."""
    from pglsolver.figures import hysteresis_plot

    hysteresis_plot(_load_cube(cube), out, axis=axis, dpi=dpi, theory=_theory_lines(theory))


def plot_atlas_files(
    cube: str | os.PathLike,
    boundaries: str | os.PathLike,
    theory: Sequence[str | os.PathLike] | None,
    shift_png: str | os.PathLike,
    families_csv: str | os.PathLike,
    collapse_png: str | os.PathLike,
    overlap_csv: str | os.PathLike,
    dpi: int = 150,
) -> None:
    """The figures of a study over b (:mod:`pglsolver.figures.atlas`) from its cube and its
    boundary table: each boundary family against its theory line by b (figure and table) and
    the classes in the theory's variables (ω b, s) (figure, and the agreement per pair of b,
    next to the same measure in (ω, γ))."""
    import pandas as pd

    from pglsolver.figures import atlas
    from pglsolver.io import write_text_atomic
    from pglsolver.study.boundaries import boundary_table

    ds = _load_cube(cube)
    lines = _theory_lines(theory)
    if lines is None:  # computed as the boundary table computes them
        lines = _computed_lines(ds)
    table = pd.read_csv(boundaries) if boundaries else boundary_table(ds, lines)
    atlas.boundary_shift_figure(table, lines, shift_png, dpi=dpi)
    write_text_atomic(atlas.boundary_families(table, lines).to_csv(index=False), families_csv)
    inits = [str(v) for v in ds["init"].values] if "init" in ds.dims else ["noise"]
    init = "noise" if "noise" in inits else inits[0]
    atlas.collapse_figure(ds, collapse_png, init=init, dpi=dpi)
    theory_vars = atlas.collapse_overlap(ds, init=init)
    plain = atlas.collapse_overlap(ds, init=init, coordinates=atlas.plain_coordinates)
    both = theory_vars.merge(plain, on=["b1", "b2"], suffixes=("", "_omega_gamma"))
    write_text_atomic(both.to_csv(index=False), overlap_csv)


def _computed_lines(ds: xr.Dataset) -> dict[float, xr.Dataset]:
    """Lines 1–7 at the cube's ω for each of its b (no theory files given)."""
    from pglsolver.theory.sampling import sampled_phase_lines

    omega = ds["omega"].values.astype(float)
    return {float(b): sampled_phase_lines(omega, float(b)) for b in ds["b"].values}


def plot_drift_file(cube: str | os.PathLike, out: str | os.PathLike, dpi: int = 150) -> None:
    """drift.png of a drift study (:func:`pglsolver.figures.drift_figure`)."""
    from pglsolver.figures import drift_figure

    drift_figure(_load_cube(cube), out, dpi=dpi)


def plot_study(
    cube: str | os.PathLike,
    theory: Sequence[str | os.PathLike] | None,
    phase_png: str | os.PathLike,
    phase_svg: str | os.PathLike | None = None,
    gallery_png: str | os.PathLike | None = None,
    dpi: int = 150,
) -> None:
    """Draw the phase diagram (PNG and SVG) and the gallery of a cube."""
    from pglsolver.figures import gallery, phase_diagram

    ds = _load_cube(cube)
    outs = [p for p in (phase_png, phase_svg) if p is not None]
    phase_diagram(ds, outs, theory=_theory_lines(theory), dpi=dpi)
    if gallery_png is not None:
        gallery(ds, gallery_png, dpi=dpi)


def write_explorer_file(
    cube: str | os.PathLike,
    out: str | os.PathLike,
    theory: Sequence[str | os.PathLike] | None = None,
    thumb: int | None = None,
) -> None:
    """The explorer page of a cube (:func:`pglsolver.figures.explorer.write_explorer`), each
    point with the `pgl run` line of the cube's study config (none without one); its theory
    lines from ``theory`` files, else from the study's ``theory/b~*.nc`` beside the cube."""
    import yaml

    from pglsolver.cli.query import run_command
    from pglsolver.figures.explorer import THUMB, write_explorer
    from pglsolver.study.config import load_config

    with xr.open_dataset(cube, engine="netcdf4") as ds:
        text = ds.attrs.get("study_config")
    command = None
    if text:
        cfg = load_config(yaml.safe_load(text))
        command = functools.partial(run_command, cfg)
    if theory is None:
        from pglsolver.study.layout import StudyLayout

        theory = StudyLayout.of_cube(cube).theory_files()
    write_explorer(cube, out, command=command, thumb=thumb or THUMB,
                   theory=_theory_lines(theory))  # fmt: skip


def study_figures(
    cube: str | os.PathLike,
    theory: Sequence[str | os.PathLike],
    *,
    png: str | os.PathLike,
    svg: str | os.PathLike,
    gallery: str | os.PathLike,
    boundaries_csv: str | os.PathLike,
    boundaries_md: str | os.PathLike,
    explorer: str | os.PathLike,
    dpi: int = 150,
) -> None:
    """Everything rule phase_diagram makes from a cube: :func:`plot_study`'s phase diagram
    and gallery, the boundary table (:func:`pglsolver.study.boundaries.write_boundary_files`)
    and the explorer page (:func:`write_explorer_file`)."""
    from pglsolver.study.boundaries import write_boundary_files

    plot_study(cube, theory, png, svg, gallery, dpi=dpi)
    write_boundary_files(cube, theory, boundaries_csv, boundaries_md)
    write_explorer_file(cube, explorer, theory)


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
    with log_to(args.log):
        STAGES[args.stage].run(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
