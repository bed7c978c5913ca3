"""The table of each paper figure on docs/paper.md: rows of (what, the paper states, pglsolver
gives) from the figure's numbers, and the erratum where the paper is wrong.

Each function is the ``render`` step of a figure of :mod:`pglsolver.paper.registry`. Every
number in the right-hand column comes from the numbers (``<label>.json``), none is typed here;
docs/theory.md has the derivations of the errata, the tests named there pin them.
"""

from __future__ import annotations

from collections.abc import Mapping

from pglsolver.paper.figure import Row

__all__ = ["adj", "int_num", "int_spec", "interf_speed", "phase", "phase_theory", "sequence",
           "sup_osc"]  # fmt: skip


def _f(v: float | None, fmt: str = ".4g") -> str:
    return "—" if v is None else format(v, fmt)


def int_num(n: Mapping) -> tuple[list[Row], str]:
    rows = [
        ("far field", "not stated; \"for b ≠ 0 the asymptotic behavior of the interface "
         "exhibits decaying oscillations\"",
         f"A(±∞) = {_f(n['A_left'], '.6f')}, {_f(n['A_right'], '.6f')}; "
         f"√(s−1) = {_f(n['a_sat'], '.6f')}"),
        ("B", "\"dashed line to B\"; its size not stated",
         f"max |B| = {_f(n['B_max_abs'], '.4f')}, B(±∞) = "
         f"{_f(n['B_left'], '.1g')}, {_f(n['B_right'], '.1g')}"),
        ("centre", "not stated", f"A(0) = {_f(n['A_center'], '.1e')}"),
    ]
    return rows, ("the b = 0 profile is tanh(√((s−1)/2) x), not the printed "
                  "tanh(√(s−1) x/2) (docs/theory.md, erratum 6).")


#: What the paper's text says of the two curves of Fig. int_spec (quoted).
_SPEC_STATES = {
    "unstable": "\"λ(k) > 0 in the band of wavenumbers |k| < k_c\"",
    "stable": "\"for small ω the interface is stable with respect to transverse undulations, "
              "i.e. λ(k) ≤ 0\"",
}


def int_spec(n: Mapping) -> tuple[list[Row], str]:
    rows = []
    for c in n["curves"]:
        state = "unstable" if c["lam_max"] > 1e-9 else "stable"
        rows.append((f"ω = {c['omega']:g} ({'solid' if c['style'] == '-' else 'dashed'})",
                     _SPEC_STATES["unstable" if c["omega"] == 1.3 else "stable"],
                     f"{state}: max λ = {_f(c['lam_max'], '.4g')} at k = {_f(c['k_max'], '.4f')}"
                     f", band to k = {_f(c['k_band_top'], '.4f')}; σ = {_f(c['sigma'], '.4f')}"))
    return rows, ("eq16 prints + b k² (B̃, −Ã); the spectrum needs − b k² (docs/theory.md, "
                  "erratum 7); both curves are drawn from the corrected operator.")


def adj(n: Mapping) -> tuple[list[Row], str]:
    rows = [
        ("A⁺, B⁺", "\"the adjoint functions A⁺, B⁺ are localized\"",
         f"max |A⁺| = {_f(n['A_plus_max'], '.4f')}, max |B⁺| = {_f(n['B_plus_max'], '.4f')} "
         f"(ratio {_f(n['ratio_B_to_A'], '.4f')})"),
        ("normalisation", "not stated; (speed) divides by \"∫(A⁺∂ₓA₀ + B⁺∂ₓB₀)dx\"",
         f"∫(A⁺A₀′ + B⁺B₀′) dx = {_f(n['normalisation'], '.6f')}"),
        ("integrals", "\"cos Φ ∫A⁺dx + sin Φ ∫B⁺dx\" in (speed); their values not stated",
         f"∫A⁺ = {_f(n['int_A_plus'], '.4f')}, ∫B⁺ = {_f(n['int_B_plus'], '.4f')}"),
    ]
    return rows, ""


def interf_speed(n: Mapping) -> tuple[list[Row], str]:
    p = n["params"]
    rows = [
        ("v(q) at Φ = 0", "\"v = q α sin(Φ − Φ₀)\" (speed); α, Φ₀ not stated",
         f"dv/dq = {_f(n['dv_dq'], '.5f')} (α = {_f(n['alpha'], '.5f')}, "
         f"Φ0 = {_f(n['Phi0'], '.5f')})"),
        (f"inset, q = {p['q_inset']:g}", "\"v = q α sin(Φ − Φ₀)\" (speed)",
         f"amplitude q α = {_f(n['v_amplitude_inset'], '.5f')}"),
    ]
    for pt in n.get("points", []):
        rel = abs(pt["v"] - pt["v_theory"]) / max(abs(pt["v_theory"]), 1e-12)
        rows.append((f"(•) q = {pt['q']:g}, Φ = {pt['Phi']:.4f}",
                     "\"(•) - numerical results, (—) - analytical expression\"",
                     f"v = {_f(pt['v'], '.5f')} (theory {_f(pt['v_theory'], '.5f')}; "
                     f"differs by {_f(rel * 100, '.2f')} %)"))
    return rows, ("at b = 0 the paper prints v = ∓(3/2) q/(s−1); it is ∓3q/(√2 (s−1)) "
                  "(docs/theory.md, erratum 8).")


