"""``pgl plot``: phase diagram, gallery and boundary table of a cube (what rule phase_diagram
does)."""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

#: pglsolver.figures.gallery.SCALES, spelt out so that ``pgl --help`` needs no matplotlib
#: (tests/figures check that the two agree).
SCALES = ("auto", "shared", "per_panel")
#: accepted --dpi range: below 10 nothing is readable, above 1200 a gallery is gigapixels
DPI_RANGE = (10, 1200)


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl plot``."""
    p = subparsers.add_parser(
        "plot",
        help="draw the phase diagram and gallery of a cube, list its class boundaries",
        description="Write phase_diagram.png, phase_diagram.svg, gallery.png and the boundary "
        "table boundaries.csv / boundaries.md of CUBE (theory lines from --theory files, else "
        "computed) and print the table; also hysteresis.png / drift.png of such a study, and "
        "atlas_boundaries.png/.csv, atlas_collapse.png/.csv of a study over b (--b draws one "
        "b plane only).",
    )
    p.add_argument("cube", help="result cube (netCDF, cube.nc)")
    p.add_argument("-d", "--outdir", help="output directory (default: the cube's directory)")
    p.add_argument("--theory", nargs="*", help="theory files (theory/b~<b>.nc); none: computed")
    p.add_argument("--b", type=float, help="draw only this b plane of the cube (an atlas over b)")
    p.add_argument(
        "--dpi",
        type=int,
        default=150,
        help=f"resolution of the PNG figures, {DPI_RANGE[0]}-{DPI_RANGE[1]} (default 150)",
    )
    p.add_argument(
        "--scale",
        choices=SCALES,
        default="auto",
        help="gallery colour scale: one shared scale, one per tile, or shared with weak "
        "tiles on their own scale (auto; default)",
    )
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Draw the figures, write and print the boundary table, list the files written."""
    from pglsolver.cli.checks import input_file, output_file
    from pglsolver.errors import ParameterError

    input_file(args.cube, "cube", "cube")
    for t in args.theory or ():
        input_file(t, "theory", "theory")
    if not DPI_RANGE[0] <= args.dpi <= DPI_RANGE[1]:
        raise ParameterError("--dpi", args.dpi, f"must be in {DPI_RANGE[0]}..{DPI_RANGE[1]}")
    out = Path(args.outdir) if args.outdir else Path(args.cube).parent
    if out.exists() and not out.is_dir():
        raise ParameterError("--outdir", str(out), "is not a directory")
    if not out.exists():  # a new folder for the figures, in an existing place only
        output_file(out, "--outdir")
        out.mkdir()
    output_file(out / "phase_diagram.png", "--outdir")
    if args.b is not None:  # the plane as a cube of its own, drawn as any cube
        with tempfile.TemporaryDirectory() as tmp:
            args.cube = b_plane(args.cube, args.b, Path(tmp) / "plane.nc")
            return _draw(args, out)
    return _draw(args, out)


def b_plane(cube: str | os.PathLike, b: float, out: Path) -> Path:
    """Write the plane ``b`` of ``cube`` (its b dim kept, of length 1) to ``out``; a b the
    cube does not hold is refused, naming the ones it holds."""
    import numpy as np
    import xarray as xr

    from pglsolver.cli.checks import finite
    from pglsolver.cube.merge import cube_encoding
    from pglsolver.errors import ParameterError
    from pglsolver.io import write_atomic

    finite("--b", b)
    with xr.open_dataset(cube, engine="netcdf4") as ds:
        values = ds["b"].values.astype(float) if "b" in ds.dims else np.array([])
        hit = np.flatnonzero(np.isclose(values, b, rtol=0, atol=1e-9))
        if not hit.size:
            held = ", ".join(f"{v:g}" for v in values) or "none (no b axis)"
            raise ParameterError("--b", b, f"is not a b of the cube; it has b = {held}")
        plane = ds.isel(b=[int(hit[0])]).load()
    write_atomic(plane, out, encoding=cube_encoding(plane))
    return out


def _draw(args: argparse.Namespace, out: Path) -> int:
    """The figure jobs of the cube's kinds (:func:`pglsolver.study.kinds.cube_kinds`: what
    the workflow draws for such a study) into ``out``; print the boundary table."""
    import xarray as xr

    from pglsolver.study.kinds import cube_kinds, figure_jobs

    with xr.open_dataset(args.cube, engine="netcdf4") as ds:
        jobs = figure_jobs(cube_kinds(ds))
    paths: list[Path] = []
    for job in jobs:
        outputs = {k: out / v for k, v in job.outputs.items()}
        extra = {"scale": args.scale} if job.name == "gallery" else {}
        job.function()(args.cube, args.theory, outputs, inputs={n: out / n for n in job.needs},
                       dpi=args.dpi, **extra)  # fmt: skip
        paths += outputs.values()
    print("class boundaries along gamma (boundaries.md):")
    print((out / "boundaries.md").read_text())
    for p in paths:
        print(p)
    return 0
