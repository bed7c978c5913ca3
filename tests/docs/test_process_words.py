"""User-facing text speaks to users: no words of the project's own process (its tickets,
its review rounds, its people) in README.md, docs/**/*.md, the shipped configs, the report's
captions or the ``pgl`` help texts.

A reader does not know what "issue 20", "this stop" or "the service's runs" refer to; the
history of a figure belongs in git, the figure's current value and the command that measures
it in the docs.
"""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

from tests.docs.test_quoted_numbers import ROOT

#: Phrases of the process, as regular expressions (case-insensitive). "the stop" alone is not
#: one: the label-stability stop is a feature of the solver.
PROCESS_WORDS = [
    r"\bissues? #?\d+",  # "issue 20", "issues 2 and 14"
    r"\(issue\b",  # "(issue 10)"
    r"\bthe issue\b",  # "the issue asked"
    r"\bthis stop\b",
    r"\b(?:the|two|three|last) stops? before\b",  # "the two stops before"
    r"\bengineers?\b",
    r"\bthe service'?s?\b",  # "the service's runs"
    r"\bsessions?\b",
    r"\bclassifier's owner\b",
    r"\bhelpers? engineer",
    r"\bintegrator\b",
]
PATTERN = re.compile("|".join(PROCESS_WORDS), re.I)


def user_docs(root: Path) -> list[Path]:
    """README.md and every Markdown file under docs/."""
    return [root / "README.md", *sorted((root / "docs").rglob("*.md"))]


def user_files(root: Path) -> list[Path]:
    """What else a user reads: the shipped study configs and the report's captions."""
    return [*sorted((root / "config").glob("*.yaml")),
            *sorted((root / "workflow" / "report").glob("*.rst"))]  # fmt: skip


def help_texts() -> list[tuple[str, str]]:
    """(``pgl ...``, its --help text) of every command and subcommand."""
    from pglsolver.cli import build_parser

    out = []

    def walk(name: str, parser: argparse.ArgumentParser) -> None:
        out.append((name, parser.format_help()))
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub, p in action.choices.items():
                    walk(f"{name} {sub}", p)

    walk("pgl", build_parser())
    return out


def hits(text: str) -> list[str]:
    """Every process word in ``text``, with its line."""
    return [f"{m.group(0)!r} in: {line.strip()[:120]}" for line in text.splitlines()
            for m in PATTERN.finditer(line)]  # fmt: skip


def process_words_in(root: Path) -> dict[str, list[str]]:
    """The process words of the user documents of the tree ``root``, by file."""
    return {str(p.relative_to(root)): h for p in user_docs(root) if (h := hits(p.read_text()))}


def test_no_process_words_in_the_documents() -> None:
    found = process_words_in(ROOT)
    assert not found, found


def test_no_process_words_in_the_configs_and_report_captions() -> None:
    found = {str(p.relative_to(ROOT)): h for p in user_files(ROOT) if (h := hits(p.read_text()))}
    assert not found, found


def test_no_process_words_in_the_help_texts() -> None:
    found = {name: h for name, text in help_texts() if (h := hits(text))}
    assert not found, found


@pytest.mark.parametrize("planted", ["as issue 20 asked", "in this stop's fresh clone",
                                     "beside two other engineers' tests", "in the service's runs",
                                     "as in the stops before", "this session"])  # fmt: skip
def test_a_planted_process_word_is_found(tmp_path: Path, planted: str) -> None:
    """A copy of this tree's user documents passes the check; with one process word planted
    in docs/performance.md ("The default study takes 60–120 s on 2 cores, as issue 20 asked.")
    the check names that file and that phrase, and nothing else."""
    for p in user_docs(ROOT):
        copy = tmp_path / p.relative_to(ROOT)
        copy.parent.mkdir(parents=True, exist_ok=True)
        copy.write_text(p.read_text())
    assert process_words_in(tmp_path) == {}
    page = tmp_path / "docs" / "performance.md"
    sentence = "The default study takes 60–120 s on 2 cores"
    assert sentence in page.read_text()
    page.write_text(page.read_text().replace(sentence, f"{sentence}, {planted}", 1))
    found = process_words_in(tmp_path)
    assert list(found) == ["docs/performance.md"], found
    (hit,) = found["docs/performance.md"]
    assert hit.startswith(repr(PATTERN.search(planted).group(0))), hit
    assert sentence in hit


def test_the_label_stop_is_not_a_process_word() -> None:
    """The solver's stop is a feature: its name must not trip the check."""
    assert not hits("The label-stability stop ends the median point at t = 180; the stop "
                    "waits for the walls' instability; a settling run stops before its "
                    "cap.")  # fmt: skip
