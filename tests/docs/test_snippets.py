"""Every fenced code block of README.md and docs/*.md runs as written, or says why it does not.

- ```python blocks run in a fresh interpreter (a subprocess) whose working directory holds
  ``results/`` and ``config/`` of the doc study (tests/docs/conftest.py: the shipped default
  and hysteresis configs on a tiny mesh), so ``results/default/cube.nc`` is a real cube of the
  shipped grid.
- ```bash / ```sh blocks: each ``pgl ...`` line runs in-process (:func:`pglsolver.cli.main`),
  each ``python -m pglsolver...`` line in a subprocess, in the same kind of directory; a line
  whose comment says ``# error: MESSAGE`` must exit 2 with MESSAGE on stderr, a comment that
  is a Python dict literal must be the printed output. Any other command fails the test:
  such a block needs a marker.
- ```yaml blocks must parse; ```text blocks are output excerpts and are not run.
- A block preceded by ``<!-- no-test: REASON -->`` is skipped with that reason (install lines,
  full studies); one preceded by ``<!-- run-by: TEST_FILE -->`` is run by that test instead
  (the cluster commands: tests/cluster/test_slurm.py, on a SLURM cluster). A fence without a
  language fails: say ```text.

Sizes of ``pgl`` lines and Python blocks are shrunk so that every block is quick
(:func:`shrink`: N -> 16, t_end -> 1, an ``--omega start:stop:count`` range -> 3 samples);
everything else runs as the doc writes it.
"""

from __future__ import annotations

import ast
import io
import os
import re
import shlex
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
NO_TEST = re.compile(r"^<!--\s*no-test:\s*(\S.*?)\s*-->$")
RUN_BY = re.compile(r"^<!--\s*run-by:\s*(\S+)\s*-->$")
FENCE = re.compile(r"^```(\S*)\s*$")
RUN_LANGS = {"python", "bash", "sh"}
KNOWN_LANGS = RUN_LANGS | {"yaml", "text"}
#: Lines of a shell block that set up the shell and need no run.
SHELL_NOOPS = {". .venv/bin/activate"}


@dataclass(frozen=True)
class Block:
    """One fenced block: where it is, its language, its text, its no-test reason and the
    test file that runs it instead."""

    doc: Path
    line: int
    lang: str
    code: str
    skip: str | None
    run_by: str | None = None

    @property
    def name(self) -> str:
        return f"{self.doc.relative_to(ROOT)}:{self.line}"


def blocks(doc: Path) -> list[Block]:
    """The fenced blocks of a Markdown file, with the marker on the line before each."""
    lines = doc.read_text().splitlines()
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        prev = next((ln.strip() for ln in reversed(lines[:i]) if ln.strip()), "")
        mark, by = NO_TEST.match(prev), RUN_BY.match(prev)
        out.append(Block(doc, i + 1, m.group(1), "\n".join(lines[i + 1 : j]),
                         mark.group(1) if mark else None, by.group(1) if by else None))  # fmt: skip
        i = j + 1
    return out


ALL = [b for doc in DOCS for b in blocks(doc)]


def shrink(text: str) -> str:
    """The snippet with quick sizes: mesh N = 16, t_end = 1, three omega samples."""
    text = re.sub(r"--N \d+", "--N 16", text)
    text = re.sub(r"--t-end [\d.]+", "--t-end 1", text)
    text = re.sub(r"--omega ([\d.]+):([\d.]+):\d+", r"--omega \1:\2:3", text)
    text = re.sub(r"\bN=\d+", "N=16", text)
    return re.sub(r"\bt_end=[\d.]+", "t_end=1", text)


def commands(code: str) -> list[tuple[str, str]]:
    """(command, trailing comment) of each command line of a shell block."""
    joined = re.sub(r"\\\n\s*", " ", code)
    out = []
    for line in joined.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        cmd, _, comment = line.partition(" #")
        out.append((cmd.strip(), comment.strip()))
    return out


def run_pgl(argv: list[str], cwd: Path) -> tuple[int, str, str]:
    """``pgl ARGV`` in-process in ``cwd``: (exit code, stdout, stderr)."""
    from pglsolver.cli import main

    out, err = io.StringIO(), io.StringIO()
    old = Path.cwd()
    os.chdir(cwd)
    try:
        with redirect_stdout(out), redirect_stderr(err), np.errstate(all="warn"):
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse
                code = exc.code if isinstance(exc.code, int) else 2
    finally:
        os.chdir(old)
    return code, out.getvalue(), err.getvalue()


