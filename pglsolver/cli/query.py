"""``pgl query``: print points of a result cube, by axis values or by pattern class."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from pglsolver.errors import QueryError
from pglsolver.io import STATUS_FLAGS
from pglsolver.study.axes import ALL_AXES, STUDY_AXES, SWEEP, SWEEPS, axis_param


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl query``."""
    p = subparsers.add_parser(
        "query",
        help="print points of a result cube",
        description="Select points of a cube by axis values (exact grid values, or the nearest "
        "with --nearest) and/or by class; print them as a table, CSV or JSON.",
    )
    p.add_argument("cube", help="result cube (netCDF, cube.nc)")
    add_axis_flags(p)
    p.add_argument("--nearest", action="store_true", help="take the nearest grid value")
    p.add_argument("--pattern", help="keep the points of this class (e.g. hexagons)")
    p.add_argument(
        "--status",
        help=f"keep the points of this status (one of {', '.join(STATUS_FLAGS)}; not_applicable: "
        "the start does not exist there, s <= 1)",
    )
    p.add_argument(
        "--features",
        action="store_true",
        help="print every column: the classifier's features too (default: the point, pattern, "
        "confidence, status, t_reached, failure_reason, run_file)",
    )
    p.add_argument(
        "--format",
        choices=("table", "csv", "json"),
        default="table",
        help="output format: an aligned table, CSV or JSON records",
    )
    p.add_argument(
        "--as-command",
        action="store_true",
        help="print, for each matching point, the `pgl run` line that reproduces its solve "
        "(run it in the directory the study ran in: a hysteresis point starts from its "
        "predecessor's state file)",
    )
    p.add_argument(
        "--seeds",
        action="store_true",
        help="print each cell's class fractions over its seeds instead of the points (a study "
        "with several seeds): n_seeds, one fraction_<class> column per class that occurs, the "
        "majority class and seed_dependent (1: the seeds disagree); the axis flags pick cells, "
        "--pattern the cells of that majority class",
    )
    p.set_defaults(func=run)
    return p


def add_axis_flags(p: argparse.ArgumentParser) -> None:
    """One flag per possible cube axis (:data:`~pglsolver.study.axes.ALL_AXES`: the models'
    axes, epsilon, init and seed), its help from the axis's declaration
    (:func:`~pglsolver.study.axes.axis_param`), and ``--sweep``; a flag of an axis the cube
    lacks is refused by the query with the cube's axes named."""
    for a in ALL_AXES:
        decl = axis_param(a)
        p.add_argument(f"--{a}", type=decl.kind, help=f"value of the {decl.long_name}")
    p.add_argument(f"--{SWEEP}", choices=SWEEPS, help=f"value of the {STUDY_AXES[SWEEP].long_name}")


def axis_selection(args: argparse.Namespace) -> dict[str, Any]:
    """The axis values given on the command line (finite numbers checked)."""
    from pglsolver.cli.checks import finite

    sel = {a: getattr(args, a) for a in (*ALL_AXES, SWEEP) if getattr(args, a, None) is not None}
    for a, v in sel.items():
        if isinstance(v, float):
            finite(a, v)
    return sel


def _recorded_config(cube: str, text: str | None) -> dict[str, Any]:
    """The study config a cube records in its ``study_config`` attribute, as a mapping; a cube
    without one, or with one that is not a YAML mapping, raises :class:`QueryError` saying so."""
    import yaml

    from pglsolver.io import yaml_document

    fix = "re-make the cube with `snakemake` (or `pgl merge`) from the study's config"
    if not text:
        raise QueryError(f"{cube} records no study_config: --as-command needs it; {fix}")
    try:
        raw = yaml_document(text, "study_config")
    except yaml.YAMLError as exc:
        where = getattr(exc, "problem_mark", None)
        at = f" (line {where.line + 1})" if where is not None else ""
        raise QueryError(f"{cube}: its study_config is not valid YAML{at}; {fix}") from None
    if not isinstance(raw, dict):
        raise QueryError(f"{cube}: its study_config is not a mapping of settings; {fix}")
    return raw


def _seed_table(args: argparse.Namespace, sel: dict[str, Any]) -> Any:
    """The cells of ``--seeds`` (:func:`pglsolver.cube.seeds.fractions_table`) that match."""
    import numpy as np

    from pglsolver.cube.read import open_cube
    from pglsolver.cube.seeds import fractions_table, has_seeds

    clash = [f for f, v in (("--status", args.status), ("--features", args.features),
                            ("--as-command", args.as_command), ("--nearest", args.nearest))
             if v]  # fmt: skip
    if clash:
        raise QueryError(f"--seeds prints cells, not points: it takes no {', '.join(clash)}")
    with open_cube(args.cube) as ds:
        if "seed" in sel:
            raise QueryError("--seeds: the fractions are over the seeds; drop --seed")
        if not has_seeds(ds):
            n = ds.sizes.get("seed", 0)
            raise QueryError(f"{args.cube} has {n} seed{'s' * (n != 1)}: class fractions over "
                             "seeds need a study with several seeds (grid.seed)")  # fmt: skip
        df = fractions_table(ds)
    for a, v in sel.items():
        if a not in df.columns:
            raise QueryError(f"--{a}: {args.cube} has no {a} axis")
        col = df[a]
        df = df[np.isclose(col.astype(float), v) if isinstance(v, float) else col == v]
    if args.pattern is not None:
        df = df[df["majority"] == args.pattern]
    return df


def run(args: argparse.Namespace) -> int:
    """Print the matching points; exit code 1 (and a line on stderr) when none match."""
    from pglsolver.cube.query import essentials, query, run_files
    from pglsolver.cube.read import open_cube
    from pglsolver.cube.shape import cube_axes

    sel = axis_selection(args)
    if args.seeds:
        return _print(_seed_table(args, sel), args)
    with open_cube(args.cube) as ds:
        df = query(ds, sel, pattern=args.pattern, status=args.status, nearest=args.nearest)
        study_config = ds.attrs.get("study_config")
        axes = cube_axes(ds)
    for note in df.attrs.get("notes", []):
        print(f"pgl query: note: {note}", file=sys.stderr)
    df["run_file"] = run_files(df, args.cube, axes)
    if args.as_command and len(df):
        from pglsolver.study.commands import run_command
        from pglsolver.study.config import load_config

        cfg = load_config(_recorded_config(args.cube, study_config))
        cmds = []
        for _, row in df.iterrows():
            point = {a: row[a] for a in (*ALL_AXES, SWEEP) if a in row.index}  # K: its zeta
            cmds.append(run_command(cfg, point))
        if args.format == "table":  # the lines as they are, to paste into a shell
            print("\n".join(cmds))
            return 0
        df = df[[a for a in axes if a in df.columns]].assign(command=cmds)
    elif not args.features:
        df = essentials(df)
    return _print(df, args)


def _print(df: Any, args: argparse.Namespace) -> int:
    """Print ``df`` in ``args.format``; 1 (and a line on stderr) when it is empty."""
    if not len(df):
        print(f"pgl query: no point of {args.cube} matches", file=sys.stderr)
        return 1
    if args.format == "csv":
        df.to_csv(sys.stdout, index=False)
    elif args.format == "json":  # JSON as json.dumps writes it: "/" not escaped as pandas does
        print(json.dumps(json.loads(df.to_json(orient="records")), indent=1, ensure_ascii=False))
    else:
        print(df.to_string(index=False))
    return 0
