"""``pgl refine``: new points at pattern-class boundaries of a result cube (YAML point list)."""

from __future__ import annotations

import argparse
from pathlib import Path

from pglsolver.cli.checks import add_allow_large
from pglsolver.errors import OutputPathError, ParameterError


def add_parser(subparsers) -> None:
    """Register ``refine`` on the ``pgl`` parser."""
    p = subparsers.add_parser(
        "refine",
        help="propose points at pattern-class boundaries of a cube",
        description="Find neighbouring solved points of a result cube along omega and gamma "
        "(at fixed b, q, Phi, init, seed) whose pattern classes differ, and write the "
        "2^levels - 1 equally spaced points inside each such edge as a YAML point list "
        "('points: [{omega, gamma, b, q, Phi, init, seed}, ...]'), canonically rounded, "
        "without points the cube already holds. Repeated rounds of --levels 1 bisect.",
    )
    p.add_argument("cube", metavar="CUBE.nc", help="result cube (pgl merge)")
    p.add_argument(
        "--levels",
        type=int,
        default=1,
        help="subdivisions per boundary edge: 2^levels - 1 new points (default 1)",
    )
    p.add_argument("-o", "--output", default="refine.yaml", help="fragment to write")
    add_allow_large(p)
    p.add_argument("--force", action="store_true",
                   help="replace an existing fragment at the output path (a round's points)")
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from pglsolver.cli.checks import output_file, size
    from pglsolver.cube.read import open_cube
    from pglsolver.cube.refine import boundary_edges, refine_points
    from pglsolver.study.points import write_fragment

    if args.levels < 1:
        raise ParameterError("levels", args.levels, "must be >= 1")
    size("levels", args.levels, 2**args.levels - 1, 1023, args)  # new points per edge
    output_file(args.output, "output", (".yaml", ".yml"))
    if Path(args.output).is_file() and not args.force:  # a refinement round's points
        raise OutputPathError("output", str(args.output), "exists (a fragment of a refinement "
                              "round?); --force replaces it")  # fmt: skip
    cube = open_cube(args.cube)
    try:
        edges = boundary_edges(cube)
        new = refine_points(cube, levels=args.levels)
    finally:
        cube.close()
    write_fragment(new, args.output, source=str(args.cube), levels=args.levels)
    print(
        f"{args.cube}: {len(edges)} boundary edges ({(edges['axis'] == 'omega').sum()} along "
        f"omega, {(edges['axis'] == 'gamma').sum()} along gamma) -> {len(new)} new points "
        f"written to {args.output}"
    )
    return 0
