"""The paper's files and every path of them: one object owns them (rules, jobs and page alike).

::

    <paper.out>/                      PaperLayout.out (default docs/paper)
        <picture>.png                 picture(name): a figure's pictures (its declaration's)
        <label>.json                  numbers(label): the numbers its table is rendered from
        claims.json                   claims: the checks of the claims no figure draws
    <paper.page>                      page (default docs/paper.md), its links relative to it
    <results>/<study>/                the study's folder (pglsolver.study.layout.StudyLayout)
        sequences/<label>.nc          sequence_run(label): a sequence figure's run
        paper_<label>.nc              simulation(label): a figure's own simulation
        logs/paper/                   figure_log(label), simulation_log(label),
                                      sequence_log(label), page_log
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pglsolver.study.layout import StudyLayout

__all__ = ["DEFAULT_OUT", "DEFAULT_PAGE", "PaperLayout"]

#: The paper's folder and page when the config's ``paper`` section names none.
DEFAULT_OUT = "docs/paper"
DEFAULT_PAGE = "docs/paper.md"
#: The study's folders of the paper's runs and logs.
SEQUENCES = "sequences"
LOGS = "paper"
#: The file of :mod:`pglsolver.paper.claims`'s checks in the paper's folder.
CLAIMS = "claims.json"


@dataclass(frozen=True)
class PaperLayout:
    """The paths of the paper made into ``out`` with its page ``page``; ``study``: the folder
    of the study whose config has the ``paper`` section (its runs and logs; None: a layout of
    the pictures, numbers and page alone)."""

    out: Path = Path(DEFAULT_OUT)
    page: Path = Path(DEFAULT_PAGE)
    study: StudyLayout | None = None

    @classmethod
    def of(cls, config: Mapping[str, Any], paper: Mapping[str, Any]) -> PaperLayout:
        """The layout of a validated study config and its checked ``paper`` section
        (:func:`pglsolver.paper.numbers.paper_settings`)."""
        return cls(Path(paper["out"]), Path(paper["page"]), StudyLayout.of(config))

    @staticmethod
    def picture_file(name: str) -> str:
        """The file name of the picture ``name`` (a name of a figure's ``pictures``)."""
        return f"{name}.png"

    def picture(self, name: str) -> Path:
        """``<out>/<name>.png``."""
        return self.out / self.picture_file(name)

    def pictures(self, names: tuple[str, ...] | list[str]) -> list[Path]:
        """The pictures ``names`` (a figure's), in their order."""
        return [self.picture(n) for n in names]

    def numbers(self, label: str) -> Path:
        """``<out>/<label>.json``: the numbers of figure ``label``."""
        return self.out / f"{label}.json"

    @property
    def claims(self) -> Path:
        """``<out>/claims.json``: the checks of the paper's claims that no figure draws
        (:mod:`pglsolver.paper.claims`)."""
        return self.out / CLAIMS

    def link(self, name: str) -> str:
        """The picture ``name`` as the page links it (relative to the page's folder)."""
        return Path(os.path.relpath(self.picture(name), self.page.parent)).as_posix()

    @property
    def out_link(self) -> str:
        """The folder ``out`` as the page links it."""
        return Path(os.path.relpath(self.out, self.page.parent)).as_posix()

    def _study(self) -> StudyLayout:
        if self.study is None:
            raise ValueError("this paper layout has no study folder (PaperLayout.of a config)")
        return self.study

    def sequence_run(self, label: str) -> Path:
        """``<study>/sequences/<label>.nc``: the run of sequence figure ``label`` (``"{seq}"``
        for a rule's wildcard)."""
        return self._study().root / SEQUENCES / f"{label}.nc"

    def simulation(self, label: str) -> Path:
        """``<study>/paper_<label>.nc``: the simulation figure ``label`` is computed from."""
        return self._study().root / f"paper_{label}.nc"

    def _log(self, name: str) -> Path:
        return self._study().logs / LOGS / f"{name}.log"

    def figure_log(self, label: str) -> Path:
        """``<study>/logs/paper/<label>.log``: the log of figure ``label``'s job."""
        return self._log(label)

    def simulation_log(self, label: str) -> Path:
        """``<study>/logs/paper/<label>_simulation.log``: the log of its simulation."""
        return self._log(f"{label}_simulation")

    def sequence_log(self, label: str) -> Path:
        """``<study>/logs/paper/sequence_<label>.log``: the log of a sequence's run."""
        return self._log(f"sequence_{label}")

    @property
    def page_log(self) -> Path:
        """``<study>/logs/paper/page.log``: the log of the page's job."""
        return self._log("page")
