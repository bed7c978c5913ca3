"""Study kinds: what each kind of study adds to the plain grid, declared once.

Every study is a grid of points (:data:`GRID`); a config or a cube is also of every other kind
whose test it passes: a hysteresis chain (``hysteresis.enabled``, a ``sweep`` dim), a drift
study (``analysis.drift``, the variable ``v``), a refinement round (extra ``points`` /
``point_files``), an atlas over b (several b of eq1 over (ω, γ)). A kind declares the files it
adds per point (:attr:`StudyKind.point_files`), whether its points are solved one after the
other (:attr:`StudyKind.chained`: batches of one) and its figure jobs (:class:`FigureJob`:
the files each makes from the cube, and the function that draws them). The workflow
(``workflow/rules/common.smk``: one rule per figure job of the study's kinds) and ``pgl plot``
(the same jobs, into another folder) ask :func:`config_kinds` and :func:`cube_kinds`; nothing
else tests for a kind. The paper's sequences are a kind of their own, declared by the paper's
figure registry (:mod:`pglsolver.paper.registry`).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from pglsolver.io import DRIFT_FILE
from pglsolver.study.schema import has_eq1_lines


@dataclass(frozen=True)
class FigureJob:
    """A figure job: its rule (and job stage) name, what it makes, what draws it.

    ``outputs``: option key -> file name in the study folder. ``draw``: ``"module:function"``,
    called as ``function(cube, theory, outputs, inputs=..., dpi=...)`` with paths (``theory``
    the study's theory files, possibly none; ``inputs`` the files of ``needs``, keys of other
    jobs' outputs). ``report``: (caption file in workflow/report, category) of Snakemake's
    report, or None.
    """

    name: str
    outputs: Mapping[str, str]
    draw: str
    needs: tuple[str, ...] = ()
    report: tuple[str, str] | None = None
    help: str = ""

    def function(self) -> Callable[..., None]:
        """The function that draws it (imported on first use: the figures are heavy)."""
        module, _, name = self.draw.partition(":")
        return getattr(importlib.import_module(module), name)


@dataclass(frozen=True)
class StudyKind:
    """A kind of study: when a config or cube is one, and what it adds (module docs)."""

    name: str
    description: str
    of_config: Callable[[Mapping[str, Any]], bool]
    of_cube: Callable[[Any], bool]
    figures: tuple[FigureJob, ...] = ()
    point_files: tuple[str, ...] = field(default=())
    chained: bool = False


_JOBS = "pglsolver.figures.jobs"


def _over_b(config: Mapping[str, Any]) -> bool:
    b = config["grid"].get("b", [])
    return (isinstance(b, list) and len(b) > 1 and "gamma" in config["grid"]
            and has_eq1_lines(config["model"]["name"]))  # fmt: skip


def _cube_over_b(ds: Any) -> bool:
    return ds.sizes.get("b", 1) > 1 and "gamma" in ds.dims and has_eq1_lines(ds.attrs.get("model"))


def _refined(config: Mapping[str, Any]) -> bool:
    return bool(config.get("points") or config.get("point_files"))


GRID = StudyKind(
    "grid",
    "points on a grid of the axes, each solved and labelled",
    of_config=lambda config: True,
    of_cube=lambda ds: True,
    figures=(
        FigureJob("phase_diagram",
                  {"png": "phase_diagram.png", "svg": "phase_diagram.svg"},
                  f"{_JOBS}:phase_diagram_files",
                  report=("phase_diagram.rst", "Phase diagram"),
                  help="the classes with the theory lines"),
        FigureJob("gallery", {"png": "gallery.png"}, f"{_JOBS}:gallery_file",
                  report=("gallery.rst", "Gallery"), help="the final fields"),
        FigureJob("boundaries", {"csv": "boundaries.csv", "md": "boundaries.md"},
                  f"{_JOBS}:boundary_files",
                  help="the class changes along γ against the nearest theory line"),
        FigureJob("explorer", {"html": "explorer.html"}, f"{_JOBS}:explorer_file",
                  help="the self-contained page of every point"),
    ),
)  # fmt: skip
HYSTERESIS = StudyKind(
    "hysteresis",
    "a chain up and down one axis, each point started from the previous final state",
    of_config=lambda config: bool(config["hysteresis"]["enabled"]),
    of_cube=lambda ds: "sweep" in ds.dims,
    figures=(FigureJob("hysteresis_plot", {"png": "hysteresis.png"}, f"{_JOBS}:hysteresis_file",
                       report=("hysteresis.rst", "Hysteresis"),
                       help="the classes of both sweeps along the swept axis"),),
    chained=True,
)  # fmt: skip
DRIFT = StudyKind(
    "drift",
    "the interface velocity of every run (q, Φ scans)",
    of_config=lambda config: bool(config["analysis"]["drift"]),
    of_cube=lambda ds: "v" in ds,
    figures=(FigureJob("drift_plot", {"png": "drift.png"}, f"{_JOBS}:drift_file",
                       report=("drift.rst", "Drift"), help="v against q and Φ with the theory"),),
    point_files=(DRIFT_FILE,),
)  # fmt: skip
REFINEMENT = StudyKind(
    "refinement",
    "a grid with extra points at its class boundaries (pgl refine), drawn as points",
    of_config=_refined,
    of_cube=lambda ds: False,  # the figures tell a refined cube by its own config
)
ATLAS = StudyKind(
    "atlas",
    "the phase diagram of eq1 at several b, with per-point numerics (numerics_rule)",
    of_config=_over_b,
    of_cube=_cube_over_b,
    figures=(FigureJob("atlas_plot",
                       {"shift_png": "atlas_boundaries.png", "families_csv": "atlas_boundaries.csv",
                        "collapse_png": "atlas_collapse.png", "overlap_csv": "atlas_collapse.csv"},
                       f"{_JOBS}:atlas_files", needs=("boundaries.csv",),
                       help="boundary families by b against their lines; classes in (ω b, s)"),),
)  # fmt: skip

#: Every kind, in the order their figures are listed (:func:`register_kind` adds one).
KINDS: list[StudyKind] = []


def register_kind(kind: StudyKind) -> StudyKind:
    """Add a kind to :data:`KINDS`; ValueError for a name, figure job or output file that a
    registered kind already has (a rule, a job stage and a file each have one maker)."""
    jobs = {f.name for k in KINDS for f in k.figures}
    files = {v for k in KINDS for f in k.figures for v in f.outputs.values()}
    if kind.name in {k.name for k in KINDS}:
        raise ValueError(f"kind {kind.name!r}: a kind of that name is registered")
    for f in kind.figures:
        if f.name in jobs or f.name in ("all", "figures", "merge", "theory", "solve"):
            raise ValueError(f"kind {kind.name!r}: figure job {f.name!r} is taken")
        if taken := files & set(f.outputs.values()):
            raise ValueError(f"kind {kind.name!r}: {f.name} writes {sorted(taken)}, made already")
        if not f.outputs:
            raise ValueError(f"kind {kind.name!r}: figure job {f.name!r} makes no file")
    KINDS.append(kind)
    return kind


for _kind in (GRID, HYSTERESIS, DRIFT, REFINEMENT, ATLAS):
    register_kind(_kind)
del _kind


def config_kinds(config: Mapping[str, Any]) -> list[StudyKind]:
    """The kinds of a validated study config (:data:`GRID` first)."""
    return [k for k in KINDS if k.of_config(config)]


def cube_kinds(ds: Any) -> list[StudyKind]:
    """The kinds of a cube (an xarray Dataset), from its dims, variables and attributes."""
    return [k for k in KINDS if k.of_cube(ds)]


def figure_jobs(kinds: list[StudyKind]) -> list[FigureJob]:
    """The figure jobs of ``kinds``, in order."""
    return [f for k in kinds for f in k.figures]


def point_files(kinds: list[StudyKind]) -> tuple[str, ...]:
    """The per-point files of ``kinds`` besides the state and label file."""
    return tuple(f for k in kinds for f in k.point_files)
