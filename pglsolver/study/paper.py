"""The paper regenerated: each numerical figure's data, its picture and its numbers.

Every figure is named by the paper's label. :data:`THEORY_FIGURES` are computed from
:mod:`pglsolver.theory` alone (:func:`theory_figure`); the sequences (runs with snapshot
times, :mod:`pglsolver.study.sequence`) and Fig. phase (from a study's cube) are the
workflow's studies (workflow/rules/paper.smk). Each figure writes ``<label>.png`` and
``<label>.json``, the numbers its table on docs/paper.md is rendered from
(:mod:`pglsolver.study.paper_page`).

The parameters are the paper's captions' (:data:`THEORY_PARAMS`); the paper's value of each
quantity, where it prints one, is in :mod:`pglsolver.study.paper_page`.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from pglsolver.errors import ParameterError
from pglsolver.numerics.models import is_eq1

__all__ = [
    "THEORY_FIGURES",
    "THEORY_PARAMS",
    "phase_numbers",
    "sequence_numbers",
    "theory_figure",
    "write_numbers",
]

#: The parameters of the paper's theory figures (its captions).
THEORY_PARAMS: dict[str, Any] = {
    "int_num": {"omega": 1.0, "gamma": 2.0, "b": 4.0},
    "int_spec": [{"omega": 1.3, "gamma": 2.0, "b": 4.0, "style": "-"},
                 {"omega": 1.0, "gamma": 2.0, "b": 4.0, "style": "--"}],
    "adj": {"omega": 1.3, "gamma": 2.0, "b": 4.0},
    "interf_speed": {"omega": 1.0, "gamma": 2.5, "b": 4.0, "q_inset": 0.01, "Phi_main": 0.0,
                     "q_max": 0.025},
    "phase_theory": {"b": 4.0, "omega": [0.0, 3.0, 121], "line7_points": 25,
                     "at_omega": [1.0, 2.0]},
    "sup_osc": {"omega": 1.0, "gamma": 1.8, "b": 4.0},
}

#: The numerical points of Fig. interf_speed: straight interfaces under q e^{i Phi} (eq_11), the
#: box and numerics of config/drift.yaml; v against q at Phi = 0, and against Phi at q = 0.01.
DRIFT_RUN: dict[str, Any] = {"model": "pgle", "omega": 1.0, "gamma": 2.5, "b": 4.0, "Lx": 96.0,
                             "Nx": 256, "Ly": 2.5, "Ny": 8, "stepper": "split", "dt": 0.05,
                             "t_end": 240.0, "init": "interface", "noise": 0.0, "seed": 1}
DRIFT_Q = (0.005, 0.01, 0.015, 0.02)
DRIFT_PHI = tuple(k * np.pi / 3 for k in range(-2, 4))

#: Wavenumbers of Fig. int_spec.
SPEC_K = np.linspace(0.0, 1.0, 51)


def write_numbers(numbers: Mapping[str, Any], path: str | os.PathLike) -> Path:
    """``numbers`` as sorted, indented JSON at ``path`` (atomically)."""
    from pglsolver.io import write_text_atomic

    return write_text_atomic(json.dumps(numbers, indent=1, sort_keys=True) + "\n", path)


def _meta(config_hash: str | None = None) -> dict[str, str]:
    from pglsolver.figures.style import provenance

    meta = provenance()
    if config_hash is not None:
        meta.update(study="paper", config_hash=config_hash)
    return meta


def theory_figure(name: str, out_dir: str | os.PathLike, *, dpi: int = 90,
                  config_hash: str | None = None,
                  drift: str | os.PathLike | None = None) -> dict[str, Any]:  # fmt: skip
    """Compute and draw the theory figure ``name`` (a key of :data:`THEORY_FIGURES`) into
    ``out_dir`` (``<name>.png``, ``sup_osc_a`` also ``sup_osc_b.png``) and write its numbers
    (``<name>.json``); ``drift``: the file of :func:`drift_points` (Fig. interf_speed's
    numerical points). Returns the numbers."""
    if name not in THEORY_FIGURES:
        raise ParameterError("figure", name, f"must be one of {', '.join(THEORY_FIGURES)}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    extra = {"drift": drift} if name == "interf_speed" else {}
    numbers = THEORY_FIGURES[name](out, dpi, _meta(config_hash), **extra)
    numbers["figure"] = name
    write_numbers(numbers, out / f"{name}.json")
    return numbers


def _interface(p):
    from pglsolver.theory.interface import interface_fd

    return interface_fd(p["omega"], p["gamma"], p["b"])


def _int_num(out: Path, dpi: int, meta) -> dict[str, Any]:
    """Fig. int_num (eqs. int_s): the interface at omega = 1, gamma = 2, b = 4."""
    from pglsolver.figures.paper import int_num_figure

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
    from pglsolver.figures.paper import int_spec_figure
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
    from pglsolver.figures.paper import adj_figure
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
    the simulated velocities of :func:`drift_points` (``drift``, a file) where given."""
    from pglsolver.figures.paper import interf_speed_figure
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


