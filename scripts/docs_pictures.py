"""Redraw the committed pictures of a study from its results, at the docs' size.

    python scripts/docs_pictures.py results/default docs/default
    python scripts/docs_pictures.py results/hysteresis docs/figures --prefix hysteresis_
    python scripts/docs_pictures.py results/default docs/default --explorer-shot --points-csv

Draws phase_diagram.png, gallery.png (and hysteresis.png / drift.png / atlas_*.png of such a
study) and the boundary table from ``<results>/cube.nc`` and its theory files at ``--dpi``
(90), stamped with what they were made with (:func:`pglsolver.figures.style.provenance`:
tests/docs check the stamps against the code), and stores a PNG above ``--max-kb`` as a
256-colour palette PNG with the same stamps. ``--explorer-shot`` also writes the explorer page
of the cube and a screenshot of it in headless Chromium (a point pinned), with its size and
load time.
"""

from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

from PIL import Image, PngImagePlugin


def shrink(path: Path, max_kb: int) -> None:
    """A PNG above ``max_kb`` kB becomes a 256-colour palette PNG, its text chunks kept."""
    if path.stat().st_size <= max_kb * 1024:
        return
    img = Image.open(path)
    info = PngImagePlugin.PngInfo()
    for k, v in img.info.items():
        if isinstance(v, str):
            info.add_text(k, v)
    small = img.convert("RGB").quantize(256, method=Image.Quantize.MEDIANCUT, dither=0)
    small.save(path, optimize=True, pnginfo=info)


def stamp(png: Path, cube: Path) -> None:
    """Write the cube's :func:`~pglsolver.figures.style.provenance` into a PNG's text chunks."""
    import xarray as xr

    from pglsolver.figures.style import provenance

    with xr.open_dataset(cube) as ds:
        meta = provenance(ds)
    info = PngImagePlugin.PngInfo()
    for k, v in meta.items():
        info.add_text(k, v)
    Image.open(png).save(png, pnginfo=info)


def explorer_shot(cube: Path, out: Path, cell: str | None) -> dict:
    """The explorer page of ``cube`` (beside it), a screenshot with one point pinned, the
    page's size and its load time in headless Chromium (median of 3 loads)."""
    from headless import Browser

    from pglsolver.figures.jobs import write_explorer_file

    page = cube.with_name("explorer.html")
    t0 = time.perf_counter()
    write_explorer_file(cube, page)
    build = time.perf_counter() - t0
    loads, ready = [], []
    with Browser(width=1500, height=1000) as b:
        for _ in range(3):
            loads.append(b.open(page))
            ready.append(float(b.evaluate("document.body.dataset.ready")))
        cell = cell or b.evaluate("document.querySelector('rect.cell').id")
        xy = b.evaluate(
            f"(function(){{var e=document.getElementById('{cell}').getBoundingClientRect();"
            "return [e.x+e.width/2,e.y+e.height/2]})()"
        )
        b.click(*xy)
        b.screenshot(out)
        shown = b.evaluate("document.getElementById('d-where').textContent")
    stamp(out, cube)
    return {
        "page": str(page),
        "bytes": page.stat().st_size,
        "build_s": round(build, 1),
        "load_s_median": round(sorted(loads)[1], 2),
        "ready_ms_median": sorted(ready)[1],
        "pinned": shown,
    }


def write_lines_csv(cube: Path, theory: list[Path], dst: Path) -> None:
    """γ of lines 1–7 (columns line1..line7, NaN where a line does not exist) at each ω of the
    cube, interpolated linearly in the study's theory files (their ω are 5–20× denser); with
    a column b when there are several (a study over b)."""
    import numpy as np
    import pandas as pd
    import xarray as xr

    frames = []
    with xr.open_dataset(cube) as c:
        omega = np.unique(c["omega"].values)
    for path in theory:
        with xr.open_dataset(path) as t:
            cols = {"b": float(t.attrs["b"]), "omega": omega}
            for k in t["line"].values:
                g = t["gamma"].sel(line=k)
                cols[f"line{int(k)}"] = g.interp(omega=omega).values
        frames.append(pd.DataFrame(cols))
    df = pd.concat(frames, ignore_index=True)
    df = df.drop(columns="b") if len(frames) == 1 else df
    df.to_csv(dst, index=False, float_format="%.6g")
    print(dst, dst.stat().st_size)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path, help="the study's results folder (holds cube.nc)")
    ap.add_argument("docs", type=Path, help="the docs folder to write into")
    ap.add_argument("--prefix", default="", help="file name prefix (hysteresis_, ...)")
    ap.add_argument("--dpi", type=int, default=90)
    ap.add_argument("--max-kb", type=int, default=350)
    ap.add_argument("--explorer-shot", action="store_true")
    ap.add_argument("--cell", help="id of the cell to pin in the screenshot (cell-P-K)")
    ap.add_argument("--points-csv", action="store_true",
                    help="also write every point's class and status (pgl query --format csv) as "
                         "points.csv, the table the docs tests count from")  # fmt: skip
    args = ap.parse_args()

    from pglsolver.cli import main as pgl

    cube = args.results / "cube.nc"
    theory = sorted((args.results / "theory").glob("b~*.nc"))
    tmp = args.docs / ".redraw"
    tmp.mkdir(parents=True, exist_ok=True)
    argv = ["plot", str(cube), "-d", str(tmp), "--dpi", str(args.dpi)]
    if theory:
        argv += ["--theory", *map(str, theory)]
    assert pgl(argv) == 0
    for name in ("phase_diagram.png", "gallery.png", "hysteresis.png", "drift.png",
                 "boundaries.md", "boundaries.csv", "atlas_boundaries.png", "atlas_boundaries.csv",
                 "atlas_collapse.png", "atlas_collapse.csv"):  # fmt: skip
        src = tmp / name
        if src.is_file():
            dst = args.docs / (args.prefix + name)
            if name == "hysteresis.png" and args.prefix == "hysteresis_":
                dst = args.docs / name
            shutil.move(src, dst)
            if dst.suffix == ".png":
                shrink(dst, args.max_kb)
            print(dst, dst.stat().st_size)
    shutil.rmtree(tmp)
    if args.points_csv:
        import contextlib
        import io

        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            assert pgl(["query", str(cube), "--format", "csv"]) == 0
        import pandas as pd

        table = pd.read_csv(io.StringIO(buf.getvalue()))
        axes = ("b", "q", "Phi", "init", "seed", "sweep")
        drop = ["run_file", *(a for a in axes if a in table and table[a].nunique() == 1)]
        dst = args.docs / f"{args.prefix}points.csv"
        table.drop(columns=drop).to_csv(dst, index=False)
        print(dst, dst.stat().st_size)
        if theory:  # lines 1-7 at the grid's omega, for the docs tests' region counts
            write_lines_csv(cube, theory, args.docs / f"{args.prefix}lines.csv")
    if args.explorer_shot:
        shot = args.docs / (args.prefix + "explorer.png")
        facts = explorer_shot(cube, shot, args.cell)
        shrink(shot, args.max_kb)
        print(json.dumps(facts))


if __name__ == "__main__":
    main()
