"""The solve status: one type (pglsolver.status, re-exported by pglsolver.io), and no status
name spelled as a string anywhere else in the package or the workflow."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from pglsolver.cube.merge import status_attrs
from pglsolver.io import (
    RECORD_STATUSES,
    SOLVED_STATUSES,
    STATUS_FLAGS,
    Status,
    failure_record,
    file_kind,
    write_atomic,
)

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "pglsolver"
HOME = PACKAGE / "status.py"
NAMES = {s.value for s in Status}


def _quoted_names(path: Path) -> list[tuple[int, str]]:
    """(line, name) of every string literal (f-string parts included) that is a status name."""
    tree = ast.parse(path.read_text(), str(path))
    return [
        (n.lineno, n.value)
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and n.value in NAMES
    ]


def test_no_status_name_is_spelled_outside_its_home():
    """Every module of the package names statuses through :class:`Status` (or the tables
    derived from it); only pglsolver/status.py spells them."""
    found = {
        f"{p.relative_to(ROOT)}:{line}": name
        for p in sorted(PACKAGE.rglob("*.py")) if p != HOME
        for line, name in _quoted_names(p)
    }  # fmt: skip
    assert found == {}


def test_no_status_name_is_spelled_in_the_workflow():
    """The rules and the Snakefile (code, not comments) spell no status either."""
    quoted = re.compile(r"""["']({})["']""".format("|".join(sorted(NAMES))))
    files = [ROOT / "Snakefile", *sorted((ROOT / "workflow").rglob("*.smk")),
             *sorted((ROOT / "workflow").rglob("*.py"))]  # fmt: skip
    found = []
    for f in files:
        for i, line in enumerate(f.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            if quoted.search(code):
                found.append(f"{f.relative_to(ROOT)}:{i}")
    assert found == []


def test_tables_are_the_types_facts():
    """STATUS_FLAGS (the cube's flag_meanings, in flag order), SOLVED_STATUSES and
    RECORD_STATUSES follow from the members; flags are distinct int8 values and invert."""
    assert list(STATUS_FLAGS) == [s.value for s in Status]
    assert sorted(STATUS_FLAGS.values()) == list(STATUS_FLAGS.values())
    attrs = status_attrs()
    assert attrs["flag_meanings"].split() == list(STATUS_FLAGS)
    assert attrs["flag_values"].tolist() == [s.flag for s in Status]
    assert all(-128 <= s.flag < 128 and Status.from_flag(s.flag) is s for s in Status)
    assert set(SOLVED_STATUSES) | set(RECORD_STATUSES) | {Status.NOT_RUN} == NAMES
    assert not set(SOLVED_STATUSES) & set(RECORD_STATUSES)


@pytest.mark.parametrize("status", list(Status))
def test_record_form(status, tmp_path):
    """A failure record is written for the record statuses only, and read back as a file of
    kind ``failure`` holding that status (a plain string, equal to the member)."""
    if not status.is_record:
        with pytest.raises(ValueError, match="failure record"):
            failure_record({"omega": 1.0}, RuntimeError("x"), 0.0, status=status)
        return
    path = write_atomic(failure_record({"omega": 1.0}, RuntimeError("boom"), 0.5, status=status),
                        tmp_path / "state.nc")  # fmt: skip
    assert file_kind(path) == "failure"
    import xarray as xr

    with xr.open_dataset(path) as ds:
        assert type(ds.attrs["status"]) is str
        assert ds.attrs["status"] == status
        assert ds.attrs["failure_reason"] == "boom"


def test_explorer_page_spells_no_status():
    """The explorer's JavaScript draws a cell by its status's mark, given by the page's data
    (pglsolver.figures.explorer.STATUS_MARKS), not by comparing status names: the template
    quotes none, and every mark it is given is one it draws."""
    from pglsolver.figures.explorer import STATUS_MARKS

    page = (PACKAGE / "figures" / "explorer.html").read_text()
    quoted = re.compile(r"""["']({})["']""".format("|".join(sorted(NAMES))))
    assert quoted.findall(page) == []
    assert set(STATUS_MARKS) <= NAMES
    for mark in STATUS_MARKS.values():
        assert f'mark === "{mark}"' in page
