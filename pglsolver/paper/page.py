"""docs/paper.md, rendered from the numbers the paper workflow wrote (``<label>.json``).

For each figure: the paper's caption, the picture, a table of what the paper states against
what pglsolver gives (every number in the right-hand column comes from the JSON files, none is
typed here), and the erratum where the paper is wrong (docs/theory.md has the derivations, the
tests named there pin them). :func:`render_page` is pure: the docs test renders the page again
from the committed numbers and compares.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

__all__ = ["CAPTIONS", "FIGURE_ORDER", "load_numbers", "render_page", "write_page"]

#: The figures in the paper's order, each with the pictures it has.
FIGURE_ORDER: dict[str, tuple[str, ...]] = {
    "int_num": ("int_num.png",),
    "int_spec": ("int_spec.png",),
    "adj": ("adj.png",),
    "interf_fig": ("interf_fig.png", "interf_fig_series.png"),
    "supos_a": ("supos_a.png", "supos_a_series.png"),
    "supos_b": ("supos_b.png", "supos_b_series.png"),
    "supos_c": ("supos_c.png", "supos_c_series.png"),
    "sup_osc": ("sup_osc_a.png", "sup_osc_b.png"),
    "phase_theory": ("phase_theory.png",),
    "phase": ("phase.png",),
    "interf_fig1": ("interf_fig1.png", "interf_fig1_series.png"),
    "interf_speed": ("interf_speed.png",),
    "density_squares": ("density_squares.png", "density_squares_series.png"),
}

#: The paper's captions (quoted; Fig. phase_theory and density_squares are pglsolver's).
CAPTIONS = {
    "int_num": "Interface solution to Eqs. (int_s) obtained numerically for ω = 1, b = 4, "
    "γ = 2. Solid line corresponds to A and dashed line to B, respectively.",
    "int_spec": "Spectrum of eigenvalues λ(k) for ω = 1.3, b = 4 and γ = 2 (solid line) and "
    "ω = 1, b = 4 and γ = 2 (dashed line) obtained from numerical solution of Eqs. (eq16).",
    "adj": "Adjoint eigenfunction obtained numerically for ω = 1.3, b = 4, γ = 2. Solid line "
    "corresponds to A⁺ and dashed line to B⁺, respectively.",
    "interf_fig": "(a-d) Interface instability and labyrinth formation, Eq. (eq1), ω = 2, "
    "b = 4, γ = 2.9, domain size 100 × 100 units, the snapshot are taken at times t = 1000, "
    "1600, 2300, 4640.",
    "supos_a": "Computer simulations of modified Eq. (eq1). Surface plots show Re Ψ for "
    "different stationary solutions: (a) the saturated interface, ω = 1.2, γ = 1.85, b = 4, "
    "ε = 0.002, r0 = 40, L = 160.",
    "supos_b": "(b) saturated interface with bound super-oscillons, ω = 1.2, γ = 1.75, b = 4, "
    "ε = 0.002, r0 = 40, L = 160.",
    "supos_c": "(c) single super-oscillon at ω = 1.2, γ = 2.2, b = 4, ε = 0.002, r0 = 40, "
    "L = 100.",
    "sup_osc": "(a) Axi-symmetric localized solution (super-oscillon) obtained for b = 4, "
    "ω = 1 and γ = 1.8 for Eq. (eq1) at b = 4, A-solid line, B-dashed line. (b) Localized "
    "eigenfunction corresponding to the maximum eigenvalue λ = −0.0009.",
    "phase_theory": "(pglsolver) Lines 1-7 of the paper's Fig. phase alone, without a study: "
    "line 1, γ² = (ω + b)²/(1 + b²); line 2, s² ≡ γ² − ω² = 1; line 3, s = s_c; line 4, "
    "s = s_c − ε_R; line 5, s = s_c − ε_B; line 6, s = s_c − ε_A; line 7, surface tension "
    "σ = 0.",
    "phase": "Phase diagram for Eq. (eq1) at b = 4. [...] Below line 1 there are no patterns, "
    "between lines 1 and 4 stripes are stable, between lines 5 and 6 hexagons are stable, "
    "above line 2, non-trivial flat states exist, and above line 3 they are stable. "
    "Interfaces are unstable below line 7. Hexagons and stripes coexist between lines 4 and 5.",
    "interf_fig1": "(a-d) labyrinth formation from a circular spot, SHE, δ = 1.4, domain size "
    "100 × 100 units, t = 200, 1300, 1700, 1900.",
    "interf_speed": "Interface velocity v for ω = 1, b = 4, γ = 2.5 vs q at Φ = 0. Inset: v vs "
    "Φ at q = 0.01. (•) - numerical results, (—) - analytical expression (speed).",
    "density_squares": "(pglsolver) The paper's Sec. II: coupling ψ to the layer's density "
    "(eq0a/eq0b) turns rolls into squares; the paper has no figure of it.",
}


def load_numbers(folder: str | os.PathLike) -> dict[str, dict[str, Any]]:
    """Every ``<label>.json`` of ``folder`` (a label of :data:`FIGURE_ORDER`) by label."""
    out = {}
    for name in FIGURE_ORDER:
        p = Path(folder) / f"{name}.json"
        if p.exists():
            out[name] = json.loads(p.read_text())
    return out


def _f(v: float | None, fmt: str = ".4g") -> str:
    return "—" if v is None else format(v, fmt)


def _table(rows: list[tuple[str, str, str]]) -> list[str]:
    out = ["| | the paper states | pglsolver gives |", "|---|---|---|"]
    out += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
    return out


def _int_num(n: Mapping) -> tuple[list, str]:
    rows = [
        ("far field", "A → ±√(s−1) (the two flat states, eq2a)",
         f"A(±∞) = {_f(n['A_left'], '.6f')}, {_f(n['A_right'], '.6f')}; "
         f"√(s−1) = {_f(n['a_sat'], '.6f')}"),
        ("B", "dashed, small", f"max |B| = {_f(n['B_max_abs'], '.4f')}, B(±∞) = "
         f"{_f(n['B_left'], '.1g')}, {_f(n['B_right'], '.1g')}"),
        ("centre", "A odd in x", f"A(0) = {_f(n['A_center'], '.1e')}"),
    ]
    return rows, ("the b = 0 profile is tanh(√((s−1)/2) x), not the printed "
                  "tanh(√(s−1) x/2) (docs/theory.md, erratum 6).")


def _int_spec(n: Mapping) -> tuple[list, str]:
    rows = []
    for c in n["curves"]:
        state = "unstable" if c["lam_max"] > 1e-9 else "stable"
        rows.append((f"ω = {c['omega']:g} ({'solid' if c['style'] == '-' else 'dashed'})",
                     "unstable band at small k" if c["omega"] == 1.3 else "stable (λ ≤ 0)",
                     f"{state}: max λ = {_f(c['lam_max'], '.3e')} at k = {_f(c['k_max'], '.2f')}"
                     f", band to k = {_f(c['k_band_top'], '.2f')}; σ = {_f(c['sigma'], '.4f')}"))
    return rows, ("eq16 prints + b k² (B̃, −Ã); the spectrum needs − b k² (docs/theory.md, "
                  "erratum 7); both curves are drawn from the corrected operator.")


def _adj(n: Mapping) -> tuple[list, str]:
    rows = [
        ("A⁺, B⁺", "localised at the interface",
         f"max |A⁺| = {_f(n['A_plus_max'], '.4f')}, max |B⁺| = {_f(n['B_plus_max'], '.4f')} "
         f"(ratio {_f(n['ratio_B_to_A'], '.4f')})"),
        ("normalisation", "∫(A⁺A0′ + B⁺B0′) dx = 1 (speed)", _f(n["normalisation"], ".6f")),
        ("integrals", "enter α of (speed)",
         f"∫A⁺ = {_f(n['int_A_plus'], '.4f')}, ∫B⁺ = {_f(n['int_B_plus'], '.4f')}"),
    ]
    return rows, ""


def _interf_speed(n: Mapping) -> tuple[list, str]:
    p = n["params"]
    rows = [
        ("v(q) at Φ = 0", "linear in q",
         f"dv/dq = {_f(n['dv_dq'], '.5f')} (α = {_f(n['alpha'], '.5f')}, "
         f"Φ0 = {_f(n['Phi0'], '.5f')})"),
        (f"inset, q = {p['q_inset']:g}", "v ∝ sin(Φ − Φ0)",
         f"amplitude q α = {_f(n['v_amplitude_inset'], '.5f')}"),
    ]
    for pt in n.get("points", []):
        rel = abs(pt["v"] - pt["v_theory"]) / max(abs(pt["v_theory"]), 1e-12)
        rows.append((f"(•) q = {pt['q']:g}, Φ = {pt['Phi']:.4f}", "on the line",
                     f"v = {_f(pt['v'], '.5f')} (theory {_f(pt['v_theory'], '.5f')}; "
                     f"differs by {_f(rel * 100, '.2f')} %)"))
    return rows, ("at b = 0 the paper prints v = ∓(3/2) q/(s−1); it is ∓3q/(√2 (s−1)) "
                  "(docs/theory.md, erratum 8).")


def _phase_theory(n: Mapping) -> tuple[list, str]:
    rows = []
    for w, g in n["gamma"].items():
        rows.append((f"ω = {w}", "lines 1 < 2 and 3-6 between 2 and 7",
                     ", ".join(f"{k}: {_f(v, '.4f')}" for k, v in sorted(g.items()))))
    return rows, ("line 1 is the paper's formula only for bω > 1; below, the k = 0 mode goes "
                  "first (s = 1; docs/theory.md, erratum 2); lines 4-6 use the improved "
                  "estimate (erratum 5).")


def _sup_osc(n: Mapping) -> tuple[list, str]:
    st = n["states"]
    rows = [("stable states at γ = 1.8", "one (a)", f"{len(st)}")]
    for i, s in enumerate(st):
        rows.append((f"state {i + 1}", "λ = −0.0009 (b)" if i == 0 else "not in the paper",
                     f"A(0) = {_f(s['A0'], '.3f')}, A(∞) = {_f(s['A_inf'], '.3f')}, "
                     f"λ0 = {_f(s['lam'], '.5f')}; m = 0..3: "
                     + ", ".join(_f(v, ".4f") for v in s["lam_m"])))
    return rows, ("the largest eigenvalue of the state of (a) is −0.00895, not −0.0009 "
                  "(converged in grid and domain; docs/theory.md, erratum 12): −0.0009 is "
                  "reached on that branch only at γ = 1.78861, just above its fold.")


def _phase(n: Mapping) -> tuple[list, str]:
    rows = [("source", "b = 4, ω 0-3, γ 0.8-4",
             f"{n['source']} (study {n['study']}): {n['points']} points, ω {n['omega'][0]:g}"
             f"-{n['omega'][1]:g} ({n['omega'][2]}), γ {n['gamma'][0]:g}-{n['gamma'][1]:g} "
             f"({n['gamma'][2]})")]
    for init, c in n["counts"].items():
        rows.append((f"classes, start {init}", "none, stripes, hexagons, flat, interfaces",
                     ", ".join(f"{k} {v}" for k, v in sorted(c.items()))))
    return rows, ("no hexagons from noise: the band between lines 5 and 6 is a few grid steps "
                  "wide and stripes are stable there too (docs/paper_b4.md).")


#: What the paper shows at each snapshot of a sequence (its panels).
PANELS = {
    "interf_fig": ("undulating interface", "fingers", "labyrinth forming", "labyrinth"),
    "supos_a": ("decorated interface", "saturated interface"),
    "supos_b": ("interface with bound super-oscillons",),
    "supos_c": ("single super-oscillon",),
    "interf_fig1": ("spot", "fingers from the spot", "labyrinth forming", "labyrinth"),
    "density_squares": ("squares",),
}


def _sequence(n: Mapping) -> tuple[list, str]:
    panels = PANELS.get(n["figure"], ())
    rows = [("start", "not stated" if n["figure"] != "interf_fig1" else "a circular spot",
             n["start"])]
    for j, s in enumerate(n["snapshots"]):
        paper = panels[j] if j < len(panels) else (panels[-1] if panels else "")
        rows.append((f"t = {s['t']:g}", paper,
                     f"{s['label']}; wall length {_f(s['wall_length'], '.0f')}, minority "
                     f"fraction {_f(s['frac_minor'], '.3f')}"))
    g = n.get("interface_growth")
    if g:
        rows.append(("interface instability", "(not stated)",
                     f"λ_max = {_f(g['lam_max'], '.5f')} at k = {_f(g['k_max'], '.3f')}: "
                     f"{_f(g['efold_time'], '.0f')} time units per e-fold (so the start's "
                     "noise amplitude sets when the panels' stages come)"))
    rows.append(("run", "", f"labels seen: {', '.join(n['labels_seen'])}; wall time "
                 f"{_f(n['wall_time'], '.0f')} s"))
    note = ""
    if n["figure"] in ("supos_a", "supos_b", "supos_c"):
        note = ("eq. w's 1/S makes the coupling ≈ 1e-5 at L = 160 and the interface turns "
                "into a labyrinth; these runs omit 1/S (`w_norm: none`).")
    return rows, note


RENDER: dict[str, Callable[[Mapping], tuple[list, str]]] = {
    "int_num": _int_num,
    "int_spec": _int_spec,
    "adj": _adj,
    "interf_speed": _interf_speed,
    "phase_theory": _phase_theory,
    "sup_osc": _sup_osc,
    "phase": _phase,
}

HEADER = """# The paper, regenerated