def drift_points(out: str | os.PathLike, run: Mapping[str, Any] | None = None,
                 q_values=DRIFT_Q, Phi_values=DRIFT_PHI, q_inset: float = 0.01,
                 Phi_main: float = 0.0) -> xr.Dataset:  # fmt: skip
    """Fig. interf_speed's numerical points: the velocity of straight interfaces under
    q e^{i Phi} (eq_11; :func:`pglsolver.analysis.drift.interface_velocity`) at each q of
    ``q_values`` with Phi = ``Phi_main`` and each Phi of ``Phi_values`` with q = ``q_inset``
    (``run``: the base run, default :data:`DRIFT_RUN`). Written to ``out`` (dim ``point``)."""
    from pglsolver.analysis.drift import interface_velocity
    from pglsolver.io import write_atomic
    from pglsolver.numerics.params import RunSpec
    from pglsolver.numerics.solver import run as solve

    base = dict(DRIFT_RUN if run is None else run)
    pts = [(float(q), float(Phi_main)) for q in q_values]
    pts += [(float(q_inset), float(f)) for f in Phi_values
            if not (np.isclose(f, Phi_main) and any(np.isclose(q_inset, q) for q in q_values))]
    rows = []
    for q, f in pts:
        ds = solve(RunSpec.from_dict({**base, "q": q, "Phi": f}))
        rows.append((q, f, *interface_velocity(ds)))
    a = np.array(rows, dtype=float).reshape(-1, 4)
    res = xr.Dataset({"v": ("point", a[:, 2], {"long_name": "interface velocity", "units": "1"}),
                      "v_stderr": ("point", a[:, 3], {"units": "1"})},
                     coords={"q": ("point", a[:, 0]), "Phi": ("point", a[:, 1])},
                     attrs={k: v for k, v in base.items() if isinstance(v, (int, float, str))})
    write_atomic(res, out)
    return res


def _phase_theory(out: Path, dpi: int, meta) -> dict[str, Any]:
    """Fig. phase, lines 1-7 alone (pglsolver.theory.phase_lines) at b = 4."""
    from pglsolver.figures.paper import phase_theory_figure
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
    from pglsolver.figures.paper import eigenfunction_figure, profile_figure

    states = superoscillon_states(**{k: THEORY_PARAMS["sup_osc"][k] for k in ("omega", "gamma",
                                                                            "b")})  # fmt: skip
    profile_figure(states, out / "sup_osc_a.png", dpi=dpi, meta=meta)
    eigenfunction_figure(states, out / "sup_osc_b.png", dpi=dpi, meta=meta)
    return {"params": THEORY_PARAMS["sup_osc"],
            "states": [{k: s[k] for k in ("A0", "lam", "lam_m", "A_inf")} for s in states]}


def superoscillon_states(omega: float = 1.0, gamma: float = 1.8, b: float = 4.0) -> list[dict]:
    """The stable axisymmetric super-oscillons of eq1 at (omega, gamma, b) (Fig. sup_osc):
    every state of the continued branch (:func:`~pglsolver.theory.superoscillon_branch.states_at`)
    whose leading eigenvalues for m = 0..3 are all negative, with its profile ``r, A, B``, A(0)
    (extrapolated to r = 0), the m = 0 leading eigenvalue ``lam`` and its eigenfunction
    ``vA, vB`` (:func:`~pglsolver.theory.superoscillon.leading_mode`), ``lam_m`` the leading
    eigenvalue of each m, in order of decreasing |A(0)|."""
    from pglsolver.theory.superoscillon import leading_mode
    from pglsolver.theory.superoscillon_branch import (
        leading_eigenvalues,
        states_at,
        superoscillon_branch,
    )

    br = superoscillon_branch(omega, b, gamma)
    out = []
    for s in states_at(br, gamma):
        lam_m = leading_eigenvalues(s)
        if not np.all(np.asarray(lam_m).real < 0):
            continue
        mode = leading_mode(s)
        out.append({"omega": omega, "gamma": gamma, "b": b, "r": s.r, "A": s.A, "B": s.B,
                    "A0": float((9 * s.A[0] - s.A[1]) / 8), "A_inf": float(s.A[-1]),
                    "lam": float(mode.lam.real), "lam_m": [float(v) for v in
                                                           np.asarray(lam_m).real],
                    "vA": mode.vA, "vB": mode.vB})  # fmt: skip
    return sorted(out, key=lambda d: -abs(d["A0"]))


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


