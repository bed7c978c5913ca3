"""The functions the workflow's rules and the ``pgl`` CLI call: one per stage of a study.

``solve_point`` → ``state.nc`` (or a failure record at the same path), ``classify_point`` →
``label.nc``, ``drift_point`` → ``drift.nc``, ``theory_file`` → ``theory/b~<b>.nc``,
``merge_study`` → ``cube.nc``. Each writes its output atomically, so a killed job leaves either
no file or a complete one. The job entry point the rules run, and the figure jobs (figures are
the layer above study), are in :mod:`pglsolver.cli.job`.

Imports of the solver, classifier, theory and of the study's config and cube (Snakemake's
Paramspace) are made inside the functions that use them: a per-point job imports only what its
stage needs (seconds saved per thousand jobs).
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pglsolver import NUMERICS_VERSION, __version__
from pglsolver._lazy import lazy_import
from pglsolver.analysis.patterns import NOT_RUN, flag_attrs, pattern_code
from pglsolver.errors import InapplicableStart, PglError
from pglsolver.io import (
    CONVENTIONS,
    LABEL_ENCODING,
    RECORD_STATUSES,
    Status,
    clean_attrs,
    drift_record,
    failure_record,
    field_of,
    history_line,
    not_run_label,
    read_status,
    remove_stale_temporaries,
    write_atomic,
)
from pglsolver.timing import point_line

xr = lazy_import("xarray")  # imported on first use: runs step before it loads

log = logging.getLogger(__name__)

#: The environment variable through which a study's plan (the Snakemake process) names the
#: pglsolver its jobs must import: ``<package folder>|<version>|<numerics_version>``.
PLAN_ENV = "PGLSOLVER_PLANNED"


def plan_stamp() -> str:
    """The :data:`PLAN_ENV` value of this pglsolver (what a job compares with its own)."""
    import pglsolver

    return f"{Path(pglsolver.__file__).resolve().parent}|{__version__}|{NUMERICS_VERSION}"


def check_plan(environ: Mapping[str, str] | None = None) -> None:
    """Refuse to run a job under another pglsolver than the one that planned the study.

    ``PGLSOLVER_PLANNED`` (set by ``workflow/rules/common.smk``) names the planner's package
    folder (``*``: any, a conda environment's own install), version and numerics_version; a
    job that imported another copy (a source tree
    in the working directory beside an installed package, an install not redone after a
    numerics change) raises :class:`~pglsolver.errors.PglError` naming both. Without the
    variable (a job run by hand) nothing is checked.
    """
    want = (os.environ if environ is None else environ).get(PLAN_ENV)
    if not want:
        return
    have = plan_stamp()
    w, h = want.split("|"), have.split("|")
    if w[0] == "*":  # a conda environment's own install: its version must match, not its folder
        h[0] = "*"
    if w != h:
        raise PglError(
            f"this job imported pglsolver {h[1]} (numerics_version {h[2]}) from {h[0]}, but "
            f"the study was planned with pglsolver {w[1]} (numerics_version {w[2]}) from "
            f"{w[0]}: run Snakemake with the interpreter of the pglsolver you mean, or "
            "reinstall it (pip install -e .) so that both are the same"
        )


def solve_point(params: Mapping[str, Any], out: str | os.PathLike) -> dict[str, Any]:
    """Solve one grid point (the flat :class:`~pglsolver.numerics.params.RunSpec` mapping).

    A blow-up, bad parameters or another :class:`~pglsolver.errors.PglError` (or a floating
    point error) does not raise: ``out`` then holds a failure record (attributes
    ``status="failed"``, ``failure_reason``), so the workflow sees its output and goes on. A
    start that does not exist at the point (:class:`~pglsolver.errors.InapplicableStart`: a
    start built from the flat states where s ≤ 1) leaves the same record with
    ``status="not_applicable"``: nothing failed.
    Returns ``{"status", "t_reached", "wall_time"}`` (plus ``failure_reason`` without a state).
    """
    return _solve(params, out)[0]


def _solve(params: Mapping[str, Any], out: str | os.PathLike) -> tuple[dict[str, Any], Any, Any]:
    """:func:`solve_point`'s info, the run Dataset it wrote to ``out`` (None where it wrote
    a failure record) and the features of its last in-run label (None: none), which the
    final label reuses where they are of the state the run ended in."""
    from pglsolver.numerics.params import RunSpec
    from pglsolver.numerics.solver import run

    remove_stale_temporaries(out)
    t0 = time.perf_counter()
    try:
        _check_chained_start(params)
        spec = RunSpec.from_dict(params)
        trackers = []
        if spec.numerics.label_every is not None:
            # the label-stability stop; its classifier (and scipy.fft) is imported only then,
            # about 0.2 s CPU saved per solve job of a study without it
            from pglsolver.analysis.convergence import trackers_for

            trackers = trackers_for(spec)
        ds = run(spec, out=out, trackers=trackers)
    except InapplicableStart as exc:  # nothing failed: the start does not exist here
        err, status, wall = exc, Status.NOT_APPLICABLE.value, time.perf_counter() - t0
        log.info("not solved: the start does not exist here: %s", exc)
    except (PglError, ArithmeticError) as exc:
        err, status, wall = exc, Status.FAILED.value, time.perf_counter() - t0
        log.warning("solve failed after %.2f s: %s: %s", wall, type(exc).__name__, exc)
    else:
        info = {k: ds.attrs.get(k) for k in ("status", "t_reached", "wall_time")}
        log.info("solve %s: t_reached=%s wall_time=%s", *info.values())
        wall = float(ds.attrs.get("wall_time", math.nan))
        info["label_wall_time"] = float(ds.attrs.get("label_wall_time", 0.0))
        info["write_time"] = time.perf_counter() - t0 - wall  # the run file and its dataset
        return info, ds, (trackers[0].last_features if trackers else None)
    write_atomic(failure_record(params, err, wall, status=status), out)
    return {"status": status, "t_reached": float("nan"), "wall_time": wall,
            "failure_reason": str(err)}, None, None  # fmt: skip


def _check_chained_start(params: Mapping[str, Any]) -> None:
    """A sweep point continued from its predecessor's file: when that point was not
    applicable (its start does not exist, s ≤ 1), neither is this one
    (:class:`~pglsolver.errors.InapplicableStart`: recorded ``not_applicable``, never
    ``failed`` and retried)."""
    init = params.get("init")
    if not isinstance(init, str) or not init.endswith(".nc") or not Path(init).is_file():
        return
    try:
        st = read_status(init)
    except (OSError, ValueError):
        return  # the solve says what is wrong with it
    if st["status"] == Status.NOT_APPLICABLE:
        raise InapplicableStart(
            "init", init, f"continues a point whose start does not exist ({st['failure_reason']})"
        )


def solve_batch(
    runs: Sequence[Mapping[str, Any]],
    outs: Sequence[str | os.PathLike],
    labels: Sequence[str | os.PathLike] | None = None,
    settings: Mapping[str, Any] | None = None,
    drifts: Sequence[str | os.PathLike] | None = None,
) -> list[dict[str, Any]]:
    """:func:`solve_point` for each (params, out) pair in one process (imports made once), and
    with ``labels`` each point's label file right after its solve (:func:`classify_point`,
    the classifier ``settings``), with ``drifts`` its drift file (:func:`drift_point`).

    Each point is written as soon as it is solved and kept; a rerun of the batch (interrupted,
    grown, regrouped, with a stale point or other classifier settings) links the points whose
    kept solve matches their parameters back instead of solving them again, and their kept
    labels where the classifier and its settings are the same (:mod:`pglsolver.study.resume`).
    Each point's times go to the log (:data:`pglsolver.timing.POINT_LINE`).
    """
    from pglsolver.study import resume

    for name, files in (("state", outs), ("label", labels), ("drift", drifts)):
        if files is not None and len(files) != len(runs):
            raise ValueError(f"{len(runs)} parameter sets for {len(files)} {name} files")
    from pglsolver.io import write_text_atomic
    from pglsolver.study.provenance import RECHECK_FILE, RECHECK_KEY

    full = None
    if labels is not None:
        import json

        from pglsolver.analysis.settings import ClassifierSettings

        full = json.loads(ClassifierSettings(**dict(settings or {})).as_json())
    infos = []
    for i, (params, out) in enumerate(zip(runs, outs, strict=True)):
        params = dict(params)
        mark = params.pop(RECHECK_KEY, None)  # not a run parameter: the plan's recheck mark
        if mark is not None:  # kept, so the plan gives the same mark once the point is right
            write_text_atomic(str(mark), Path(out).with_name(RECHECK_FILE))
        solved = known = None
        if resume.reuse(out, params):
            info = read_status(out)
        else:
            log.info("batch: solving %s", out)
            info, solved, known = _solve(params, out)
            resume.keep(out, params)
        classify_s = math.nan
        if labels is not None:
            t = time.perf_counter()
            if not resume.reuse_label(labels[i], params, full):
                classify_point(out, labels[i], settings, solved=solved, known=known)
                resume.keep_label(labels[i], params, full)
            classify_s = time.perf_counter() - t
        if drifts is not None:
            drift_point(out, drifts[i])
        if "write_time" in info:  # solved here, not reused
            log.info(point_line(out, float(info["wall_time"]), info["label_wall_time"],
                                info["write_time"], classify_s))  # fmt: skip
        infos.append(info)
    return infos


def classify_point(
    state: str | os.PathLike,
    out: str | os.PathLike,
    settings: Mapping[str, Any] | None = None,
    solved: Any = None,
    known: Any = None,
) -> str:
    """Classify a state file into the label file ``out``; returns the pattern name.

    A failure record (``failed`` or ``not_applicable``) gets a ``not_run`` label with its
    status and reason without calling the classifier. ``solved``: the run Dataset this process
    has just written to ``state`` (:func:`solve_batch`), classified as it is in memory, the
    same label without reading the file back (two opens, ~40 ms a point); ``known``: the
    features of its last in-run label (:func:`pglsolver.analysis.classify.classify`'s), the
    same label computing only what they lack.
    """
    from pglsolver.analysis.classify import ClassifierSettings, classify_file, classify_run

    remove_stale_temporaries(out)
    cs = ClassifierSettings(**dict(settings or {}))
    if solved is not None:
        label = classify_run(solved, *field_of(solved, state), out=out, settings=cs,
                             known=known)  # fmt: skip
    else:
        st = read_status(state)
        if st["status"] in RECORD_STATUSES:
            from pglsolver.io import read_header
            from pglsolver.study.run_record import file_params

            kind, attrs, _ = read_header(state)
            record = not_run_label(
                st["failure_reason"], pattern_code(NOT_RUN), flag_attrs(), status=st["status"],
                params=file_params(kind, attrs),
            )  # fmt: skip
            write_atomic(record, out, encoding=LABEL_ENCODING)
            return NOT_RUN
        label = classify_file(state, out=out, settings=cs)
    log.info("classified %s as %s (confidence %.3f)", state, label.pattern, label.confidence)
    return label.pattern


def classify_batch(
    states: Sequence[str | os.PathLike],
    outs: Sequence[str | os.PathLike],
    settings: Mapping[str, Any] | None = None,
) -> list[str]:
    """:func:`classify_point` for each (state, out) pair in one process."""
    if len(states) != len(outs):
        raise ValueError(f"{len(states)} state files for {len(outs)} outputs")
    return [classify_point(s, o, settings) for s, o in zip(states, outs, strict=True)]


def drift_point(state: str | os.PathLike, out: str | os.PathLike) -> float:
    """Interface velocity of a run (:func:`pglsolver.analysis.drift.interface_velocity`).

    ``out`` holds scalars ``v`` and ``v_stderr``; where the run cannot give a velocity (a failure
    record, not two straight interfaces, ...) both are NaN and the attribute ``drift_reason``
    says why. Returns v.
    """
    from pglsolver.analysis.drift import DriftDataError, interface_velocity

    remove_stale_temporaries(out)
    reason = ""
    v = se = float("nan")
    st = read_status(state)
    if st["status"] in RECORD_STATUSES:
        reason = f"no run: {st['failure_reason']}"
    else:
        try:
            v, se = interface_velocity(state)
        except DriftDataError as exc:
            reason = str(exc)
    if reason:
        log.warning("no drift velocity for %s: %s", state, reason)
    else:
        log.info("drift velocity of %s: v = %.6g +- %.2g", state, v, se)
    write_atomic(drift_record(v, se, reason), out)
    return float(v)


def theory_file(
    omega: Sequence[float] | np.ndarray, b: float, out: str | os.PathLike, line7_points: int = 9
) -> Path:
    """Write the phase-diagram lines 1–7 at ``b`` over ``omega`` (see pglsolver.theory)."""
    from pglsolver.theory.sampling import sampled_phase_lines

    ds = sampled_phase_lines(np.asarray(omega, dtype=float), float(b), line7_points)
    ds.attrs = clean_attrs(
        {
            "Conventions": CONVENTIONS,
            **ds.attrs,
            "b": float(b),
            "pglsolver_version": __version__,
            "history": history_line("pglsolver.study.jobs.theory_file"),
        }
    )
    return write_atomic(ds, out)


def merge_study(
    config: Mapping[str, Any],
    out: str | os.PathLike,
    points_out: str | os.PathLike | None = None,
    *,
    drop_points: bool | None = None,
    workers: int = 1,
) -> xr.Dataset:
    """Merge every point's state and label file of a study into the cube ``out``, the files
    read by ``workers`` processes (the same cube for any number).

    ``points_out``: also the point-indexed form (see :func:`pglsolver.cube.merge.merge`). With
    ``analysis.drift`` the drift files give ``v`` and ``v_stderr``. Before anything is written
    (:mod:`pglsolver.study.provenance`): every state file must have been computed with the
    config's settings and this ``numerics_version`` (else the merge is refused), and solved
    points in ``runs/`` the config does not list (a refinement round left out) are refused
    unless ``drop_points`` (default: the config's ``cube.drop_points``). The cube's settings
    attributes are those read from the state files; a point without a state file is
    ``not_run`` with the reason.
    """
    import yaml

    from pglsolver.cube.merge import merge
    from pglsolver.study.config import MODEL_KEYS, grid
    from pglsolver.study.layout import StudyLayout, UnlistedPointsError
    from pglsolver.study.provenance import check_states

    points = grid(config)
    layout = StudyLayout.of(config)
    runs = layout.runs
    if drop_points is None:
        drop_points = bool(config["cube"].get("drop_points", False))
    try:
        unlisted = layout.check_unlisted(points, drop_points)
    except UnlistedPointsError as exc:
        raise UnlistedPointsError(f"merge: {exc}") from None
    if unlisted:
        log.warning("merge: leaving out %d solved points not in the config", len(unlisted))
    settings = check_states(config, points, runs, workers)
    for side in ("L", "N"):  # a square box and mesh: also as the config writes them
        if side + "x" in settings and settings[side + "x"] == settings.get(side + "y"):
            settings[side] = settings[side + "x"]
    model = config["model"]
    attrs = {
        "study": config["study"],
        "model": model["name"],
        **{k: model[k] for k in MODEL_KEYS[model["name"]]},
        **settings,
        "numerics_version": settings.get("numerics_version", "none"),
        "study_config": yaml.safe_dump(dict(config), sort_keys=False),
    }
    return merge(
        points,
        runs,
        out,
        fields=config["cube"]["fields"],
        attrs=attrs,
        drift=config["analysis"]["drift"],
        points_out=points_out,
        workers=workers,
    )
