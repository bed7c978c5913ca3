"""``pgl retry``: the one recovery command of a study, whatever went wrong.

After a crash or a kill, a changed setting, failed solves, or a bad or foreign file (a
truncated, empty or garbage ``state.nc`` or ``label.nc``, a label or a cube copied as a state
file, two points' files swapped, NaN fields, an older numerics_version, a truncated cube or
theory file), in order:

1. refuses to run while a live Snakemake holds the study (it would unlock it and write the
   same files twice: :mod:`pglsolver.study.owner` says who holds it); cancels the SLURM jobs
   that a killed one left queued or running and waits until they are gone
   (:mod:`pglsolver.study.slurm_jobs`);
2. checks every file of the study against the config (:func:`pglsolver.study.provenance.
   audit_study`: every setting that changes the fields, the point's coordinates, the file's
   kind, numerics_version) and moves each that does not match to
   ``<study>/quarantine/<time>/`` with its reason in ``reasons.txt`` (a bad state file takes
   its label and drift files along);
3. deletes the failure records of failed points (``--keep-failed`` keeps them); the records
   of not applicable points stay (their start does not exist: nothing to retry);
4. keeps every finished point that matches the config (:mod:`pglsolver.study.resume`: a
   batch that runs again links it back instead of solving it);
5. runs ``snakemake --unlock``, then ``snakemake --rerun-incomplete`` (``--forcerun merge``
   when a point lacks its state file): what was moved or deleted is made again, nothing else.

More Snakemake arguments: ``pgl retry CONFIG -- ARGS`` or ``--snakemake-args "ARGS"``.
"""

from __future__ import annotations

