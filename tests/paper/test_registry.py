"""The paper's figures are declared once (pglsolver.paper.registry) and their files are the
layout's (pglsolver.paper.layout): the workflow, the config's checks and the page read both."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

from pglsolver.errors import ParameterError
from pglsolver.paper.figure import PaperFigure
from pglsolver.paper.jobs import figure_jobs, sequence_inputs
from pglsolver.paper.layout import PaperLayout
from pglsolver.paper.numbers import paper_settings
from pglsolver.paper.registry import FIGURES, figures_made, register
from pglsolver.study.config import load_config
from pglsolver.study.layout import StudyLayout

ROOT = Path(__file__).resolve().parents[2]
PAPER_DIR = ROOT / "pglsolver/paper"


def _paper_config():
    cfg = load_config(str(ROOT / "config/paper.yaml"))
    return cfg, paper_settings(cfg)


def test_the_jobs_of_config_paper_write_exactly_the_committed_files():
    """config/paper.yaml's jobs make every picture and numbers file of docs/paper/ (and only
    those, with the claims' checks and their picture that scripts/paper_claims.py writes), and
    every sequence the config lists is a declared sequence figure."""
    cfg, paper = _paper_config()
    layout = PaperLayout.of(cfg, paper)
    jobs = figure_jobs(paper, layout, "cube.nc", [])
    made = {Path(p).relative_to("docs/paper").as_posix() for j in jobs
            for p in [*j.pictures, j.numbers]}  # fmt: skip
    committed = {p.name for p in (ROOT / "docs/paper").iterdir() if p.suffix in (".png", ".json")}
    assert made | {layout.claims.name, layout.picture("claims").name} == committed
    assert layout.page == Path("docs/paper.md")
    assert [j.label for j in jobs] == list(FIGURES)  # every figure, the paper's order
    assert {j.label for j in jobs if j.figure.kind == "sequence"} == set(paper["sequences"])


def test_figure_jobs_by_kind():
    """A theory figure is given its declared parameters, a sequence its run file and the
    config's title and start, a study figure the config's own cube when paper.phase_cube does
    not exist, a figure with a simulation that simulation's file."""
    paper = _paper_config()[1]
    paper = {**paper, "phase_cube": "no/such/cube.nc",
             "sequences": {"supos_b": paper["sequences"]["supos_b"]}}  # fmt: skip
    layout = PaperLayout(Path("out"), Path("out.md"), StudyLayout(Path("res/s")))
    jobs = {j.label: j for j in figure_jobs(paper, layout, "res/s/cube.nc", ["res/s/t.nc"])}
    assert "supos_a" not in jobs  # a sequence the config does not list is not made
    assert jobs["int_num"].inputs == {}
    assert jobs["int_num"].params == FIGURES["int_num"].params
    seq = jobs["supos_b"]
    assert seq.inputs == {"run": "res/s/sequences/supos_b.nc"}
    assert seq.params == {k: paper["sequences"]["supos_b"][k] for k in ("title", "start")}
    assert seq.pictures == ["out/supos_b.png", "out/supos_b_series.png"]
    assert seq.log == "res/s/logs/paper/supos_b.log"
    assert jobs["phase"].inputs == {"cube": "res/s/cube.nc", "theory": ["res/s/t.nc"]}
    assert jobs["phase"].params["source"].startswith("the coarse noise study")
    assert jobs["interf_speed"].inputs == {"simulation": "res/s/paper_interf_speed.nc"}
    # supos_b continues supos_a's run file: its solve waits for it
    assert sequence_inputs(paper["sequences"]["supos_b"]) == ["results/paper/sequences/supos_a.nc"]
    assert sequence_inputs({"run": {"init": "spot"}}) == []


def test_the_layout_links_the_pictures_from_the_page():
    assert PaperLayout().link("adj") == "paper/adj.png"
    assert PaperLayout(Path("a/b"), Path("c/p.md")).link("x") == "../a/b/x.png"
    assert PaperLayout(Path("/t/paper"), Path("/t/paper.md")).out_link == "paper"
    with pytest.raises(ValueError, match="no study folder"):
        PaperLayout().sequence_run("interf_fig")


def test_register_refuses_a_taken_label_or_picture_and_bad_declarations():
    fig = FIGURES["adj"]
    with pytest.raises(ValueError, match="adj is already registered"):
        register(fig)
    clash = PaperFigure("adj2", "", ("int_num",), fig.compute, fig.draw, fig.render)
    with pytest.raises(ValueError, match="int_num and adj2 both draw 'int_num'"):
        register(clash)
    assert "adj2" not in FIGURES
    with pytest.raises(ValueError, match="must be an identifier"):
        PaperFigure("a-b", "", ("x",), fig.compute, fig.draw, fig.render)
    with pytest.raises(ValueError, match="kind 'movie' is not one of theory, sequence, study"):
        PaperFigure("a", "", ("x",), fig.compute, fig.draw, fig.render, kind="movie")


def test_a_config_sequence_must_be_a_sequence_figure():
    run = {"model": "pgle", "omega": 2.0, "gamma": 2.9, "b": 4.0, "L": 30.0, "N": 32,
           "dt": 0.1}  # fmt: skip
    with pytest.raises(ParameterError, match=r"^paper\.sequences\.adj=.*one of interf_fig, "
                       r"supos_a, supos_b, supos_c, interf_fig1, density_squares"):  # fmt: skip
        paper_settings({"paper": {"sequences": {"adj": {"run": run, "times": [1.0]}}}})
    paper = paper_settings({"paper": {}})
    assert [f.label for f in figures_made(paper)] == [
        k for k, f in FIGURES.items() if f.kind != "sequence"]


def _imports(path: Path, top_only: bool) -> set[str]:
    tree = ast.parse(path.read_text())
    nodes = tree.body if top_only else list(ast.walk(tree))
    out = {n.module for n in nodes if isinstance(n, ast.ImportFrom) and n.module}
    return out | {a.name for n in nodes if isinstance(n, ast.Import) for a in n.names}


def test_only_the_draw_steps_use_the_figure_layer():
    """The paper's numbers, tables, page, registry and jobs import no figure module and no
    matplotlib; the draw steps import them inside each function only. Importing the registry,
    the page and the jobs loads neither (the page renders without them)."""
    figure_layer = ("pglsolver.figures", "matplotlib")
    for path in sorted(PAPER_DIR.glob("*.py")):
        found = _imports(path, top_only=path.name == "draw.py")
        assert not [m for m in found if m.startswith(figure_layer)], path.name
    code = ("import sys, pglsolver.paper.page, pglsolver.paper.jobs, pglsolver.paper.numbers; "
            "print(sorted(m for m in sys.modules if m.startswith(('matplotlib', "
            "'pglsolver.figures'))))")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout  # fmt: skip
    assert out.strip() == "[]"


def test_paper_smk_spells_no_path_and_no_figure():
    """workflow/rules/paper.smk takes every path from PaperLayout and every figure from the
    registry: no string in its code names a file or folder of the paper or a figure."""
    spelled = re.compile(r"""\.(png|json|nc|md|log)\b|docs/|sequences/|logs/""")
    found = []
    for i, line in enumerate((ROOT / "workflow/rules/paper.smk").read_text().splitlines(), 1):
        for text in re.findall(r""""[^"]*"|'[^']*'""", line.split("#", 1)[0]):
            words = set(re.split(r"[^A-Za-z0-9_]+", text))
            if spelled.search(text) or words & set(FIGURES):
                found.append(f"{i}: {text}")
    assert found == []
