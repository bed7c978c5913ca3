"""Picture of the classifier's validation set: every member with its eye and predicted label."""

from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from pglsolver.analysis.amplitude import flat_amplitude
from pglsolver.analysis.classify import theory_point
from pglsolver.analysis.features import estimate_theta, phase_locked
from pglsolver.analysis.patterns import class_names
from pglsolver.analysis.synthetic import Member, synthetic_members
from pglsolver.analysis.validation import classify_member, solver_members
from pglsolver.figures.style import provenance, save

#: Colour range of A/a for members with a flat-state amplitude a (rolls reach about 2.5 a).
A_OVER_A_RANGE = 2.5
#: Resolution of the saved picture (titles readable, file about a few MB for ~100 panels).
DPI = 70
#: Size of one member's panel in inches (width, height: the height leaves room for a
#: three-line title above the tile)
PANEL_INCHES = (2.3, 3.0)
#: Short tags of the parts of the set in the titles.
_PART_TAG = {"held_out": "HELD-OUT", "tuning": "tuning", "ambiguous": "AMBIGUOUS"}


def _image(m: Member) -> tuple[np.ndarray, float, str]:
    """A = Re(ψ e^{−iθ}) with its colour limit: ±2.5 a where a is known, else ±max |A|."""
    point = theory_point(m.attrs)
    a, theta = flat_amplitude(point[0], point[1]) if point else (0.0, float("nan"))
    if a > 0:
        return phase_locked(m.psi, theta), A_OVER_A_RANGE * a, f"A/a in ±{A_OVER_A_RANGE}"
    th, _ = estimate_theta(m.psi)
    A = phase_locked(m.psi, th)
    return A, float(np.max(np.abs(A))) or 1.0, "A in ±max"


def title(m: Member) -> tuple[str, bool]:
    """The panel title (name, part, eye label, prediction with confidence) and if it is right."""
    lab = classify_member(m)
    part = _PART_TAG.get(str(m.attrs.get("part", "")), m.source)
    text = (f"{m.name}\n{part} · eye: {m.label}\n"
            f"pred: {lab.pattern} ({lab.confidence:.2f})")  # fmt: skip
    return text, lab.pattern == m.label


def gallery(path: str | Path, members: list[Member] | None = None, ncols: int = 10) -> Path:
    """Picture of every member (locked component A) with its eye label and the prediction.

    Default members: the stored solver runs and one held-out synthetic member per class. Titles
    of wrong predictions are red; the colour scale is fixed at ±2.5 a for eq1 runs with flat
    states (so rolls and domains can be compared by their swing), ±max |A| otherwise.
    """
    if members is None:
        members = solver_members()
        for kind in class_names():
            members.extend(list(synthetic_members(1, seed=1, classes=(kind,))))
    nrows = int(np.ceil(len(members) / ncols))
    pw, ph = PANEL_INCHES
    fig, axes = plt.subplots(nrows, ncols, figsize=(pw * ncols, ph * nrows), squeeze=False)
    for ax in axes.ravel():
        ax.axis("off")
    for ax, m in zip(axes.ravel(), members, strict=False):
        A, v, scale = _image(m)
        ax.imshow(A, cmap="RdBu_r", vmin=-v, vmax=v, origin="lower",
                  extent=(0, m.box[0], 0, m.box[1]))  # fmt: skip
        text, ok = title(m)
        ax.set_title(f"{text} · {scale}", fontsize=7, color="black" if ok else "red")
    fig.suptitle("classifier validation set: A = Re(psi e^{-i theta}); red title = prediction"
                 " differs from the eye label", fontsize=10)  # fmt: skip
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.4 / (ph * nrows)), h_pad=1.2)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    save(fig, path, DPI, provenance())
    _palette(path)
    return path


def _palette(path: Path) -> None:
    """Rewrite the PNG with a 256-colour palette (a few times smaller, same look)."""
    from PIL import Image  # matplotlib's own dependency
    from PIL.PngImagePlugin import PngInfo

    from pglsolver.io import atomic_path

    with Image.open(path) as im:
        meta = PngInfo()
        for key, value in im.info.items():
            if isinstance(value, str):  # the provenance text chunks
                meta.add_text(key, value)
        small = im.convert("RGB").quantize(colors=256)
    with atomic_path(path) as tmp:
        small.save(tmp, format="PNG", optimize=True, pnginfo=meta)
