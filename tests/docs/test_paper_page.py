"""docs/paper.md: its tables are rebuilt from the numbers the paper workflow wrote
(docs/paper/<label>.json), and those numbers are recomputed here, independently where cheap.

The page is written by `snakemake --cores 2 --configfile config/paper.yaml` (rule paper_page);
nothing in its tables is typed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from pglsolver.paper.page import FIGURE_ORDER, load_claims, load_numbers, render_page
from tests.docs.test_quoted_numbers import ROOT

NUMBERS = load_numbers(ROOT / "docs/paper")
CLAIMS = load_claims(ROOT / "docs/paper")


def test_the_page_is_the_rendering_of_the_committed_numbers() -> None:
    """The page is the committed numbers and config/paper.yaml's notes, rendered again."""
    from pglsolver.paper.numbers import paper_settings, read_notes
    from pglsolver.study.config import load_config

    notes = read_notes(paper_settings(load_config(str(ROOT / "config/paper.yaml")))["notes"])
    assert (ROOT / "docs/paper.md").read_text() == render_page(NUMBERS, notes, claims=CLAIMS)


def test_every_figure_of_the_page_is_committed() -> None:
    """Each figure with numbers has its pictures in docs/paper/, and every figure is made."""
    assert set(NUMBERS) == set(FIGURE_ORDER)
    for pictures in FIGURE_ORDER.values():
        for p in pictures:
            assert (ROOT / "docs/paper" / p).stat().st_size < 400_000, p
    assert (ROOT / "docs/paper" / CLAIMS["picture"]).stat().st_size < 400_000  # the checks'


def test_interface_numbers_against_the_flat_states() -> None:
    """Fig. int_num: A(±∞) = ±√(s−1), s² = γ² − ω² (eq2a), B(±∞) = 0; the adjoint mode is
    normalised as the paper's (speed) needs."""
    n = NUMBERS["int_num"]
    p = n["params"]
    a = math.sqrt(math.sqrt(p["gamma"] ** 2 - p["omega"] ** 2) - 1)
    assert n["A_left"] == pytest.approx(-a, abs=1e-8)
    assert n["A_right"] == pytest.approx(a, abs=1e-8)
    assert NUMBERS["adj"]["normalisation"] == pytest.approx(1.0, abs=1e-10)


def test_interface_numbers_recomputed() -> None:
    """σ, α, Φ0 and the adjoint's integrals again from pglsolver.theory (a changed solver or
    a stale JSON fails here)."""
    from pglsolver.theory.interface import adjoint_mode, drift, interface_fd, surface_tension

    for c in NUMBERS["int_spec"]["curves"]:
        f = interface_fd(c["omega"], c["gamma"], c["b"])
        assert surface_tension(f) == pytest.approx(c["sigma"], rel=1e-8)
    n = NUMBERS["interf_speed"]
    p = n["params"]
    d = drift(interface_fd(p["omega"], p["gamma"], p["b"]))
    assert d.alpha == pytest.approx(n["alpha"], rel=1e-8)
    assert d.Phi0 == pytest.approx(n["Phi0"], abs=1e-8)
    assert n["dv_dq"] == pytest.approx(d.alpha * math.sin(-d.Phi0), rel=1e-8)
    n = NUMBERS["adj"]
    f = interface_fd(**n["params"])
    ap, _ = adjoint_mode(f)
    assert np.sum(ap) * f.h == pytest.approx(n["int_A_plus"], rel=1e-8)


def test_int_spec_signs_match_the_surface_tension() -> None:
    """λ(k) ≈ −σ k² at small k: an unstable band exactly where σ < 0 (line 7's meaning)."""
    for c in NUMBERS["int_spec"]["curves"]:
        assert (c["lam_max"] > 1e-9) == (c["sigma"] < 0)