import argparse
import shlex
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pglsolver
from pglsolver.errors import ParameterError, PglError
from pglsolver.io import DRIFT_FILE, LABEL_FILE, STATE_FILE, Status, read_status, write_text_atomic


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl retry``."""
    p = subparsers.add_parser(
        "retry",
        help="finish a study after a crash, a kill, a changed setting or a bad file",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument(
        "config",
        nargs="+",
        help="study config(s), as given to --configfile; after `--`: Snakemake arguments",
    )
    p.add_argument("--cores", default="2", help="Snakemake --cores")
    p.add_argument(
        "-s",
        "--snakefile",
        type=Path,
        help="the workflow (default: ./Snakefile, else the one of the source tree pglsolver "
        "runs from)",
    )
    p.add_argument("--keep-failed", action="store_true", help="do not retry failed points")
    p.add_argument(
        "-n", "--dry-run", action="store_true", help="say what would run, change nothing"
    )
    p.add_argument(
        "--snakemake-args",
        default="",
        metavar="ARGS",
        help='more Snakemake arguments as one string, e.g. --snakemake-args="--keep-going" '
        "(default none; or give them after `--`)",
    )
    p.set_defaults(func=run, after=[])
    p.parse_known_args = _split_at_dashes(p.parse_known_args)  # type: ignore[method-assign]
    return p


def _split_at_dashes(parse: Any) -> Any:
    """``parse_known_args`` that hands the words after ``--`` to Snakemake (``after``)."""

    def parse_known_args(args: Any = None, namespace: Any = None) -> Any:
        words = list(sys.argv[1:] if args is None else args)
        tail: list[str] = []
        if "--" in words:
            i = words.index("--")
            words, tail = words[:i], words[i + 1 :]
        ns, rest = parse(words, namespace)
        ns.after = tail
        return ns, rest

    return parse_known_args


def snakefile(given: Path | None) -> Path:
    """The Snakefile to run: ``given`` (which must exist), else ./Snakefile, else the one
    next to pglsolver."""
    if given is not None:
        if not given.is_file():
            raise ParameterError("--snakefile", str(given), "no such file")
        return given
    shipped = Path(pglsolver.__file__).resolve().parents[1] / "Snakefile"
    for cand in (Path("Snakefile"), shipped):
        if cand.is_file():
            return cand
    raise ParameterError("--snakefile", None, "no ./Snakefile and none beside pglsolver (give -s)")


def quarantine(problems: list, study: Path, *, dry_run: bool = False) -> Path | None:
    """Move each problem's file (and a bad state's label and drift files) to
    ``<study>/quarantine/<time>/`` (same relative paths) with ``reasons.txt``; its folder."""
    from pglsolver.study.layout import StudyLayout

    if not problems:
        return None
    dest = StudyLayout(study).quarantine / time.strftime("%Y%m%dT%H%M%S")
    lines = []
    for p in problems:
        rel = p.path.relative_to(study)
        lines.append(f"{rel}: {p.reason}")
        if dry_run:
            continue
        moved = [p.path]
        if p.role == "state":
            moved += [p.path.with_name(n) for n in (LABEL_FILE, DRIFT_FILE)]
        for f in moved:
            if f.is_file():
                target = dest / f.relative_to(study)
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.move(str(f), str(target))
    if not dry_run:  # appended: the reasons of earlier retries stay
        reasons = dest / "reasons.txt"
        before = reasons.read_text() if reasons.is_file() else ""
        write_text_atomic(before + "\n".join(lines) + "\n", reasons)
    return dest


def prepare(cfg: dict, *, retry_failed: bool = True, dry_run: bool = False) -> dict[str, int]:
    """Quarantine the files that do not match the config, delete failure records
    (``retry_failed``) and keep every finished point; the counts ``{"finished", "failed",
    "not_applicable", "missing", "quarantined"}`` (failed and quarantined points are missing
    afterwards; not_applicable records stay: their start does not exist, a rerun changes
    nothing)."""
    from pglsolver.study import resume
    from pglsolver.study.config import grid, solve_params
    from pglsolver.study.layout import StudyLayout
    from pglsolver.study.provenance import audit_study

    layout = StudyLayout.of(cfg)
    study = layout.root
    problems = audit_study(cfg)
    where = quarantine(problems, study, dry_run=dry_run)
    for p in problems:
        print(f"quarantined {p}" if not dry_run else f"would quarantine {p}")
    if where is not None and not dry_run:
        print(f"(moved to {where}, reasons in {where / 'reasons.txt'})")
    bad_states = {p.path for p in problems if p.role == "state"}
    points = grid(cfg)
    counts = {"finished": 0, Status.FAILED: 0, Status.NOT_APPLICABLE: 0, "missing": 0,
              "quarantined": len(problems)}  # fmt: skip
    for state, point in zip(layout.point_files(points, STATE_FILE), points.to_dict("records"),
                            strict=True):  # fmt: skip
        if not state.is_file() or (dry_run and state in bad_states):
            counts["missing"] += 1
            continue
        status = read_status(state)["status"]
        if status == Status.FAILED:
            counts[Status.FAILED] += 1
            if retry_failed and not dry_run:
                for name in (STATE_FILE, LABEL_FILE, DRIFT_FILE):
                    (state.parent / name).unlink(missing_ok=True)
            continue
        counts[Status.NOT_APPLICABLE if status == Status.NOT_APPLICABLE else "finished"] += 1
        if not dry_run:  # not_applicable is final too
            resume.keep(state, solve_params(cfg, point))
    return counts


def _refuse_if_held(cfg: dict) -> None:
    """:class:`PglError` when a live Snakemake holds the study (who, and what to do)."""
    from pglsolver.study.layout import StudyLayout
    from pglsolver.study.owner import CLAIM, holder

    study = StudyLayout.of(cfg).root
    who = holder(study)
    if who is not None:
        raise PglError(
            f"study {cfg['study']} is held by {who}: pgl retry would unlock it and a second "
            "run would write the same files; wait for that run to end or stop it, then run "
            f"pgl retry again (if it is gone, remove {study / CLAIM})"
        )


def _cancel_leftover_jobs(cfg: dict, *, dry_run: bool) -> None:
    """Cancel the cluster jobs a killed Snakemake left on the study (say which, or would)."""
    from pglsolver.study.layout import StudyLayout
    from pglsolver.study.slurm_jobs import cancel_leftover_jobs

    jobs = cancel_leftover_jobs(StudyLayout.of(cfg).root, dry_run=dry_run)
    if jobs:
        listed = ", ".join(f"{j} ({state.lower()})" for j, state in jobs.items())
        verb = "would cancel" if dry_run else "cancelled"
        print(f"{cfg['study']}: {verb} {len(jobs)} SLURM jobs of the interrupted run: {listed}")


def _refuse_if_read_only(cfg: dict) -> None:
    """A study whose folders cannot be written is named as such (not one of its files)."""
    import os

    from pglsolver.errors import OutputPathError
    from pglsolver.study.layout import StudyLayout

    layout = StudyLayout.of(cfg)
    for d in (layout.root, layout.runs):
        if d.is_dir() and not os.access(d, os.W_OK | os.X_OK):
            raise OutputPathError(
                "results", str(d), "is not writable: pgl retry rewrites the study there "
                "(chmod -R u+w it, or copy the study to a writable folder)",
            )  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Check the holder, prepare the run directories, unlock, rerun; Snakemake's exit code."""
    from pglsolver.study.config import load_config

    configs = list(map(str, args.config))
    sf = snakefile(args.snakefile)
    cfg = load_config(configs)
    _refuse_if_held(cfg)
    _refuse_if_read_only(cfg)
    _cancel_leftover_jobs(cfg, dry_run=args.dry_run)
    counts = prepare(cfg, retry_failed=not args.keep_failed, dry_run=args.dry_run)
    holes = counts["missing"] + (0 if args.keep_failed else counts[Status.FAILED])
    failed, na = counts[Status.FAILED], counts[Status.NOT_APPLICABLE]
    print(
        f"{cfg['study']}: {counts['finished']} finished points kept, {failed} failed "
        f"({'kept' if args.keep_failed else 'retried'}), {counts['missing']} without a state "
        f"file, {na} not applicable (kept: their start does not exist), "
        f"{counts['quarantined']} files quarantined (made again)"
    )
    # -P: Snakemake plans with this pglsolver, not a source tree in the working directory
    base = [sys.executable, "-P", "-m", "snakemake", "-s", str(sf), "--configfile", *configs]
    extra = shlex.split(args.snakemake_args) + list(args.after)
    cmds = [[*base, "--unlock"]]
    main_cmd = [*base, "--cores", str(args.cores), "--rerun-incomplete", *extra]
    if holes:
        main_cmd += ["--forcerun", "merge"]
    cmds.append(main_cmd)
    if args.dry_run:
        for c in cmds:
            print(" ".join(c))
        return 0
    for c in cmds:
        rc = subprocess.run(c, check=False).returncode
        if rc:
            return rc
    return 0
