"""`snakemake --report`: an HTML report with the phase diagram, the gallery and their captions."""

from __future__ import annotations

import re

from .conftest import ROOT, SNAKEFILE, TINY, run_snakemake, write_config

REPORT_DIR = ROOT / "workflow" / "report"


def _caption_start(name: str) -> str:
    """The first words of a caption file (what the rendered report must contain)."""
    text = (REPORT_DIR / f"{name}.rst").read_text()
    return " ".join(re.sub(r"[*`]", "", text).split()[:4])


def test_report_has_figures_and_captions(tiny_copy):
    cfg = write_config(tiny_copy / "tiny.yaml", TINY)
    out = tiny_copy / "report.html"
    run_snakemake(tiny_copy, cfg, "--report", str(out))
    html = out.read_text()
    assert len(html) > 10_000
    for figure in ("phase_diagram.png", "gallery.png"):
        assert figure in html
    for caption in ("phase_diagram", "gallery"):
        assert _caption_start(caption) in html, caption
    for category in ("Phase diagram", "Gallery"):
        assert category in html
    assert "System Message" not in html  # a caption docutils could not parse
    if re.search(r"^report:", SNAKEFILE.read_text(), re.M):  # the workflow description
        assert "Parameter study" in html
        assert "tiny" in html
