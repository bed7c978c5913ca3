"""``pgl show``: one run drawn (final field, snapshots, diagnostics, label history), from its run
file or as a point of a cube."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

#: accepted --dpi range (as pgl plot)
DPI_RANGE = (10, 1200)


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``pgl show``."""
    from pglsolver.cli.query import add_axis_flags

    p = subparsers.add_parser(
        "show",
        help="draw one run: final field, snapshots, diagnostics over time, label history",
        description="Draw one run in one figure: its final Re psi and |psi|, its stored "
        "snapshots, the time series of its diagnostics (mean |psi|^2, the relative rate of "
        "change, the areas of the two flat phases) and its in-run labels (the label-stability "
        "stop). FILE is a run file (pgl run, a study's state.nc), or a cube (cube.nc, points.nc) "
        "with axis flags that pick one point: its run file beside the cube is drawn when it "
        "exists, else its final field from the cube.",
    )
    p.add_argument("file", help="run file, or cube with axis flags picking one point")
    p.add_argument(
        "-o",
        "--output",
        help="figure to write (.png, .pdf or .svg; default: "
        "FILE with .png for a run file, show_<point>.png beside the cube for a cube point)",
    )
    add_axis_flags(p)
    p.add_argument("--nearest", action="store_true", help="take the nearest grid value")
    p.add_argument(
        "--dpi",
        type=int,
        default=100,
        help=f"resolution of a PNG, {DPI_RANGE[0]}-{DPI_RANGE[1]} (default 100)",
    )
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Check the inputs, draw the figure, print its path and what it shows."""
    from pglsolver.cli.checks import input_file, output_file
    from pglsolver.cli.query import axis_selection
    from pglsolver.errors import ParameterError
    from pglsolver.io import file_kind

    if not DPI_RANGE[0] <= args.dpi <= DPI_RANGE[1]:
        raise ParameterError("--dpi", args.dpi, f"must be in {DPI_RANGE[0]}..{DPI_RANGE[1]}")
    kind = file_kind(args.file)
    sel = axis_selection(args)
    if kind == "failure":
        from pglsolver.io import read_status

        st = read_status(args.file)
        raise ParameterError(
            "file",
            args.file,
            f"is a failure record (status {st['status']}: "
            f"{st.get('failure_reason', '')}); it has no field to draw",
        )
    input_file(args.file, "file", "run", "cube", "points")
    if kind == "run" and sel:
        raise ParameterError(
            f"--{next(iter(sel))}",
            next(iter(sel.values())),
            "picks a point of a cube; FILE is a run file",
        )
    suffixes = (".png", ".pdf", ".svg")
    if kind == "run":
        out = output_file(args.output or Path(args.file).with_suffix(".png"), "--output", suffixes)
        what = show_run_file(args.file, out, dpi=args.dpi)
    else:
        if not sel:
            raise ParameterError(
                "file",
                args.file,
                "is a cube: pick a point with axis flags (e.g. --omega 1.25 --gamma 2.1)",
            )
        what, out = show_cube_point(args.file, sel, args.output, nearest=args.nearest, dpi=args.dpi)
    print(f"{out}: {what}")
    return 0


def _label_beside(state: Path) -> dict | None:
    """The label of a run file from its label file (a study's label.nc, pgl classify's
    <stem>.label.nc), if there is one."""
    import xarray as xr

    from pglsolver.analysis.classify import label_path
    from pglsolver.figures.runview import label_of

    for p in (state.with_name("label.nc"), label_path(state)):
        if p.is_file() and p != state:
            with xr.open_dataset(p, engine="netcdf4") as lab:
                return label_of(lab)
    return None


def show_run_file(path: str | Path, out: str | Path, *, where: str = "", dpi: int = 100) -> str:
    """Draw the run file ``path`` to ``out``; the label from its label file, else the classifier
    run now (default settings). Returns a summary line."""
    import xarray as xr

    from pglsolver.figures.runview import run_figure

    path = Path(path)
    label = _label_beside(path)
    with xr.open_dataset(path, engine="netcdf4") as ds:
        ds = ds.load()
    if label is None:
        from pglsolver.analysis.classify import classify, theory_point
        from pglsolver.io import read_psi

        _, psi, box = read_psi(path)
        tp = theory_point(ds.attrs)
        kw = dict(zip(("omega", "gamma", "b"), tp, strict=True)) if tp else {}
        lab = classify(psi, box, **kw)
        label = {"pattern": lab.pattern, "confidence": lab.confidence,
                 "reason": f"classified now, default settings: {lab.reason}"}  # fmt: skip
    run_figure(ds, out, label=label, where=where or str(path), dpi=dpi)
    snaps = ds.sizes.get("t_snap", 0)
    return (f"{label['pattern']} ({label['confidence']:.2f}), status {ds.attrs.get('status')}, "
            f"t {ds.attrs.get('t_reached')}, {ds.sizes.get('time', 0)} diagnostics samples, "
            f"{snaps} snapshots, {ds.sizes.get('label_time', 0)} in-run labels")  # fmt: skip


def show_cube_point(
    cube: str | Path,
    sel: dict,
    output: str | Path | None,
    *,
    nearest: bool = False,
    dpi: int = 100,
) -> tuple[str, Path]:
    """Draw the one point of ``cube`` that ``sel`` picks: its run file beside the cube, else its
    final field from the cube. Returns (summary, figure path)."""
    import numpy as np
    import xarray as xr

    from pglsolver.analysis.patterns import pattern_name
    from pglsolver.cli.checks import output_file
    from pglsolver.cube.query import query
    from pglsolver.cube.shape import figure_axes
    from pglsolver.errors import QueryError
    from pglsolver.figures.runview import run_figure
    from pglsolver.io import SOLVED_STATUSES, run_dataset
    from pglsolver.study.layout import StudyLayout
    from pglsolver.study.points import point_path

    with xr.open_dataset(cube, engine="netcdf4") as ds:
        df = query(ds, sel, nearest=nearest)
        for note in df.attrs.get("notes", []):
            print(f"pgl show: note: {note}", file=sys.stderr)
        if len(df) != 1:
            axes = [a for a in figure_axes(ds) if a in df.columns and df[a].nunique() > 1]
            raise QueryError(f"{len(df)} points of {cube} match; pick one (also give "
                             f"{', '.join('--' + a for a in axes)})")  # fmt: skip
        row = df.iloc[0]
        point = {a: row[a] for a in figure_axes(ds) if a in df.columns}
        name = point_path(point).replace("/", "_").replace("~", "")
        out = output_file(output or Path(cube).with_name(f"show_{name}.png"), "--output",
                          (".png", ".pdf", ".svg"))  # beside the cube, as a run file's figure
        state = StudyLayout.of_cube(cube).state(point)
        where = f"{cube}: {', '.join(f'{k}={v}' for k, v in point.items())}"
        if state.is_file() and str(row["status"]) in SOLVED_STATUSES:
            return show_run_file(state, out, where=f"{where}; its run file {state}", dpi=dpi), out
        if str(row["status"]) not in SOLVED_STATUSES or "psi_re" not in ds:
            raise QueryError(
                f"{where}: status {row['status']} and no run file at {state}; nothing to draw"
            )
        p = ds.sel({a: v for a, v in point.items() if a in ds.dims}) if "point" not in ds.dims \
            else ds.isel(point=int(df.index[0]))  # fmt: skip
        p = p.squeeze()
        attrs = {k: (v.item() if hasattr(v, "item") else v) for k, v in point.items()}
        attrs.update(status=str(row["status"]), t_reached=float(row.get("t_reached", np.nan)),
                     stop_reason="not in the cube (no run file)")  # fmt: skip
        box = (
            float(ds["x"][-1] - ds["x"][0]) * ds.sizes["x"] / (ds.sizes["x"] - 1),
            float(ds["y"][-1] - ds["y"][0]) * ds.sizes["y"] / (ds.sizes["y"] - 1),
        )
        run = run_dataset({"psi_re": p["psi_re"].values, "psi_im": p["psi_im"].values}, box,
                          attrs)  # fmt: skip
        label = {"pattern": pattern_name(int(p["pattern"])), "confidence": float(p["confidence"]),
                 "reason": ""}  # fmt: skip
    run_figure(run, out, label=label, where=f"{where} (from the cube: no run file)", dpi=dpi)
    summary = f"{label['pattern']} ({label['confidence']:.2f}), status {row['status']}"
    return f"{summary}, field only", out
