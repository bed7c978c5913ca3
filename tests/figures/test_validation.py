"""Picture of the classifier's validation set."""

import matplotlib.image as mpimg
import pytest

from pglsolver.analysis.synthetic import synthetic_members
from pglsolver.analysis.validation import solver_members
from pglsolver.figures.validation import PANEL_INCHES, gallery, title


def test_gallery_has_one_panel_per_member_in_its_grid(tmp_path):
    members = list(synthetic_members(1, seed=1, classes=("stripes", "flat", "hexagons")))
    out = gallery(tmp_path / "sub" / "v.png", members, ncols=2)
    h, w = mpimg.imread(out).shape[:2]
    pw, ph = PANEL_INCHES
    assert h / w == pytest.approx(2 * ph / (2 * pw), rel=0.05)  # 2 rows, 2 cols


def test_titles_carry_part_eye_label_and_prediction():
    m = next(x for x in solver_members() if x.attrs["part"] == "held_out")
    text, ok = title(m)
    assert m.name in text
    assert "HELD-OUT" in text
    assert f"eye: {m.label}" in text
    assert ok == (text.split("pred: ")[1].split(" ")[0] == m.label)
