"""scripts/restamp.py: a picture of no study carried over a NUMERICS_VERSION bump keeps its
pixels and its other stamps, records the old version and the reason, and a study's picture or
one of another version is refused and left as it was."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, PngImagePlugin

from pglsolver import NUMERICS_VERSION

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("restamp", ROOT / "scripts" / "restamp.py")
restamp = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(restamp)


def _picture(path: Path, **meta: str) -> np.ndarray:
    pixels = np.random.default_rng(0).integers(0, 255, (12, 9, 3), dtype=np.uint8)
    info = PngImagePlugin.PngInfo()
    for k, v in meta.items():
        info.add_text(k, v)
    Image.fromarray(pixels).save(path, pnginfo=info)
    return pixels


def test_a_picture_of_no_study_is_carried_over(tmp_path):
    png = tmp_path / "theory.png"
    pixels = _picture(png, study="none", numerics_version="0", classifier_version="2")
    assert restamp.main([str(png), "--from", "0", "--reason", "a theory figure"]) == 0
    img = Image.open(png)
    assert np.array_equal(np.asarray(img), pixels)
    assert img.info["numerics_version"] == NUMERICS_VERSION
    assert img.info["classifier_version"] == "2"
    assert img.info["restamped"] == f"numerics_version 0 -> {NUMERICS_VERSION}: a theory figure"


@pytest.mark.parametrize(
    ("meta", "word"),
    [({"study": "atlas", "numerics_version": "0"}, "study='atlas'"),
     ({"study": "none", "numerics_version": "1"}, "numerics_version='1', not '0'"),
     ({}, "study=None")],
)  # fmt: skip
def test_a_study_s_picture_or_another_version_is_refused(tmp_path, capsys, meta, word):
    png = tmp_path / "p.png"
    _picture(png, **meta)
    before = png.read_bytes()
    assert restamp.main([str(png), "--from", "0", "--reason", "x"]) == 2
    assert word in capsys.readouterr().err
    assert png.read_bytes() == before


def _hash(study: str) -> str:
    from pglsolver.figures.style import config_hash
    from pglsolver.study.config import load_config

    return config_hash(load_config(str(ROOT / "config" / f"{study}.yaml")))


@pytest.mark.parametrize(("study", "ok"), [("drift", True), ("paper_b4", False)])
def test_label_stop_only_takes_a_study_that_runs_without_it(tmp_path, study, ok):
    """config/drift.yaml has no label-stability stop, config/paper_b4.yaml has: under
    ``--label-stop-only`` the first's picture is carried over, the second's refused; a picture
    of another config of the first is refused too."""
    png = tmp_path / "p.png"
    _picture(png, study=study, numerics_version="0", config_hash=_hash(study))
    argv = [str(png), "--from", "0", "--label-stop-only", "--reason", "x"]
    assert restamp.main(argv) == (0 if ok else 2)
    assert (Image.open(png).info["numerics_version"] == NUMERICS_VERSION) == ok
    _picture(png, study=study, numerics_version="0", config_hash="another")
    assert restamp.main(argv) == 2