def phase_theory(n: Mapping) -> tuple[list[Row], str]:
    rows = []
    for w, g in n["gamma"].items():
        rows.append((f"ω = {w}", "not stated (the lines' formulas only: the caption)",
                     ", ".join(f"{k}: {_f(v, '.4f')}" for k, v in sorted(g.items()))))
    return rows, ("line 1 is the paper's formula only for bω > 1; below, the k = 0 mode goes "
                  "first (s = 1; docs/theory.md, erratum 2); lines 4-6 use the improved "
                  "estimate (erratum 5).")


def sup_osc(n: Mapping) -> tuple[list[Row], str]:
    st = n["states"]
    rows = [("stable states at γ = 1.8", "not stated (one is shown, (a))", f"{len(st)}")]
    for i, s in enumerate(st):
        rows.append((f"state {i + 1}", "which state (a) shows: not stated; \"maximum eigenvalue "
                     "λ = −0.0009\" (b)",
                     f"A(0) = {_f(s['A0'], '.3f')}, A(∞) = {_f(s['A_inf'], '.3f')}, "
                     f"λ0 = {_f(s['lam'], '.5f')}; m = 0..3: "
                     + ", ".join(_f(v, ".4f") for v in s["lam_m"])))  # fmt: skip
    lams = " and ".join(f"{s['lam']:.5f} (A(0) = {s['A0']:.3f})" for s in st)
    return rows, (f"the paper's λ = −0.0009 is the leading eigenvalue of neither stable state "
                  f"at γ = 1.8: {lams}, converged in grid and domain (docs/theory.md, erratum "
                  "12); the paper's figure is not in its source, so which state (a) shows is "
                  "not known.")


def phase(n: Mapping) -> tuple[list[Row], str]:
    rows = [("source", "\"Phase diagram for Eq. (eq1) at b = 4\"; its ω, γ ranges not stated",
             f"{n['source']} (study {n['study']}): {n['points']} points, ω {n['omega'][0]:g}"
             f"-{n['omega'][1]:g} ({n['omega'][2]}), γ {n['gamma'][0]:g}-{n['gamma'][1]:g} "
             f"({n['gamma'][2]}); starts {', '.join(n.get('inits') or n['counts'])}"
             + "".join(f", {k} = {v:g}" if isinstance(v, (int, float)) else f", {k} {v}"
                       for k, v in (n.get("settings") or {}).items()))]  # fmt: skip
    for init, c in n["counts"].items():
        rows.append((f"classes, start {init}", "\"no patterns\", \"stripes\", \"hexagons\", "
                     "\"non-trivial flat states\", \"Interfaces\" (how started: not stated)",
                     ", ".join(f"{k} {v}" for k, v in sorted(c.items()))))
    return rows, ("no hexagons from noise: the band between lines 5 and 6, where the caption "
                  "puts them, is a few steps of the paper_b4 grid wide and stripes are stable "
                  "there too (docs/paper_b4.md).")


def sequence(n: Mapping, panels: tuple[str, ...] = (), start: str = "not stated",
             note: str = "") -> tuple[list[Row], str]:  # fmt: skip
    """A sequence: what the paper shows at each snapshot (``panels``, the last repeated) against
    the label, wall length and minority fraction at that time; ``start``: how the paper starts
    it; ``note``: where the run differs from the paper."""
    rows = [("start", start, n["start"])]
    for j, s in enumerate(n["snapshots"]):
        paper = panels[j] if j < len(panels) else (panels[-1] if panels else "")
        rows.append((f"t = {s['t']:g}", paper,
                     f"{s['label']}; wall length {_f(s['wall_length'], '.0f')}, minority "
                     f"fraction {_f(s['frac_minor'], '.3f')}"))
    g = n.get("interface_growth")
    if g:
        rows.append(("interface instability", "not stated",
                     f"λ_max = {_f(g['lam_max'], '.5f')} at k = {_f(g['k_max'], '.3f')}: "
                     f"{_f(g['efold_time'], '.0f')} time units per e-fold (so the start's "
                     "noise amplitude sets when the panels' stages come)"))
    rows.append(("run", "", f"labels seen: {', '.join(n['labels_seen'])}; wall time "
                 f"{_f(n['wall_time'], '.0f')} s"))
    return rows, note
