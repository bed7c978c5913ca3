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
   when a point lacks its state or label file, and the figures' rules when a theory file is
   missing): what was moved or deleted is made again, nothing else.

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

#: ``pgl retry --help``: what it does, for users.
DESCRIPTION = """\
Finish a study after a crash or a kill, a changed setting, failed solves, or a bad or foreign
file (a truncated, empty or garbage state.nc or label.nc, a file of another point or kind, NaN
fields, an older numerics_version, a truncated cube or theory file). In order it:

1. refuses to run while a live Snakemake holds the study (it would write the same files);
2. checks every file of the study against the config and moves each one that does not match
   to <results>/<study>/quarantine/<time>/, with its reason in reasons.txt (a bad state file
   takes its label and drift files along);
3. deletes the failure records of failed points (--keep-failed keeps them); not applicable
   points stay (their start does not exist there: nothing to retry);
4. keeps every finished point that matches the config (a batch that runs again links it
   back instead of solving it again);
5. runs snakemake --unlock, then snakemake --rerun-incomplete: what was moved or deleted is
   made again, nothing else.

It plans and audits with the pglsolver it runs from (it says which) and refuses a Snakefile
beside a pglsolver of another numerics_version. More Snakemake arguments: pgl retry CONFIG
-- ARGS, or --snakemake-args "ARGS"."""


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl retry``."""
    p = subparsers.add_parser(
        "retry",
        help="finish a study after a crash, a kill, a changed setting or a bad file",
        description=DESCRIPTION,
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


#: How `pgl retry` starts Snakemake: with this pglsolver imported first (``-P``: never a source
#: tree in the working directory), so that the workflow plans with the pglsolver that audits,
#: even where the Snakefile's folder (which Snakemake puts first on sys.path) holds another.
SNAKEMAKE_MAIN = ("import sys, pglsolver; from snakemake.cli import main; "
                  "sys.argv[0] = 'snakemake'; main()")  # fmt: skip


def one_pglsolver(sf: Path) -> str:
    """The pglsolver that plans and audits the study (this one), as a line to print; refuses
    (:class:`PglError`) a Snakefile whose folder holds a pglsolver of another numerics_version
    (a checkout not reinstalled), whose rules belong to that version."""
    import re

    ours = Path(pglsolver.__file__).resolve().parent
    stamp = f"pglsolver {pglsolver.__version__} (numerics_version {pglsolver.NUMERICS_VERSION})"
    theirs = sf.resolve().parent / "pglsolver"
    init = theirs / "__init__.py"
    if init.is_file() and theirs.resolve() != ours:
        m = re.search(r"^NUMERICS_VERSION\s*=\s*[\"']([^\"']*)[\"']", init.read_text(), re.M)
        found = m.group(1) if m else "unknown"
        if found != str(pglsolver.NUMERICS_VERSION):
            raise PglError(
                f"the Snakefile {sf} belongs to the checkout {theirs.parent}, whose pglsolver "
                f"has numerics_version {found}, but this pgl is {stamp} from {ours}: the study "
                "would be planned with one and audited with the other (every point solved "
                f"again at every retry); install that checkout (pip install -e {theirs.parent}) "
                "or give -s the Snakefile of this one"
            )
    return f"pgl retry: planning and auditing with {stamp} from {ours}"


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
    problems = audit_study(cfg, keep=not dry_run)  # a dry run writes nothing
    where = quarantine(problems, study, dry_run=dry_run)
    for p in problems:
        print(f"quarantined {p}" if not dry_run else f"would quarantine {p}")
    if where is not None and not dry_run:
        print(f"(moved to {where}, reasons in {where / 'reasons.txt'})")
    bad_states = {p.path for p in problems if p.role == "state"}
    points = grid(cfg)
    bad_labels = {p.path for p in problems if p.role == "label"}
    counts = {"finished": 0, Status.FAILED: 0, Status.NOT_APPLICABLE: 0, "missing": 0,
              "unlabelled": 0, "quarantined": len(problems),
              "no_theory": len(missing_theory(cfg, {p.path for p in problems}))}  # fmt: skip
    for state, point in zip(layout.point_files(points, STATE_FILE), points.to_dict("records"),
                            strict=True):  # fmt: skip
        if not state.is_file() or (dry_run and state in bad_states):
            counts["missing"] += 1
            continue
        label = state.with_name(LABEL_FILE)
        if not label.is_file() or (dry_run and label in bad_labels):
            counts["unlabelled"] += 1  # Snakemake alone would not classify it again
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


def missing_theory(cfg: dict, gone: set[Path] = frozenset()) -> list[Path]:
    """The theory files of the study (eq1's lines, one per b) that are missing or in
    ``gone`` (quarantined)."""
    from pglsolver.study.config import axis_values
    from pglsolver.study.layout import StudyLayout
    from pglsolver.study.schema import has_eq1_lines

    if not has_eq1_lines(cfg["model"]["name"]):
        return []
    layout = StudyLayout.of(cfg)
    files = [layout.theory_file(b) for b in axis_values(cfg, "b")]
    return [f for f in files if not f.is_file() or f in gone]


def theory_readers(cfg: dict) -> list[str]:
    """The rules of the study that read its theory files (workflow/rules/plot.smk, studies.smk):
    forced when one is missing, since Snakemake alone does not make a missing input of an
    up-to-date figure again (a paper study's figures: none forced)."""
    from pglsolver.study.config import axis_values

    if "paper" in cfg:
        return []
    atlas = len(axis_values(cfg, "b")) > 1 and "gamma" in cfg["grid"]
    return ["phase_diagram", *["hysteresis_plot"] * bool(cfg["hysteresis"]["enabled"]),
            *["atlas_plot"] * atlas]  # fmt: skip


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


def _remove_stale_temporaries(cfg: dict) -> None:
    """What killed writers left in the study folder (a figure that the rerun finds up to
    date is not written again, so its writer's temporary would stay)."""
    from pglsolver.atomic import remove_stale_temporaries_under
    from pglsolver.study.layout import StudyLayout

    root = StudyLayout.of(cfg).root
    if root.is_dir() and (stale := remove_stale_temporaries_under(root)):
        print(f"removed {len(stale)} temporaries of killed writers (e.g. {stale[0]})")


def run(args: argparse.Namespace) -> int:
    """Check the holder, prepare the run directories, unlock, rerun; Snakemake's exit code."""
    from pglsolver.study.config import load_config

    configs = list(map(str, args.config))
    sf = snakefile(args.snakefile)
    which = one_pglsolver(sf)
    cfg = load_config(configs)
    _refuse_if_held(cfg)
    if not args.dry_run:  # a dry run changes nothing: a read-only study can be looked at
        _refuse_if_read_only(cfg)
        _remove_stale_temporaries(cfg)
    _cancel_leftover_jobs(cfg, dry_run=args.dry_run)
    counts = prepare(cfg, retry_failed=not args.keep_failed, dry_run=args.dry_run)
    # a missing state or label file, or theory file, whose readers are up to date is not made
    # again by Snakemake alone ("Nothing to be done"): their readers are forced to run
    holes = counts["missing"] + counts["unlabelled"] + (
        0 if args.keep_failed else counts[Status.FAILED])  # fmt: skip
    failed, na = counts[Status.FAILED], counts[Status.NOT_APPLICABLE]
    print(
        f"{cfg['study']}: {counts['finished']} finished points kept, {failed} failed "
        f"({'kept' if args.keep_failed else 'retried'}), {counts['missing']} without a state "
        f"file, {na} not applicable (kept: their start does not exist), "
        f"{counts['unlabelled']} without a label file, "
        f"{counts['quarantined']} files quarantined (made again)"
    )
    print(which)
    base = [sys.executable, "-P", "-c", SNAKEMAKE_MAIN, "-s", str(sf), "--configfile", *configs]
    extra = shlex.split(args.snakemake_args) + list(args.after)
    cmds = [[*base, "--unlock"]]
    main_cmd = [*base, "--cores", str(args.cores), "--rerun-incomplete", *extra]
    forced = (["merge"] if holes else []) + (theory_readers(cfg) if counts["no_theory"] else [])
    if forced:
        main_cmd += ["--forcerun", *forced]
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
