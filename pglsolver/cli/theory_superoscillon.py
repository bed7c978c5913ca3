"""``pgl theory superoscillon``: the stable super-oscillons at one (omega, gamma, b) (Fig. sup_osc),
their profiles and the eigenfunctions of their largest eigenvalues, to netCDF and figures."""

from __future__ import annotations

import argparse
import logging

import numpy as np
import xarray as xr

from pglsolver.cf import CONVENTIONS
from pglsolver.cli.checks import finite, output_file

log = logging.getLogger("pglsolver.cli")


def add_superoscillon_parser(sub) -> None:
    """Register ``superoscillon`` on the ``pgl theory`` subparsers."""
    q = sub.add_parser(
        "superoscillon",
        help="the stable super-oscillons at one gamma: profile A, B and leading eigenfunction",
        description="Find every stable axisymmetric super-oscillon of eq1 at (omega, gamma, b) on "
        "its continued branch (Fig. sup_osc; two at omega = 1, gamma = 1.8, b = 4), print A(0) and "
        "the leading eigenvalues (m = 0..3) of each, and write r, A, B and the eigenfunction "
        "(dA, dB) of the largest m = 0 eigenvalue to a CF netCDF file (dim state, r). --plot-a "
        "and --plot-b draw Fig. sup_osc (a) and (b). A few seconds.",
    )
    q.add_argument("--omega", dest="su_omega", type=float, default=1.0, metavar="OMEGA",
                   help="frequency detuning omega (eq1)")
    q.add_argument("--gamma", dest="su_gamma", type=float, default=1.8, metavar="GAMMA",
                   help="forcing amplitude gamma (eq1)")
    q.add_argument("--b", dest="su_b", type=float, default=4.0, metavar="B",
                   help="dispersion ratio b (eq1)")
    q.add_argument("-o", "--output", default="superoscillon.nc", help="output netCDF file")
    q.add_argument("--plot-a", default=None, metavar="PNG", help="Fig. sup_osc (a) here")
    q.add_argument("--plot-b", default=None, metavar="PNG", help="Fig. sup_osc (b) here")
    q.set_defaults(func=run_superoscillon)  # fmt: skip


def states_dataset(states: list[dict]) -> xr.Dataset:
    """The states of :func:`pglsolver.paper.numbers.superoscillon_states` as a CF Dataset."""
    from pglsolver import __version__

    r = np.asarray(states[0]["r"])
    stack = {k: np.vstack([s[k] for s in states]) for k in ("A", "B", "vA", "vB")}
    long = {"A": "profile A (eq2a frame)", "B": "profile B", "vA": "eigenfunction dA of the "
            "largest m = 0 eigenvalue", "vB": "eigenfunction dB"}  # fmt: skip
    ds = xr.Dataset(
        {k: (("state", "r"), v, {"long_name": long[k], "units": "1"}) for k, v in stack.items()},
        coords={"r": ("r", r, {"long_name": "radius", "units": "1"}),
                "state": ("state", np.arange(len(states)))},
    )
    ds["A0"] = ("state", [s["A0"] for s in states], {"long_name": "A(0)", "units": "1"})
    ds["lam"] = ("state", [s["lam"] for s in states],
                 {"long_name": "largest m = 0 eigenvalue", "units": "1"})  # fmt: skip
    ds["lam_m"] = (("state", "m"), np.array([s["lam_m"] for s in states]),
                   {"long_name": "leading eigenvalue of azimuthal number m (m = 1: next to the "
                    "translation mode)", "units": "1"})  # fmt: skip
    s0 = states[0]
    ds.attrs = {"Conventions": CONVENTIONS, "omega": s0["omega"], "gamma": s0["gamma"],
                "b": s0["b"], "source": f"pglsolver {__version__} theory superoscillon",
                "title": "Stable super-oscillons of eq1 (Fig. sup_osc)"}  # fmt: skip
    return ds


def run_superoscillon(args: argparse.Namespace) -> int:
    from pglsolver.io import write_atomic
    from pglsolver.paper.numbers import superoscillon_states
    from pglsolver.theory import TheoryError

    for name in ("su_omega", "su_gamma", "su_b"):
        finite(name.removeprefix("su_"), getattr(args, name))
    output_file(args.output, "output", (".nc",))
    for flag in ("plot_a", "plot_b"):
        if getattr(args, flag):
            output_file(getattr(args, flag), flag.replace("_", "-"), (".png", ".pdf", ".svg"))
    states = superoscillon_states(args.su_omega, args.su_gamma, args.su_b)
    if not states:
        raise TheoryError(f"gamma={args.su_gamma!r}: no stable super-oscillon at "
                          f"omega={args.su_omega!r}, b={args.su_b!r}")  # fmt: skip
    for i, s in enumerate(states):
        lam = ", ".join(f"{v:.6f}" for v in s["lam_m"])
        print(f"state {i}: A(0)={s['A0']:.6f} A(inf)={s['A_inf']:.6f} lambda0={s['lam']:.6f} "
              f"(m = 0..3: {lam})")  # fmt: skip
    write_atomic(states_dataset(states), args.output)
    if args.plot_a or args.plot_b:
        import matplotlib

        matplotlib.use("Agg")
        from pglsolver.figures.paper import eigenfunction_figure, profile_figure
        from pglsolver.figures.style import provenance

        if args.plot_a:
            profile_figure(states, args.plot_a, meta=provenance())
        if args.plot_b:
            eigenfunction_figure(states, args.plot_b, meta=provenance())
    log.info("wrote %s: %d stable states", args.output, len(states))
    return 0
