"""``pgl merge``: build a study's result cube from its run files (what rule merge does)."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl merge``."""
    p = subparsers.add_parser(
        "merge",
        help="merge a study's run and label files into its cube",
        description="Merge <results>/<study>/runs/*/{state,label}.nc of the study CONFIG into "
        "a result cube; points without a state file are kept as not_run, with the reason. "
        "Refused when a state file was computed with other settings or another "
        "numerics_version than the config, or when solved points in runs/ are not in the "
        "config (a refinement fragment left out; --drop-points drops them).",
    )
    p.add_argument(
        "config",
        nargs="+",
        help="study config (YAML), e.g. config/config.yaml; several are merged in order, as "
        "Snakemake's --configfile A B",
    )
    p.add_argument("-o", "--output", help="cube path (default: <results>/<study>/cube.nc)")
    p.add_argument(
        "--points",
        help="point-indexed file (default: points.nc next to the cube; 'none' to skip)",
    )
    p.add_argument(
        "--drop-points",
        action="store_true",
        default=None,
        help="leave out solved points the config does not list (default: refuse; the "
        "config's cube.drop_points)",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=2,
        help="processes reading the point files (default 2; the same cube for any number)",
    )
    from pglsolver.cli.checks import add_force

    add_force(p)
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Validate the config and the outputs, merge, print the status counts."""
    from pglsolver.cli.checks import output_file
    from pglsolver.study.config import load_config
    from pglsolver.study.jobs import merge_study
    from pglsolver.study.layout import POINTS_FILE, StudyLayout

    if args.workers < 1:
        from pglsolver.errors import ParameterError

        raise ParameterError("--workers", args.workers, "must be at least 1")
    cfg = load_config(args.config)
    layout = StudyLayout.of(cfg)
    out = Path(args.output) if args.output else layout.cube
    pts = None if args.points == "none" else Path(args.points or out.with_name(POINTS_FILE))
    outputs = (("output", out, layout.cube, args.output), ("points", pts, layout.points,
                                                             args.points))  # fmt: skip
    for flag, path, own, given in outputs:
        if path is None or not (given or path.parent.is_dir()):
            continue  # the study's folder, made by the merge
        _not_in_runs(flag, path, layout.runs)
        # the study's own cube and points file are what the merge makes: replaced as asked
        force = args.force or path.resolve() == own.resolve()
        output_file(path, flag, (".nc",), force=force)
    if pts is not None and pts.resolve() == out.resolve():
        from pglsolver.errors import OutputPathError

        raise OutputPathError("points", str(pts), "is the cube's path too; give another file")
    ds = merge_study(cfg, out, points_out=pts, drop_points=args.drop_points,
                     workers=args.workers)  # fmt: skip
    print(f"{out}: {ds.attrs['comment']}")
    return 0


def _not_in_runs(flag: str, path: Path, runs: Path) -> None:
    """The merge reads every file under the study's ``runs/``: its outputs go elsewhere."""
    from pglsolver.errors import OutputPathError

    if runs.resolve() in path.resolve().parents:
        raise OutputPathError(flag, str(path), f"is inside {runs}, the merge's input; give "
                              "another file")  # fmt: skip
