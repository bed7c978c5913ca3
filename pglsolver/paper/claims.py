"""What the paper claims that no figure of docs/paper.md draws, computed: the density coupling
from an interface (eq0a, eq0b), the Swift-Hohenberg equation's localised states (sh1) and every
sequence on the paper's 256² mesh.

Each check runs the paper's sequences (config/paper.yaml's ``paper.sequences``) or its own runs
and returns plain numbers; ``python scripts/paper_claims.py`` writes them to
``<paper.out>/claims.json`` (:attr:`pglsolver.paper.layout.PaperLayout.claims`), and the page's
last section is rendered from that file (:func:`claim_rows`), as every other table of the page
is from its JSON.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "DENSITY_DT",
    "DENSITY_K",
    "EXPERIMENTS",
    "QUOTES",
    "SHE_GONE_AREA",
    "SHE_GROWN",
    "SHE_RUN",
    "SHE_STARTS",
    "SHE_STEADY",
    "claim_rows",
    "density_file",
    "density_interface",
    "density_rescaled",
    "mesh_check",
    "resolved",
    "she_file",
    "she_spots",
    "spot_area",
    "spot_fate",
]

#: Couplings K = ζρ0/β of the density check: 0 (ρ uniform: eq1 itself) and three on the
#: rolls' side. From a saturated interface, ρ gathers on the walls (at rest
#: ρ ∝ exp(−ζ|ψ|²/β), ζ/β = K/ρ0); at K = 0.75 its peaks there are already too narrow for the
#: 128² mesh and ρ goes negative (a run the check shows and does not count; at K = 1 by t = 10).
DENSITY_K = (0.0, 0.25, 0.5, 0.75)
#: The density check's time step (eq0a's units): eq0b's flux is stepped explicitly, and at
#: the rescaled sequence's dt = 0.05 the split step blows up at K = 0.75 (t ≈ 40).
DENSITY_DT = 0.01


def density_rescaled(
    run: Mapping[str, Any], times: Sequence[float], K: float, rho0: float = 1.0, beta: float = 1.0
) -> tuple[dict[str, Any], list[float]]:
    r"""An eq1 run (``run``, snapshots at ``times``) as the density model's (eq0a, eq0b) whose
    uniform-ρ limit it is, with coupling K = ζρ0/β.

    At ρ ≡ ρ0, eq0a is eq1 with the loss 1 + ρ0 = c; t = t'/c, x = x'/√c, ψ = √c ψ' turn it
    into eq1 at ω' = ω/c, γ' = γ/c (b unchanged). So the density run has ω = cω', γ = cγ',
    L = L'/√c, dt = dt'/c, noise ×√c and snapshot times t'/c: with ζ = 0 it is the eq1 run
    in other units (tests/numerics/test_density_rescaling.py: the two differ by the schemes'
    error alone), with ζ > 0 it adds the thickness's transport to the same physics.
    """
    c = 1.0 + rho0
    out = {k: v for k, v in run.items() if k not in ("model", "eps", "r0", "w_norm")}
    out.update(model="density", omega=c * run["omega"], gamma=c * run["gamma"],
               zeta=K * beta / rho0, beta=beta, rho0=rho0, dt=run["dt"] / c)  # fmt: skip
    for key in ("L", "Lx", "Ly"):
        if key in run:
            out[key] = run[key] / math.sqrt(c)
    if "noise" in run:
        out["noise"] = run["noise"] * math.sqrt(c)
    if "t_end" in run:
        out["t_end"] = run["t_end"] / c
    return out, [t / c for t in times]


def density_interface(seq: Mapping[str, Any], K_values: Sequence[float] = DENSITY_K,
                      rho0: float = 1.0, dt: float = DENSITY_DT,
                      work: str | os.PathLike | None = None) -> dict[str, Any]:  # fmt: skip
    """The sequence ``seq`` (Fig. interf_fig's: two straight interfaces below line 7) run with
    the density coupling (eq0a, eq0b) at each K of ``K_values`` (:func:`density_rescaled`,
    time step ``dt``): per K, at each of the sequence's snapshot times t' (eq1's clock), the
    classifier's label, wall length and minority fraction of ψ' = ψ/√c on the box
    L' = √c L with eq1's ω', γ', b (the units of the eq1 run), and ρ's least and largest value
    at the end (ρ < 0 would be a mesh too coarse for ρ's peaks). With ``work``, each run's file
    is kept there (:func:`density_file`)."""
    from pglsolver.analysis.classify import classify
    from pglsolver.study.sequence import run_sequence

    c = 1.0 + rho0
    p = seq["run"]
    eq1 = {"omega": float(p["omega"]), "gamma": float(p["gamma"]), "b": float(p["b"])}
    runs = []
    for K in K_values:
        run, times = density_rescaled(p, seq["times"], K, rho0)
        out = density_file(work, K) if work is not None else None
        ds = run_sequence({**run, "dt": dt}, times, out)
        box = (float(ds.attrs["Lx"]) * math.sqrt(c), float(ds.attrs["Ly"]) * math.sqrt(c))
        rows = []
        for i, t in enumerate(ds["t_snap"].values):
            psi = (ds["psi_re_snap"].values[i] + 1j * ds["psi_im_snap"].values[i]) / math.sqrt(c)
            lab = classify(psi, box, **eq1)
            rows.append({"t_eq1": float(t) * c, "label": lab.pattern,
                         "wall_length": float(lab.features["interface_length"] * box[0] * box[1]),
                         "frac_minor": float(lab.features["frac_minor"])})  # fmt: skip
        rho = ds["rho"].values
        runs.append({"K": float(K), "zeta": float(run["zeta"]), "snapshots": rows,
                     "rho_min": float(rho.min()), "rho_max": float(rho.max()),
                     "wall_time": float(ds.attrs["wall_time"])})  # fmt: skip
    base = {k: v for k, v in density_rescaled(p, seq["times"], 0.0, rho0)[0].items()
            if k != "zeta"}  # fmt: skip
    return {"rho0": rho0, "beta": 1.0, "loss_factor": c, "eq1": eq1, "runs": runs,
            "density_run": {**base, "dt": dt}}


#: The Swift-Hohenberg check's starts: δ of sh1 (below, near and above the interface
#: threshold δ_th) and the spots' radii (the other phase, A = −1, in A = +1).
SHE_STARTS: dict[str, tuple[float, ...]] = {
    "delta": (0.3, 0.5, 0.6, 0.75, 0.9, 1.0, 1.2),
    "radius": (4.0, 8.0),
}
#: The box, mesh and time step of the SHE runs, their end, and the seeded noise on the spot.
SHE_RUN: dict[str, Any] = {"model": "sh", "L": 40.0, "N": 128, "dt": 0.1, "stepper": "split",
                           "init": "spot", "seed": 1, "noise": 0.01, "t_end": 4000.0}
#: A spot is gone below this area; has grown (into a labyrinth) once its area exceeds this
#: many times the disc's it started from; is stationary when its area over the run's second
#: half changes by less than this fraction.
SHE_GONE_AREA = 0.5
SHE_GROWN = 2.0
SHE_STEADY = 1e-3


def spot_area(A: np.ndarray, box: tuple[float, float]) -> float:
    """The area of the phase A = −A∞ in the phase A∞: ∫ (A∞ − A)/(2A∞), A∞ the median of
    A > 0 (sh1's uniform state A = 1 is A∞ = 1 + O(dt²) under the split step: 1.0008 at
    dt = 0.1, which would add 4e-4 of the box to the area)."""
    plus = A[A > 0]
    far = float(np.median(plus)) if plus.size else 1.0
    return float(np.mean((far - A) / (2.0 * far)) * box[0] * box[1])


def spot_fate(area_start: float, area_half: float, area_end: float) -> str:
    """``gone``, ``grown``, ``stationary``, ``shrinking`` or ``growing``: a spot's fate from
    its area at the start, the run's half time and its end (:data:`SHE_GONE_AREA`,
    :data:`SHE_GROWN`, :data:`SHE_STEADY`)."""
    if area_end < SHE_GONE_AREA:
        return "gone"
    if max(area_half, area_end) > SHE_GROWN * area_start:
        return "grown"
    change = (area_end - area_half) / area_end
    if abs(change) < SHE_STEADY:
        return "stationary"
    return "shrinking" if change < 0 else "growing"


def she_spots(starts: Mapping[str, Sequence[float]] = SHE_STARTS,
              run: Mapping[str, Any] = SHE_RUN,
              work: str | os.PathLike | None = None) -> dict[str, Any]:  # fmt: skip
    """Spots of sh1 (a disc of A = −1, radius r, in A = +1, plus seeded noise) run at each δ
    and r of ``starts``: the spot's area (:func:`spot_area`) at the half time and the end,
    its fate (:func:`spot_fate`), the radius √(area/π) of a stationary one, and the front's
    transverse threshold δ_th (:func:`pglsolver.theory.swift_hohenberg.delta_th`) they are
    compared with. With ``work``, each run's file is kept there (:func:`she_file`)."""
    from pglsolver.study.sequence import run_sequence
    from pglsolver.theory.swift_hohenberg import delta_th

    t_end = float(run["t_end"])
    rows = []
    for delta in starts["delta"]:
        for r in starts["radius"]:
            out = she_file(work, delta, r) if work is not None else None
            ds = run_sequence({**run, "delta": float(delta), "radius": float(r)},
                              [t_end / 2, t_end], out)  # fmt: skip
            box = (float(ds.attrs["Lx"]), float(ds.attrs["Ly"]))
            half, end = (spot_area(a, box) for a in ds["psi_re_snap"].values)
            fate = spot_fate(math.pi * r**2, half, end)
            rows.append({"delta": float(delta), "radius": float(r), "area_half": half,
                         "area_end": end, "fate": fate,
                         "radius_end": math.sqrt(end / math.pi) if fate == "stationary" else None,
                         "A_min_end": float(ds["psi_re_snap"].values[-1].min()),
                         "wall_time": float(ds.attrs["wall_time"])})  # fmt: skip
    return {"run": dict(run), "delta_th": delta_th(), "steady": SHE_STEADY, "spots": rows}


def resolved(run: Mapping[str, Any]) -> bool:
    """Whether a run of :func:`density_interface` counts: ρ stayed ≥ 0 (its mesh held ρ's
    peaks)."""
    return run["rho_min"] >= 0


def density_file(work: str | os.PathLike, K: float) -> Path:
    """The run file of the density check at K in ``work``."""
    return Path(work) / f"density_K{K:g}.nc"


def she_file(work: str | os.PathLike, delta: float, radius: float) -> Path:
    """The run file of the SHE check at δ from a disc of ``radius`` in ``work``."""
    return Path(work) / f"she_delta{delta:g}_r{radius:g}.nc"


def mesh_check(sequences: Mapping[str, Mapping[str, Any]], coarse: Mapping[str, Mapping],
               work: str | os.PathLike, factor: int = 2,
               progress: Callable[[str], None] | None = None) -> dict[str, Any]:  # fmt: skip
    """Every sequence of ``sequences`` (config/paper.yaml's) again on a mesh ``factor`` times
    finer (N → factor·N, the same box, time step and seeded noise: the noise field is the
    same on any mesh), against ``coarse`` (label -> the committed numbers,
    ``<label>.json``): per snapshot both labels, wall lengths and minority fractions. A
    sequence that continues another's run file (``init: <path>``) continues that sequence's
    fine run; the fine runs are written to ``work``."""
    from pglsolver.paper.numbers import sequence_numbers
    from pglsolver.study.sequence import run_sequence

    work = Path(work)
    work.mkdir(parents=True, exist_ok=True)
    fine_files = {}
    out = {}
    for name, seq in _in_order(sequences):
        run = dict(seq["run"])
        run["N"] = factor * int(run["N"])
        init = str(run.get("init", ""))
        if init.endswith(".nc"):
            source = Path(init).stem
            run["init"] = str(fine_files[source])
        fine_files[name] = work / f"{name}_N{run['N']}.nc"
        if progress:
            progress(f"{name}: N = {run['N']}")
        ds = run_sequence(run, seq["times"], fine_files[name],
                          series_every=seq.get("series_every"))
        fine = sequence_numbers(ds)
        rows = []
        for a, b in zip(coarse[name]["snapshots"], fine["snapshots"], strict=True):
            rows.append({
                "t": a["t"], "label": a["label"], "label_fine": b["label"],
                "wall_length": a["wall_length"], "wall_length_fine": b["wall_length"],
                "frac_minor": a["frac_minor"], "frac_minor_fine": b["frac_minor"],
            })  # fmt: skip
        out[name] = {"N": int(seq["run"]["N"]), "N_fine": run["N"], "snapshots": rows,
                     "wall_time_fine": fine["wall_time"]}  # fmt: skip
    return out


def _in_order(sequences: Mapping[str, Mapping[str, Any]]) -> list[tuple[str, Mapping]]:
    """The sequences with each one that continues another's run file after that one."""
    done: list[tuple[str, Mapping]] = []
    left = dict(sequences)
    while left:
        ready = [n for n, seq in left.items()
                 if not str(seq["run"].get("init", "")).endswith(".nc")
                 or Path(str(seq["run"]["init"])).stem in dict(done)]  # fmt: skip
        if not ready:
            raise ValueError(f"sequences {sorted(left)} continue run files of no sequence")
        done += [(n, left.pop(n)) for n in ready]
    return done


#: The paper's words of each claim the page checks here (its last section's left column).
QUOTES: dict[str, str] = {
    "density": "\"We also checked that the coupling to the density field introduced in Ref. "
               "[at] also does not provide desired saturation\"",
    "she": "\"Swift-Hohenberg equation also possesses localized solutions\" (\"analogous to "
           "the super-oscillons of Eq. (eq1)\")",
    "mesh": "\"quasi-spectral split-step method in a 100×100 domain with 256×256 mesh points\"",
}
#: The paper's experimental figures, which no equation of the paper computes.
EXPERIMENTS = ("the experimental figures (Figs. phd, wid, fig_rel, fig_accl, fig_dis, fig_de)",
               "out of scope: measurements on vibrated layers of copper and bronze balls, which "
               "no equation of the paper computes")  # fmt: skip


def _g(x: float) -> str:
    return f"{x:.3g}"


def _density_row(d: Mapping[str, Any]) -> str:
    e, run = d["eq1"], d["density_run"]
    c = d["loss_factor"]
    times = ", ".join(f"{s['t_eq1']:g}" for s in d["runs"][0]["snapshots"])
    parts = []
    for r in d["runs"]:
        seq = ", ".join(f"{s['label']} ({s['wall_length']:.0f})" for s in r["snapshots"])
        what = " (ρ uniform: eq1 itself)" if r["K"] == 0 else (
            f", ρ from {r['rho_min']:.2g} to {r['rho_max']:.2g} at the end")
        parts.append(f"K = {_g(r['K'])}{what}: {seq}")
    bad = [r["K"] for r in d["runs"] if not resolved(r)]
    good = [r for r in d["runs"] if resolved(r)]
    finals = {r["K"]: r["snapshots"][-1]["label"] for r in good}
    coupled = [k for k in finals if k > 0]
    first = {r["K"]: next((s["t_eq1"] for s in r["snapshots"] if s["label"] == "labyrinth"),
                          None) for r in good}  # fmt: skip
    if coupled and all(finals[k] == "labyrinth" for k in coupled):
        when = ", ".join(f"t' = {first[k]:g} at K = {_g(k)}" for k in finals)
        sooner = first.get(0.0) is not None and all(
            first[k] is not None and first[k] < first[0.0] for k in coupled)
        verdict = (f"The thickness does not saturate the interface instability: at K = "
                   f"{', '.join(_g(k) for k in coupled)} the walls still grow into a labyrinth, "
                   f"as without it{', and sooner' if sooner else ''} (first labelled labyrinth: "
                   f"{when}).")
    else:
        verdict = ("The final states differ from the uncoupled labyrinth at K = "
                   + ", ".join(f"{_g(k)} ({finals[k]})" for k in coupled
                               if finals[k] != "labyrinth") + ".")  # fmt: skip
    if bad:
        verdict += (f" At K = {', '.join(_g(k) for k in bad)} ρ goes negative: its peaks on the "
                    "walls are too narrow for this mesh, so that run is not counted (towards "
                    "the squares' side, K > 1, is out of reach here).")
    return (f"checked (`python scripts/paper_claims.py density`): Fig. interf_fig's run (two "
            f"straight interfaces + noise, ω = {_g(e['omega'])}, γ = {_g(e['gamma'])}, b = "
            f"{_g(e['b'])}) with eq0b's thickness ρ, in eq0a's units (ρ0 = {_g(d['rho0'])}, "
            f"β = {_g(d['beta'])}: loss 1 + ρ0 = {_g(c)}, ω = {_g(run['omega'])}, γ = "
            f"{_g(run['gamma'])}, L = {_g(run['L'])}, N = {run['N']}, dt = {_g(run['dt'])}, "
            f"t = t'/{_g(c)}); label (wall length, eq1's units) at t' = {times}: "
            + "; ".join(parts) + ". " + verdict)


def _she_row(d: Mapping[str, Any]) -> str:
    run, spots = d["run"], d["spots"]
    by_fate: dict[str, dict[float, list[float]]] = {}
    for sp in spots:
        by_fate.setdefault(sp["fate"], {}).setdefault(sp["delta"], []).append(sp["radius"])

    def where(fate: str) -> str:
        return "; ".join(f"δ = {_g(delta)} from radius {' and '.join(_g(r) for r in radii)}"
                         for delta, radii in sorted(by_fate.get(fate, {}).items()))  # fmt: skip

    sizes = []
    for delta in sorted(by_fate.get("stationary", {})):
        ends = sorted({round(sp["radius_end"], 2) for sp in spots
                       if sp["delta"] == delta and sp["fate"] == "stationary"})  # fmt: skip
        sizes.append(f"δ = {_g(delta)}: radius {', '.join(f'{r:.2f}' for r in ends)}")
    text = (f"checked (`python scripts/paper_claims.py she`): sh1 from a disc of A = −1 (radius "
            f"{' and '.join(_g(r) for r in sorted({sp['radius'] for sp in spots}))}, + noise "
            f"{_g(run['noise'])}) in A = +1, L = {_g(run['L'])}, N = {run['N']}, to t = "
            f"{run['t_end']:g}. Stationary localised spots (area changing by less than "
            f"{_g(d['steady'])} of itself over the second half): {where('stationary')} (the "
            f"spot's radius √(area/π): {'; '.join(sizes)})")
    for fate, words in (("gone", "the disc shrinks away"),
                        ("grown", "it grows into a labyrinth"), ("growing", "still growing"),
                        ("shrinking", "still shrinking at the end")):  # fmt: skip
        if fate in by_fate:
            text += f"; {words}: {where(fate)}"
    return (text + f". The front's transverse threshold is δ_th = {d['delta_th']:.4f}: "
            "localised states live where straight fronts are stable but their line tension is "
            "small, as eq1's super-oscillons live just above line 7.")


def _mesh_row(d: Mapping[str, Any]) -> str:
    rows = [(name, sn) for name, m in d.items() for sn in m["snapshots"]]
    same = [r for r in rows if r[1]["label"] == r[1]["label_fine"]]
    gap = [abs(sn["wall_length_fine"] - sn["wall_length"]) / max(sn["wall_length"], 1e-12)
           for _, sn in rows]  # fmt: skip
    worst_name, worst = rows[int(np.argmax(gap))]
    fine = ", ".join(f"{name} {m['N_fine']}²" for name, m in d.items())
    seconds = sum(m["wall_time_fine"] for m in d.values())
    text = (f"checked (`python scripts/paper_claims.py mesh`, about {seconds / 60:.0f} min of "
            f"solves): every sequence again on a mesh twice as fine ({fine}; the same box, "
            f"dt and seeded noise): the label is the same at {len(same)} of {len(rows)} "
            f"snapshots; the wall length differs by a median {100 * float(np.median(gap)):.1f} % "
            f"and at most {100 * max(gap):.1f} % ({worst_name} at t = {worst['t']:g}: "
            f"{worst['wall_length']:.1f} against {worst['wall_length_fine']:.1f})")
    diff = [f"{name} t = {sn['t']:g}: {sn['label']} at {d[name]['N']}², {sn['label_fine']} at "
            f"{d[name]['N_fine']}²" for name, sn in rows if sn["label"] != sn["label_fine"]]
    return text + (f"; labels differ at {'; '.join(diff)}" if diff else "") + "."


def claim_rows(claims: Mapping[str, Any]) -> list[tuple[str, str]]:
    """The page's last table: each claim of :data:`QUOTES` with what its check in ``claims``
    (the parts of the paper's claims.json) found, or that it is not checked; then
    :data:`EXPERIMENTS`."""
    render = {"density": _density_row, "she": _she_row, "mesh": _mesh_row}
    rows = []
    for part, quote in QUOTES.items():
        if part in claims:
            rows.append((quote, render[part](claims[part])))
        else:
            rows.append((quote, f"not checked in this folder: `python scripts/paper_claims.py "
                                f"{part}` computes it"))
    return [*rows, EXPERIMENTS]