def test_phase_lines_1_and_2_are_the_captions_formulas() -> None:
    """Fig. phase's caption: line 1, γ² = (ω + b)²/(1 + b²) (cond1, bω > 1 here); line 2,
    γ² − ω² = 1; and line 7 above line 3 at ω = 1, 2."""
    n = NUMBERS["phase_theory"]
    b = n["params"]["b"]
    for w, g in n["gamma"].items():
        om = float(w)
        assert g["1"] == pytest.approx(math.sqrt((om + b) ** 2 / (1 + b * b)), rel=1e-10)
        assert g["2"] == pytest.approx(math.sqrt(1 + om * om), rel=1e-10)
        assert g["7"] > g["3"] > g["2"] > g["1"]


def test_sup_osc_numbers_recomputed() -> None:
    """Fig. sup_osc: both stable states at γ = 1.8 again, A(0) and λ0 (docs/theory.md,
    erratum 12: the paper prints −0.0009 for the first, it is −0.00895)."""
    from pglsolver.paper.numbers import superoscillon_states

    n = NUMBERS["sup_osc"]
    again = superoscillon_states(**n["params"])
    assert len(again) == len(n["states"]) == 2
    for s, t in zip(again, n["states"], strict=True):
        assert s["A0"] == pytest.approx(t["A0"], abs=1e-8)
        assert s["lam"] == pytest.approx(t["lam"], abs=1e-8)
    assert n["states"][0]["lam"] == pytest.approx(-0.00895, abs=1e-4)
    assert n["states"][1]["lam"] == pytest.approx(-0.00061, abs=1e-5)


def test_sequences_reach_the_papers_times_and_phase_counts_add_up() -> None:
    cfg_times = {"interf_fig": [1000, 1600, 2300, 4640], "interf_fig1": [200, 1300, 1700, 1900]}
    for name, times in cfg_times.items():
        assert [s["t"] for s in NUMBERS[name]["snapshots"]] == pytest.approx(times)
    ph = NUMBERS["phase"]
    assert sum(sum(c.values()) for c in ph["counts"].values()) == ph["points"]


def test_interf_speed_points_lie_on_the_line() -> None:
    """Fig. interf_speed: the simulated velocities on q α sin(Φ − Φ0) (speed) within 1 % of
    q α, at every q (Φ = 0) and every Φ of the inset (q = 0.01)."""
    n = NUMBERS["interf_speed"]
    assert len(n["points"]) >= 8
    for pt in n["points"]:
        scale = pt["q"] * n["alpha"]
        assert pt["v_theory"] == pytest.approx(scale * math.sin(pt["Phi"] - n["Phi0"]), rel=1e-10)
        assert abs(pt["v"] - pt["v_theory"]) < 0.01 * scale


def test_phase_note_is_the_one_of_the_cube_it_was_drawn_from() -> None:
    """Fig. phase's note is chosen by the study its numbers came from: the paper_b4 one for
    the committed numbers, the coarse one for config/paper.yaml's own cube (the page a fresh
    clone without the paper_b4 cube makes), a line saying none was written for another; each
    note's grid and mesh are its config's."""
    import re

    from pglsolver.paper.numbers import read_notes
    from pglsolver.study.config import load_config

    notes = read_notes(ROOT / "docs/paper/notes.yaml")
    assert set(notes["phase"]) == {"paper_b4", "paper"}
    for study, config in (("paper_b4", "paper_b4.yaml"), ("paper", "paper.yaml")):
        numbers = {**NUMBERS, "phase": {**NUMBERS["phase"], "study": study}}
        page = render_page(numbers, notes)
        section = page[page.index("## Fig. phase\n"):page.index("## Fig. interf_fig1")]
        assert " ".join(notes["phase"][study].split()) in section
        other = "paper" if study == "paper_b4" else "paper_b4"
        assert " ".join(notes["phase"][other].split()) not in section
        cfg = load_config(str(ROOT / "config" / config))
        nw, ng = cfg["grid"]["omega"]["num"], cfg["grid"]["gamma"]["num"]
        assert f"{nw} × {ng} points" in notes["phase"][study]
        mesh = re.search(r"L = (\d+), N = (\d+)", notes["phase"][study]).groups()
        assert (float(mesh[0]), int(mesh[1])) == (cfg["mesh"]["L"], cfg["mesh"]["N"])
    page = render_page({**NUMBERS, "phase": {**NUMBERS["phase"], "study": "other"}}, notes)
    assert "No note was written for this picture drawn from the study other" in page


