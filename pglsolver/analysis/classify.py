"""Automatic label of a final state: the pattern class, a confidence, and the features behind it.

:func:`classify` computes the features (:class:`pglsolver.analysis.features.FieldFeatures`: those
of :func:`~pglsolver.analysis.features.extract_features`, and of
:func:`pglsolver.analysis.amplitude.amplitude_features` when the run's ω, γ are known) and
applies the decision rules (:func:`pglsolver.analysis.rules.decide`, settings
:class:`ClassifierSettings`); :func:`classify_file` labels a run file and writes its CF label
file (:func:`label_dataset`), stamped with :data:`CLASSIFIER_VERSION`.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from pglsolver.analysis.features import FEATURE_INFO, FieldFeatures
from pglsolver.analysis.patterns import PATTERN_FLAGS, flag_attrs, pattern_code
from pglsolver.analysis.rules import ClassifierSettings, Label, decide
from pglsolver.analysis.settings import CLASSIFIER_VERSION
from pglsolver.io import (
    CONVENTIONS,
    Status,
    clean_attrs,
    history_line,
    read_psi,
    write_atomic,
)
from pglsolver.numerics.models import DEFAULT_MODEL, is_eq1
from pglsolver.theory.linear import flat_state

__all__ = [
    "CLASSIFIER_VERSION",
    "ClassifierSettings",
    "Label",
    "classify",
    "classify_file",
    "classify_run",
    "converged",
    "decide",
    "label_dataset",
    "label_path",
    "theory_point",
    "theta_from_attrs",
]




def converged(attrs: dict[str, Any]) -> bool:
    """Whether a run reached its stop criterion: its ``status`` attribute is "ok" (a file without
    a status, or provisional / not_converged, is not known to be converged)."""
    return str(attrs.get("status", "")) == Status.OK


def theory_point(attrs: dict[str, Any]) -> tuple[float, float, float | None] | None:
    """(ω, γ, b) of a plain eq1 run from its attributes, for the flat-state features; else None.

    None for another model (``model`` not pgle; a file without ``model`` counts as eq1), a
    non-local term (``eps`` ≠ 0) or a subharmonic drive (``q`` ≠ 0), which shift the flat states,
    and when ω or γ is missing or not a finite number. A NaN eps or q counts as absent (0); b is
    None when unknown.
    """
    if not is_eq1(str(attrs.get("model", DEFAULT_MODEL))):
        return None
    try:
        shifts = [float(attrs.get(k, 0.0)) for k in ("eps", "q")]
        omega, gamma = float(attrs["omega"]), float(attrs["gamma"])
    except (KeyError, TypeError, ValueError):
        return None
    if any(np.isfinite(x) and x != 0.0 for x in shifts):  # NaN: not recorded, i.e. absent
        return None
    if not (np.isfinite(omega) and np.isfinite(gamma)):
        return None
    try:
        b = float(attrs["b"])
    except (KeyError, TypeError, ValueError):
        b = None
    return omega, gamma, (b if b is not None and np.isfinite(b) else None)


def classify(
    psi: np.ndarray,
    box: tuple[float, float],
    *,
    theta: float | None = None,
    omega: float | None = None,
    gamma: float | None = None,
    b: float | None = None,
    settings: ClassifierSettings | None = None,
    lazy: bool = False,
    known: FieldFeatures | None = None,
) -> Label:
    """Label the pattern of a complex field ψ (Ny, Nx) on the periodic box ``box = (Lx, Ly)``.

    Parameters
    ----------
    psi
        Final field. Must be finite.
    box
        Box size (Lx, Ly) in the model's length units.
    theta
        Phase of the flat states, θ = ½ atan2(ω, s), if the parameters are known; it only fixes
        which phase is called "+" (the axis is estimated from the field). Taken from ω, γ
        when omitted.
    omega, gamma, b
        The eq1 parameters of the run, if known (:func:`theory_point`): the pattern is then
        measured against the flat-state amplitude (roll vs domain pattern). Without them the
        label rests on the field alone and a stripes/labyrinth label gets a lower confidence.
    settings
        Thresholds; defaults to ``ClassifierSettings()``.
    lazy
        Compute only the features the rules read on the way to the label (the label and its
        confidence are the same); ``label.features`` is then the mapping
        (:class:`~pglsolver.analysis.features.FieldFeatures`) that computes any other feature
        when it is read. Default: every feature, as a dict.
    known
        Features computed before, e.g. by the last in-run label of the run that ended in ψ
        (:class:`~pglsolver.analysis.convergence.LabelStability`): used, with what they hold,
        where they describe this very ψ, box, phase, settings and point
        (:meth:`~pglsolver.analysis.features.FieldFeatures.describes`), else ignored. The label
        and every feature are the same either way.
    """
    st = settings or ClassifierSettings()
    psi = np.asarray(psi)
    if psi.ndim != 2 or min(psi.shape) < 8:
        raise ValueError(f"psi has shape {psi.shape}; a 2-D field of at least 8 x 8 is needed")
    if not np.all(np.isfinite(psi)):
        raise ValueError("psi contains NaN or infinite values")
    if (omega is None) != (gamma is None):
        raise ValueError(f"omega={omega!r}, gamma={gamma!r}: give both or neither")
    if theta is None and omega is not None:
        theta = theta_from_attrs({"omega": omega, "gamma": gamma})
    point = (omega, gamma, b)
    if known is not None and known.describes(psi, box, theta, st, point):
        feats = known
    else:
        feats = FieldFeatures(psi, box, theta=theta, settings=st, amplitude=point)
    with np.errstate(all="ignore"):
        label = decide(feats, box, st)
        if not lazy:
            label.features = feats.as_dict()
    return label


def theta_from_attrs(attrs: dict[str, Any]) -> float | None:
    """θ = ½ atan2(ω, s) of the flat states from run attributes, or None (unknown / s ≤ 1).

    θ of :func:`pglsolver.theory.linear.flat_state` (eq1, eq2a).
    """
    try:
        omega, gamma = float(attrs["omega"]), float(attrs["gamma"])
        return flat_state(omega, gamma)[1]
    except (KeyError, TypeError, ValueError):  # TheoryError is a ValueError
        return None


def label_path(path: str | os.PathLike) -> Path:
    """The label file next to a run file: ``run.nc`` → ``run.label.nc``."""
    p = Path(path)
    return (
        p.with_name(p.stem + ".label.nc")
        if p.suffix == ".nc"
        else p.with_name(p.name + ".label.nc")
    )


def label_dataset(
    label: Label, attrs: dict[str, Any], settings: ClassifierSettings | None = None
) -> xr.Dataset:
    """The CF label Dataset: int8 flag ``pattern``, ``confidence``, ``converged``, features.

    ``attrs`` are the run file's global attributes (parameters), copied into the label file;
    ``settings`` (default ``ClassifierSettings()``), the ones the label was decided with, are
    recorded whole as ``classifier_settings`` (JSON) beside ``classifier_version``.
    """
    data: dict[str, tuple] = {
        "pattern": ((), np.int8(pattern_code(label.pattern)), flag_attrs()),
        "confidence": ((), np.float64(label.confidence),
                       {"long_name": "confidence of the pattern label", "units": "1",
                        "valid_range": np.array([0.0, 1.0])}),
        "converged": ((), np.int8(converged(attrs)),
                      {"long_name": "run converged: status attribute of the run file is ok",
                       "flag_values": np.array([0, 1], dtype=np.int8),
                       "flag_meanings": "not_converged converged"}),
    }  # fmt: skip
    for name, value in label.features.items():
        long_name, units = FEATURE_INFO.get(name, (name, "1"))
        data[f"feature_{name}"] = ((), np.float64(value), {"long_name": long_name, "units": units})
    run_attrs = {k: v for k, v in attrs.items() if k not in ("Conventions", "history", "title")}
    # the Dataset in one go: one merge of all variables (~1 ms), not one per variable (~35 ms)
    return xr.Dataset(
        data,
        attrs=clean_attrs(
            {
                "Conventions": CONVENTIONS,
                "title": "pattern label of a pglsolver run",
                "history": history_line("pgl classify"),
                "label_reason": label.reason,
                "classifier_version": CLASSIFIER_VERSION,
                "classifier_settings": (settings or ClassifierSettings()).as_json(),
                "label_patterns": " ".join(PATTERN_FLAGS),
                **{f"run_{k}" if k in ("source",) else k: v for k, v in run_attrs.items()},
            }
        ),
    )


def classify_file(
    path: str | os.PathLike,
    *,
    out: str | os.PathLike | None = None,
    settings: ClassifierSettings | None = None,
) -> Label:
    """Classify a run file (or plain psi file) and write its label file atomically.

    The label file goes to ``out``, by default next to the run file (``run.label.nc``). Raises
    :class:`pglsolver.errors.RunFileError` for a file that is not a readable run/psi file.
    """
    ds, psi, box = read_psi(path)
    return classify_run(ds, psi, box, out=out if out is not None else label_path(path),
                        settings=settings)  # fmt: skip


def classify_run(
    ds: xr.Dataset,
    psi: np.ndarray,
    box: tuple[float, float],
    *,
    out: str | os.PathLike,
    settings: ClassifierSettings | None = None,
    known: FieldFeatures | None = None,
) -> Label:
    """:func:`classify_file` of a run Dataset already in memory (its field ``psi``, ``box``:
    :func:`pglsolver.io.field_of`), e.g. the one a solve just wrote: the same label file
    without reading the run file back. ``known``: as for :func:`classify` (the solve's last
    in-run features, so that its final label computes only what they lack)."""
    attrs = dict(ds.attrs)
    point = theory_point(attrs)
    if point is None:
        label = classify(psi, box, theta=theta_from_attrs(attrs), settings=settings, known=known)
    else:
        omega, gamma, b = point
        label = classify(psi, box, omega=omega, gamma=gamma, b=b, settings=settings,
                         known=known)  # fmt: skip
    label.features["converged"] = float(converged(attrs))
    write_atomic(label_dataset(label, attrs, settings), out)
    return label
