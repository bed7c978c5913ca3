"""The paper's figures, each declared once, in the paper's order: :data:`FIGURES`.

A declaration (:class:`~pglsolver.paper.figure.PaperFigure`) names the figure's label, caption,
parameters, pictures and its compute (:mod:`pglsolver.paper.theory`,
:mod:`pglsolver.paper.numbers`), draw (:mod:`pglsolver.paper.draw`) and render
(:mod:`pglsolver.paper.tables`) steps. The workflow (workflow/rules/paper.smk, through
:mod:`pglsolver.paper.jobs`), the jobs, the config's checks and the page read the figures from
here. A sequence figure (:func:`sequence_figure`) says what the figure is; the config's
``paper.sequences.<label>`` chooses its run, and a sequence the config does not list is not made.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import partial
from typing import Any

from pglsolver.errors import ParameterError
from pglsolver.paper import draw, numbers, tables, theory
from pglsolver.paper.figure import PaperFigure, check_pictures

__all__ = ["FIGURES", "figures_made", "paper_figure", "register", "sequence_figure"]

#: label -> declaration, in the paper's order (the page's).
FIGURES: dict[str, PaperFigure] = {}


def register(figure: PaperFigure) -> PaperFigure:
    """Add ``figure`` to :data:`FIGURES` (after those there); a label or picture name already
    taken is refused (ValueError)."""
    if figure.label in FIGURES:
        raise ValueError(f"paper figure {figure.label} is already registered")
    check_pictures([*FIGURES.values(), figure])
    FIGURES[figure.label] = figure
    return figure


def paper_figure(label: str) -> PaperFigure:
    """The declaration of figure ``label`` (ParameterError naming the known labels)."""
    if label not in FIGURES:
        raise ParameterError("figure", label, f"must be one of {', '.join(FIGURES)}")
    return FIGURES[label]


def figures_made(paper: Mapping[str, Any]) -> list[PaperFigure]:
    """The figures a checked ``paper`` section makes (:func:`pglsolver.paper.numbers.
    paper_settings`), in the paper's order: every figure but the sequences it does not list."""
    return [f for f in FIGURES.values() if not f.configured or f.label in paper["sequences"]]


def sequence_figure(label: str, caption: str, panels: tuple[str, ...], *,
                    start: str = "not stated", note: str = "") -> PaperFigure:  # fmt: skip
    """A sequence figure: the panels ``<label>.png`` and the series ``<label>_series.png`` of
    the run the config's ``paper.sequences.<label>`` chooses; its table sets what the paper
    shows at each snapshot (``panels``) and how it starts (``start``) against the run's
    labels; ``note``: where the run differs from the paper."""
    return PaperFigure(label, caption, (label, f"{label}_series"), numbers.sequence,
                       draw.sequence, partial(tables.sequence, panels=panels, start=start,
                                              note=note), kind="sequence")  # fmt: skip


_W_NORM = ("eq. w's 1/S makes the coupling ≈ 1e-5 at L = 160 and the interface turns into a "
           "labyrinth; these runs omit 1/S (`w_norm: none`). Without 1/S eq. w blows up any "
           "pattern that grows from noise, in finite time (t ≈ 13 from noise 0.01 at γ = 1.75, "
           "the same at dt = 0.1 and 0.02, N = 128 and 256): on stripes of wavenumber "
           "k_c = √(ω/b) it adds ε π r0² k_c² A²/2 = 3.02 A²/2 to the forcing, more than their "
           "cubic saturation 3A²/4, so these runs start from interfaces or a spot, and a run "
           "from noise is refused (pglsolver.numerics.models.pgle.nonlocal_blowup).")  # fmt: skip

