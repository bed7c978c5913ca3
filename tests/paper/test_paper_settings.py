"""The paper section of a config and the page's notes file: bad input names its key."""

from __future__ import annotations

import pytest

from pglsolver.errors import ParameterError
from pglsolver.paper.numbers import read_notes
from pglsolver.paper.page import FIGURE_ORDER, render_page


def test_notes_name_a_figure_and_are_text(tmp_path):
    p = tmp_path / "notes.yaml"
    p.write_text("int_num: the interface\n")
    assert read_notes(p) == {"int_num": "the interface"}
    p.write_text("int_nmu: typo\n")
    with pytest.raises(ParameterError, match=r"^paper\.notes\.int_nmu="):
        read_notes(p)
    p.write_text("adj: [1, 2]\n")
    with pytest.raises(ParameterError, match=r"^paper\.notes\.adj=.*must be a string"):
        read_notes(p)
    assert read_notes(None) == {}


def test_page_of_no_numbers_lists_every_figure_once_with_its_caption():
    page = render_page({}, {"adj": "a  note\n over lines"})
    for name in FIGURE_ORDER:
        assert page.count(f"## Fig. {name}\n") == 1
    assert page.count("not made in this run") == len(FIGURE_ORDER)
    assert "a note over lines" not in page  # a note follows a table, and there is none


@pytest.mark.parametrize(
    ("key", "value", "why"),
    [
        ("out", "../../x", "inside docs/ or results/"),
        ("out", "/tmp/x", "inside docs/ or results/"),
        ("page", "README.md", "inside docs/ or results/"),
        ("page", "docs/../README.md", "inside docs/ or results/"),
        ("page", "/etc/passwd.md", "inside docs/ or results/"),
        ("page", "docs/workflow.md", "not a page pglsolver wrote"),
        ("page", "docs/paper.txt", "must end in .md"),
        ("out", "docs/workflow.md", "is a file"),
    ],
)
def test_paper_paths_stay_in_docs_or_results(key, value, why, tmp_path, monkeypatch):
    """Issue 36:4: paper.out and paper.page are checked as results: is (relative, no '..'),
    and an existing page is replaced only when pglsolver wrote it."""
    from pglsolver.paper.numbers import paper_settings

    monkeypatch.chdir(tmp_path)
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "workflow.md").write_text("# Workflow, written by hand\n")
    with pytest.raises(ParameterError, match=rf"^paper\.{key}={value!r}: .*{why}"):
        paper_settings({"paper": {key: value}})


def test_paper_paths_accept_the_defaults_and_a_generated_page(tmp_path, monkeypatch):
    from pglsolver.paper.numbers import paper_settings

    monkeypatch.chdir(tmp_path)
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "paper.md").write_text(render_page({}))
    cfg = paper_settings({"paper": {}})
    assert (cfg["out"], cfg["page"]) == ("docs/paper", "docs/paper.md")
    assert paper_settings({"paper": {"out": "results/p", "page": "results/p/page.md"}})


SEQ = {"run": {"model": "pgle", "omega": 2.0, "gamma": 2.9, "b": 4.0, "L": 30.0, "N": 32,
               "dt": 0.1, "stepper": "split", "init": "interface", "seed": 1}, "times": [2.0]}


@pytest.mark.parametrize(
    ("change", "field", "why"),
    [
        ({"times": [1e12]}, "paper.sequences.interf_fig.times=1000000000000.0",
         "1e+13 time steps, more than the limit 1e+07 time steps"),
        ({"series_every": 0}, "paper.sequences.interf_fig.series_every=0", "must be > 0"),
        ({"series_every": 1e-9}, "paper.sequences.interf_fig.series_every=1e-09",
         "series samples, more than the limit"),
        ({"times": [float(t) for t in range(1, 4001)]},
         "paper.sequences.interf_fig.snapshot_times='4000 times'", "GB of snapshots"),
    ],
)
def test_a_sequence_is_bounded_before_it_runs(change, field, why):
    """Issue 36:7: a paper sequence's steps, snapshots and series samples are bounded like a
    run's (`times: [1e12]` asked 10^13 steps, `series_every: 0` a sample every step forever)."""
    from pglsolver.paper.numbers import paper_settings

    seq = {**SEQ, **change}
    if "times" in change:
        seq["run"] = {**SEQ["run"], "N": 256} if len(change["times"]) > 1 else SEQ["run"]
    with pytest.raises(ParameterError) as info:
        paper_settings({"paper": {"sequences": {"interf_fig": seq}}})
    assert str(info.value).startswith(field), info.value
    assert why in str(info.value)


def test_paper_dpi_has_a_maximum():
    from pglsolver.paper.numbers import paper_settings

    with pytest.raises(ParameterError, match=r"^paper\.dpi=100000: must be in 20\.\.1200"):
        paper_settings({"paper": {"dpi": 100000}})


def test_a_note_keeps_its_markdown_table_and_joins_its_other_paragraphs():
    """A note's paragraphs are each joined into one line, but a Markdown table (every line
    starting with |) stays line by line, with blank lines around it."""
    from pglsolver.paper.page import _paragraphs

    note = "one  two\nthree |A|\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\nfour\nfive"
    assert _paragraphs(note) == ["one two three |A|", "", "| a | b |", "|---|---|", "| 1 | 2 |",
                                 "", "four five"]  # fmt: skip
    assert _paragraphs("a  note\n over lines") == ["a note over lines"]
