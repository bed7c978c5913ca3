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
