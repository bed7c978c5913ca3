"""docs/paper.md, rendered from the numbers the paper workflow wrote (``<label>.json``).

For each figure of :mod:`pglsolver.paper.registry`, in its order: the paper's caption, the
pictures, a table of what the paper states against what pglsolver gives (the figure's render
step, :mod:`pglsolver.paper.tables`: every number in the right-hand column comes from the JSON
files, none is typed here), the erratum where the paper is wrong and the note on the picture.
:func:`render_page` is pure: the docs test renders the page again from the committed numbers
and compares.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from pglsolver.paper.figure import Row
from pglsolver.paper.layout import PaperLayout
from pglsolver.paper.registry import FIGURES

__all__ = ["FIGURE_ORDER", "load_claims", "load_numbers", "render_page", "write_page"]


class _FigureOrder(Mapping[str, tuple[str, ...]]):
    """label -> the file names of its pictures, in the paper's order: a view of
    :data:`pglsolver.paper.registry.FIGURES`."""

    def __getitem__(self, label: str) -> tuple[str, ...]:
        return tuple(PaperLayout.picture_file(p) for p in FIGURES[label].pictures)

    def __iter__(self) -> Iterator[str]:
        return iter(FIGURES)

    def __len__(self) -> int:
        return len(FIGURES)


#: The figures in the paper's order, each with the pictures it has.
FIGURE_ORDER: Mapping[str, tuple[str, ...]] = _FigureOrder()


def load_numbers(folder: str | os.PathLike) -> dict[str, dict[str, Any]]:
    """Every ``<label>.json`` of ``folder`` (a figure of the registry) by label."""
    layout = PaperLayout(out=Path(folder))
    out = {}
    for name in FIGURES:
        p = layout.numbers(name)
        if p.exists():
            out[name] = json.loads(p.read_text())
    return out


def load_claims(folder: str | os.PathLike) -> dict[str, Any]:
    """The checks of the paper's claims that no figure draws in ``folder``
    (:attr:`PaperLayout.claims`, written by ``python scripts/paper_claims.py``); empty where it
    has none."""
    p = PaperLayout(out=Path(folder)).claims
    return json.loads(p.read_text()) if p.exists() else {}


def _table(rows: list[Row]) -> list[str]:
    out = ["| | the paper states | pglsolver gives |", "|---|---|---|"]
    out += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
    return out


#: The page's head; ``{out}``: the paper's folder, ``{link}``: that folder as the page links it.
HEADER = """# The paper, regenerated

<!-- written by `snakemake --cores 2 --configfile config/paper.yaml`
     (pglsolver.paper.page); do not edit: the docs test renders it again from
     {out}/*.json -->

Every numerical figure of Blair, Aranson et al. from one command,
`snakemake --cores 2 --configfile config/paper.yaml`, into [{out}/]({link}/) (figures and
the numbers below, `<label>.json`). Each section: the paper's caption, the picture, what the
paper states against what pglsolver gives, and the erratum where the paper is wrong.
"""


def _note(note: str | Mapping[str, str] | None, numbers: Mapping[str, Any]) -> str:
    """A figure's note: the text, or a study figure's note for the study its numbers came from
    (``numbers["study"]``), or a line saying none was written for that study."""
    if not isinstance(note, Mapping):
        return str(note or "")
    study = numbers.get("study", "")
    if study in note:
        return str(note[study])
    return (f"*No note was written for this picture drawn from the study {study}; the notes "
            f"describe the picture of {', '.join(note)}.*")


def _paragraphs(note: str) -> list[str]:
    """A note's paragraphs (split at blank lines), each a line of its words, but for a
    Markdown table (a paragraph whose every line starts with ``|``), kept line by line; a blank
    line between them."""
    out: list[str] = []
    for para in (p for p in note.split("\n\n") if p.strip()):
        rows = [ln.strip() for ln in para.strip().splitlines()]
        out += [*([""] if out else []), *(rows if all(r.startswith("|") for r in rows)
                                          else [" ".join(para.split())])]  # fmt: skip
    return out


def render_page(numbers: Mapping[str, Mapping[str, Any]], notes: Mapping[str, str] | None = None,
                missing: str = "not made in this run",
                layout: PaperLayout | None = None,
                claims: Mapping[str, Any] | None = None) -> str:  # fmt: skip
    """The page for ``numbers`` (label -> that figure's JSON); ``notes`` (label -> text, the
    config's ``paper.notes``: what the picture shows, written after looking at it) follow the
    tables (a study figure's: study -> text, the note of the study its numbers came from);
    ``layout``: where the page and the pictures are (None: docs/paper.md and docs/paper/);
    ``claims``: the checks of :func:`load_claims` (the last section's right-hand column)."""
    from pglsolver.paper.claims import claim_rows

    notes = notes or {}
    layout = layout or PaperLayout()
    lines = [HEADER.format(out=layout.out.as_posix(), link=layout.out_link)]
    for name, fig in FIGURES.items():
        lines += [f"## Fig. {name}", "", f"> {fig.caption}", ""]
        n = numbers.get(name)
        if n is None:
            lines += [f"*{missing}.*", ""]
            continue
        lines += [f"![Fig. {name}]({layout.link(p)})" for p in fig.pictures] + [""]
        rows, erratum = fig.render(n)
        lines += [*_table(rows), ""]
        if erratum:
            lines += [f"**Erratum / difference:** {erratum}", ""]
        note = _note(notes.get(name), n)
        if note:
            lines += [*_paragraphs(note), ""]
    lines += ["## The paper's claims that no figure draws", ""]
    if claims and claims.get("picture"):
        lines += [f"![the checks' fields]({layout.link(Path(claims['picture']).stem)})", ""]
    lines += ["| the paper states | here |", "|---|---|"]
    lines += [f"| {a} | {b} |" for a, b in claim_rows(claims or {})] + [""]
    return "\n".join(lines).rstrip() + "\n"


def write_page(folder: str | os.PathLike, out: str | os.PathLike,
               notes: Mapping[str, str] | None = None) -> Path:  # fmt: skip
    """Render the page from the numbers in ``folder`` and write it to ``out`` atomically (its
    pictures linked relative to it)."""
    from pglsolver.io import write_text_atomic

    layout = PaperLayout(out=Path(folder), page=Path(out))
    page = render_page(load_numbers(folder), notes, layout=layout, claims=load_claims(folder))
    return write_text_atomic(page, out)