<!-- written by `snakemake --cores 2 --configfile config/paper.yaml`
     (pglsolver.paper.page); do not edit: the docs test renders it again from
     docs/paper/*.json -->

Every numerical figure of Blair, Aranson et al. from one command,
`snakemake --cores 2 --configfile config/paper.yaml`, into [docs/paper/](paper/) (figures and
the numbers below, `<label>.json`). Each section: the paper's caption, the picture, what the
paper states against what pglsolver gives, and the erratum where the paper is wrong.
"""


def render_page(numbers: Mapping[str, Mapping[str, Any]], notes: Mapping[str, str] | None = None,
                missing: str = "not made in this run") -> str:  # fmt: skip
    """The page for ``numbers`` (label -> that figure's JSON); ``notes`` (label -> text, the
    config's ``paper.notes``: what the picture shows, written after looking at it) follow the
    tables."""
    notes = notes or {}
    lines = [HEADER]
    for name, pictures in FIGURE_ORDER.items():
        lines += [f"## Fig. {name}", "", f"> {CAPTIONS[name]}", ""]
        n = numbers.get(name)
        if n is None:
            lines += [f"*{missing}.*", ""]
            continue
        lines += [f"![Fig. {name}](paper/{p})" for p in pictures] + [""]
        rows, erratum = (RENDER.get(name) or _sequence)(n)
        lines += [*_table(rows), ""]
        if erratum:
            lines += [f"**Erratum / difference:** {erratum}", ""]
        if notes.get(name):
            lines += [" ".join(str(notes[name]).split()), ""]
    return "\n".join(lines).rstrip() + "\n"


def write_page(folder: str | os.PathLike, out: str | os.PathLike,
               notes: Mapping[str, str] | None = None) -> Path:  # fmt: skip
    """Render the page from the numbers in ``folder`` and write it to ``out`` atomically."""
    from pglsolver.io import write_text_atomic

    return write_text_atomic(render_page(load_numbers(folder), notes), out)