# The captions are the paper's (quoted); Fig. phase_theory and density_squares are pglsolver's.
register(PaperFigure(
    "int_num",
    "Interface solution to Eqs. (int_s) obtained numerically for ω = 1, b = 4, γ = 2. Solid "
    "line corresponds to A and dashed line to B, respectively.",
    ("int_num",), theory.int_num, draw.int_num, tables.int_num,
    params={"omega": 1.0, "gamma": 2.0, "b": 4.0},
))  # fmt: skip
register(PaperFigure(
    "int_spec",
    "Spectrum of eigenvalues λ(k) for ω = 1.3, b = 4 and γ = 2 (solid line) and ω = 1, b = 4 "
    "and γ = 2 (dashed line) obtained from numerical solution of Eqs. (eq16).",
    ("int_spec",), theory.int_spec, draw.int_spec, tables.int_spec,
    params=[{"omega": 1.3, "gamma": 2.0, "b": 4.0, "style": "-"},
            {"omega": 1.0, "gamma": 2.0, "b": 4.0, "style": "--"}],
))  # fmt: skip
register(PaperFigure(
    "adj",
    "Adjoint eigenfunction obtained numerically for ω = 1.3, b = 4, γ = 2. Solid line "
    "corresponds to A⁺ and dashed line to B⁺, respectively.",
    ("adj",), theory.adj, draw.adj, tables.adj,
    params={"omega": 1.3, "gamma": 2.0, "b": 4.0},
))  # fmt: skip
register(sequence_figure(
    "interf_fig",
    "(a-d) Interface instability and labyrinth formation, Eq. (eq1), ω = 2, b = 4, γ = 2.9, "
    "domain size 100 × 100 units, the snapshot are taken at times t = 1000, 1600, 2300, 4640.",
    ("\"decorated\" interfaces (a)",) + ("\"the undulations grow and finally form "
                                          "labyrinthine patterns\" (b-d)",) * 3,
))  # fmt: skip
register(sequence_figure(
    "supos_a",
    "Computer simulations of modified Eq. (eq1). Surface plots show Re Ψ for different "
    "stationary solutions: (a) the saturated interface, ω = 1.2, γ = 1.85, b = 4, ε = 0.002, "
    "r0 = 40, L = 160.",
    ("\"the saturated interface\", \"interfaces with stable decorations\" (a stationary "
     "state; its time not stated)",), note=_W_NORM,
))  # fmt: skip
register(sequence_figure(
    "supos_b",
    "(b) saturated interface with bound super-oscillons, ω = 1.2, γ = 1.75, b = 4, "
    "ε = 0.002, r0 = 40, L = 160.",
    ("\"a decorated interface and a chain of super-oscillons bound to the decorations\" (a "
     "stationary state; its time and start not stated)",), note=_W_NORM,
))  # fmt: skip
register(sequence_figure(
    "supos_c",
    "(c) single super-oscillon at ω = 1.2, γ = 2.2, b = 4, ε = 0.002, r0 = 40, L = 100.",
    ("\"single super-oscillon\" (a stationary state; its time not stated)",), note=_W_NORM,
))  # fmt: skip
register(PaperFigure(
    "sup_osc",
    "(a) Axi-symmetric localized solution (super-oscillon) obtained for b = 4, ω = 1 and "
    "γ = 1.8 for Eq. (eq1) at b = 4, A-solid line, B-dashed line. (b) Localized eigenfunction "
    "corresponding to the maximum eigenvalue λ = −0.0009.",
    ("sup_osc_a", "sup_osc_b"), theory.sup_osc, draw.sup_osc, tables.sup_osc,
    params={"omega": 1.0, "gamma": 1.8, "b": 4.0},
))  # fmt: skip
register(PaperFigure(
    "phase_theory",
    "(pglsolver) Lines 1-7 of the paper's Fig. phase alone, without a study: line 1, "
    "γ² = (ω + b)²/(1 + b²); line 2, s² ≡ γ² − ω² = 1; line 3, s = s_c; line 4, s = s_c − ε_R; "
    "line 5, s = s_c − ε_B; line 6, s = s_c − ε_A; line 7, surface tension σ = 0.",
    ("phase_theory",), theory.phase_theory, draw.phase_theory, tables.phase_theory,
    params={"b": 4.0, "omega": [0.0, 3.0, 121], "line7_points": 25, "at_omega": [1.0, 2.0]},
))  # fmt: skip
register(PaperFigure(
    "phase",
    "Phase diagram for Eq. (eq1) at b = 4. [...] Below line 1 there are no patterns, between "
    "lines 1 and 4 stripes are stable, between lines 5 and 6 hexagons are stable, above line "
    "2, non-trivial flat states exist, and above line 3 they are stable. Interfaces are "
    "unstable below line 7. Hexagons and stripes coexist between lines 4 and 5.",
    ("phase",), numbers.phase, draw.phase, tables.phase, kind="study",
))  # fmt: skip
register(sequence_figure(
    "interf_fig1",
    "(a-d) labyrinth formation from a circular spot, SHE, δ = 1.4, domain size 100 × 100 "
    "units, t = 200, 1300, 1700, 1900.",
    ("not stated per panel; \"labyrinth formation from a circular spot\"",),
    start="\"from a circular spot\"; its size and noise not stated",
))  # fmt: skip
register(PaperFigure(
    "interf_speed",
    "Interface velocity v for ω = 1, b = 4, γ = 2.5 vs q at Φ = 0. Inset: v vs Φ at q = 0.01. "
    "(•) - numerical results, (—) - analytical expression (speed).",
    ("interf_speed",), theory.interf_speed, draw.interf_speed, tables.interf_speed,
    params={"omega": 1.0, "gamma": 2.5, "b": 4.0, "q_inset": 0.01, "Phi_main": 0.0,
            "q_max": 0.025},
    simulate=numbers.drift_points,
))  # fmt: skip
register(sequence_figure(
    "density_squares",
    "(pglsolver) The paper's Sec. II: coupling ψ to the layer's density (eq0a/eq0b) turns "
    "rolls into squares; the paper has no figure of it.",
    ("not a paper figure; Sec. II: at small ζρ0/β \"the primary bifurcation is subcritical "
     "and leads to the emergence of square patterns\" (Refs. at, atv)",),
))  # fmt: skip
