"""Study kinds (pglsolver.study.kinds): a kind is its declaration, nothing else.

The toy kind (toy_kind.py) is registered in every Python process of a Snakemake run (a
``sitecustomize`` on PYTHONPATH: the workflow's parse and its jobs) and in this one for
``pgl plot``. The workflow then has its figure job as a rule and makes its file, and ``pgl plot``
draws it for such a cube; no file of the package or the workflow names the toy.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from pglsolver.study import kinds
from pglsolver.study.config import load_config
from pglsolver.study.kinds import FigureJob, StudyKind, config_kinds, register_kind
from tests.workflow.conftest import TINY, job_counts, run_snakemake, write_config

HERE = Path(__file__).resolve().parent
SITE = f"""
import sys
sys.path.insert(0, {str(HERE)!r})
import toy_kind
from pglsolver.study.kinds import register_kind
register_kind(toy_kind.TOY_KIND)
"""


@pytest.fixture
def toy(monkeypatch):
    sys.path.insert(0, str(HERE))
    import toy_kind

    register_kind(toy_kind.TOY_KIND)
    yield toy_kind.TOY_KIND
    kinds.KINDS.remove(toy_kind.TOY_KIND)
    sys.path.remove(str(HERE))


def test_the_builtin_kinds_of_the_shipped_configs():
    """Each shipped config is of the kinds its settings say (the grid always first)."""
    root = HERE.parents[1] / "config"
    got = {p.stem: [k.name for k in config_kinds(load_config(p))] for p in root.glob("*.yaml")}
    assert got["config"] == ["grid"]
    assert got["hysteresis"] == ["grid", "hysteresis"]
    assert got["drift"] == ["grid", "drift"]
    assert got["atlas"] == ["grid", "atlas"]
    assert all(names[0] == "grid" for names in got.values())


def test_a_kind_that_clashes_is_refused():
    job = FigureJob("gallery", {"png": "other.png"}, "x:y")
    with pytest.raises(ValueError, match="figure job 'gallery' is taken"):
        register_kind(StudyKind("clash", "", lambda c: False, lambda d: False, figures=(job,)))
    job = FigureJob("mine", {"png": "gallery.png"}, "x:y")
    with pytest.raises(ValueError, match="made already"):
        register_kind(StudyKind("clash", "", lambda c: False, lambda d: False, figures=(job,)))
    with pytest.raises(ValueError, match="kind 'grid'"):
        register_kind(StudyKind("grid", "", lambda c: False, lambda d: False))


@pytest.mark.slow
def test_a_registered_kind_gets_its_rule_and_its_file(toy, tmp_path, monkeypatch):
    from pglsolver.cli import main

    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(SITE)
    path = os.pathsep.join(p for p in (str(site), os.environ.get("PYTHONPATH")) if p)
    monkeypatch.setenv("PYTHONPATH", path)
    cfg = write_config(tmp_path / "toy.yaml", {**TINY, "study": "toyone"})
    proc = run_snakemake(tmp_path, cfg)
    assert job_counts(proc.stdout)["toy_count"] == 1
    study = tmp_path / "results" / "toyone"
    n = len(TINY["grid"]["omega"]) * len(TINY["grid"]["gamma"])
    assert (study / "toy_count.txt").read_text().split() == [str(n), "1"]  # one b: one file
    out = tmp_path / "replot"
    out.mkdir()
    assert main(["plot", str(study / "cube.nc"), "-d", str(out), "--dpi", "30"]) == 0
    assert (out / "toy_count.txt").read_text().split() == [str(n), "0"]  # no theory given
    assert (out / "phase_diagram.png").is_file()  # and the grid's figures, as for any study
    # a study not of the kind has no such rule
    plain = write_config(tmp_path / "plain.yaml", TINY)
    assert "toy_count" not in job_counts(run_snakemake(tmp_path, plain, "-n").stdout)
