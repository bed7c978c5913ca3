"""What a paper figure is: its declaration (:class:`PaperFigure`) and what its compute step
returns (:class:`Computed`). The declarations are :mod:`pglsolver.paper.registry`'s."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

__all__ = ["KINDS", "Computed", "PaperFigure", "Row", "check_pictures"]

#: What a figure is made from (its ``kind``):
KINDS: dict[str, str] = {
    "theory": "its declared parameters alone (and its own simulation, where it has one)",
    "sequence": "a run with snapshot times that the config's paper.sequences.<label> chooses",
    "study": "a study's cube and theory lines (paper.phase_cube, else the config's own study)",
}

#: One row of a figure's table on the page: (what, the paper states, pglsolver gives).
Row = tuple[str, str, str]


class Computed(NamedTuple):
    """What a figure's compute step returns."""

    #: the figure's numbers, written as ``<label>.json``: what its table is rendered from
    numbers: dict[str, Any]
    #: what its draw step needs beyond the numbers (profiles, a run, a cube's path)
    data: Any = None


@dataclass(frozen=True)
class PaperFigure:
    """One figure of the paper, declared once.

    ``label``: the paper's label (the files' names, the page's section); ``caption``: the
    paper's caption (quoted); ``pictures``: the names of its pictures (``<name>.png``);
    ``compute(params, inputs) -> Computed``: its numbers from its parameters and its input
    files by name (``simulation``; ``run`` for a sequence; ``cube``, ``theory`` for a study
    figure); ``draw(computed, pictures, *, dpi, meta)``: the pictures (paths, in the order of
    ``pictures``; ``meta``: the PNG metadata); ``render(numbers) -> (rows, erratum)``: its
    table on the page and the erratum where the paper is wrong ("" for none); ``params``: the
    caption's parameters (a ``theory`` figure's; a sequence's come from the config); ``kind``:
    one of :data:`KINDS`; ``simulate(out)``: a simulation of its own written to the file
    ``out``, given to compute as ``inputs["simulation"]`` (None: none).
    """

    label: str
    caption: str
    pictures: tuple[str, ...]
    compute: Callable[[Any, Mapping[str, Any]], Computed]
    draw: Callable[..., None]
    render: Callable[[Mapping[str, Any]], tuple[list[Row], str]]
    params: Any = None
    kind: str = "theory"
    simulate: Callable[[Path], object] | None = None

    def __post_init__(self) -> None:
        if not self.label.isidentifier():
            raise ValueError(f"paper figure label {self.label!r}: must be an identifier")
        if self.kind not in KINDS:
            raise ValueError(f"paper figure {self.label}: kind {self.kind!r} is not one of "
                             f"{', '.join(KINDS)}")  # fmt: skip
        if not self.pictures or len(set(self.pictures)) != len(self.pictures):
            raise ValueError(f"paper figure {self.label}: pictures {self.pictures!r} must be "
                             "one or more distinct names")  # fmt: skip

    @property
    def configured(self) -> bool:
        """Whether the config chooses its parameters (a sequence: ``paper.sequences``)."""
        return self.kind == "sequence"


def check_pictures(figures: Sequence[PaperFigure]) -> None:
    """Refuse two figures with the same picture name (ValueError naming both)."""
    seen: dict[str, str] = {}
    for f in figures:
        for p in f.pictures:
            if p in seen and seen[p] != f.label:
                raise ValueError(f"paper figures {seen[p]} and {f.label} both draw {p!r}")
            seen[p] = f.label
