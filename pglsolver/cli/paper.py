"""Job entry point of the paper workflow (workflow/rules/paper.smk):
``python -m pglsolver.cli.paper STAGE ... --log LOG``.

Stages: ``figure LABEL`` (a figure of :mod:`pglsolver.paper.registry`: its pictures and
numbers, :func:`pglsolver.paper.jobs.make_figure`; ``--spec``: its parameters and inputs as
JSON, :meth:`pglsolver.paper.jobs.FigureJob.spec`), ``simulate LABEL`` (the simulation a figure
is computed from), ``sequence`` (a run with snapshot times, its spec as JSON on stdin:
:func:`pglsolver.study.sequence.run_sequence`) and ``page`` (docs/paper.md from the numbers).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence


def build_parser() -> argparse.ArgumentParser:
    """The parser of the paper jobs (one subcommand per stage)."""
    p = argparse.ArgumentParser(prog="python -m pglsolver.cli.paper", description=__doc__)
    sub = p.add_subparsers(dest="stage", required=True)
    f = sub.add_parser("figure", help="a figure's pictures and numbers")
    f.add_argument("label")
    f.add_argument("--out-dir", required=True)
    f.add_argument("--spec", default=None, help="JSON: {params, inputs} (default: the "
                   "figure's declared parameters, no inputs)")  # fmt: skip
    f.add_argument("--dpi", type=int, default=90)
    f.add_argument("--config-hash", default=None)
    m = sub.add_parser("simulate", help="the simulation a figure is computed from")
    m.add_argument("label")
    m.add_argument("--out", required=True)
    s = sub.add_parser("sequence", help="a run with snapshot times (spec as JSON on stdin)")
    s.add_argument("--out", required=True)
    g = sub.add_parser("page", help="docs/paper.md from the numbers")
    g.add_argument("--numbers-dir", required=True)
    g.add_argument("--out", required=True)
    g.add_argument("--notes", default=None, help="YAML file: figure label -> text after its table")
    for q in (f, m, s, g):
        q.add_argument("--log", required=True)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run one paper job with its log in ``--log``; returns the exit code."""
    import matplotlib

    matplotlib.use("Agg")
    from pglsolver.cli.job import log_to

    args = build_parser().parse_args(argv)
    with log_to(args.log) as log:
        if args.stage == "figure":
            from pglsolver.paper.jobs import make_figure

            spec = json.loads(args.spec) if args.spec else {}
            make_figure(args.label, args.out_dir, spec.get("params"), spec.get("inputs"),
                        dpi=args.dpi, config_hash=args.config_hash)  # fmt: skip
        elif args.stage == "simulate":
            from pglsolver.paper.jobs import simulate

            simulate(args.label, args.out)
        elif args.stage == "sequence":
            from pglsolver.study.sequence import run_sequence

            spec = json.loads(sys.stdin.read())
            ds = run_sequence(spec["run"], spec["times"], args.out,
                              series_every=spec.get("series_every"))  # fmt: skip
            log.info("sequence %s: t_reached %g, wall %.1f s", args.out, ds.attrs["t_reached"],
                     ds.attrs["wall_time"])  # fmt: skip
        else:
            from pglsolver.paper.numbers import read_notes
            from pglsolver.paper.page import write_page

            write_page(args.numbers_dir, args.out, read_notes(args.notes))
    return 0


if __name__ == "__main__":
    sys.exit(main())
