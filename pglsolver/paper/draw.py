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


def claims(numbers: Mapping, work: Path, out: Path, *, dpi: int, meta: Meta) -> None:
    """The checks of the claims no figure draws (:mod:`pglsolver.paper.claims`), from their
    run files in ``work``: the density check's Re ψ' (eq1's units) at each resolved K at the
    first snapshot and the uncoupled run at the last; sh1's A at the end at each δ from the
    smallest disc (a stationary spot's centre, 16 × 16, or the whole box)."""
    import math

    import xarray as xr

    from pglsolver.figures.sequence import field_rows
    from pglsolver.paper.claims import density_file, resolved, she_file

    d = numbers["density"]
    c = d["loss_factor"]
    dens = []
    for r in [r for r in d["runs"] if resolved(r)]:
        with xr.open_dataset(density_file(work, r["K"])) as ds:
            L = float(ds.attrs["Lx"]) * math.sqrt(c)
            ext = (0.0, L, 0.0, L)
            picks = [0, -1] if r["K"] == 0 else [0]
            for i in picks:
                f = ds["psi_re_snap"].values[i] / math.sqrt(c)
                dens.append((f, ext, f"K = {r['K']:g}, t' = {float(ds['t_snap'][i]) * c:g}"))
    she = []
    spots = numbers["she"]["spots"]
    r0 = min(s["radius"] for s in spots)
    for s in [s for s in spots if s["radius"] == r0 and s["fate"] != "gone"]:
        with xr.open_dataset(she_file(work, s["delta"], r0)) as ds:
            A = ds["psi_re_snap"].values[-1]
            L, n = float(ds.attrs["Lx"]), A.shape[0]
        if s["fate"] == "stationary":
            m = round(8.0 / L * n)
            A, ext = A[n // 2 - m:n // 2 + m, n // 2 - m:n // 2 + m], (-8.0, 8.0, -8.0, 8.0)
        else:
            ext = (0.0, L, 0.0, L)
        she.append((A, ext, f"δ = {s['delta']:g}: {s['fate']}"))
    field_rows([("Re ψ' (eq1's units)", dens), ("A (sh1)", she)], out, dpi=dpi, meta=meta,
               title="top: Fig. interf_fig's run with the density coupling K; bottom: sh1 "
                     f"from a disc of radius {r0:g} at t = {numbers['she']['run']['t_end']:g} "
                     "(a stationary spot: the box's centre, 16 × 16)")
