"""``pgl explore``: the explorer page of a cube (what rule explorer writes beside every cube)."""

from __future__ import annotations

import argparse
from pathlib import Path

#: accepted --thumb range (pixels a side of each point's embedded field image)
THUMB_RANGE = (8, 256)


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl explore``."""
    p = subparsers.add_parser(
        "explore",
        help="write a self-contained HTML page to look at every point of a cube",
        description="Write one HTML page (works offline: data, images and script inline) with "
        "the phase diagram of every panel of CUBE (each b, start, ...). Hovering over a cell "
        "shows that point, clicking pins it: its final Re psi, class, confidence, status, stop "
        "reason, the time reached, the rule and features that decided its class, and the "
        "`pgl run` line that solves it again. Check boxes filter by class and status.",
    )
    p.add_argument("cube", help="result cube (netCDF, cube.nc; or points.nc)")
    p.add_argument("-o", "--output", help="page to write (default: explorer.html beside CUBE)")
    p.add_argument(
        "--thumb",
        type=int,
        default=64,
        help=f"largest side of each point's field image in pixels, {THUMB_RANGE[0]}-"
        f"{THUMB_RANGE[1]} (larger fields are block-averaged; default 64)",
    )
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Check the inputs, write the page, print its path and size."""
    from pglsolver.cli.checks import input_file, output_file
    from pglsolver.errors import ParameterError
    from pglsolver.figures.jobs import write_explorer_file

    input_file(args.cube, "cube", "cube", "points")
    if not THUMB_RANGE[0] <= args.thumb <= THUMB_RANGE[1]:
        lo, hi = THUMB_RANGE
        raise ParameterError("--thumb", args.thumb, f"must be in {lo}..{hi}")
    out = output_file(args.output or Path(args.cube).with_name("explorer.html"), "--output",
                      (".html", ".htm"))  # fmt: skip
    write_explorer_file(args.cube, out, thumb=args.thumb)
    print(f"{out}: {out.stat().st_size / 1e6:.2f} MB")
    return 0
