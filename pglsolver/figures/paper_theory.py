"""The paper's theory figures: each computed from :mod:`pglsolver.theory`, drawn
(:mod:`pglsolver.figures.paper`) and its numbers written beside it.

:func:`theory_figure` makes ``<label>.png`` and ``<label>.json`` of a label of
:data:`THEORY_FIGURES` at the captions' parameters (:data:`pglsolver.paper.numbers.THEORY_PARAMS`);
docs/paper.md's tables are rendered from the numbers (:mod:`pglsolver.paper.page`). The
figure layer's half of the paper: the studies, sequences and numbers of the runs are
:mod:`pglsolver.paper.numbers`'s.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from pglsolver.errors import ParameterError
from pglsolver.figures.paper import (
    adj_figure,
    eigenfunction_figure,
    int_num_figure,
    int_spec_figure,
    interf_speed_figure,
    phase_theory_figure,
    profile_figure,
)
from pglsolver.figures.style import provenance
from pglsolver.paper.numbers import SPEC_K, THEORY_PARAMS, superoscillon_states, write_numbers

__all__ = ["THEORY_FIGURES", "figure_meta", "theory_figure"]


def figure_meta(config_hash: str | None = None) -> dict[str, str]:
    """The PNG metadata of a paper figure (pglsolver.figures.style.provenance; with
    ``config_hash``, stamped as the paper study's)."""
    meta = provenance()
    if config_hash is not None:
        meta.update(study="paper", config_hash=config_hash)
    return meta


def theory_figure(name: str, out_dir: str | os.PathLike, *, dpi: int = 90,
                  config_hash: str | None = None,
                  drift: str | os.PathLike | None = None) -> dict[str, Any]:  # fmt: skip
    """Compute and draw the theory figure ``name`` (a key of :data:`THEORY_FIGURES`) into
    ``out_dir`` (``<name>.png``, ``sup_osc_a`` also ``sup_osc_b.png``) and write its numbers
    (``<name>.json``); ``drift``: the file of :func:`pglsolver.paper.numbers.drift_points`
    (Fig. interf_speed's numerical points). Returns the numbers."""
    if name not in THEORY_FIGURES:
        raise ParameterError("figure", name, f"must be one of {', '.join(THEORY_FIGURES)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    extra = {"drift": drift} if name == "interf_speed" else {}
    numbers = THEORY_FIGURES[name](out, dpi, figure_meta(config_hash), **extra)
    numbers["figure"] = name
    write_numbers(numbers, out / f"{name}.json")
    return numbers


def _interface(p):
    from pglsolver.theory.interface import interface_fd

    return interface_fd(p["omega"], p["gamma"], p["b"])


def _int_num(out: Path, dpi: int, meta) -> dict[str, Any]:
    """Fig. int_num (eqs. int_s): the interface at omega = 1, gamma = 2, b = 4."""

    p = THEORY_PARAMS["int_num"]
    f = _interface(p)
    int_num_figure(f.x, f.A, f.B, p, out / "int_num.png", dpi=dpi, meta=meta)
    i0 = int(np.argmin(abs(f.x)))
    return {"params": p, "s": f.s, "a_sat": float(np.sqrt(f.s - 1)), "A_left": float(f.A[0]),
            "A_right": float(f.A[-1]), "A_center": float(f.A[i0]),
            "B_max_abs": float(np.max(abs(f.B))), "B_left": float(f.B[0]),
            "B_right": float(f.B[-1])}  # fmt: skip


def _int_spec(out: Path, dpi: int, meta) -> dict[str, Any]:
    """Fig. int_spec (eq16, corrected sign): lambda(k) at omega = 1.3 and 1, gamma = 2."""
    from pglsolver.theory.interface import surface_tension, transverse_spectrum

    curves, rows = [], []
    for p in THEORY_PARAMS["int_spec"]:
        f = _interface(p)
        lam = np.asarray(transverse_spectrum(SPEC_K, f), float)
        curves.append({**p, "k": SPEC_K, "lam": lam})
        j = int(np.argmax(lam))
        pos = SPEC_K[lam > 1e-9]
        rows.append({**p, "sigma": surface_tension(f), "lam_max": float(lam[j]),
                     "k_max": float(SPEC_K[j]), "k_band_top": float(pos.max()) if pos.size
                     else 0.0, "lam_at_k1": float(lam[-1])})  # fmt: skip
    lz = 1.5 * max(max(r["lam_max"] for r in rows), 1e-3)
    int_spec_figure(curves, out / "int_spec.png", dpi=dpi, meta=meta, zoom=(0.35, lz))
    return {"curves": rows, "k": [float(SPEC_K[0]), float(SPEC_K[-1]), int(SPEC_K.size)]}


def _adj(out: Path, dpi: int, meta) -> dict[str, Any]:
    """Fig. adj (LA): the adjoint null mode at omega = 1.3, gamma = 2, b = 4."""
    from pglsolver.theory.interface import adjoint_mode
    from pglsolver.theory.interface_profile import d1

    p = THEORY_PARAMS["adj"]
    f = _interface(p)
    ap, bp = adjoint_mode(f)
    adj_figure(f.x, ap, bp, p, out / "adj.png", dpi=dpi, meta=meta)
    norm = float(np.sum(ap * d1(f.A, f.h) + bp * d1(f.B, f.h)) * f.h)
    h = f.h
    return {"params": p, "A_plus_max": float(np.max(abs(ap))), "B_plus_max": float(np.max(abs(bp))),
            "ratio_B_to_A": float(np.max(abs(bp)) / np.max(abs(ap))),
            "int_A_plus": float(np.sum(ap) * h), "int_B_plus": float(np.sum(bp) * h),
            "normalisation": norm}  # fmt: skip


def _interf_speed(out: Path, dpi: int, meta, drift=None) -> dict[str, Any]:
    """Fig. interf_speed (speed): v = q alpha sin(Phi - Phi0) at omega = 1, gamma = 2.5, and
    the simulated velocities of :func:`pglsolver.paper.numbers.drift_points` (``drift``, a file)
    where given."""
    from pglsolver.theory.interface import drift as theory_drift

    p = THEORY_PARAMS["interf_speed"]
    d = theory_drift(_interface(p))
    q = np.linspace(0.0, p["q_max"], 51)
    phi = np.linspace(-np.pi, np.pi, 181)
    pts_q = pts_phi = None
    rows = []
    if drift is not None:
        pts = xr.load_dataset(drift)
        qv, fv, vv = (pts[k].values for k in ("q", "Phi", "v"))
        on_q = np.isclose(fv, p["Phi_main"])
        on_phi = np.isclose(qv, p["q_inset"])
        pts_q, pts_phi = (qv[on_q], vv[on_q]), (fv[on_phi], vv[on_phi])
        for qq, ff, v, se in zip(qv, fv, vv, pts["v_stderr"].values, strict=True):
            vt = float(d.velocity(qq, ff))
            rows.append({"q": float(qq), "Phi": float(ff), "v": float(v), "v_stderr": float(se),
                         "v_theory": vt})  # fmt: skip
    interf_speed_figure(q, d.velocity(q, p["Phi_main"]), phi, d.velocity(p["q_inset"], phi), p,
                        out / "interf_speed.png", q_inset=p["q_inset"],
                        Phi_main=p["Phi_main"], points_q=pts_q, points_Phi=pts_phi, dpi=dpi,
                        meta=meta)  # fmt: skip
    return {"params": p, "alpha": d.alpha, "Phi0": d.Phi0,
            "dv_dq": float(d.alpha * np.sin(p["Phi_main"] - d.Phi0)),
            "v_amplitude_inset": float(p["q_inset"] * d.alpha), "points": rows}  # fmt: skip


def _phase_theory(out: Path, dpi: int, meta) -> dict[str, Any]:
    """Fig. phase, lines 1-7 alone (pglsolver.theory.phase_lines) at b = 4."""
    from pglsolver.theory.lines import phase_lines
    from pglsolver.theory.sampling import sampled_phase_lines

    p = THEORY_PARAMS["phase_theory"]
    lo, hi, n = p["omega"]
    lines = sampled_phase_lines(np.linspace(lo, hi, int(n)), p["b"], p["line7_points"])
    phase_theory_figure(lines, out / "phase_theory.png", dpi=dpi, meta=meta)
    at = phase_lines(np.asarray(p["at_omega"], float), p["b"])
    table = {f"{w:g}": {str(int(ln)): _num(at["gamma"].sel(line=ln, omega=w).item())
                        for ln in at["line"].values} for w in p["at_omega"]}  # fmt: skip
    return {"params": p, "gamma": table}


def _sup_osc(out: Path, dpi: int, meta) -> dict[str, Any]:
    """Fig. sup_osc: the stable super-oscillons at omega = 1, gamma = 1.8, b = 4 (both found on
    the continued branch), their profiles (a) and m = 0 leading eigenfunctions (b)."""

    states = superoscillon_states(**{k: THEORY_PARAMS["sup_osc"][k] for k in ("omega", "gamma",
                                                                            "b")})  # fmt: skip
    profile_figure(states, out / "sup_osc_a.png", dpi=dpi, meta=meta)
    eigenfunction_figure(states, out / "sup_osc_b.png", dpi=dpi, meta=meta)
    return {"params": THEORY_PARAMS["sup_osc"],
            "states": [{k: s[k] for k in ("A0", "lam", "lam_m", "A_inf")} for s in states]}


def _num(v: float) -> float | None:
    return None if not np.isfinite(v) else float(v)


#: Theory figures: label -> maker (out folder, dpi, PNG metadata) -> numbers.
THEORY_FIGURES = {
    "int_num": _int_num,
    "int_spec": _int_spec,
    "adj": _adj,
    "interf_speed": _interf_speed,
    "phase_theory": _phase_theory,
    "sup_osc": _sup_osc,
}
