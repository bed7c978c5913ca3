"""``pgl drift``: interface velocity from run files (speed) and eq2_1 fits of lab data (CSV)."""

from __future__ import annotations

import argparse
import os

from pglsolver.analysis.drift import measure, theory_drift
from pglsolver.analysis.lab_fits import CSV_KINDS, fit_csv


def add_parser(subparsers) -> None:
    """Register ``drift measure`` and ``drift fit`` on the ``pgl`` parser."""
    p = subparsers.add_parser(
        "drift",
        help="interface drift: measure v from runs, fit the relaxation model to lab data",
        description="Interface drift under the added subharmonic forcing q exp(i Phi) (paper "
        "label eq_11): its speed v = q alpha sin(Phi - Phi0) (label speed), and the "
        "experiment's relaxation model dX/dt = -X/tau + q alpha sin(Phi - Phi0) (label eq2_1).",
    )
    sub = p.add_subparsers(dest="drift_command", metavar="SUBCOMMAND", required=True)
    m = sub.add_parser(
        "measure",
        help="v +- stderr of two-interface runs, with the theory value",
        description="Velocity of the rising interface of runs started from 'init: interface' "
        "(two straight interfaces along y): v = -Lx/(4R) d<A>/dt, the slope of mean_locked "
        "fitted over the late part of the run; theory q alpha sin(Phi - Phi0) (speed).",
    )
    m.add_argument("runs", nargs="+", metavar="RUN.nc",
                   help="run files of pglsolver.numerics.solver")  # fmt: skip
    m.add_argument("--t-min", type=float, default=None,
                   help="fit from this time on (default: the late half of each run)")  # fmt: skip
    m.add_argument("--no-theory", action="store_true", help="skip the theory value")
    m.add_argument("--plot", default=None, metavar="PNG",
                   help="plot v vs q (and vs Phi) with the theory curve")  # fmt: skip
    m.set_defaults(func=_measure)
    f = sub.add_parser(
        "fit",
        help="fit the relaxation model dX/dt = -X/tau + q alpha sin(Phi - Phi0) to a CSV file",
        description="Fit the experiment model eq2_1 to a CSV file with a header row. Columns "
        "by kind: stationary 'Phi,X' (Phi in rad), relaxation 't,mu', response 'delta_f,X_m'; "
        "an optional 'sigma' column gives one-sigma errors of the second column. Lines "
        "starting with '#' are skipped.",
    )
    f.add_argument("csv", metavar="DATA.csv")
    f.add_argument("--kind", choices=list(CSV_KINDS), required=True)
    f.add_argument(
        "--q", type=float, default=None,
        help="subharmonic amplitude: gives alpha (response; stationary with --tau)",
    )  # fmt: skip
    f.add_argument("--tau", type=float, default=None,
                   help="relaxation time (stationary: alpha = X_max/(q tau))")  # fmt: skip
    f.add_argument("--plot", default=None, metavar="PNG", help="plot data and fit here")
    f.set_defaults(func=_fit)


def _measure(args: argparse.Namespace) -> int:
    rows = []
    for path in args.runs:
        m = measure(path, t_min=args.t_min)
        rows.append(m)
        line = (
            f"{path}: q={m.q:g} Phi={m.Phi:.6g}  v={m.v:+.6e} +- {m.stderr:.2e}"
            f"  (t >= {m.t_min:g}, {m.n_samples} samples)"
        )
        if not args.no_theory:
            th = m.theory
            line += f"  theory={th:+.6e}"
            if m.q:
                line += f"  (v - theory)/(q alpha)={_rel(m, th):+.2e}"
        print(line)
    if args.plot:
        from pglsolver.figures.drift import plot_velocity  # matplotlib only when asked to plot

        plot_velocity(rows, path=args.plot)
        print(f"plot written to {args.plot}")
    return 0


def _rel(m, th: float) -> float:
    return (m.v - th) / (m.q * theory_drift(m.omega, m.gamma, m.b).alpha)


def _fit(args: argparse.Namespace) -> int:
    from pglsolver.figures.drift import format_pm, plot_fit  # matplotlib: only `drift fit`

    data, res = fit_csv(args.csv, args.kind, q=args.q, tau=args.tau)
    n = len(next(iter(data.values())))
    print(f"{args.csv}: {args.kind} fit (eq2_1) of {n} points")
    for k, v in res.values.items():
        print(f"{k} = {format_pm(v, res.stderr[k])}   ({v:.8g} +- {res.stderr[k]:.3g})")
    if args.plot:
        title = f"{args.kind} fit (eq2_1): {os.path.basename(args.csv)}"
        plot_fit(data, res, args.kind, title=title, path=args.plot)
        print(f"plot written to {args.plot}")
    return 0