def sequence_numbers(ds: xr.Dataset, name: str, start: str = "") -> dict[str, Any]:
    """The numbers of a sequence's run file: per snapshot time the label, wall length and
    minority fraction of the nearest series sample (and the classifier's label of the
    snapshot itself), the run's parameters, t_reached and wall time."""
    from pglsolver.analysis.classify import classify
    from pglsolver.analysis.patterns import pattern_name

    t = ds["t_series"].values
    a = ds.attrs
    eq1 = {k: float(a[k]) for k in ("omega", "gamma", "b")} if is_eq1(a.get("model")) else {}
    box = (float(a["Lx"]), float(a["Ly"]))
    rows = []
    for i, ts in enumerate(ds["t_snap"].values):
        j = int(np.argmin(abs(t - ts)))
        psi = ds["psi_re_snap"].values[i] + 1j * ds["psi_im_snap"].values[i]
        lab = classify(psi, box, **eq1)
        rows.append({"t": float(ts), "label": lab.pattern,
                     "wall_length": float(lab.features["interface_length"] * box[0] * box[1]),
                     "frac_minor": float(lab.features["frac_minor"]),
                     "series_t": float(t[j]),
                     "series_label": pattern_name(int(ds["series_pattern"].values[j]))})
    keys = ("model", "omega", "gamma", "b", "delta", "eps", "r0", "w_norm", "zeta", "beta",
            "rho0", "Lx", "Nx",
            "dt", "stepper", "init", "seed", "noise", "radius")  # fmt: skip
    params = {k: _plain(a[k]) for k in keys if k in a}
    growth = None
    pgle = is_eq1(a.get("model")) and float(a.get("eps", 0.0)) == 0.0
    if pgle and a.get("init") == "interface":
        growth = interface_growth(*(float(a[k]) for k in ("omega", "gamma", "b")))
    return {"figure": name, "start": start, "params": params, "snapshots": rows,
            "interface_growth": growth,
            "t_reached": float(a["t_reached"]), "wall_time": float(a["wall_time"]),
            "final_label": rows[-1]["label"],
            "labels_seen": sorted({pattern_name(int(c)) for c in ds["series_pattern"].values})}


def interface_growth(omega: float, gamma: float, b: float) -> dict[str, float]:
    """Largest transverse growth rate of the straight interface (corrected eq16) over
    k = 0..0.5 (refined around the maximum by a parabola), its k and 1/lambda_max."""
    from pglsolver.theory.interface import interface_fd, transverse_spectrum

    f = interface_fd(omega, gamma, b)
    k = np.linspace(0.0, 0.5, 26)
    lam = np.asarray(transverse_spectrum(k, f), float)
    j = int(np.clip(np.argmax(lam), 1, k.size - 2))
    kk = np.linspace(k[j - 1], k[j + 1], 9)
    ll = np.asarray(transverse_spectrum(kk, f), float)
    c = np.polyfit(kk, ll, 2)
    k_max = float(-c[1] / (2 * c[0]))
    lam_max = float(np.polyval(c, k_max))
    return {"lam_max": lam_max, "k_max": k_max,
            "efold_time": 1.0 / lam_max if lam_max > 0 else None}


