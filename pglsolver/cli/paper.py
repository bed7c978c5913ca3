"""Job entry point of the paper workflow (workflow/rules/paper.smk):
``python -m pglsolver.cli.paper STAGE ... --log LOG``.

Stages: ``theory NAME`` (a theory figure, :func:`pglsolver.figures.paper_theory.theory_figure`),
``drift`` (Fig. interf_speed's simulated points, :func:`pglsolver.paper.numbers.drift_points`),
``sequence`` (a run with snapshot times, its spec as JSON on stdin:
:func:`pglsolver.study.sequence.run_sequence`), ``sequence-figures`` (its panels, series and
numbers), ``phase`` (Fig. phase from a cube) and ``page`` (docs/paper.md from the numbers).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path


def build_parser() -> argparse.ArgumentParser:
    """The parser of the paper jobs (one subcommand per stage)."""
    p = argparse.ArgumentParser(prog="python -m pglsolver.cli.paper", description=__doc__)
    sub = p.add_subparsers(dest="stage", required=True)
    t = sub.add_parser("theory", help="a theory figure and its numbers")
    t.add_argument("name")
    t.add_argument("--out-dir", required=True)
    t.add_argument("--drift", default=None, help="Fig. interf_speed: the drift points file")
    d = sub.add_parser("drift", help="Fig. interf_speed's numerical points")
    d.add_argument("--out", required=True)
    s = sub.add_parser("sequence", help="a run with snapshot times (spec as JSON on stdin)")
    s.add_argument("--out", required=True)
    f = sub.add_parser("sequence-figures", help="panels, series figure and numbers of a run")
    f.add_argument("run")
    f.add_argument("--name", required=True)
    f.add_argument("--out-dir", required=True)
    f.add_argument("--title", default="")
    f.add_argument("--start", default="")
    h = sub.add_parser("phase", help="Fig. phase from a study's cube")
    h.add_argument("cube")
    h.add_argument("--theory", nargs="*", default=[])
    h.add_argument("--source", default="")
    h.add_argument("--out-dir", required=True)
    g = sub.add_parser("page", help="docs/paper.md from the numbers")
    g.add_argument("--numbers-dir", required=True)
    g.add_argument("--out", required=True)
    g.add_argument("--notes", default=None, help="YAML file: figure label -> text after its table")
    for q in (t, d, s, f, h, g):
        q.add_argument("--log", required=True)
    for q in (t, f, h):
        q.add_argument("--dpi", type=int, default=90)
        q.add_argument("--config-hash", default=None)
    return p


def sequence_figures(run: str, name: str, out_dir: str, *, title: str = "", start: str = "",
                     dpi: int = 90, config_hash: str | None = None) -> dict:
    """``<name>.png`` (the panels), ``<name>_series.png`` and ``<name>.json`` of a sequence's
    run file."""
    import xarray as xr

    from pglsolver.figures.paper_theory import figure_meta
    from pglsolver.figures.sequence import sequence_figure, series_figure
    from pglsolver.paper.numbers import sequence_numbers, write_numbers

    ds = xr.load_dataset(run)
    out = Path(out_dir)
    meta = figure_meta(config_hash)
    caption = f"{title}\nstart: {start}" if start else title
    sequence_figure(ds, out / f"{name}.png", title=caption, dpi=dpi, meta=meta)
    series_figure(ds, out / f"{name}_series.png", title=title, dpi=dpi, meta=meta)
    numbers = sequence_numbers(ds, name, start)
    write_numbers(numbers, out / f"{name}.json")
    return numbers


def phase_figure(cube: str, theory: Sequence[str], out_dir: str, source: str, *,
                 dpi: int = 90) -> dict:  # fmt: skip
    """``phase.png`` (the study's phase diagram, its own provenance) and ``phase.json``."""
    from pglsolver.figures.jobs import load_cube, plot_study
    from pglsolver.paper.numbers import phase_numbers, write_numbers

    out = Path(out_dir)
    plot_study(cube, theory, out / "phase.png", dpi=dpi)
    numbers = phase_numbers(load_cube(cube), source)
    write_numbers(numbers, out / "phase.json")
    return numbers


def main(argv: Sequence[str] | None = None) -> int:
    """Run one paper job with its log in ``--log``; returns the exit code."""
    import matplotlib

    matplotlib.use("Agg")
    from pglsolver.cli.job import log_to

    args = build_parser().parse_args(argv)
    with log_to(args.log) as log:
        if args.stage == "theory":
            from pglsolver.figures.paper_theory import theory_figure

            theory_figure(args.name, args.out_dir, dpi=args.dpi, config_hash=args.config_hash,
                          drift=args.drift)  # fmt: skip
        elif args.stage == "drift":
            from pglsolver.paper.numbers import drift_points

            drift_points(args.out)
        elif args.stage == "sequence":
            from pglsolver.study.sequence import run_sequence

            spec = json.loads(sys.stdin.read())
            ds = run_sequence(spec["run"], spec["times"], args.out,
                              series_every=spec.get("series_every"))  # fmt: skip
            log.info("sequence %s: t_reached %g, wall %.1f s", args.out, ds.attrs["t_reached"],
                     ds.attrs["wall_time"])  # fmt: skip
        elif args.stage == "sequence-figures":
            sequence_figures(args.run, args.name, args.out_dir, title=args.title,
                             start=args.start, dpi=args.dpi,
                             config_hash=args.config_hash)  # fmt: skip
        elif args.stage == "phase":
            phase_figure(args.cube, args.theory, args.out_dir, args.source, dpi=args.dpi)
        else:
            from pglsolver.paper.numbers import read_notes
            from pglsolver.paper.page import write_page

            write_page(args.numbers_dir, args.out, read_notes(args.notes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
