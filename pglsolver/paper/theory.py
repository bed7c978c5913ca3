"""The paper's theory figures computed from :mod:`pglsolver.theory` at their declared parameters.

Each function is the ``compute`` step of a figure of :mod:`pglsolver.paper.registry`: it takes
the figure's parameters and inputs and returns a :class:`~pglsolver.paper.figure.Computed`, its
numbers (``<label>.json``) and what its draw step (:mod:`pglsolver.paper.draw`) needs beyond
them.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from pglsolver.paper.figure import Computed

__all__ = ["SPEC_K", "adj", "int_num", "int_spec", "interf_speed", "phase_theory", "sup_osc"]

#: Wavenumbers of Fig. int_spec.
SPEC_K = np.linspace(0.0, 1.0, 51)


def _interface(p: Mapping[str, Any]):
    from pglsolver.theory.interface import interface_fd

    return interface_fd(p["omega"], p["gamma"], p["b"])


def int_num(p: Mapping[str, Any], inputs: Mapping[str, Any]) -> Computed:
    """Fig. int_num (eqs. int_s): the interface at (omega, gamma, b) of ``p``, its far field,
    centre and B."""
    f = _interface(p)
    i0 = int(np.argmin(abs(f.x)))
    numbers = {"params": p, "s": f.s, "a_sat": float(np.sqrt(f.s - 1)), "A_left": float(f.A[0]),
               "A_right": float(f.A[-1]), "A_center": float(f.A[i0]),
               "B_max_abs": float(np.max(abs(f.B))), "B_left": float(f.B[0]),
               "B_right": float(f.B[-1])}  # fmt: skip
    return Computed(numbers, f)


def int_spec(params: list[Mapping[str, Any]], inputs: Mapping[str, Any]) -> Computed:
    """Fig. int_spec (eq16, corrected sign): lambda(k) of the interface at each parameter set
    of ``params`` (with its line ``style``), on :data:`SPEC_K`; its maximum and band edge by a
    root finder (:func:`~pglsolver.theory.interface_stability.transverse_maximum`)."""
    from pglsolver.theory.interface import (
        surface_tension,
        transverse_maximum,
        transverse_spectrum,
    )

    curves, rows = [], []
    for p in params:
        f = _interface(p)
        lam = np.asarray(transverse_spectrum(SPEC_K, f), float)
        curves.append({**p, "k": SPEC_K, "lam": lam})
        top = transverse_maximum(f, float(SPEC_K[-1]), SPEC_K.size)
        rows.append({**p, "sigma": surface_tension(f), "lam_max": top.lam_max,
                     "k_max": top.k_max, "k_band_top": top.k_band_top,
                     "lam_at_k1": float(lam[-1])})  # fmt: skip
    numbers = {"curves": rows, "k": [float(SPEC_K[0]), float(SPEC_K[-1]), int(SPEC_K.size)]}
    return Computed(numbers, curves)


def adj(p: Mapping[str, Any], inputs: Mapping[str, Any]) -> Computed:
    """Fig. adj (LA): the adjoint null mode of the interface at (omega, gamma, b) of ``p``."""
    from pglsolver.theory.interface import adjoint_mode
    from pglsolver.theory.interface_profile import d1

    f = _interface(p)
    ap, bp = adjoint_mode(f)
    norm = float(np.sum(ap * d1(f.A, f.h) + bp * d1(f.B, f.h)) * f.h)
    h = f.h
    numbers = {"params": p, "A_plus_max": float(np.max(abs(ap))),
               "B_plus_max": float(np.max(abs(bp))),
               "ratio_B_to_A": float(np.max(abs(bp)) / np.max(abs(ap))),
               "int_A_plus": float(np.sum(ap) * h), "int_B_plus": float(np.sum(bp) * h),
               "normalisation": norm}  # fmt: skip
    return Computed(numbers, (f.x, ap, bp))


def interf_speed(p: Mapping[str, Any], inputs: Mapping[str, Any]) -> Computed:
    """Fig. interf_speed (speed): v = q alpha sin(Phi - Phi0) at (omega, gamma, b) of ``p``,
    and the simulated velocities of :func:`pglsolver.paper.numbers.drift_points` (the file
    ``inputs["simulation"]``) where given."""
    import xarray as xr

    from pglsolver.theory.interface import drift as theory_drift

    d = theory_drift(_interface(p))
    q = np.linspace(0.0, p["q_max"], 51)
    phi = np.linspace(-np.pi, np.pi, 181)
    pts_q = pts_phi = None
    rows = []
    if inputs.get("simulation") is not None:
        pts = xr.load_dataset(inputs["simulation"])
        qv, fv, vv = (pts[k].values for k in ("q", "Phi", "v"))
        on_q = np.isclose(fv, p["Phi_main"])
        on_phi = np.isclose(qv, p["q_inset"])
        pts_q, pts_phi = (qv[on_q], vv[on_q]), (fv[on_phi], vv[on_phi])
        for qq, ff, v, se in zip(qv, fv, vv, pts["v_stderr"].values, strict=True):
            vt = float(d.velocity(qq, ff))
            rows.append({"q": float(qq), "Phi": float(ff), "v": float(v), "v_stderr": float(se),
                         "v_theory": vt})  # fmt: skip
    numbers = {"params": p, "alpha": d.alpha, "Phi0": d.Phi0,
               "dv_dq": float(d.alpha * np.sin(p["Phi_main"] - d.Phi0)),
               "v_amplitude_inset": float(p["q_inset"] * d.alpha), "points": rows}  # fmt: skip
    lines = {"q": q, "v_q": d.velocity(q, p["Phi_main"]), "Phi": phi,
             "v_Phi": d.velocity(p["q_inset"], phi), "points_q": pts_q,
             "points_Phi": pts_phi}  # fmt: skip
    return Computed(numbers, lines)


def phase_theory(p: Mapping[str, Any], inputs: Mapping[str, Any]) -> Computed:
    """Fig. phase, lines 1-7 alone (pglsolver.theory.phase_lines) at b of ``p``: sampled over
    its omega range, and their gamma at each omega of ``at_omega``."""
    from pglsolver.theory.lines import phase_lines
    from pglsolver.theory.sampling import sampled_phase_lines

    lo, hi, n = p["omega"]
    lines = sampled_phase_lines(np.linspace(lo, hi, int(n)), p["b"], p["line7_points"])
    at = phase_lines(np.asarray(p["at_omega"], float), p["b"])
    table = {f"{w:g}": {str(int(ln)): _num(at["gamma"].sel(line=ln, omega=w).item())
                        for ln in at["line"].values} for w in p["at_omega"]}  # fmt: skip
    return Computed({"params": p, "gamma": table}, lines)


def sup_osc(p: Mapping[str, Any], inputs: Mapping[str, Any]) -> Computed:
    """Fig. sup_osc: the stable super-oscillons at (omega, gamma, b) of ``p``
    (:func:`pglsolver.paper.numbers.superoscillon_states`), for their profiles (a) and m = 0
    leading eigenfunctions (b)."""
    from pglsolver.paper.numbers import superoscillon_states

    states = superoscillon_states(**{k: p[k] for k in ("omega", "gamma", "b")})
    numbers = {"params": p,
               "states": [{k: s[k] for k in ("A0", "lam", "lam_m", "A_inf")} for s in states]}
    return Computed(numbers, states)


def _num(v: float) -> float | None:
    return None if not np.isfinite(v) else float(v)
