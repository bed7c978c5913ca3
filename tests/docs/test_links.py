"""Every relative link of README.md and docs/**/*.md resolves: the file (or folder) exists, and
an anchor (``page.md#a-heading``) is a heading of that page, spelt as GitHub makes anchors."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.docs.test_process_words import user_docs
from tests.docs.test_quoted_numbers import ROOT

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^```.*?^```", re.S | re.M)
CODE = re.compile(r"`[^`\n]*`")


def anchors(page: Path) -> set[str]:
    """GitHub's anchors of a Markdown page's headings: lower case, punctuation dropped, spaces
    as hyphens, a repeated one with -1, -2, ..."""
    out: set[str] = set()
    for line in FENCE.sub("", page.read_text()).splitlines():
        if not (m := re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)):
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(1).strip().lower()).replace(" ", "-")
        base, n = slug, 0
        while slug in out:
            n += 1
            slug = f"{base}-{n}"
        out.add(slug)
    return out


def links(page: Path) -> list[str]:
    """The link targets of a page, outside code blocks and code spans."""
    text = CODE.sub("", FENCE.sub("", page.read_text()))
    return LINK.findall(text)


def broken(page: Path) -> list[str]:
    """The relative links of ``page`` that do not resolve, each with why."""
    out = []
    for target in links(page):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # https:, mailto:
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            out.append(f"{target}: no such file")
        elif anchor and dest.suffix == ".md" and anchor not in anchors(dest):
            out.append(f"{target}: no heading #{anchor} in {dest.name}")
    return out


@pytest.mark.parametrize("page", user_docs(ROOT), ids=lambda p: str(p.relative_to(ROOT)))
def test_relative_links_resolve(page: Path) -> None:
    assert not broken(page), broken(page)


def test_a_broken_link_or_anchor_is_found(tmp_path: Path) -> None:
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "a.md").write_text("# A page\n\n## Output files (`results/<study>/`)\n")
    page = tmp_path / "README.md"
    page.write_text("[ok](docs/a.md#output-files-resultsstudy) [top](docs/a.md#a-page) "
                    "[web](https://example.org) `[code](nowhere.md)`\n")  # fmt: skip
    assert broken(page) == []
    page.write_text("[gone](docs/b.md) [anchor](docs/a.md#output-files)\n")
    assert broken(page) == ["docs/b.md: no such file",
                            "docs/a.md#output-files: no heading #output-files in a.md"]  # fmt: skip


def test_every_docs_page_is_in_the_index() -> None:
    """docs/index.md links every page of docs/ (the generated tables beside the result pages
    excepted: they are linked from their page)."""
    page = ROOT / "docs/index.md"
    index = {(page.parent / t.partition("#")[0]).resolve() for t in links(page)}
    pages = {p.resolve() for p in (ROOT / "docs").glob("*.md")} - {page.resolve()}
    assert not pages - index, sorted(p.name for p in pages - index)
