"""README.md stays a front door: at most 200 lines, its quickstart two commands on a fresh
machine (the install-and-run line and the exact test command of .ci/run), the licence and
citation files it names present, and docs/cli.md naming every ``pgl`` command."""

from __future__ import annotations

import re

import yaml

from tests.docs.test_quoted_numbers import ROOT
from tests.docs.test_snippets import blocks

README = ROOT / "README.md"
INSTALL = ("python3 -m venv .venv && .venv/bin/pip install '.[test]' && "
           'PATH="$PWD/.venv/bin:$PATH" snakemake --cores 2')  # fmt: skip


def test_readme_is_at_most_200_lines() -> None:
    assert len(README.read_text().splitlines()) <= 200


def test_quickstart_is_two_commands_and_the_second_is_ci_s() -> None:
    """The quickstart's two blocks: install and run the default study; the test command, which
    is the last command of .ci/run, word for word."""
    text = README.read_text()
    quick = text.split("## Install and quickstart", 1)[1].split("\n## ", 1)[0]
    shell = [b.code.strip() for b in blocks(README) if b.lang == "bash" and b.code.strip() in quick]
    ci = [ln.strip() for ln in (ROOT / ".ci/run").read_text().splitlines()
          if ln.strip() and not ln.lstrip().startswith("#")]  # fmt: skip
    assert shell == [INSTALL, ci[-1]]
    assert ci[-1] == ".venv/bin/python -m pytest -q -n 3"


def test_licence_and_citation_are_the_package_s() -> None:
    """LICENSE is the MIT licence pyproject.toml declares; CITATION.cff cites this version of
    the software and, as its preferred citation, the paper with its six authors."""
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT"  # an SPDX expression (setuptools >= 77)
    assert project["license-files"] == ["LICENSE"]
    licence = (ROOT / "LICENSE").read_text()
    assert licence.startswith("MIT License")
    assert "WITHOUT WARRANTY OF ANY KIND" in licence
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0"
    assert cff["version"] == project["version"]
    assert cff["license"] == "MIT"
    paper = cff["preferred-citation"]
    assert paper["title"] == "High-acceleration patterns in thin vibrated granular layers"
    assert [a["family-names"] for a in paper["authors"]] == [
        "Blair", "Aranson", "Crabtree", "Vinokur", "Tsimring", "Josserand"]  # fmt: skip
    assert "[LICENSE](LICENSE)" in README.read_text()
    assert "[CITATION.cff](CITATION.cff)" in README.read_text()


def test_cli_page_names_every_command() -> None:
    from pglsolver.cli import SUBCOMMANDS

    page = (ROOT / "docs/cli.md").read_text()
    listed = re.findall(r"^\| `pgl (\w+)` \|", page, re.M)
    assert listed
    assert sorted(listed) == sorted(SUBCOMMANDS)


def test_readme_config_example_validates() -> None:
    """The README's "Writing a config" example is a valid study config."""
    from pglsolver.study.config import grid, load_config

    (example,) = [b.code for b in blocks(README) if b.lang == "yaml"]
    cfg = load_config(yaml.safe_load(example))
    assert cfg["study"] == "mine"
    assert len(grid(cfg)) == 4 * 2


def test_points_csv_is_the_default_cube_s_points(doc_study) -> None:
    """docs/default/points.csv has the default study's points, and `pgl query CUBE --format csv`
    prints the same points with more columns (docs/default.md)."""
    import io

    import pandas as pd

    from tests.docs.test_snippets import run_pgl

    code, out, err = run_pgl(["query", "results/default/cube.nc", "--format", "csv"], doc_study)
    assert code == 0, err
    query = pd.read_csv(io.StringIO(out))
    committed = pd.read_csv(ROOT / "docs/default/points.csv")
    assert set(committed.columns) < set(query.columns)

    def points(df):
        return sorted(map(tuple, df[["omega", "gamma"]].to_numpy()))

    assert points(query) == points(committed)


def test_architecture_names_every_module() -> None:
    """docs/architecture.md names every subpackage of pglsolver (as ``pglsolver/NAME/``) and
    every module in it and at the top (by its name)."""
    page = (ROOT / "docs/architecture.md").read_text()
    pkg = ROOT / "pglsolver"
    subs = [p for p in sorted(pkg.iterdir()) if (p / "__init__.py").exists()]
    missing = [p.name for p in subs if f"pglsolver/{p.name}/" not in page]
    for mod in [*pkg.glob("*.py"), *(m for p in subs for m in p.glob("*.py"))]:
        named = re.search(rf"(?<!\w){re.escape(mod.stem)}(?!\w)", page)
        if mod.stem not in ("__init__", "__main__") and not named:
            missing.append(str(mod.relative_to(pkg)))
    assert not missing, missing
