"""The numbers of the paper's runs: the sequences, Fig. phase's cube, Fig. interf_speed's
simulated points and the super-oscillons of Fig. sup_osc, and the config's ``paper`` section.

The figures are declared in :mod:`pglsolver.paper.registry`; :func:`sequence` and :func:`phase`
are the compute steps of the sequence figures and of Fig. phase (the theory figures' are
:mod:`pglsolver.paper.theory`'s). Each figure's numbers are written as ``<label>.json``
(:func:`write_numbers`), what its table on docs/paper.md is rendered from
(:mod:`pglsolver.paper.page`). This module draws nothing.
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
from pglsolver.paper.figure import Computed
from pglsolver.paper.layout import DEFAULT_OUT, DEFAULT_PAGE

__all__ = [
    "paper_settings",
    "phase",
    "phase_numbers",
    "read_notes",
    "sequence",
    "sequence_numbers",
    "write_numbers",
]

#: The numerical points of Fig. interf_speed: straight interfaces under q e^{i Phi} (eq_11), the
#: box and numerics of config/drift.yaml; v against q at Phi = 0, and against Phi at q = 0.01.
DRIFT_RUN: dict[str, Any] = {"model": "pgle", "omega": 1.0, "gamma": 2.5, "b": 4.0, "Lx": 96.0,
                             "Nx": 256, "Ly": 2.5, "Ny": 8, "stepper": "split", "dt": 0.05,
                             "t_end": 240.0, "init": "interface", "noise": 0.0, "seed": 1}
DRIFT_Q = (0.005, 0.01, 0.015, 0.02)
DRIFT_PHI = tuple(k * np.pi / 3 for k in range(-2, 4))

def write_numbers(numbers: Mapping[str, Any], path: str | os.PathLike) -> Path:
    """``numbers`` as sorted, indented JSON at ``path`` (atomically)."""
    from pglsolver.io import write_text_atomic

    return write_text_atomic(json.dumps(numbers, indent=1, sort_keys=True) + "\n", path)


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


def sequence(params: Mapping[str, Any], inputs: Mapping[str, Any]) -> Computed:
    """A sequence figure's numbers (:func:`sequence_numbers`) from its run file
    ``inputs["run"]``; ``params``: the config's sequence (its ``title`` and ``start``)."""
    ds = xr.load_dataset(inputs["run"])
    start = params.get("start", "")
    return Computed(sequence_numbers(ds, start), (ds, params.get("title", ""), start))


def sequence_numbers(ds: xr.Dataset, start: str = "") -> dict[str, Any]:
    """The numbers of a sequence's run file: per snapshot time the label, wall length and
    minority fraction of the nearest series sample (and the classifier's label of the
    snapshot itself), the run's parameters, t_reached and wall time; ``start``: how the run
    started, in words."""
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
    return {"start": start, "params": params, "snapshots": rows,
            "interface_growth": growth,
            "t_reached": float(a["t_reached"]), "wall_time": float(a["wall_time"]),
            "final_label": rows[-1]["label"],
            "labels_seen": sorted({pattern_name(int(c)) for c in ds["series_pattern"].values})}


def interface_growth(omega: float, gamma: float, b: float) -> dict[str, float]:
    """Largest transverse growth rate of the straight interface (corrected eq16) over
    k = 0..0.5, found by a root finder
    (:func:`~pglsolver.theory.interface_stability.transverse_maximum`), its k and
    1/lambda_max."""
    from pglsolver.theory.interface import interface_fd, transverse_maximum

    top = transverse_maximum(interface_fd(omega, gamma, b), 0.5, 26)
    return {"lam_max": top.lam_max, "k_max": top.k_max,
            "efold_time": 1.0 / top.lam_max if top.lam_max > 0 else None}


def _plain(v: Any) -> Any:
    if isinstance(v, np.generic):
        return v.item()
    return v


def phase(params: Mapping[str, Any], inputs: Mapping[str, Any]) -> Computed:
    """Fig. phase's numbers (:func:`phase_numbers`) from the cube ``inputs["cube"]``, drawn
    with its theory files ``inputs["theory"]``; ``params["source"]``: where the cube came
    from, in words."""
    from pglsolver.cube.read import open_cube

    with open_cube(inputs["cube"]) as ds:
        numbers = phase_numbers(ds, params["source"])
    return Computed(numbers, (inputs["cube"], list(inputs.get("theory", []))))


#: The settings of a Fig. phase cube (its attributes) that its table names.
PHASE_SETTINGS = ("L", "N", "dt", "t_end", "stepper", "steady_tol", "label_every")


def phase_numbers(ds: xr.Dataset, source: str) -> dict[str, Any]:
    """Class counts (per start) of a Fig. phase cube, where it came from and its settings
    (:data:`PHASE_SETTINGS`, those of its attributes it has)."""
    from pglsolver import decode_flags

    names = decode_flags(ds["pattern"]).load()
    counts: dict[str, dict[str, int]] = {}
    for init in ds["init"].values:
        sub = names.sel(init=init).values.ravel()
        vals, cnt = np.unique(sub.astype(str), return_counts=True)
        counts[str(init)] = {str(v): int(c) for v, c in zip(vals, cnt, strict=True)}
    settings = {k: _plain(ds.attrs[k]) for k in PHASE_SETTINGS if k in ds.attrs}
    return {"figure": "phase", "source": source, "study": str(ds.attrs.get("study", "")),
            "settings": settings, "inits": [str(i) for i in ds["init"].values],
            "points": int(names.size), "omega": [float(ds.omega.min()), float(ds.omega.max()),
                                                 int(ds.omega.size)],
            "gamma": [float(ds.gamma.min()), float(ds.gamma.max()), int(ds.gamma.size)],
            "counts": counts}  # fmt: skip


