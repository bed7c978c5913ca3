"""Every bad input of tests/cli/bad_inputs.py: one line on stderr, exit 2, nothing written."""

from __future__ import annotations

import importlib
import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from snakemake.utils import update_config

from pglsolver.cli import main
from tests.workflow.conftest import ROOT

from .bad_inputs import CASES, FRAGMENT_POINTS, render
from .conftest import snapshot


def _prepare(case, study: Path, tmp: Path) -> list[str]:
    """The command line of ``case`` with its placeholders filled in."""
    (tmp / "d.nc").mkdir()
    (tmp / "n.yaml").write_text('N: "16.0"\nomega: 1\ngamma: 2\nb: 4\nL: 20\ndt: 0.1\nt_end: 1\n')
    cube = study / "results" / "clitiny" / "cube.nc"
    corrupt = tmp / "corrupt.nc"
    corrupt.write_bytes(cube.read_bytes()[:3000])
    cfg = study / "study.yaml"
    if case.config:
        raw = yaml.safe_load(cfg.read_text())
        update_config(raw, case.config)
        cfg = study / f"{case.id}.yaml"
        cfg.write_text(yaml.dump(raw, sort_keys=False))
    point = {"omega": 0.5, "gamma": 2.0, "b": 4.0, "q": 0.0, "Phi": 0.0, "init": "flat",
             "seed": 1}  # fmt: skip
    for cid, bad in FRAGMENT_POINTS.items():
        (study / f"fragment-{cid}.yaml").write_text(yaml.dump({"points": [{**point, **bad}]}))
    (tmp / "dup.yaml").write_text(cfg.read_text() + "study: again\n")
    runs = sorted((study / "results" / "clitiny" / "runs").rglob("state.nc"))
    pairs = zip("abcdefgh", "bcdefghi", strict=True)
    bomb = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{n}: &{n} [{', '.join(['*' + p] * 9)}]\n" for p, n in pairs)
    (tmp / "bomb.yaml").write_text(bomb)  # 9^9 = 3.9e8 x's, 306 bytes
    (tmp / "other").mkdir()
    (tmp / "other" / "cube.nc").write_bytes(cube.read_bytes())
    names = {"cube": cube, "run": runs[0], "corrupt": corrupt, "cfg": cfg, "tmp": tmp,
             "dir_nc": tmp / "d.nc", "n_string": tmp / "n.yaml", "label": runs[0].with_name(
                 "label.nc"), "cube2": tmp / "other" / "cube.nc",
             "dup": tmp / "dup.yaml", "bomb": tmp / "bomb.yaml"}  # fmt: skip
    return [a.format(**{k: str(v) for k, v in names.items()}) for a in case.argv]


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_is_one_line_and_exit_2(case, solved_study, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(solved_study)
    argv = _prepare(case, solved_study, tmp_path)
    if case.patch:
        target, exc = case.patch
        mod, name = target.rsplit(".", 1)

        def fail(*args, **kwargs):
            raise exc

        monkeypatch.setattr(importlib.import_module(mod), name, fail)
    before_study = snapshot(solved_study / "results")
    before_tmp = snapshot(tmp_path)
    capsys.readouterr()
    rc = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    errors = [line for line in err if ": error: " in line]
    assert rc == 2, err
    assert len(errors) == 1, err
    assert errors[0].startswith(f"pgl {argv[0]}: error: "), err
    assert case.expect in errors[0], errors[0]
    assert "Traceback" not in "\n".join(err)
    assert snapshot(solved_study / "results") == before_study  # nothing written or changed
    assert snapshot(tmp_path) == before_tmp


def test_broken_pipe_is_quiet(solved_study):
    cube = solved_study / "results" / "clitiny" / "cube.nc"
    cmd = f"{sys.executable} -m pglsolver.cli query {cube} --format csv | head -c 10"
    proc = subprocess.run(["bash", "-o", "pipefail", "-c", cmd], capture_output=True, text=True,
                          cwd=solved_study, timeout=120)  # fmt: skip
    assert len(proc.stdout) == 10
    assert "Traceback" not in proc.stderr, proc.stderr
    assert "BrokenPipe" not in proc.stderr, proc.stderr
    assert proc.returncode == 0


def test_query_matching_nothing_says_so(solved_study, monkeypatch, capsys):
    monkeypatch.chdir(solved_study)
    rc = main(["query", "results/clitiny/cube.nc", "--pattern", "hexagons", "--format", "csv"])
    cap = capsys.readouterr()
    assert rc == 1
    assert cap.out == ""
    assert "no point of results/clitiny/cube.nc matches" in cap.err


def test_query_prints_essentials_unless_features_asked(solved_study, monkeypatch, capsys):
    monkeypatch.chdir(solved_study)
    main(["query", "results/clitiny/cube.nc", "--format", "csv"])
    head = capsys.readouterr().out.splitlines()[0].split(",")
    assert head == ["omega", "gamma", "b", "q", "Phi", "init", "seed", "pattern", "confidence",
                    "status", "failure_reason", "t_reached", "run_file"]  # fmt: skip
    main(["query", "results/clitiny/cube.nc", "--format", "json"])  # run_file: its state.nc
    recs = json.loads(capsys.readouterr().out)
    assert all(r["run_file"].endswith("/state.nc") and Path(r["run_file"]).is_file()
               for r in recs)  # fmt: skip
    main(["query", "results/clitiny/cube.nc", "--format", "csv", "--features"])
    full = capsys.readouterr().out.splitlines()[0].split(",")
    assert set(head) < set(full)
    assert len(full) > len(head) + 10


def test_every_help_shows_defaults_and_units(capsys):
    from pglsolver.cli import SUBCOMMANDS

    for name in SUBCOMMANDS:
        with pytest.raises(SystemExit):
            main([name, "--help"])
        out = capsys.readouterr().out
        assert "dimensionless units of eq1" in out, name
    with pytest.raises(SystemExit):
        main(["query", "--help"])
    assert "(default: table)" in " ".join(capsys.readouterr().out.split())


def test_docs_bad_inputs_is_generated_from_the_cases():
    assert (ROOT / "docs" / "bad_inputs.md").read_text() == render()


def test_allow_large_lifts_a_limit(solved_study, tmp_path, monkeypatch):
    """The override is real: the same --omega count passes the check with --allow-large (the
    work itself is stubbed: the check, not the computation, is under test)."""
    import pglsolver.theory.lines as lines

    monkeypatch.setattr(lines, "parse_range", lambda s: (_ for _ in ()).throw(SystemExit(7)))
    with pytest.raises(SystemExit) as info:
        main(["theory", "--omega", "0:3:1000000000", "--allow-large", "-o", str(tmp_path / "l.nc")])
    assert info.value.code == 7  # got past the size check to the parsing


def _all_parsers():
    """(name, parser) of every subcommand and sub-subcommand of `pgl`."""
    import argparse

    from pglsolver.cli import build_parser

    out = []

    def walk(name, parser):
        out.append((name, parser))
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for sub, p in action.choices.items():
                    walk(f"{name} {sub}".strip(), p)

    walk("", build_parser())
    return out


def test_every_help_is_plain_text():
    """No `pgl ... --help` shows reST markup (a role such as :func:`x`, or ``literal``)."""
    import re

    for name, parser in _all_parsers():
        text = parser.format_help()
        assert not re.search(r"``|:(func|mod|class|data|meth|attr):`", text), (name, text)