def run_python(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """A fresh interpreter in ``cwd`` (headless plotting)."""
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONWARNINGS": "ignore"}
    return subprocess.run([sys.executable, *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=300)  # fmt: skip


def check_shell(block: Block, cwd: Path) -> None:
    """Run every command of a shell block; AssertionError naming the first that breaks."""
    for cmd, comment in commands(block.code):
        where = f"{block.name}: `{cmd}`"
        if cmd in SHELL_NOOPS:
            continue
        words = shlex.split(cmd)
        if words[0] == "pgl":
            code, out, err = run_pgl(shlex.split(shrink(cmd))[1:], cwd)
        elif words[:2] == ["python", "-m"] and words[2:3] and words[2].startswith("pglsolver"):
            proc = run_python(words[1:], cwd)
            code, out, err = proc.returncode, proc.stdout, proc.stderr
        else:
            raise AssertionError(
                f"{where}: not a pgl command; mark the block <!-- no-test: reason --> "
                "if it is not meant to run here"
            )
        if comment.startswith("error:"):
            expected = comment.removeprefix("error:").strip()
            got = f"{where}: expected error {expected!r}, got exit {code}: {err.strip()[-500:]}"
            assert code == 2, got
            assert expected in err, got
            continue
        nothing = code == 1 and words[:2] == ["pgl", "query"] and "matches" in err
        assert code == 0 or nothing, f"{where}: exit {code}\n{err[-2000:]}"
        if comment.startswith("{"):
            assert ast.literal_eval(out.strip()) == ast.literal_eval(comment), \
                f"{where}: printed {out.strip()}, the doc says {comment}"  # fmt: skip


def check(block: Block, cwd: Path) -> None:
    """Run (or parse) one block as its language says."""
    assert block.lang in KNOWN_LANGS, (
        f"{block.name}: fence language {block.lang!r}; use one of {sorted(KNOWN_LANGS)} "
        "(```text for output excerpts)"
    )
    if block.lang == "python":
        proc = run_python(["-c", shrink(block.code)], cwd)
        assert proc.returncode == 0, f"{block.name}:\n{proc.stderr[-3000:]}"
    elif block.lang in ("bash", "sh"):
        check_shell(block, cwd)
    elif block.lang == "yaml":
        yaml.safe_load(block.code)


@pytest.mark.slow
@pytest.mark.parametrize("block", ALL, ids=[b.name for b in ALL])
def test_snippet(block: Block, request) -> None:
    """The block runs as written (on the doc study), or its marker says why not."""
    if block.skip:
        pytest.skip(block.skip)
    if block.run_by and block.lang in RUN_LANGS:
        assert (ROOT / block.run_by).is_file(), f"{block.name}: no {block.run_by}"
        pytest.skip(f"run by {block.run_by}")
    cwd = request.getfixturevalue("doc_dir") if block.lang in RUN_LANGS else ROOT
    check(block, cwd)


def test_markers_precede_fences() -> None:
    """Every no-test or run-by marker is the last thing before a fence (none left dangling)."""
    for doc in DOCS:
        lines = doc.read_text().splitlines()
        for i, ln in enumerate(lines):
            if NO_TEST.match(ln.strip()) or RUN_BY.match(ln.strip()):
                nxt = next((x for x in lines[i + 1 :] if x.strip()), "")
                assert FENCE.match(nxt), f"{doc.name}:{i + 1}: marker not before a fence"


def test_a_broken_snippet_fails(tmp_path) -> None:
    """The checks catch a Python error, a failing pgl command and a wrong quoted output."""
    bad = [
        Block(ROOT / "README.md", 0, "python", "import pglsolver\npglsolver.no_such_name", None),
        Block(ROOT / "README.md", 0, "bash", "pgl query no_such_cube.nc --omega 1", None),
        Block(ROOT / "README.md", 0, "bash", "ls", None),
        Block(ROOT / "README.md", 0, "bash",
              "python -m pglsolver.study.resources --N 64 --t-end 1 --dt 0.1 --stepper etdrk4"
              "  # {'runtime': 1, 'mem_mb': 1}", None),
        Block(ROOT / "README.md", 0, "", "some output", None),
    ]
    for block in bad:
        with pytest.raises(AssertionError):
            check(block, tmp_path)
