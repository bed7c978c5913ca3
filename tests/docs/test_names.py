"""Every dotted ``pglsolver.…`` name the docs write in code spans (prose and blocks alike)
exists: a module, or an attribute of one (catches renamed or removed names)."""

from __future__ import annotations

import importlib
import re

import pytest

from tests.docs.test_snippets import DOCS, ROOT

NAME = re.compile(r"\bpglsolver(?:\.[A-Za-z_]\w*)+")


def resolves(name: str) -> bool:
    """True when ``name`` is an importable module or an attribute path below one."""
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for attr in parts[i:]:
            if not hasattr(obj, attr):
                return False
            obj = getattr(obj, attr)
        return True
    return False


def names() -> list[tuple[str, str]]:
    out = set()
    for doc in DOCS:
        for span in re.findall(r"`+([^`]+)`+", doc.read_text()):
            out.update((str(doc.relative_to(ROOT)), n) for n in NAME.findall(span))
    return sorted(out)


@pytest.mark.parametrize(("doc", "name"), names())
def test_name_exists(doc: str, name: str) -> None:
    assert resolves(name), f"{doc}: {name} does not exist"


def test_job_stages_named_in_the_docs_exist() -> None:
    """Every ``python -m pglsolver.cli.job STAGE`` the docs name is a stage of the job entry
    point (the workflow's rules run these; a removed stage such as classify-batch fails here)."""
    from pglsolver.cli.job import STAGES

    stage = re.compile(r"pglsolver\.cli\.job ([a-z][a-z-]*)")
    named = {(str(doc.relative_to(ROOT)), s) for doc in DOCS
             for s in stage.findall(doc.read_text())}  # fmt: skip
    assert named
    assert not {(d, s) for d, s in named if s not in STAGES}, sorted(named)


def test_rules_named_in_the_docs_exist() -> None:
    """Every ``rule `X``` and ``snakemake [--cores N] X`` target the docs name is a rule of the
    workflow: a figure job of a study kind, or one of the fixed rules."""
    from pglsolver.study.kinds import KINDS

    rules = {f.name for k in KINDS for f in k.figures} | {"all", "figures", "merge", "theory",
                                                          "solve"}  # fmt: skip
    pattern = re.compile(r"rule `([a-z_]+)`|snakemake (?:--cores \d+ )?([a-z_]+)\b")
    named = {(str(doc.relative_to(ROOT)), a or b) for doc in DOCS
             for a, b in pattern.findall(doc.read_text())}  # fmt: skip
    assert named
    assert not {(d, r) for d, r in named if r not in rules}, sorted(named)
