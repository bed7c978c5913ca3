"""``pgl retry``: finish a study after a crash, a kill or failed solves, without recomputing.

What it does, in order: reads the study config as the workflow does; deletes the failure
records of failed points (with their label and drift files) so they are solved again; keeps
the records of not applicable points (their start does not exist there: nothing to retry) and
every finished point (:mod:`pglsolver.study.resume`: a batch rerun links it back instead of
solving it); runs ``snakemake --unlock`` (a kill leaves the directory locked) and then
``snakemake --rerun-incomplete`` with ``--forcerun merge`` when a point has no state file (a
hole: Snakemake alone says "Nothing to be done" while the cube is up to date). Run it when no
other Snakemake works on the same directory.
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
from pathlib import Path

import pglsolver
from pglsolver.io import DRIFT_FILE, LABEL_FILE, STATE_FILE, read_status


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl retry``."""
    p = subparsers.add_parser(
        "retry",
        help="finish a study after a crash or kill; solve failed and missing points again",
        description=__doc__.split("\n\n", 1)[1],
    )
    p.add_argument("config", nargs="+", help="study config(s), as given to --configfile")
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
        "(default none)",
    )
    p.set_defaults(func=run)
    return p


def snakefile(given: Path | None) -> Path:
    """The Snakefile to run: ``given``, else ./Snakefile, else the one next to pglsolver."""
    shipped = Path(pglsolver.__file__).resolve().parents[1] / "Snakefile"
    for cand in (given, Path("Snakefile"), shipped):
        if cand is not None and cand.is_file():
            return cand
    from pglsolver.errors import ParameterError

    raise ParameterError("snakefile", str(given), "no such file (give -s PATH)")


def prepare(cfg: dict, *, retry_failed: bool = True, dry_run: bool = False) -> dict[str, int]:
    """Delete failure records (``retry_failed``) and keep every finished point; the counts
    ``{"finished", "failed", "not_applicable", "missing"}`` (failed points are missing
    afterwards; not_applicable records stay: their start does not exist, a rerun changes
    nothing)."""
    from pglsolver.study import resume
    from pglsolver.study.config import grid, solve_params, study_dir
    from pglsolver.study.points import point_paths

    points = grid(cfg)
    runs = study_dir(cfg) / "runs"
    counts = {"finished": 0, "failed": 0, "not_applicable": 0, "missing": 0}
    for path, point in zip(point_paths(points), points.to_dict("records"), strict=True):
        state = runs / path / STATE_FILE
        if not state.is_file():
            counts["missing"] += 1
            continue
        status = read_status(state)["status"]
        if status == "failed":
            counts["failed"] += 1
            if retry_failed and not dry_run:
                for name in (STATE_FILE, LABEL_FILE, DRIFT_FILE):
                    (state.parent / name).unlink(missing_ok=True)
            continue
        counts["not_applicable" if status == "not_applicable" else "finished"] += 1
        if not dry_run:  # not_applicable is final too; resume.keep decides what it links
            resume.keep(state, solve_params(cfg, point))
    return counts


def release(cfg: dict) -> None:
    """Remove the kept copies :func:`prepare` made that no batch used."""
    from pglsolver.study import resume
    from pglsolver.study.config import grid, solve_params, study_dir
    from pglsolver.study.points import point_paths

    points = grid(cfg)
    runs = study_dir(cfg) / "runs"
    for path, point in zip(point_paths(points), points.to_dict("records"), strict=True):
        resume.release(runs / path / STATE_FILE, solve_params(cfg, point))


def run(args: argparse.Namespace) -> int:
    """Prepare the run directories, unlock, rerun; Snakemake's exit code."""
    from pglsolver.study.config import load_config

    cfg = load_config(args.config)
    counts = prepare(cfg, retry_failed=not args.keep_failed, dry_run=args.dry_run)
    holes = counts["missing"] + (0 if args.keep_failed else counts["failed"])
    print(
        f"{cfg['study']}: {counts['finished']} finished points kept, {counts['failed']} failed "
        f"({'kept' if args.keep_failed else 'retried'}), {counts['missing']} without a state "
        f"file, {counts['not_applicable']} not applicable (kept: their start does not exist)"
    )
    base = [sys.executable, "-m", "snakemake", "-s", str(snakefile(args.snakefile))]
    base += ["--configfile", *map(str, args.config)]
    extra = shlex.split(args.snakemake_args)
    cmds = [[*base, "--unlock"]]
    main_cmd = [*base, "--cores", str(args.cores), "--rerun-incomplete", *extra]
    if holes:
        main_cmd += ["--forcerun", "merge"]
    cmds.append(main_cmd)
    if args.dry_run:
        for c in cmds:
            print(" ".join(c))
        return 0
    try:
        for c in cmds:
            rc = subprocess.run(c, check=False).returncode
            if rc:
                return rc
    finally:
        release(cfg)
    return 0