def test_a_study_note_must_be_text(tmp_path) -> None:
    """A study figure's note by study takes text only, named by its key path; a theory
    figure's note takes no mapping."""
    from pglsolver.errors import ParameterError
    from pglsolver.paper.numbers import read_notes

    bad = tmp_path / "notes.yaml"
    bad.write_text("phase: {paper: 3}\n")
    with pytest.raises(ParameterError, match=r"paper\.notes\.phase\.paper"):
        read_notes(bad)
    bad.write_text("int_num: {paper: text}\n")
    with pytest.raises(ParameterError, match=r"paper\.notes\.int_num"):
        read_notes(bad)


def test_mesh_check_compares_the_committed_sequences() -> None:
    """The page's mesh check (docs/paper/claims.json, `python scripts/paper_claims.py mesh`)
    covers every sequence of config/paper.yaml, at twice its N, and its coarse side is each
    sequence's committed numbers: a sequence run again without its check fails here."""
    from pglsolver.paper.numbers import paper_settings
    from pglsolver.study.config import load_config

    seqs = paper_settings(load_config(str(ROOT / "config/paper.yaml")))["sequences"]
    mesh = CLAIMS["mesh"]
    assert set(mesh) == set(seqs)
    for name, m in mesh.items():
        assert m["N"] == seqs[name]["run"]["N"]
        assert m["N_fine"] == 2 * m["N"]
        coarse = NUMBERS[name]["snapshots"]
        assert [(s["t"], s["label"]) for s in m["snapshots"]] == [
            (s["t"], s["label"]) for s in coarse]
        for a, b in zip(m["snapshots"], coarse, strict=True):
            assert a["wall_length"] == pytest.approx(b["wall_length"], rel=1e-12)


def test_density_check_without_coupling_is_fig_interf_fig() -> None:
    """K = 0 keeps ρ = ρ0: the run is Fig. interf_fig's eq1 run in other units (a different
    noise field: its box differs), so at each snapshot it has interf_fig's label and wall
    length within 5 %; every counted run keeps ρ > 0."""
    d = CLAIMS["density"]
    runs = {r["K"]: r for r in d["runs"]}
    free = runs[0.0]
    assert free["rho_min"] == pytest.approx(d["rho0"]) == pytest.approx(free["rho_max"])
    eq1 = NUMBERS["interf_fig"]["snapshots"]
    assert [s["t_eq1"] for s in free["snapshots"]] == pytest.approx([s["t"] for s in eq1])
    assert [s["label"] for s in free["snapshots"]] == [s["label"] for s in eq1]
    for a, b in zip(free["snapshots"], eq1, strict=True):
        assert a["wall_length"] == pytest.approx(b["wall_length"], rel=0.05)


def test_she_check_against_the_front_threshold() -> None:
    """The SHE check's spots: δ_th is the theory's; a stationary spot only below δ_th and a
    spot that grows into a labyrinth only above it; the stationary spot at δ = 0.6 has the
    area a run in a box half as wide gives (tests/paper/test_claims.py runs that box)."""
    from pglsolver.paper.claims import spot_area
    from pglsolver.study.sequence import run_sequence
    from pglsolver.theory.swift_hohenberg import delta_th

    d = CLAIMS["she"]
    assert d["delta_th"] == pytest.approx(delta_th(), rel=1e-8)
    fates = {(s["delta"], s["radius"]): s for s in d["spots"]}
    assert any(s["fate"] == "stationary" for s in fates.values())
    for s in fates.values():
        if s["fate"] == "stationary":
            assert s["delta"] < d["delta_th"]
        if s["fate"] == "grown":
            assert s["delta"] > d["delta_th"]
    ds = run_sequence({**d["run"], "delta": 0.6, "radius": 4.0, "L": 20.0, "N": 64,
                       "t_end": 600.0}, [600.0])  # fmt: skip
    area = spot_area(ds["psi_re_snap"].values[-1], (20.0, 20.0))
    assert area == pytest.approx(fates[0.6, 4.0]["area_end"], rel=0.01)
