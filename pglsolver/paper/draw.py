"""The draw steps of the paper's figures: each turns what its compute step returned into its
pictures through :mod:`pglsolver.figures` (:mod:`pglsolver.figures.paper`, ``.sequence``, the
study's phase diagram).

``draw(computed, pictures, *, dpi, meta)``: ``pictures`` the paths of the figure's pictures in
its declaration's order, ``meta`` the PNG metadata (:func:`figure_meta`). The figure modules are
imported when a figure is drawn: the registry, the numbers and the page load none of them.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

from pglsolver.paper.figure import Computed

__all__ = ["adj", "figure_meta", "int_num", "int_spec", "interf_speed", "phase", "phase_theory",
           "sequence", "sup_osc"]  # fmt: skip

Meta = Mapping[str, str]


def figure_meta(config_hash: str | None = None) -> dict[str, str]:
    """The PNG metadata of a paper figure (pglsolver.figures.style.provenance; with
    ``config_hash``, stamped as the paper study's)."""
    from pglsolver.figures.style import provenance

    meta = provenance()
    if config_hash is not None:
        meta.update(study="paper", config_hash=config_hash)
    return meta


def int_num(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """Fig. int_num: the interface, A solid, B dashed."""
    from pglsolver.figures.paper import int_num_figure

    f = c.data
    int_num_figure(f.x, f.A, f.B, c.numbers["params"], pictures[0], dpi=dpi, meta=meta)


def int_spec(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """Fig. int_spec: every curve in one panel, an inset of the unstable band near k = 0."""
    from pglsolver.figures.paper import int_spec_figure

    lz = 1.5 * max(max(r["lam_max"] for r in c.numbers["curves"]), 1e-3)
    int_spec_figure(c.data, pictures[0], dpi=dpi, meta=meta, zoom=(0.35, lz))


def adj(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """Fig. adj: the adjoint mode, A+ solid, B+ dashed."""
    from pglsolver.figures.paper import adj_figure

    x, ap, bp = c.data
    adj_figure(x, ap, bp, c.numbers["params"], pictures[0], dpi=dpi, meta=meta)


def interf_speed(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """Fig. interf_speed: v against q (main panel) and Phi (inset), theory and simulation."""
    from pglsolver.figures.paper import interf_speed_figure

    p, d = c.numbers["params"], c.data
    interf_speed_figure(d["q"], d["v_q"], d["Phi"], d["v_Phi"], p, pictures[0],
                        q_inset=p["q_inset"], Phi_main=p["Phi_main"], points_q=d["points_q"],
                        points_Phi=d["points_Phi"], dpi=dpi, meta=meta)  # fmt: skip


def phase_theory(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """Fig. phase's lines 1-7 alone."""
    from pglsolver.figures.paper import phase_theory_figure

    phase_theory_figure(c.data, pictures[0], dpi=dpi, meta=meta)


def sup_osc(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """Fig. sup_osc: (a) the profiles, (b) the eigenfunctions, one panel per state."""
    from pglsolver.figures.paper import eigenfunction_figure, profile_figure

    profile_figure(c.data, pictures[0], dpi=dpi, meta=meta)
    eigenfunction_figure(c.data, pictures[1], dpi=dpi, meta=meta)


def sequence(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """A sequence: its panels (titled with the config's title and start) and its series."""
    from pglsolver.figures.sequence import sequence_figure, series_figure

    ds, title, start = c.data
    caption = f"{title}\nstart: {start}" if start else title
    sequence_figure(ds, pictures[0], title=caption, dpi=dpi, meta=meta)
    series_figure(ds, pictures[1], title=title, dpi=dpi, meta=meta)


def phase(c: Computed, pictures: Sequence[Path], *, dpi: int, meta: Meta) -> None:
    """Fig. phase: the study's phase diagram with its theory lines (its own provenance)."""
    from pglsolver.figures.jobs import plot_study

    cube, theory = c.data
    plot_study(cube, theory, pictures[0], dpi=dpi)
