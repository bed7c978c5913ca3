"""What the paper workflow runs (workflow/rules/paper.smk): one job per figure made, and the job.

:func:`figure_jobs` lists, for the figures a config makes (:func:`~pglsolver.paper.registry.
figures_made`), each one's input files, outputs, log and the parameters its compute step is
given; paper.smk turns each into a rule. :func:`make_figure` is the job itself (``python -m
pglsolver.cli.paper figure LABEL``): compute, draw, write the numbers.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pglsolver.paper.figure import PaperFigure
from pglsolver.paper.layout import PaperLayout
from pglsolver.paper.registry import figures_made, paper_figure

__all__ = ["FigureJob", "figure_jobs", "make_figure", "phase_source", "sequence_inputs",
           "simulate"]  # fmt: skip

#: The config keys of a sequence that its figure is given (the rest make its run).
SEQUENCE_FIGURE_KEYS = ("title", "start")


@dataclass(frozen=True)
class FigureJob:
    """One figure's job: its ``inputs`` (name -> file or files, as compute reads them), the
    ``params`` its compute step is given, its pictures, numbers file and log."""

    figure: PaperFigure
    inputs: dict[str, str | list[str]]
    params: Any
    pictures: list[str]
    numbers: str
    log: str

    @property
    def label(self) -> str:
        """The figure's label."""
        return self.figure.label

    def spec(self) -> str:
        """What the job is given (``--spec``): the parameters and inputs, as JSON."""
        return json.dumps({"params": self.params, "inputs": self.inputs}, sort_keys=True)


def phase_source(paper: Mapping[str, Any], cube: str, theory: Sequence[str]
                 ) -> tuple[str, list[str], str]:  # fmt: skip
    """The cube of a study figure, its theory files and where it came from, in words:
    ``paper.phase_cube`` (with the files of ``paper.phase_theory`` that exist) when that cube
    exists, else the config's own study (``cube``, ``theory``)."""
    b4 = paper["phase_cube"]
    if b4 and os.path.exists(b4):
        return b4, [p for p in paper["phase_theory"] if os.path.exists(p)], "the paper_b4 study"
    return cube, list(theory), "the coarse noise study of config/paper.yaml"


def sequence_inputs(sequence: Mapping[str, Any]) -> list[str]:
    """The run file a checked sequence continues from (``run.init: PATH``; [] for a start of
    a kind: noise, interface, ...)."""
    from pglsolver.numerics.params import INIT_KINDS

    init = sequence["run"].get("init", "noise")
    return [] if init in INIT_KINDS else [init]


def figure_jobs(paper: Mapping[str, Any], layout: PaperLayout, cube: str,
                theory: Sequence[str]) -> list[FigureJob]:  # fmt: skip
    """The job of every figure a checked ``paper`` section makes, in the paper's order;
    ``cube``, ``theory``: the config's own study's cube and theory files (a study figure's
    when ``paper.phase_cube`` does not exist)."""
    jobs = []
    for fig in figures_made(paper):
        inputs: dict[str, str | list[str]] = {}
        params = fig.params
        if fig.kind == "sequence":
            inputs["run"] = str(layout.sequence_run(fig.label))
            seq = paper["sequences"][fig.label]
            params = {k: seq[k] for k in SEQUENCE_FIGURE_KEYS}
        elif fig.kind == "study":
            inputs["cube"], inputs["theory"], source = phase_source(paper, cube, theory)
            params = {**(fig.params or {}), "source": source}
        if fig.simulate is not None:
            inputs["simulation"] = str(layout.simulation(fig.label))
        jobs.append(FigureJob(fig, inputs, params, [str(p) for p in layout.pictures(fig.pictures)],
                              str(layout.numbers(fig.label)), str(layout.figure_log(fig.label))))
    return jobs


def make_figure(label: str, out_dir: str | os.PathLike, params: Any = None,
                inputs: Mapping[str, Any] | None = None, *, dpi: int = 90,
                config_hash: str | None = None) -> dict[str, Any]:  # fmt: skip
    """Compute figure ``label`` from ``params`` (None: its declared ones) and its ``inputs``
    (name -> file), draw its pictures into ``out_dir`` and write its numbers there
    (``<label>.json``, atomically). Returns the numbers."""
    from pglsolver.paper.draw import figure_meta
    from pglsolver.paper.numbers import write_numbers

    fig = paper_figure(label)
    layout = PaperLayout(out=Path(out_dir))
    layout.out.mkdir(parents=True, exist_ok=True)
    computed = fig.compute(fig.params if params is None else params, inputs or {})
    fig.draw(computed, layout.pictures(fig.pictures), dpi=dpi, meta=figure_meta(config_hash))
    numbers = {**computed.numbers, "figure": label}
    write_numbers(numbers, layout.numbers(label))
    return numbers


def simulate(label: str, out: str | os.PathLike) -> None:
    """Run the simulation figure ``label`` is computed from into the file ``out``
    (ParameterError for a figure without one)."""
    from pglsolver.errors import ParameterError

    fig = paper_figure(label)
    if fig.simulate is None:
        raise ParameterError("figure", label, "has no simulation")
    fig.simulate(out)
