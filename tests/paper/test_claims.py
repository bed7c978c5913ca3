"""pglsolver.paper.claims: the checks of the paper's claims that no figure draws, against
independent runs (a smaller box, the theory's threshold) and their rendering."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pglsolver.paper.claims import (
    QUOTES,
    SHE_STEADY,
    claim_rows,
    spot_area,
    spot_fate,
)
from pglsolver.study.sequence import run_sequence


def test_spot_area_of_a_disc_is_its_area():
    """∫(1 − A)/2 of A = −1 in a disc of radius 5 and +1 outside: π 25 to the pixels' error."""
    n, L = 256, 20.0
    x = (np.arange(n) + 0.5) * L / n - L / 2
    X, Y = np.meshgrid(x, x)
    A = np.where(np.hypot(X, Y) < 5.0, -1.0, 1.0)
    assert spot_area(A, (L, L)) == pytest.approx(math.pi * 25, rel=5e-3)


@pytest.mark.parametrize(("half", "end", "fate"), [
    (10.0, 10.0 * (1 - SHE_STEADY / 2), "stationary"), (10.0, 9.0, "shrinking"),
    (10.0, 11.0, "growing"), (3.0, 0.1, "gone"), (10.0, 31.0, "grown"), (40.0, 30.0, "grown"),
])  # fmt: skip
def test_spot_fate(half, end, fate):
    assert spot_fate(15.0, half, end) == fate


def _spot(delta: float, radius: float, L: float = 20.0, N: int = 64, t: float = 600.0):
    """(start, half-time, end) areas of the spot of sh1 at δ from a disc of ``radius``."""
    ds = run_sequence({"model": "sh", "delta": delta, "L": L, "N": N, "dt": 0.1,
                       "stepper": "split", "init": "spot", "radius": radius, "seed": 1,
                       "noise": 0.01, "t_end": t}, [t / 2, t])  # fmt: skip
    return [math.pi * radius**2, *(spot_area(a, (L, L)) for a in ds["psi_re_snap"].values)]


def test_she_has_a_stationary_localised_spot_below_the_front_threshold():
    """sh1 at δ = 0.6 (below δ_th ≈ 1.01, where straight fronts are stable): a disc of A = −1
    of radius 4 shrinks to a spot that then keeps its area (a localised state), in a box of
    20 (not the check's 40); at δ = 0.3 the same disc shrinks away; at δ = 1.2 (above δ_th)
    it grows into a labyrinth."""
    from pglsolver.theory.swift_hohenberg import delta_th

    assert 0.6 < delta_th() < 1.2
    start, half, end = _spot(0.6, 4.0)
    assert spot_fate(start, half, end) == "stationary"
    assert 5.0 < end < start  # smaller than the disc, not gone
    assert spot_fate(*_spot(0.3, 4.0)) == "gone"
    assert spot_fate(*_spot(1.2, 4.0, t=200.0)) == "grown"


def test_claim_rows_say_what_is_not_checked_and_render_what_is():
    """Without checks every claim is 'not checked' with the command that checks it; a check's
    numbers appear in its row (a label changed in the numbers changes the row)."""
    rows = claim_rows({})
    assert [q for q, _ in rows[:3]] == list(QUOTES.values())
    for (_, here), part in zip(rows, QUOTES, strict=False):
        assert f"python scripts/paper_claims.py {part}" in here
        assert "not checked" in here
    assert "out of scope" in rows[-1][1]
    snap = {"t": 1000.0, "label": "labyrinth", "label_fine": "labyrinth", "wall_length": 100.0,
            "wall_length_fine": 103.0, "frac_minor": 0.5, "frac_minor_fine": 0.5}  # fmt: skip
    mesh = {"mesh": {"interf_fig": {"N": 128, "N_fine": 256, "snapshots": [snap],
                                    "wall_time_fine": 1.0}}}  # fmt: skip
    row = dict(claim_rows(mesh))[QUOTES["mesh"]]
    assert "same at 1 of 1 snapshots" in row
    assert "3.0 %" in row
    mesh["mesh"]["interf_fig"]["snapshots"][0]["label_fine"] = "interface"
    row = dict(claim_rows(mesh))[QUOTES["mesh"]]
    assert "same at 0 of 1" in row
    assert "labyrinth at 128², interface at 256²" in row