#: The largest resolution of a figure (dots per inch), as ``pgl plot --dpi``: a config's
#: ``plot.dpi`` and ``paper.dpi`` too (100000 dpi asks for terabytes of pixels).
MAX_DPI = 1200

#: Keys of a config's ``paper`` section (key: (type, default; None: required)).
PAPER_KEYS: dict[str, tuple[type | tuple[type, ...], Any]] = {
    "out": (str, DEFAULT_OUT),
    "page": (str, DEFAULT_PAGE),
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


#: The folders the paper's outputs may go to (relative to the working directory).
PAPER_ROOTS = ("docs", "results")


def check_paper_paths(cfg: Mapping[str, Any]) -> None:
    """``paper.out`` (a folder) and ``paper.page`` (a ``.md`` file) must lie inside
    :data:`PAPER_ROOTS` (relative, no ``..``), as ``results:`` inside results/; an existing
    page is replaced only when pglsolver wrote it (it starts with the page's title), an
    existing file is no folder. Raises :class:`ParameterError` naming the key and the value."""
    from pglsolver.paper.page import HEADER

    for key in ("out", "page"):
        value = cfg[key]
        p = Path(value)
        if p.is_absolute() or ".." in p.parts or len(p.parts) < 2 or p.parts[0] not in PAPER_ROOTS:
            raise ParameterError(
                f"paper.{key}", value, "must be inside docs/ or results/ (relative, no '..')"
            )
    out, page = Path(cfg["out"]), Path(cfg["page"])
    if out.is_file():
        raise ParameterError("paper.out", cfg["out"], "is a file; give a folder for the figures")
    if page.suffix != ".md":
        raise ParameterError("paper.page", cfg["page"], "must end in .md")
    if page.is_dir():
        raise ParameterError("paper.page", cfg["page"], "is a directory; give a .md file")
    if page.is_file():
        with open(page, encoding="utf-8", errors="replace") as fh:
            head = fh.read(len(HEADER.splitlines()[0]))
        if head != HEADER.splitlines()[0]:
            raise ParameterError(
                "paper.page", cfg["page"], "exists and is not a page pglsolver wrote (its first "
                f"line is not {HEADER.splitlines()[0]!r}); give another file",
            )  # fmt: skip


def paper_settings(config: Mapping[str, Any]) -> dict[str, Any]:
    """The validated ``paper`` section of a study config, defaults filled in (None when the
    config has none). Each sequence's run is checked as a RunSpec with its snapshot times
    (:func:`pglsolver.study.sequence.sequence_spec`); an error names the key path
    (``paper.sequences.interf_fig.run.gamma=...``)."""
    from pglsolver.paper.registry import FIGURES
    from pglsolver.study.limits import check_size, sequence_sizes
    from pglsolver.study.sequence import sequence_spec

    if "paper" not in config:
        return None
    allow = bool(config.get("allow_large"))
    cfg = _check(config["paper"], PAPER_KEYS, "paper")
    check_paper_paths(cfg)
    if not 20 <= cfg["dpi"] <= MAX_DPI:
        raise ParameterError("paper.dpi", cfg["dpi"], f"must be in 20..{MAX_DPI}")
    seqs = {}
    for name, seq in cfg["sequences"].items():
        where = f"paper.sequences.{name}"
        if name not in FIGURES or not FIGURES[name].configured:
            seqs_known = ", ".join(k for k, f in FIGURES.items() if f.configured)
            raise ParameterError(where, name, f"is not a sequence figure of the paper (one of "
                                 f"{seqs_known})")  # fmt: skip
        if not isinstance(seq, Mapping):
            raise ParameterError(where, seq, "must be a mapping")
        s = _check(seq, SEQUENCE_KEYS, where)
        try:
            spec = sequence_spec(s["run"], s["times"])
        except ParameterError as exc:
            sub = "times" if exc.field == "snapshot_times" else f"run.{exc.field}"
            raise ParameterError(f"{where}.{sub}", exc.value, exc.reason) from None
        if not s["series_every"] > 0:
            raise ParameterError(f"{where}.series_every", s["series_every"], "must be > 0")
        for key, value, n, limit in sequence_sizes(spec, s["times"], s["series_every"]):
            check_size(f"{where}.{key}", value, n, limit, allow_large=allow,
                       override="allow_large: true")  # fmt: skip
        seqs[name] = s
    cfg["sequences"] = seqs
    return cfg


def read_notes(path: str | os.PathLike | None) -> dict[str, str]:
    """The notes file of the page (YAML: figure label -> what its picture shows, written after
    looking at it; a study figure's: study name -> text, the note of the picture drawn from
    that study's cube); {} for None. An unknown label or a non-text note is refused, naming
    it."""
    from pglsolver.io import read_yaml_mapping
    from pglsolver.paper.registry import FIGURES

    if path is None:
        return {}
    notes = read_yaml_mapping(path, "paper.notes")
    for name, text in notes.items():
        if name not in FIGURES:
            raise ParameterError(f"paper.notes.{name}", text, "is not a figure of the paper")
        by_study = FIGURES[name].kind == "study" and isinstance(text, dict)
        texts = text.items() if by_study else [(None, text)]
        for study, t in texts:
            if not isinstance(t, str):
                where = f"paper.notes.{name}" + (f".{study}" if study is not None else "")
                raise ParameterError(where, t, "must be a string" + (
                    "" if FIGURES[name].kind != "study" else " or, for a study figure, a "
                    "mapping study -> string"))  # fmt: skip
    return notes
