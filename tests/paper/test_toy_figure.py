"""A new paper figure is its declaration and its compute, draw and render code, nothing else.

The toy (toy_figure.py: the squares of 0..n-1) is registered in every Python process of a
Snakemake run (a ``sitecustomize`` on PYTHONPATH: the workflow's parse and its jobs), as a
figure declared in pglsolver.paper.registry would be. The workflow (workflow/rules/paper.smk)
then has its rule and makes its picture and numbers, and the page job renders its section. No
file of the package or the workflow names the toy.
"""

from __future__ import annotations

import copy
import json
import os
from pathlib import Path

import pytest
from PIL import Image

from pglsolver.paper.jobs import figure_jobs
from pglsolver.paper.layout import PaperLayout
from pglsolver.paper.numbers import paper_settings
from pglsolver.paper.registry import FIGURES, register
from tests.paper.toy_figure import TOY
from tests.workflow.conftest import TINY, job_counts, run_snakemake, write_config

SITE = """
import sys
sys.path.insert(0, {toy_dir!r})
import toy_figure
from pglsolver.paper.registry import register
register(toy_figure.TOY)
"""


@pytest.fixture
def toy():
    register(TOY)
    yield TOY
    del FIGURES[TOY.label]


@pytest.mark.slow
def test_the_workflow_makes_a_registered_figure_and_the_page_its_section(toy, tmp_path,
                                                                          monkeypatch):  # fmt: skip
    from pglsolver.cli.paper import main

    site = tmp_path / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(SITE.format(toy_dir=str(Path(__file__).parent)))
    path = os.pathsep.join(p for p in (str(site), os.environ.get("PYTHONPATH")) if p)
    monkeypatch.setenv("PYTHONPATH", path)
    cfg = copy.deepcopy(TINY)
    cfg["paper"] = {"out": "results/paper_out", "page": "results/paper.md", "dpi": 40}
    conf = write_config(tmp_path / "paper.yaml", cfg)

    paper = paper_settings(cfg)
    layout = PaperLayout(tmp_path / "results/paper_out", tmp_path / "results/paper.md")
    (job,) = [j for j in figure_jobs(paper, PaperLayout.of({"results": "r", "study": "s"}, paper),
                                     "cube.nc", []) if j.label == "toy"]  # fmt: skip
    assert job.pictures == ["results/paper_out/toy.png"]
    assert job.params == {"n": 5}
    proc = run_snakemake(tmp_path, conf, *job.pictures, job.numbers)
    assert job_counts(proc.stdout) == {"paper_figure_toy": 1}  # the toy's rule, nothing else

    numbers = json.loads(layout.numbers("toy").read_text())
    n = 5
    assert numbers["figure"] == "toy"
    assert numbers["rows"] == [{"x": x, "x2": x**2} for x in range(n)]
    assert numbers["sum"] == n * (n - 1) * (2 * n - 1) // 6
    with Image.open(layout.picture("toy")) as im:
        assert im.format == "PNG"
        assert im.info["study"] == "paper"  # stamped by the figure job with the config's hash
        assert len(im.info["config_hash"]) > 8

    log = tmp_path / "page.log"
    assert main(["page", "--numbers-dir", str(layout.out), "--out", str(layout.page),
                 "--log", str(log)]) == 0  # fmt: skip
    page = layout.page.read_text()
    section = page[page.index("## Fig. toy"):]
    assert section.startswith("## Fig. toy\n\n> A toy: the squares of 0..n-1.\n\n"
                              "![Fig. toy](paper_out/toy.png)\n")  # fmt: skip
    assert "| sum of x² for x < n | n(n−1)(2n−1)/6 at n = 5 | 30 |" in section
    assert page.count("not made in this run") == len(FIGURES) - 1