def _plain(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    return v


def phase_numbers(ds: xr.Dataset, source: str) -> dict[str, Any]:
    """Class counts (per start) of a Fig. phase cube and where it came from."""
    from pglsolver import decode_flags

    names = decode_flags(ds["pattern"]).load()
    counts: dict[str, dict[str, int]] = {}
    for init in ds["init"].values:
        sub = names.sel(init=init).values.ravel()
        vals, cnt = np.unique(sub.astype(str), return_counts=True)
        counts[str(init)] = {str(v): int(c) for v, c in zip(vals, cnt, strict=True)}
    return {"figure": "phase", "source": source, "study": str(ds.attrs.get("study", "")),
            "points": int(names.size), "omega": [float(ds.omega.min()), float(ds.omega.max()),
                                                 int(ds.omega.size)],
            "gamma": [float(ds.gamma.min()), float(ds.gamma.max()), int(ds.gamma.size)],
            "counts": counts}  # fmt: skip


#: Keys of a config's ``paper`` section (key: (type, default; None: required)).
PAPER_KEYS: dict[str, tuple[type | tuple[type, ...], Any]] = {
    "out": (str, "docs/paper"),
    "page": (str, "docs/paper.md"),
    "dpi": (int, 90),
    "phase_cube": ((str, type(None)), None),
    "phase_theory": (list, []),
    "sequences": (dict, {}),
    "notes": ((str, type(None)), None),
}
#: Keys of one sequence (key: (type, default; ... : required)).
SEQUENCE_KEYS: dict[str, tuple[type | tuple[type, ...], Any]] = {
    "run": (dict, ...),
    "times": (list, ...),
    "series_every": ((int, float), 20.0),
    "title": (str, ""),
    "start": (str, ""),
}


def _check(mapping: Mapping[str, Any], keys: Mapping, where: str) -> dict[str, Any]:
    out = {}
    for k in mapping:
        if k not in keys:
            raise ParameterError(f"{where}.{k}", mapping[k], f"unknown key (one of "
                                 f"{', '.join(keys)})")  # fmt: skip
    for k, (typ, default) in keys.items():
        if k not in mapping:
            if default is ...:
                raise ParameterError(f"{where}.{k}", None, "is required")
            out[k] = default
            continue
        v = mapping[k]
        if not isinstance(v, typ) or isinstance(v, bool):
            raise ParameterError(f"{where}.{k}", v, f"must be of type {typ}")
        out[k] = v
    return out


def paper_settings(config: Mapping[str, Any]) -> dict[str, Any]:
    """The validated ``paper`` section of a study config, defaults filled in (None when the
    config has none). Each sequence's run is checked as a RunSpec with its snapshot times
    (:func:`pglsolver.study.sequence.sequence_spec`); an error names the key path
    (``paper.sequences.interf_fig.run.gamma=...``)."""
    from pglsolver.study.paper_page import FIGURE_ORDER
    from pglsolver.study.sequence import sequence_spec

    if "paper" not in config:
        return None
    cfg = _check(config["paper"], PAPER_KEYS, "paper")
    if cfg["dpi"] < 20:
        raise ParameterError("paper.dpi", cfg["dpi"], "must be at least 20")
    seqs = {}
    for name, seq in cfg["sequences"].items():
        where = f"paper.sequences.{name}"
        if name not in FIGURE_ORDER or name in THEORY_FIGURES or name == "phase":
            raise ParameterError(where, name, "is not a sequence figure of the paper")
        if not isinstance(seq, Mapping):
            raise ParameterError(where, seq, "must be a mapping")
        s = _check(seq, SEQUENCE_KEYS, where)
        try:
            sequence_spec(s["run"], s["times"])
        except ParameterError as exc:
            sub = "times" if exc.field == "snapshot_times" else f"run.{exc.field}"
            raise ParameterError(f"{where}.{sub}", exc.value, exc.reason) from None
        seqs[name] = s
    cfg["sequences"] = seqs
    return cfg


def read_notes(path: str | os.PathLike | None) -> dict[str, str]:
    """The notes file of the page (YAML: figure label -> what its picture shows, written after
    looking at it); {} for None. An unknown label or a non-text note is refused, naming it."""
    from pglsolver.io import read_yaml_mapping
    from pglsolver.study.paper_page import FIGURE_ORDER

    if path is None:
        return {}
    notes = read_yaml_mapping(path, "paper.notes")
    for name, text in notes.items():
        if name not in FIGURE_ORDER:
            raise ParameterError(f"paper.notes.{name}", text, "is not a figure of the paper")
        if not isinstance(text, str):
            raise ParameterError(f"paper.notes.{name}", text, "must be a string")
    return notes
